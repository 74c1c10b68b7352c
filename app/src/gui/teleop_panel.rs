//! Teleoperation: start and stop, the desktop operator's arm and keys, each arm's state (streaming,
//! fixed orientation, IK reach, gripper), and live plots of input against the robot with the lag.

use std::time::Instant;

use embody_robot::{Baxter, JointCommand, LatencyStage, Reach, Replay, Side, head_yaw};
use embody_xr::SessionState;

use super::desk_keys::{
    self, GRIP_KEY, HEAD_LEFT_KEY, HEAD_RIGHT_KEY, MENU_KEY, TOUCHPAD_KEY, TRIGGER_KEY,
};
use super::{Notice, PanelCx, plot_axes, show_notice};
use crate::headset_bridge::HeadsetBridge;
use crate::series::Series;
use crate::workstation::{Activity, LatencyFigures, Session, SessionStatus, TeleopLag};
use embody_xr::{ArmInput, HandConfig, InputChoice};

/// Seconds of history in the teleop plots.
const WINDOW_SECS: f64 = 20.0;
/// The least y span of the teleop plots: a hand at rest shows within 10 cm, a still head within
/// 0.2 rad.
const MIN_SPAN_M: f64 = 0.1;
const MIN_SPAN_RAD: f64 = 0.2;

/// Teleoperation: the desktop operator, the arms' state and the plots of input against robot.
pub(super) struct TeleopPanel {
    /// The arm the desk's drag and keys act on.
    pub(super) side: Side,
    /// What drives the arms from the headset.
    input: InputChoice,
    /// The bare hands' settings.
    hands: HandConfig,
    plots: TeleopPlots,
    pub(super) notice: Notice,
}

impl TeleopPanel {
    pub(super) fn new() -> Self {
        Self {
            side: Side::Right,
            input: InputChoice::default(),
            hands: HandConfig::default(),
            plots: TeleopPlots::default(),
            notice: None,
        }
    }

    /// Lets the session's desk operator drive while the desk does, with the keys held now (the
    /// session makes its frames at the command loop's rate), and samples the plots.
    pub(super) fn logic(
        &mut self,
        ui: &egui::Ui,
        session: &Session,
        status: &SessionStatus,
        desktop_drives: bool,
    ) {
        session.drive_from_desk(desktop_drives);
        let input = if ui.ctx().egui_wants_keyboard_input() {
            crate::workstation::DeskInput {
                side: self.side,
                ..Default::default()
            }
        } else {
            ui.input(|i| desk_keys::read(i, self.side))
        };
        session.desk_input(input);
        self.plots.sample(status);
    }

    pub(super) fn plots_ui(&self, ui: &mut egui::Ui, status: &SessionStatus) {
        let lag = matches!(status.activity, Activity::Teleoperating(_)).then(|| {
            let median = |stage| status.latency.stage(stage).map(|f| f.median_secs);
            TeleopLag {
                arms: [median(LatencyStage::CommandToState); 2],
                head: median(LatencyStage::HeadCommandToState),
            }
        });
        self.plots.show(ui, None, lag);
    }

