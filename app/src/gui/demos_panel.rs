//! Recording demonstrations and the folder they go to: Record / Stop with the object and box
//! positions, the list with each file's length or error, rename, delete, import, and the plots.

use embody_lbd::FrameSource;
use embody_robot::Recording;

use super::choices::{PointChoice, PointSource};
use super::{Workstation, show_notice};
use crate::workstation::{RecordRequest, SessionError};

impl Workstation {
    pub(super) fn demos_section(&mut self, ui: &mut egui::Ui) {
        ui.label(format!("Task: {}", self.library.task.name()));
        ui.horizontal(|ui| {
            let label = ui.label("Folder");
            let mut dir = self.choices.demos_dir.display().to_string();
            if ui
                .text_edit_singleline(&mut dir)
                .labelled_by(label.id)
                .lost_focus()
                && dir != self.choices.demos_dir.display().to_string()
            {
                self.choices.demos_dir = dir.into();
                self.refresh_demos();
            }
            if ui.button("Refresh").clicked() {
                self.refresh_demos();
            }
        });
        self.task_frames(ui);
        ui.horizontal(|ui| {
            if self.status.recording.is_none() {
                if ui.button("Record").clicked() {
                    self.start_recording();
                }
            } else if ui.button("Stop recording").clicked() {
                self.notices.demos = self
                    .session
                    .stop_recording()
                    .err()
                    .map(|e| Err(e.to_string()));
            }
        });
        show_notice(ui, &self.notices.demos);
        ui.separator();
        let mut action = None;
        egui::Grid::new("demos").striped(true).show(ui, |ui| {
            for (i, entry) in self.library.entries.iter().enumerate() {
                let selected = self.selected_demo == Some(i);
                if ui.selectable_label(selected, &entry.name).clicked() {
                    self.selected_demo = Some(i);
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
        if self.library.entries.is_empty() {
            ui.label("No demonstrations in this folder yet: teleoperate and Record.");
        }
        if let Some(i) = self
            .selected_demo
            .filter(|&i| i < self.library.entries.len())
        {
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
        if let Some(action) = action {
            let result = match action {
                DemoAction::Delete(i) => self.library.delete(i).map(|()| "deleted".to_owned()),
                DemoAction::Rename(i) => self
                    .library
                    .rename(i, &self.rename_to)
                    .map(|()| "renamed".to_owned()),
                DemoAction::Import => self
                    .library
                    .import(std::path::Path::new(self.import_from.trim()))
                    .map(|n| format!("imported {n}")),
            };
            self.selected_demo = None;
            self.notices.demos = Some(result);
        }
    }

    /// The task frames' positions recording and reproduction take (one choice for both): the
    /// workstation's task's, the robot's detection (in the detector's order) or box, or typed.
    pub(super) fn task_frames(&mut self, ui: &mut egui::Ui) {
        let mut detected = 0;
        for frame in self.library.task.frames() {
            let robot_knows = match frame.source {
                FrameSource::Detected => {
                    detected += 1;
                    let object = self
                        .world
                        .as_ref()
                        .and_then(|w| w.objects.get(detected - 1));
                    object.map(|o| o.centre())
                }
                FrameSource::Typed => self
                    .world
                    .as_ref()
                    .map(|w| w.container.bottom_center_in_base),
                FrameSource::Column => None,
            };
            let label = format!("{} ({})", frame.name, frame.label);
            point_row(ui, &label, self.choices.frame_mut(&frame.name), robot_knows);
        }
    }

    fn refresh_demos(&mut self) {
        self.library.dir.clone_from(&self.choices.demos_dir);
        self.notices.demos = self.library.refresh().err().map(Err);
    }

    fn start_recording(&mut self) {
        let result = std::fs::create_dir_all(&self.choices.demos_dir)
            .map_err(|e| SessionError::File(format!("{}: {e}", self.choices.demos_dir.display())))
            .and_then(|()| {
                self.library.dir.clone_from(&self.choices.demos_dir);
                let request = RecordRequest {
                    task: self.library.task.clone(),
                    frames: self.choices.typed_frames(&self.library.task),
                    ..RecordRequest::new(self.library.next_recording())
                };
                self.session.start_recording(&request)
            });
        self.notices.demos = result.err().map(|e| Err(e.to_string()));
    }

    pub(super) fn recorded(&mut self, result: Result<Recording, SessionError>) {
        self.notices.demos = Some(match result {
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
        if let Err(e) = self.library.refresh() {
            self.notices.demos = Some(Err(e));
        }
    }

    pub(super) fn demo_plots(&mut self, ui: &mut egui::Ui) {
        let aligned = self.training.as_ref().map(|t| &t.aligned_curves);
        ui.columns(3, |columns| {
            for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                let ui = &mut columns[axis];
                ui.label(format!("Hand {name}, m: raw (solid) and aligned (dashed)"));
                egui_plot::Plot::new(format!("demos {name}"))
                    .x_axis_label("s")
                    .show(ui, |plot| {
                        for entry in &self.library.entries {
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
