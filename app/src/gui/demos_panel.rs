//! Recording demonstrations and the folder they go to: Record / Stop with the object and box
//! positions, the list with each file's length or error, rename, delete, import, and the plots.

use embody_lbd::FrameSource;
use embody_robot::{ExportOptions, Exported, Recording};

use super::choices::{PointChoice, PointSource};
use super::{Notice, PanelCx, show_notice};
use crate::workstation::{
    DemoLibrary, DemonstrateRequest, Demonstrated, HandCurves, Pending, SessionError,
};

/// Demonstrations "Demonstrate for me" gives unless the operator asks for another number: as
/// many as training needs for its default K range.
const DEFAULT_DEMONSTRATIONS: usize = 6;

/// The demonstrations: recording them, and the folder's files.
pub(super) struct DemosPanel {
    /// The selected demonstration (for its rename).
    selected: Option<usize>,
    rename_to: String,
    import_from: String,
    pub(super) notice: Notice,
    recording: Option<Pending<Recording>>,
    /// The operator's note for the next recording (kept in its label).
    note: String,
    /// The LeRobot dataset the Export button writes to.
    export_to: String,
    export: Option<Pending<Exported>>,
    /// How many "Demonstrate for me" gives, and its run.
    demonstrations: usize,
    demonstrating: Option<Pending<Demonstrated>>,
}

impl Default for DemosPanel {
    fn default() -> Self {
        Self {
            selected: None,
            rename_to: String::new(),
            import_from: String::new(),
            notice: None,
            recording: None,
            note: String::new(),
            export_to: String::new(),
            export: None,
            demonstrations: DEFAULT_DEMONSTRATIONS,
            demonstrating: None,
        }
    }
}

impl DemosPanel {
    /// Takes the recording's, the export's and the scripted demonstrations' results once they
    /// are finished.
    pub(super) fn logic(&mut self) {
        if let Some(result) = self.recording.as_ref().and_then(Pending::try_take) {
            self.recording = None;
            self.recorded(result);
        }
        if let Some(result) = self.demonstrating.as_ref().and_then(Pending::try_take) {
            self.demonstrating = None;
            self.notice = Some(demonstrated_text(result));
        }
        if let Some(result) = self.export.as_ref().and_then(Pending::try_take) {
            self.export = None;
            self.notice = Some(
                result
                    .map(|e| {
                        format!(
                            "exported to {}: {} episodes, {} frames",
                            e.dir.display(),
                            e.total_episodes,
                            e.total_frames
                        )
                    })
                    .map_err(|e| e.to_string()),
            );
        }
    }

