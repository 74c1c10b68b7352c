//! Reproduction: the object and box, the rate and adaptive time scaling, Reproduce and Clear the
//! table, progress and the per-step timing, and live plots of target, commanded and hand.

use std::time::Instant;

use embody_robot::{Reach, Side, gripper_pointing_down};
use nalgebra::Point3;

use super::history::Series;
use super::{Workstation, show_notice};
use crate::workstation::{
    Activity, ArmProgress, ClearTableRequest, ClearTableResult, Ending, ReproduceRequest,
    ReproductionProgress, ReproductionResult, SessionError, SessionStatus,
};

/// Seconds of history in the reproduction plots: a whole reproduction.
const WINDOW_SECS: f64 = 180.0;
/// Most hand targets kept for the 3D view's path.
const MAX_PATH: usize = 2000;
/// Most objects Clear the table moves.
const MAX_OBJECTS: usize = 10;

impl Workstation {
    pub(super) fn reproduce_section(&mut self, ui: &mut egui::Ui) {
        self.task_frames(ui);
        ui.horizontal(|ui| {
            ui.add(
                egui::DragValue::new(&mut self.choices.rate_hz)
                    .range(1.0..=100.0)
                    .suffix(" Hz"),
            );
            ui.checkbox(&mut self.choices.adaptive, "adaptive time scaling");
        });
        // The session's own flag, not the status sampled this frame: it is set the moment a
        // request is accepted, so a second press cannot be made while one starts.
        let idle = !self.session.is_busy();
        ui.horizontal(|ui| {
            let can = idle && self.model.is_some();
            if ui
                .add_enabled(can, egui::Button::new("Reproduce"))
                .clicked()
            {
                let result = self
                    .reproduce_request()
                    .map(|request| self.session.reproduce(request));
                self.notices.reproduce = match result {
                    Some(Err(e)) => Some(Err(e.to_string())),
                    _ => Some(Ok("reproducing".to_owned())),
                };
                self.reproduction_plots.clear();
            }
            if ui
                .add_enabled(can, egui::Button::new("Clear the table"))
                .clicked()
            {
                let result = self.reproduce_request().map(|reproduction| {
                    self.session.clear_table(ClearTableRequest {
                        reproduction,
                        max_objects: MAX_OBJECTS,
                    })
                });
                self.notices.reproduce = match result {
                    Some(Err(e)) => Some(Err(e.to_string())),
                    _ => Some(Ok("clearing the table".to_owned())),
                };
                self.reproduction_plots.clear();
            }
            let resumable = self.interrupted.as_ref().filter(|_| can);
            if let Some(interrupted) = resumable
                && ui
                    .button("Resume")
                    .on_hover_text("Continue the interrupted reproduction where it stopped")
                    .clicked()
                && let Some(request) = self.reproduce_request()
            {
                let request = request.resuming(interrupted);
                self.notices.reproduce = Some(match self.session.reproduce(request) {
                    Ok(()) => Ok("resuming".to_owned()),
                    Err(e) => Err(e.to_string()),
                });
                self.interrupted = None;
            }
            if self.model.is_none() {
                ui.label("train or load a model first");
            }
        });
        let progress = match &self.status.activity {
            Activity::Reproducing(progress) => Some(*progress),
            Activity::ClearingTable { done, current } => {
                ui.label(format!("{done} objects in the box so far"));
                *current
            }
            _ => None,
        };
        if let Some(p) = progress {
            let arms: Vec<String> = Side::BOTH
                .into_iter()
                .zip(&p.arms)
                .filter_map(|(side, arm)| {
                    let arm = arm.as_ref()?;
                    let reach = match arm.reach {
                        Reach::Unreachable { .. } => "unreachable",
                        _ => "in reach",
                    };
                    let turn = arm.orientation.map_or_else(String::new, |q| {
                        let angle = q.angle_to(&gripper_pointing_down(0.0));
                        format!(", hand {:.0}° from pointing down", angle.to_degrees())
                    });
                    Some(format!(
                        "{}: gripper {:?}, target {reach}{turn}",
                        side.name(),
                        arm.grip
                    ))
                })
                .collect();
            ui.add(egui::ProgressBar::new(p.fraction as f32).text(format!(
                "step {} · {}",
                p.step,
                arms.join(" · ")
            )));
            let t = &p.timing;
            ui.label(format!(
                "step {:.1} ms: state {:.1} · policy {:.1} · IK {:.1} · command {:.1}",
                t.total_secs() * 1e3,
                t.state_read_secs * 1e3,
                t.policy_secs * 1e3,
                t.ik_secs * 1e3,
                t.command_secs * 1e3
            ));
        }
        show_notice(ui, &self.notices.reproduce);
    }

    fn reproduce_request(&self) -> Option<ReproduceRequest> {
        let model = self.model.clone()?;
        Some(ReproduceRequest {
            frames: self.choices.typed_frames(&model.task),
            rate_hz: self.choices.rate_hz,
            adaptive: self.choices.adaptive,
            ..ReproduceRequest::new(model)
        })
    }

    pub(super) fn reproduced(&mut self, result: Result<ReproductionResult, SessionError>) {
        self.notices.reproduce = Some(match &result {
            Ok(result) => outcome_text(result),
            Err(e) => Err(e.to_string()),
        });
        self.interrupted = result
            .ok()
            .filter(|r| matches!(r.ending, Ending::Interrupted(_)));
    }

