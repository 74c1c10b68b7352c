//! Reproduction: the object and box, the rate and adaptive time scaling, Reproduce and Clear the
//! table, progress and the per-step timing, and live plots of target, commanded and hand.

use std::time::Instant;

use embody_robot::{Reach, Side, gripper_pointing_down};
use nalgebra::Point3;

use super::demos_panel::task_frames_ui;
use super::{Notice, PanelCx, show_notice};
use crate::series::Series;
use crate::workstation::{
    Activity, ArmProgress, ClearTableRequest, ClearTableResult, Ending, Learned, Pending,
    ReproduceRequest, ReproductionProgress, ReproductionResult, SessionError, SessionStatus,
};

/// Seconds of history in the reproduction plots: a whole reproduction.
const WINDOW_SECS: f64 = 180.0;
/// Most hand targets kept for the 3D view's path.
const MAX_PATH: usize = 2000;
/// Most objects Clear the table moves.
const MAX_OBJECTS: usize = 10;

/// Reproduction: Reproduce, Clear the table and Resume, the progress, and the plots.
#[derive(Default)]
pub(super) struct ReproducePanel {
    pub(super) plots: ReproductionPlots,
    notice: Notice,
    reproduction: Option<Pending<ReproductionResult>>,
    clearing: Option<Pending<ClearTableResult>>,
}

impl ReproducePanel {
    /// Takes what finished, and samples the plots.
    pub(super) fn logic(&mut self, status: &SessionStatus) {
        if let Some(result) = self.reproduction.as_ref().and_then(Pending::try_take) {
            self.reproduction = None;
            self.reproduced(result);
        }
        if let Some(result) = self.clearing.as_ref().and_then(Pending::try_take) {
            self.clearing = None;
            self.table_cleared(result);
        }
        self.plots.sample(status);
    }

    pub(super) fn ui(&mut self, ui: &mut egui::Ui, cx: &mut PanelCx<'_>) {
        task_frames_ui(ui, cx);
        ui.horizontal(|ui| {
            ui.add(
                egui::DragValue::new(&mut cx.choices.rate_hz)
                    .range(1.0..=100.0)
                    .suffix(" Hz"),
            );
            ui.checkbox(&mut cx.choices.adaptive, "adaptive time scaling");
        });
        // The session's own flag, not the status sampled this frame: it is set the moment a
        // request is accepted, so a second press cannot be made while one starts.
        let idle = !cx.session.is_busy();
        let request = reproduce_request(cx, cx.learned);
        ui.horizontal(|ui| {
            let can = idle && request.is_some();
            if ui
                .add_enabled(can, egui::Button::new("Reproduce"))
                .clicked()
                && let Some(request) = request.clone()
            {
                self.reproduction = self.started(cx.session.reproduce(request), "reproducing");
            }
            if ui
                .add_enabled(can, egui::Button::new("Clear the table"))
                .clicked()
                && let Some(reproduction) = request.clone()
            {
                self.clearing = self.started(
                    cx.session.clear_table(ClearTableRequest {
                        reproduction,
                        max_objects: MAX_OBJECTS,
                    }),
                    "clearing the table",
                );
            }
            if can
                && cx.session.can_resume()
                && ui
                    .button("Resume")
                    .on_hover_text("Continue the interrupted reproduction where it stopped")
                    .clicked()
                && let Some(request) = request.clone()
            {
                self.reproduction = self.started(cx.session.resume(request), "resuming");
            }
            if request.is_none() {
                ui.label("train or load a model first");
            }
        });
        let progress = match &cx.status.activity {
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
                    let grip = match arm.grip {
                        embody_lbd::Grip::Open => "open",
                        embody_lbd::Grip::Closed => "closed",
                    };
                    Some(format!(
                        "{}: gripper {grip}, target {reach}{turn}",
                        side.name()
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
        show_notice(ui, &self.notice);
    }

    /// A command that started (its plots begin anew) or the error that refused it.
    fn started<T>(
        &mut self,
        started: Result<Pending<T>, SessionError>,
        doing: &str,
    ) -> Option<Pending<T>> {
        self.plots.clear();
        match started {
            Ok(pending) => {
                self.notice = Some(Ok(doing.to_owned()));
                Some(pending)
            }
            Err(e) => {
                self.notice = Some(Err(e.to_string()));
                None
            }
        }
    }

    fn reproduced(&mut self, result: Result<ReproductionResult, SessionError>) {
        self.notice = Some(match &result {
            Ok(result) => outcome_text(result),
            Err(e) => Err(e.to_string()),
        });
    }

    fn table_cleared(&mut self, result: Result<ClearTableResult, SessionError>) {
        self.notice = Some(match result {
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

/// A reproduction of the model the session uses, with the panel's settings.
fn reproduce_request(cx: &PanelCx<'_>, learned: &Learned) -> Option<ReproduceRequest> {
    let model = learned.model.clone()?;
    Some(ReproduceRequest {
        frames: cx.choices.typed_frames(&model.task),
        rate_hz: cx.choices.rate_hz,
        adaptive: cx.choices.adaptive,
        ..ReproduceRequest::new(model)
    })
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