    pub(super) fn ui(&mut self, ui: &mut egui::Ui, cx: &mut PanelCx<'_>) {
        let library = cx.library;
        ui.label(format!("Task: {}", library.task.name()));
        ui.horizontal(|ui| {
            let label = ui.label("Folder");
            let mut dir = cx.choices.demos_dir.display().to_string();
            if ui
                .text_edit_singleline(&mut dir)
                .labelled_by(label.id)
                .lost_focus()
                && dir != cx.choices.demos_dir.display().to_string()
            {
                cx.choices.demos_dir = dir.into();
                self.notice = cx
                    .session
                    .open_library(&cx.choices.demos_dir, library.task.clone())
                    .err()
                    .map(|e| Err(e.to_string()));
            }
            if ui.button("Refresh").clicked() {
                self.notice = cx
                    .session
                    .refresh_library()
                    .err()
                    .map(|e| Err(e.to_string()));
            }
        });
        task_frames_ui(ui, cx);
        ui.horizontal(|ui| {
            let label = ui.label("Note");
            ui.text_edit_singleline(&mut self.note)
                .labelled_by(label.id)
                .on_hover_text("Kept with the next recording, and exported with it");
        });
        ui.horizontal(|ui| {
            if cx.status.recording.is_none() {
                if ui.button("Record").clicked() {
                    let frames = cx.choices.typed_frames(&library.task);
                    match cx.session.record_demonstration(frames, &self.note) {
                        Ok(pending) => {
                            self.recording = Some(pending);
                            self.notice = None;
                        }
                        Err(e) => self.notice = Some(Err(e.to_string())),
                    }
                }
            } else if ui.button("Stop recording").clicked() {
                self.notice = cx
                    .session
                    .stop_recording()
                    .err()
                    .map(|e| Err(e.to_string()));
            }
        });
        self.demonstrate_ui(ui, cx);
        show_notice(ui, &self.notice);
        ui.separator();
        let mut action = None;
        egui::Grid::new("demos").striped(true).show(ui, |ui| {
            for (i, entry) in library.entries.iter().enumerate() {
                let selected = self.selected == Some(i);
                if ui.selectable_label(selected, &entry.name).clicked() {
                    self.selected = Some(i);
                    self.rename_to = entry.name.clone();
                }
                match &entry.loaded {
                    Ok(demo) => {
                        let secs = demo.time().last().copied().unwrap_or(0.0)
                            - demo.time().first().copied().unwrap_or(0.0);
                        ui.label(format!("{} samples, {secs:.1} s", demo.len()));
                    }
                    Err(e) => {
                        ui.colored_label(ui.visuals().error_fg_color, e);
                    }
                }
                if ui.small_button("Delete").clicked() {
                    action = Some(DemoAction::Delete(i));
                }
                ui.end_row();
            }
        });
        if library.entries.is_empty() {
            ui.label(
                "No demonstrations in this folder yet. To see the whole loop: \
                 1. Demonstrate for me (or Teleoperate and Record yourself) six times; \
                 2. Train, under Learning; 3. Reproduce, under Reproduction: the arm puts the \
                 cube in the box.",
            );
        }
        if let Some(i) = self.selected.filter(|&i| i < library.entries.len()) {
            ui.horizontal(|ui| {
                let label = ui.label("New name");
                ui.text_edit_singleline(&mut self.rename_to)
                    .labelled_by(label.id);
                if ui.button("Rename").clicked() {
                    action = Some(DemoAction::Rename(i));
                }
            });
        }
        ui.horizontal(|ui| {
            let label = ui.label("Import from");
            ui.text_edit_singleline(&mut self.import_from)
                .labelled_by(label.id)
                .on_hover_text("A folder of demonstration CSVs");
            if ui.button("Import folder").clicked() {
                action = Some(DemoAction::Import);
            }
        });
        self.export_ui(ui, cx);
        if let Some(action) = action {
            let result = match action {
                DemoAction::Delete(i) => cx.session.delete_demo(i).map(|()| "deleted".to_owned()),
                DemoAction::Rename(i) => cx
                    .session
                    .rename_demo(i, &self.rename_to)
                    .map(|()| "renamed".to_owned()),
                DemoAction::Import => cx
                    .session
                    .import_demos(std::path::Path::new(self.import_from.trim()))
                    .map(|n| format!("imported {n}")),
            };
            self.selected = None;
            self.notice = Some(result.map_err(|e| e.to_string()));
        }
    }

    /// Export of the listed demonstrations as a LeRobot dataset (made, or appended to).
    fn export_ui(&mut self, ui: &mut egui::Ui, cx: &mut PanelCx<'_>) {
        ui.horizontal(|ui| {
            let label = ui.label("LeRobot dataset");
            ui.text_edit_singleline(&mut self.export_to)
                .labelled_by(label.id)
                .on_hover_text("A folder: made, or the episodes appended to it");
            let idle = self.export.is_none();
            if ui.add_enabled(idle, egui::Button::new("Export")).clicked() {
                let out = std::path::Path::new(self.export_to.trim());
                match cx
                    .session
                    .export_demos_lerobot(out, ExportOptions::default())
                {
                    Ok(pending) => {
                        self.export = Some(pending);
                        self.notice = Some(Ok("exporting…".to_owned()));
                    }
                    Err(e) => self.notice = Some(Err(e.to_string())),
                }
            }
        });
    }

    /// "Demonstrate for me" and its count, or its progress and Stop while it runs.
    fn demonstrate_ui(&mut self, ui: &mut egui::Ui, cx: &PanelCx<'_>) {
        ui.horizontal(|ui| {
            if let Some(run) = cx.status.demonstrating {
                ui.label(format!(
                    "The scripted operator demonstrates: {} of {} recorded{}",
                    run.done,
                    run.of,
                    if run.attempt > 1 {
                        format!(", attempt {} at the next", run.attempt)
                    } else {
                        String::new()
                    }
                ));
                if ui.button("Stop demonstrating").clicked() {
                    cx.session.stop();
                }
                return;
            }
            let idle = !cx.session.is_busy() && cx.status.recording.is_none();
            if ui
                .add_enabled(idle, egui::Button::new("Demonstrate for me"))
                .on_hover_text(
                    "The scripted operator of `embody demo` teleoperates the simulated Baxter \
                     and records each demonstration here, the object put down anew each time",
                )
                .clicked()
            {
                let request = DemonstrateRequest {
                    count: self.demonstrations,
                    // Another run into the same folder puts the objects elsewhere.
                    seed: cx.library.entries.len() as u64,
                };
                match cx.session.demonstrate_for_me(request) {
                    Ok(pending) => {
                        self.demonstrating = Some(pending);
                        self.notice = None;
                    }
                    Err(e) => self.notice = Some(Err(e.to_string())),
                }
            }
            let label = ui.label("times");
            ui.add(egui::DragValue::new(&mut self.demonstrations).range(1..=50))
                .labelled_by(label.id);
        });
    }

