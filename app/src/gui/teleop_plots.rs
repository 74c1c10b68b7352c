//! The teleop plots: input against the robot per axis of each arm and for the head, live in a
//! window while teleoperating, or over a whole recording in replay, with the lag.

use std::time::Instant;

use embody_robot::{Baxter, JointCommand, Replay, Side, head_yaw};

use super::plot_axes;
use crate::series::Series;
use crate::workstation::{Activity, SessionStatus, TeleopLag};

/// Seconds of history in the teleop plots.
const WINDOW_SECS: f64 = 20.0;
/// The least y span of the teleop plots: a hand at rest shows within 10 cm, a still head within
/// 0.2 rad.
const MIN_SPAN_M: f64 = 0.1;
const MIN_SPAN_RAD: f64 = 0.2;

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

    pub(super) fn sample(&mut self, status: &SessionStatus) {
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
