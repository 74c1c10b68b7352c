//! Teleoperation: start and stop, the desktop operator's arm and keys, each arm's state (streaming,
//! fixed orientation, IK reach, gripper), and live plots of input against the robot with the lag.

use std::time::{Duration, Instant};

use embody_robot::{Baxter, JointCommand, OperatorFrame, Reach, Replay, Side, head_yaw};

use super::desktop_operator::{
    GRIP_KEY, HEAD_LEFT_KEY, HEAD_RIGHT_KEY, MENU_KEY, TOUCHPAD_KEY, TRIGGER_KEY,
};
use super::history::Series;
use super::{Workstation, show_notice};
use crate::lag::lag_secs;
use crate::workstation::{Activity, SessionStatus};

/// Seconds of history in the teleop plots.
const WINDOW_SECS: f64 = 20.0;
/// The longest lag looked for.
const MAX_LAG_SECS: f64 = 1.0;

impl Workstation {
    pub(super) fn teleop_section(&mut self, ui: &mut egui::Ui) {
        let teleop = match &self.status.activity {
            Activity::Teleoperating(teleop) => Some(*teleop),
            _ => None,
        };
        ui.horizontal(|ui| {
            if teleop.is_none() {
                let idle = !self.session.is_busy();
                if ui
                    .add_enabled(idle, egui::Button::new("Teleoperate"))
                    .clicked()
                {
                    self.notices.teleop =
                        self.session.teleoperate().err().map(|e| Err(e.to_string()));
                }
            } else if ui.button("Stop teleoperation").clicked() {
                self.session.stop();
            }
            ui.label("Desktop hand:");
            ui.selectable_value(&mut self.operator.side, Side::Left, "left");
            ui.selectable_value(&mut self.operator.side, Side::Right, "right");
        });
        show_notice(ui, &self.notices.teleop);
        if let Some(headset) = &self.headset {
            headset_status(ui, &headset.status());
        }
        let key = |k: egui::Key| k.name();
        ui.label(format!(
            "Keys (held): {} grip (toggles streaming) · {} touchpad (gripper down) · {} trigger \
             (close) · {} menu · {}/{} head; Ctrl-drag in the 3D view moves the hand.",
            key(GRIP_KEY),
            key(TOUCHPAD_KEY),
            key(TRIGGER_KEY),
            key(MENU_KEY),
            key(HEAD_LEFT_KEY),
            key(HEAD_RIGHT_KEY),
        ));
        let Some(teleop) = teleop else {
            return;
        };
        egui::Grid::new("teleop arms").striped(true).show(ui, |ui| {
            for heading in ["arm", "streaming", "fixed", "IK", "gripper"] {
                ui.strong(heading);
            }
            ui.end_row();
            for side in Side::BOTH {
                let arm = teleop.arms[side as usize];
                ui.label(format!("{side:?}").to_lowercase());
                ui.label(if arm.streaming { "on" } else { "off" });
                ui.label(if arm.fixed_orientation {
                    "down"
                } else {
                    "free"
                });
                ui.label(reach_text(
                    &teleop.reach[side as usize],
                    arm.clamped_to_workspace,
                ));
                let gripper = self.status.state.as_ref().map(|s| s.arm(side).gripper);
                ui.label(gripper.map_or("-".to_owned(), |g| {
                    format!(
                        "{:.0}%{}",
                        g.position,
                        if g.gripping { " holding" } else { "" }
                    )
                }));
                ui.end_row();
            }
        });
        ui.label(format!(
            "{:.0} commands/s · input {:.0} ms old",
            teleop.command_rate_hz,
            teleop.input_age_secs * 1000.0
        ));
    }
}

fn headset_status(ui: &mut egui::Ui, status: &crate::headset_bridge::BridgeStatus) {
    let headset = &status.headset;
    let runtime = headset
        .runtime
        .as_ref()
        .map_or("no runtime".to_owned(), |r| {
            format!("{} {} ({})", r.name, r.version, r.system_name)
        });
    ui.label(format!(
        "Headset: {runtime}; {:?}; {} frames; controllers {}",
        headset.state,
        headset.frames,
        if headset.controllers_located {
            "located"
        } else {
            "not located"
        }
    ));
    if headset.exited {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "The headset session ended: the desktop operator drives.",
        );
    }
    for error in [&headset.last_error, &status.camera_error]
        .into_iter()
        .flatten()
    {
        ui.colored_label(ui.visuals().error_fg_color, error);
    }
}

fn reach_text(reach: &Reach, clamped: bool) -> String {
    let clamped = if clamped { " (clamped)" } else { "" };
    match reach {
        Reach::NoTarget => "-".to_owned(),
        Reach::Reached {
            position_error_m, ..
        } => format!("reached, {:.1} mm{clamped}", position_error_m * 1000.0),
        Reach::Unreachable {
            position_error_m, ..
        } => format!(
            "UNREACHABLE, {:.0} mm off{clamped}",
            position_error_m * 1000.0
        ),
        Reach::NonFinite => "not a number: holding".to_owned(),
    }
}

/// Input against the robot, per axis of each arm and for the head: live while teleoperating, or
/// a whole recording in replay.
pub(super) struct TeleopPlots {
    start: Instant,
    /// What drives each arm: the IK target live; in a replay, where the recorded commands put
    /// the hand (the recording keeps the postures sent, not the targets).
    input_name: &'static str,
    /// Per arm and axis: the input, and the endpoint.
    input: [[Series; 3]; 2],
    endpoint: [[Series; 3]; 2],
    head_input: Series,
    head_pan: Series,
    /// The lags last estimated (x of each arm, head), and when.
    lags: ([Option<f64>; 2], Option<f64>),
    estimated_at: f64,
}

