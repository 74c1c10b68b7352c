//! Teleoperation's lag, measured where teleoperation runs: each arm's target against its
//! endpoint and the operator's head yaw against the head's pan, over the last seconds, so the
//! panel and the headset show the same figure, with or without the other.

use std::time::Duration;

use embody_robot::{RobotState, Side};
use nalgebra::Point3;

use crate::lag::lag_secs;
use crate::series::Series;

/// Seconds of history the lag is measured over.
const WINDOW_SECS: f64 = 10.0;
/// The longest lag looked for.
const MAX_LAG_SECS: f64 = 1.0;
/// How often the lag is measured again, seconds.
const EVERY_SECS: f64 = 1.0;

/// How far the robot follows behind the operator, seconds; `None` until the input has moved
/// enough to tell.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TeleopLag {
    /// Each arm's endpoint behind its target (x), indexed by [`Side`].
    pub arms: [Option<f64>; 2],
    /// The head's pan behind the operator's yaw.
    pub head: Option<f64>,
}

impl TeleopLag {
    /// The lag of each arm's `endpoint` behind its `input` (indexed by [`Side`]) and of the
    /// head's `pan` behind the operator's `yaw`, over what the series hold.
    pub(crate) fn between(
        input: [&Series; 2],
        endpoint: [&Series; 2],
        yaw: &Series,
        pan: &Series,
    ) -> Self {
        Self {
            arms: std::array::from_fn(|s| {
                lag_secs(&input[s].drawn(), &endpoint[s].drawn(), MAX_LAG_SECS)
            }),
            head: lag_secs(&yaw.drawn(), &pan.drawn(), MAX_LAG_SECS),
        }
    }

    /// The right arm's lag (the thesis's), else the left's.
    pub fn arm(&self) -> Option<Duration> {
        let [left, right] = self.arms;
        right
            .or(left)
            .and_then(|secs| Duration::try_from_secs_f64(secs).ok())
    }
}

/// The recent input and output of each arm and the head.
pub(super) struct LagMeter {
    target: [Series; 2],
    endpoint: [Series; 2],
    head_yaw: Series,
    head_pan: Series,
    lag: TeleopLag,
    measured_at: f64,
}

impl Default for LagMeter {
    fn default() -> Self {
        let series = || std::array::from_fn(|_| Series::new(WINDOW_SECS));
        Self {
            target: series(),
            endpoint: series(),
            head_yaw: Series::new(WINDOW_SECS),
            head_pan: Series::new(WINDOW_SECS),
            lag: TeleopLag::default(),
            measured_at: f64::NEG_INFINITY,
        }
    }
}

impl LagMeter {
    /// Takes one teleoperation cycle at `t` seconds: each streaming arm's target, the robot's
    /// state and the operator's head yaw; returns the lag last measured.
    pub(super) fn sample(
        &mut self,
        t: f64,
        targets: [Option<Point3<f64>>; 2],
        state: &RobotState,
        head_yaw: f64,
    ) -> TeleopLag {
        for side in Side::BOTH {
            let s = side as usize;
            if let Some(target) = targets[s] {
                self.target[s].push(t, target.x);
            }
            let endpoint = state.arm(side).endpoint_in_base.translation.vector;
            self.endpoint[s].push(t, endpoint.x);
        }
        self.head_yaw.push(t, head_yaw);
        self.head_pan.push(t, state.head.pan);
        if t - self.measured_at >= EVERY_SECS {
            self.measured_at = t;
            self.lag = TeleopLag::between(
                [&self.target[0], &self.target[1]],
                [&self.endpoint[0], &self.endpoint[1]],
                &self.head_yaw,
                &self.head_pan,
            );
        }
        self.lag
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embody_robot::Baxter;

    #[test]
    fn the_arm_and_head_lag_of_a_delayed_copy_is_measured_every_second() {
        let rest = RobotState::at_rest(&Baxter::embedded().unwrap(), 0.0);
        let wave = |t: f64| (t * 1.3).sin() * 0.3;
        let mut meter = LagMeter::default();
        let mut lag = TeleopLag::default();
        for i in 0..500 {
            let t = f64::from(i) * 0.01;
            let mut state = rest;
            state.right.endpoint_in_base.translation.x = wave(t - 0.2);
            state.head.pan = wave(t - 0.1);
            let target = Point3::new(wave(t), 0.0, 0.0);
            lag = meter.sample(t, [None, Some(target)], &state, wave(t));
        }
        let right = lag.arms[Side::Right as usize].unwrap();
        assert!((right - 0.2).abs() < 0.015, "{lag:?}");
        assert!((lag.head.unwrap() - 0.1).abs() < 0.015, "{lag:?}");
        assert_eq!(
            lag.arms[Side::Left as usize],
            None,
            "the left arm had no target"
        );
        assert_eq!(lag.arm(), Duration::try_from_secs_f64(right).ok());
    }
}