    pub(super) fn ui(
        &mut self,
        ui: &mut egui::Ui,
        cx: &mut PanelCx<'_>,
        headset: Option<&HeadsetBridge>,
    ) {
        let teleop = match &cx.status.activity {
            Activity::Teleoperating(teleop) => Some(*teleop),
            _ => None,
        };
        ui.horizontal(|ui| {
            if teleop.is_none() {
                let idle = !cx.session.is_busy();
                if ui
                    .add_enabled(idle, egui::Button::new("Teleoperate"))
                    .clicked()
                {
                    self.notice = cx.session.teleoperate().err().map(|e| Err(e.to_string()));
                }
            } else if ui.button("Stop teleoperation").clicked() {
                cx.session.stop();
            }
            ui.label("Desktop hand:");
            ui.selectable_value(&mut self.side, Side::Left, "left");
            ui.selectable_value(&mut self.side, Side::Right, "right");
        });
        show_notice(ui, &self.notice);
        if let Some(headset) = headset {
            let status = headset.status();
            headset_status(ui, &status);
            operator_input_ui(ui, &mut self.input, headset, &status);
            hand_filter_ui(ui, &mut self.hands, headset);
        }
        let key = |k: egui::Key| k.name();
        ui.label(format!(
            "Keys (held): {} grip (toggles streaming) · {} touchpad (gripper down) · {} trigger \
             (close) · {} menu · {}/{} head; in the 3D view Ctrl-drag moves the hand across, \
             Ctrl-Shift-drag up and down.",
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
                ui.label(side.name());
                ui.label(if arm.streaming { "on" } else { "off" });
                ui.label(if arm.fixed_orientation {
                    "down"
                } else {
                    "free"
                });
                ui.label(reach_text(
                    &teleop.reach[side as usize],
                    arm.streaming,
                    arm.clamped_to_workspace,
                ));
                let gripper = cx.status.state.as_ref().map(|s| s.arm(side).gripper);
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
        ui.label(format!("{:.0} commands/s", teleop.command_rate_hz));
        latency_ui(ui, &cx.status.latency);
    }
}

/// Each stage of the operator's path over the last 10 s, as the session measured it.
fn latency_ui(ui: &mut egui::Ui, latency: &LatencyFigures) {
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

fn headset_status(ui: &mut egui::Ui, status: &crate::headset_bridge::BridgeStatus) {
    let headset = &status.headset;
    let runtime = headset
        .runtime
        .as_ref()
        .map_or("no runtime".to_owned(), |r| {
            format!("{} {} ({})", r.name, r.version, r.system_name)
        });
    ui.label(format!(
        "Headset: {runtime}; {}; {} frames; controllers {}",
        headset_state_words(headset.state),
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

/// The operator's choice of what drives the arms from the headset, and what does now.
fn operator_input_ui(
    ui: &mut egui::Ui,
    input: &mut InputChoice,
    headset: &HeadsetBridge,
    status: &crate::headset_bridge::BridgeStatus,
) {
    ui.horizontal(|ui| {
        ui.label("Headset input:");
        let before = *input;
        ui.selectable_value(input, InputChoice::Auto, "controllers, else hands");
        ui.selectable_value(input, InputChoice::Controllers, "controllers");
        ui.selectable_value(input, InputChoice::Hands, "hands");
        if *input != before {
            headset.set_input(*input);
        }
    });
    let name = |d: Option<ArmInput>| match d {
        Some(ArmInput::Controller) => "controller",
        Some(ArmInput::Hand) => "hand",
        None => "nothing",
    };
    let [left, right] = status.headset.driving;
    ui.label(format!(
        "Driving: left arm {}, right arm {}; hand tracking {}",
        name(left),
        name(right),
        if status.headset.hand_tracking {
            "offered"
        } else {
            "not offered by the runtime"
        }
    ));
}

/// The bare hand's filter: smoothing at rest against lag in motion.
fn hand_filter_ui(ui: &mut egui::Ui, hands: &mut HandConfig, headset: &HeadsetBridge) {
    ui.horizontal(|ui| {
        ui.label("Hand filter:");
        let filter = &mut hands.filter;
        let cutoff = ui.add(
            egui::DragValue::new(&mut filter.min_cutoff_hz)
                .range(0.05..=30.0)
                .speed(0.05)
                .prefix("cutoff at rest ")
                .suffix(" Hz"),
        );
        let beta = ui.add(
            egui::DragValue::new(&mut filter.beta)
                .range(0.0..=20.0)
                .speed(0.05)
                .prefix("speed coefficient "),
        );
        if cutoff.changed() || beta.changed() {
            headset.set_hand_config(*hands);
        }
    });
}

/// The headset session's state in words.
fn headset_state_words(state: Option<SessionState>) -> &'static str {
    match state {
        None => "no session",
        Some(SessionState::Unknown) => "starting",
        Some(SessionState::Idle) => "idle",
        Some(SessionState::Ready) => "ready",
        Some(SessionState::Synchronized) => "synchronised, not shown yet",
        Some(SessionState::Visible) => "shown, input elsewhere",
        Some(SessionState::Focused) => "shown and focused",
        Some(SessionState::Stopping) => "stopping",
        Some(SessionState::LossPending) => "lost: retrying",
        Some(SessionState::Exiting) => "exiting",
    }
}

/// The IK column: how the streaming arm's target was met (clamped: pulled back into the
/// workspace first).
fn reach_text(reach: &Reach, streaming: bool, clamped: bool) -> String {
    let clamped = if clamped { " (clamped)" } else { "" };
    match reach {
        Reach::NoTarget if streaming => format!("holding: no fresh target{clamped}"),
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
    /// Seconds the plots show: the live window, or all of a recording.
    window_secs: f64,
    /// A recording's lags over the whole of it; live, the session measures them.
    recorded_lag: TeleopLag,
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
            window_secs,
            recorded_lag: TeleopLag::default(),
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
        // As measured when recorded; an older recording's estimated on the x axis.
        plots.recorded_lag = TeleopLag::recorded(replay.latency()).unwrap_or_else(|| {
            TeleopLag::between(
                [&plots.input[0][0], &plots.input[1][0]],
                [&plots.endpoint[0][0], &plots.endpoint[1][0]],
                &plots.head_input,
                &plots.head_pan,
            )
        });
        plots
    }

    fn sample(&mut self, status: &SessionStatus) {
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
        self.head_input.push(t, teleop.operator_yaw);
        self.head_pan.push(t, state.head.pan);
    }

    /// The plots; `now`, in a replay, marks the instant shown; `live_lag` is the session's
    /// measure while teleoperating (else a recording's own is shown).
    pub(super) fn show(&self, ui: &mut egui::Ui, now: Option<f64>, live_lag: Option<TeleopLag>) {
        let lags = live_lag.unwrap_or(self.recorded_lag);
        let lag = |l: Option<f64>| {
            l.map_or("lag: no motion yet".to_owned(), |l| {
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
        let drawn = |series: &[[Series; 3]; 2]| {
            series
                .each_ref()
                .map(|arm| arm.each_ref().map(Series::drawn))
        };
        let (input, endpoint) = (drawn(&self.input), drawn(&self.endpoint));
        let (head_input, head_pan) = (self.head_input.drawn(), self.head_pan.drawn());
        let all = input
            .iter()
            .chain(&endpoint)
            .flatten()
            .chain([&head_input, &head_pan]);
        let window = plot_axes::time_window(all.map(Vec::as_slice), self.window_secs);
        let values = |series: &[&Vec<[f64; 2]>]| {
            series
                .iter()
                .flat_map(|s| s.iter().map(|p| p[1]))
                .collect::<Vec<_>>()
        };
        ui.columns(4, |columns| {
            for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                let shown = [
                    &input[0][axis],
                    &input[1][axis],
                    &endpoint[0][axis],
                    &endpoint[1][axis],
                ];
                let y = plot_axes::padded(values(&shown), MIN_SPAN_M);
                let ui = &mut columns[axis];
                ui.label(format!(
                    "{recorded} {name}, m ({})",
                    lag(lags.arms[Side::Right as usize])
                ));
                plot_axes::with_units(egui_plot::Plot::new(format!("teleop {name}")), "m")
                    .legend(egui_plot::Legend::default())
                    .show(ui, |plot| {
                        plot_axes::set_bounds(plot, window, y);
                        for side in Side::BOTH {
                            let s = side as usize;
                            let arm = side.name();
                            plot.line(egui_plot::Line::new(
                                format!("{arm} {}", self.input_name),
                                input[s][axis].clone(),
                            ));
                            plot.line(egui_plot::Line::new(
                                format!("{arm} arm"),
                                endpoint[s][axis].clone(),
                            ));
                        }
                        mark_now(plot);
                    });
            }
            let ui = &mut columns[3];
            ui.label(format!("Head, rad ({})", lag(lags.head)));
            let y = plot_axes::padded(values(&[&head_input, &head_pan]), MIN_SPAN_RAD);
            plot_axes::with_units(egui_plot::Plot::new("teleop head"), "rad")
                .legend(egui_plot::Legend::default())
                .show(ui, |plot| {
                    plot_axes::set_bounds(plot, window, y);
                    plot.line(egui_plot::Line::new("operator yaw", head_input.clone()));
                    plot.line(egui_plot::Line::new("head pan", head_pan.clone()));
                    mark_now(plot);
                });
        });
    }
}