    /// The session read the folder again when the recording went into it.
    fn recorded(&mut self, result: Result<Recording, SessionError>) {
        self.notice = Some(match result {
            Ok(recording) => {
                let gaps = if recording.gaps.is_empty() {
                    String::new()
                } else {
                    format!(", {} gaps: check it before training", recording.gaps.len())
                };
                Ok(format!(
                    "recorded {} ({} rows, {:.1} s{gaps})",
                    recording.csv.display(),
                    recording.rows,
                    recording.duration_secs
                ))
            }
            Err(e) => Err(e.to_string()),
        });
    }

    /// Each demonstration's hand path, and the aligned ones of the last training.
    pub(super) fn plots_ui(
        &self,
        ui: &mut egui::Ui,
        library: &DemoLibrary,
        aligned: Option<&[HandCurves]>,
    ) {
        ui.columns(3, |columns| {
            for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                let ui = &mut columns[axis];
                ui.label(format!("Hand {name}, m: raw (solid) and aligned (dashed)"));
                super::plot_axes::with_units(egui_plot::Plot::new(format!("demos {name}")), "m")
                    .show(ui, |plot| {
                        for entry in &library.entries {
                            plot.line(egui_plot::Line::new(
                                entry.name.clone(),
                                entry.curves[axis].clone(),
                            ));
                        }
                        for (i, curves) in aligned.into_iter().flatten().enumerate() {
                            plot.line(
                                egui_plot::Line::new(format!("aligned {i}"), curves[axis].clone())
                                    .style(egui_plot::LineStyle::dashed_dense()),
                            );
                        }
                    });
            }
        });
    }
}

/// The task frames' positions recording and reproduction take (one choice for both): the
/// library's task's, the robot's detection (in the detector's order) or box, or typed.
pub(super) fn task_frames_ui(ui: &mut egui::Ui, cx: &mut PanelCx<'_>) {
    let mut detected = 0;
    for frame in cx.library.task.frames() {
        let robot_knows = match frame.source {
            FrameSource::Detected => {
                detected += 1;
                let object = cx.world.and_then(|w| w.objects.get(detected - 1));
                object.map(|o| o.centre())
            }
            FrameSource::Typed => cx.world.map(|w| w.container.bottom_center_in_base),
            FrameSource::Column => None,
        };
        let label = format!("{} ({})", frame.name, frame.label);
        point_row(ui, &label, cx.choices.frame_mut(&frame.name), robot_knows);
    }
}

/// What a run of the scripted operator's demonstrations did, for the notice.
fn demonstrated_text(result: Result<Demonstrated, SessionError>) -> Result<String, String> {
    let done = result.map_err(|e| e.to_string())?;
    let n = done.recordings.len();
    Ok(if done.stopped {
        format!("stopped after {n} recorded; the one under way was deleted")
    } else {
        format!("the scripted operator recorded {n} demonstrations: Train them under Learning")
    })
}

enum DemoAction {
    Delete(usize),
    Rename(usize),
    Import,
}

/// A task frame's row: from the robot (with what it knows now) or typed.
fn point_row(
    ui: &mut egui::Ui,
    label: &str,
    point: &mut PointChoice,
    robot_knows: Option<nalgebra::Point3<f64>>,
) {
    ui.horizontal(|ui| {
        ui.label(label);
        ui.selectable_value(&mut point.source, PointSource::Robot, "robot");
        ui.selectable_value(&mut point.source, PointSource::Typed, "typed");
        match point.source {
            PointSource::Robot => {
                ui.label(robot_knows.map_or("from detection".to_owned(), |p| {
                    format!("({:.3}, {:.3}, {:.3})", p.x, p.y, p.z)
                }));
            }
            PointSource::Typed => {
                for v in &mut point.typed {
                    ui.add(
                        egui::DragValue::new(v)
                            .speed(0.005)
                            .fixed_decimals(3)
                            .suffix(" m"),
                    );
                }
            }
        }
    });
}
