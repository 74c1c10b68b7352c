//! The latency table: each stage of the operator's path over the last 10 s.

use embody_robot::LatencyStage;

use crate::workstation::LatencyFigures;

/// Each stage of the operator's path over the last 10 s, as the session measured it.
pub(super) fn latency_ui(ui: &mut egui::Ui, latency: &LatencyFigures) {
    ui.strong("Latency, last 10 s");
    egui::Grid::new("latency stages")
        .striped(true)
        .show(ui, |ui| {
            for heading in ["stage", "median", "p99", "samples"] {
                ui.strong(heading);
            }
            ui.end_row();
            for stage in LatencyStage::ALL {
                ui.label(stage.label());
                match latency.stage(stage) {
                    Some(f) => {
                        ui.label(format!("{:.1} ms", f.median_secs * 1000.0));
                        ui.label(format!("{:.1} ms", f.p99_secs * 1000.0));
                        ui.label(f.samples.to_string());
                    }
                    None => {
                        ui.label(no_figure(stage));
                        ui.label("");
                        ui.label("0");
                    }
                }
                ui.end_row();
            }
        });
}

/// Why a stage has no figure.
fn no_figure(stage: LatencyStage) -> &'static str {
    match stage {
        LatencyStage::CommandToState | LatencyStage::HeadCommandToState => "no motion yet",
        LatencyStage::CameraToHeadsetUpload | LatencyStage::CameraToHeadsetShown => "no headset",
        _ => "none yet",
    }
}