    pub(super) fn table_cleared(&mut self, result: Result<ClearTableResult, SessionError>) {
        self.notices.reproduce = Some(match result {
            Ok(result) if result.clear => Ok(format!(
                "the table is clear: {} objects moved",
                result.objects.len()
            )),
            Ok(result) => Err(format!(
                "{} objects moved; the table is not clear",
                result.objects.len()
            )),
            Err(e) => Err(e.to_string()),
        });
    }
}

/// What a reproduction did, for the operator: success only when the task is done.
fn outcome_text(result: &ReproductionResult) -> Result<String, String> {
    let ending = match &result.ending {
        Ending::Stopped => "stopped: the arm holds".to_owned(),
        Ending::TimedOut => "timed out: the arm holds".to_owned(),
        other => other.to_string(),
    };
    let task = result
        .task
        .failure()
        .unwrap_or_else(|| "the object is in the box".to_owned());
    let text = format!("{ending} after {} steps; {task}", result.steps);
    if result.succeeded() {
        Ok(text)
    } else {
        Err(text)
    }
}

/// One arm's target, commanded posture and hand during a reproduction.
struct ArmPlots {
    target: [Series; 3],
    commanded: [Series; 3],
    hand: [Series; 3],
    /// The hand targets so far, for the 3D view.
    path: Vec<Point3<f64>>,
}

impl Default for ArmPlots {
    fn default() -> Self {
        let series = || std::array::from_fn(|_| Series::new(WINDOW_SECS));
        Self {
            target: series(),
            commanded: series(),
            hand: series(),
            path: Vec::new(),
        }
    }
}

impl ArmPlots {
    fn push(&mut self, t: f64, arm: &ArmProgress) {
        for axis in 0..3 {
            self.target[axis].push(t, arm.target[axis]);
            if let Some(commanded) = arm.commanded {
                self.commanded[axis].push(t, commanded[axis]);
            }
            self.hand[axis].push(t, arm.hand[axis]);
        }
        if self.path.len() < MAX_PATH {
            self.path.push(arm.target);
        }
    }
}

/// Target, commanded posture and hand of each arm the reproduction moves.
pub(super) struct ReproductionPlots {
    start: Instant,
    /// Per arm, indexed by [`Side`].
    arms: [ArmPlots; 2],
    step_ms: Series,
    last_step: Option<usize>,
}

impl Default for ReproductionPlots {
    fn default() -> Self {
        Self {
            start: Instant::now(),
            arms: Default::default(),
            step_ms: Series::new(WINDOW_SECS),
            last_step: None,
        }
    }
}

impl ReproductionPlots {
    fn clear(&mut self) {
        *self = Self::default();
    }

    /// Each arm's hand targets so far (indexed by [`Side`]), for the 3D view.
    pub(super) fn paths(&self) -> [&[Point3<f64>]; 2] {
        self.arms.each_ref().map(|arm| arm.path.as_slice())
    }

    pub(super) fn sample(&mut self, status: &SessionStatus) {
        let progress: Option<ReproductionProgress> = match &status.activity {
            Activity::Reproducing(p) => Some(*p),
            Activity::ClearingTable { current, .. } => *current,
            _ => None,
        };
        let Some(p) = progress else { return };
        if self.last_step == Some(p.step) {
            return;
        }
        self.last_step = Some(p.step);
        let t = self.start.elapsed().as_secs_f64();
        for (plots, arm) in self.arms.iter_mut().zip(&p.arms) {
            if let Some(arm) = arm {
                plots.push(t, arm);
            }
        }
        self.step_ms.push(t, p.timing.total_secs() * 1e3);
    }

    pub(super) fn show(&self, ui: &mut egui::Ui) {
        let moving: Vec<(Side, &ArmPlots)> = Side::BOTH
            .into_iter()
            .zip(&self.arms)
            .filter(|(_, arm)| !arm.path.is_empty())
            .collect();
        // Lines are named by arm only when two share a plot.
        let name = |side: Side, line: &str| match moving.len() {
            1 => line.to_owned(),
            _ => format!("{} {line}", side.name()),
        };
        ui.columns(4, |columns| {
            for (axis, axis_name) in ["x", "y", "z"].iter().enumerate() {
                let ui = &mut columns[axis];
                ui.label(format!("Hand {axis_name}, m"));
                egui_plot::Plot::new(format!("reproduction {axis_name}"))
                    .legend(egui_plot::Legend::default())
                    .x_axis_label("s")
                    .show(ui, |plot| {
                        for &(side, arm) in &moving {
                            let lines = [
                                ("target", &arm.target[axis]),
                                ("commanded", &arm.commanded[axis]),
                                ("hand", &arm.hand[axis]),
                            ];
                            for (line, series) in lines {
                                plot.line(egui_plot::Line::new(name(side, line), series.drawn()));
                            }
                        }
                    });
            }
            let ui = &mut columns[3];
            ui.label("Step time, ms");
            egui_plot::Plot::new("reproduction timing")
                .x_axis_label("s")
                .show(ui, |plot| {
                    plot.line(egui_plot::Line::new("step", self.step_ms.drawn()));
                });
        });
    }
}