impl Default for TeleopPlots {
    fn default() -> Self {
        Self::new("target", WINDOW_SECS)
    }
}

impl TeleopPlots {
    fn new(input_name: &'static str, window_secs: f64) -> Self {
        let series = || std::array::from_fn(|_| std::array::from_fn(|_| Series::new(window_secs)));
        Self {
            start: Instant::now(),
            input_name,
            input: series(),
            endpoint: series(),
            head_input: Series::new(window_secs),
            head_pan: Series::new(window_secs),
            lags: ([None, None], None),
            estimated_at: 0.0,
        }
    }

    /// The whole of `replay`: the commanded postures' hands against the endpoints, the
    /// operator's head yaw against the head pan, with the lags over the recording.
    pub(super) fn of_recording(replay: &Replay, baxter: &Baxter) -> Self {
        let mut plots = Self::new("commanded", f64::INFINITY);
        for (t, state) in replay.states() {
            for side in Side::BOTH {
                let endpoint = state.arm(side).endpoint_in_base.translation.vector;
                for axis in 0..3 {
                    plots.endpoint[side as usize][axis].push(*t, endpoint[axis]);
                }
            }
            plots.head_pan.push(*t, state.head.pan);
        }
        for (t, command) in replay.commands() {
            for side in Side::BOTH {
                if let JointCommand::Position(q) = command.arm(side).joints {
                    let hand = baxter.endpoint_in_base(side, &q).translation.vector;
                    for axis in 0..3 {
                        plots.input[side as usize][axis].push(*t, hand[axis]);
                    }
                }
            }
        }
        for (t, operator) in replay.operator() {
            plots.head_input.push(*t, head_yaw(&operator.head));
        }
        plots.estimate_lags();
        plots
    }

    pub(super) fn sample(&mut self, status: &SessionStatus, operator: &OperatorFrame) {
        let Activity::Teleoperating(teleop) = &status.activity else {
            return;
        };
        let Some(state) = &status.state else { return };
        let t = self.start.elapsed().as_secs_f64();
        for side in Side::BOTH {
            let s = side as usize;
            let endpoint = state.arm(side).endpoint_in_base.translation.vector;
            for axis in 0..3 {
                if let Some(target) = teleop.targets[s] {
                    self.input[s][axis].push(t, target[axis]);
                }
                self.endpoint[s][axis].push(t, endpoint[axis]);
            }
        }
        self.head_input.push(t, head_yaw(&operator.head));
        self.head_pan.push(t, state.head.pan);
        if t - self.estimated_at > 1.0 {
            self.estimated_at = t;
            self.estimate_lags();
        }
    }

    fn estimate_lags(&mut self) {
        self.lags = (
            std::array::from_fn(|s| {
                lag_secs(
                    &self.input[s][0].drawn(),
                    &self.endpoint[s][0].drawn(),
                    MAX_LAG_SECS,
                )
            }),
            lag_secs(
                &self.head_input.drawn(),
                &self.head_pan.drawn(),
                MAX_LAG_SECS,
            ),
        );
    }

    /// The measured lag of the right arm (the thesis's), else the left's.
    pub(super) fn arm_lag(&self) -> Option<Duration> {
        let [left, right] = self.lags.0;
        right
            .or(left)
            .and_then(|secs| Duration::try_from_secs_f64(secs).ok())
    }

    /// The plots; `now`, in a replay, marks the instant shown.
    pub(super) fn show(&self, ui: &mut egui::Ui, now: Option<f64>) {
        let lag = |l: Option<f64>| {
            l.map_or("lag: needs motion".to_owned(), |l| {
                format!("lag {:.0} ms", l * 1000.0)
            })
        };
        let mark_now = |plot: &mut egui_plot::PlotUi<'_>| {
            if let Some(t) = now {
                plot.vline(egui_plot::VLine::new("now", t));
            }
        };
        let recorded = if now.is_some() {
            "Recorded endpoint"
        } else {
            "Endpoint"
        };
        ui.columns(4, |columns| {
            for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                let ui = &mut columns[axis];
                ui.label(format!(
                    "{recorded} {name}, m ({})",
                    lag(self.lags.0[Side::Right as usize])
                ));
                egui_plot::Plot::new(format!("teleop {name}"))
                    .legend(egui_plot::Legend::default())
                    .x_axis_label("s")
                    .show(ui, |plot| {
                        for side in Side::BOTH {
                            let s = side as usize;
                            let arm = format!("{side:?}").to_lowercase();
                            plot.line(egui_plot::Line::new(
                                format!("{arm} {}", self.input_name),
                                self.input[s][axis].drawn(),
                            ));
                            plot.line(egui_plot::Line::new(
                                format!("{arm} arm"),
                                self.endpoint[s][axis].drawn(),
                            ));
                        }
                        mark_now(plot);
                    });
            }
            let ui = &mut columns[3];
            ui.label(format!("Head, rad ({})", lag(self.lags.1)));
            egui_plot::Plot::new("teleop head")
                .legend(egui_plot::Legend::default())
                .x_axis_label("s")
                .show(ui, |plot| {
                    plot.line(egui_plot::Line::new(
                        "operator yaw",
                        self.head_input.drawn(),
                    ));
                    plot.line(egui_plot::Line::new("head pan", self.head_pan.drawn()));
                    mark_now(plot);
                });
        });
    }
}
