//! A recording's teleoperation lag: the recorded command → arm and command → head samples
//! when it has them (`/embody/latency`), else estimated from its series (each arm's input
//! against its endpoint, the operator's head yaw against the head's pan). Live, the session
//! measures every stage instead ([`super::LatencyFigures`]).

use embody_robot::{LatencySample, LatencyStage};

use crate::lag::lag_secs;
use crate::series::Series;

/// The longest lag looked for.
const MAX_LAG_SECS: f64 = 1.0;

/// How far the robot follows behind the operator, seconds; `None` when the input did not move
/// enough to tell.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TeleopLag {
    /// Each arm's endpoint behind its target (x), indexed by `Side`.
    pub arms: [Option<f64>; 2],
    /// The head's pan behind the operator's yaw.
    pub head: Option<f64>,
}

impl TeleopLag {
    /// The medians of the recorded command → arm and command → head samples; `None` when the
    /// recording has no arm sample (it predates them, or nothing moved).
    pub(crate) fn recorded(samples: &[(f64, LatencySample)]) -> Option<Self> {
        let median = |stage: LatencyStage| {
            let mut secs: Vec<f64> = samples
                .iter()
                .filter(|(_, s)| s.stage == stage)
                .map(|(_, s)| s.latency_secs)
                .collect();
            secs.sort_by(f64::total_cmp);
            secs.get(secs.len() / 2).copied()
        };
        let arm = median(LatencyStage::CommandToState)?;
        Some(Self {
            arms: [Some(arm); 2],
            head: median(LatencyStage::HeadCommandToState),
        })
    }

    /// The lag of each arm's `endpoint` behind its `input` (indexed by `Side`) and of the
    /// head's `pan` behind the operator's `yaw`, over what the series hold.
    pub(crate) fn between(
        input: [&Series; 2],
        endpoint: [&Series; 2],
        yaw: &Series,
        pan: &Series,
    ) -> Self {
        // The best shift at the end of the search says the output did not follow within it
        // (a held arm), not that it lagged a second.
        let lag = |input: &Series, output: &Series| {
            lag_secs(&input.drawn(), &output.drawn(), MAX_LAG_SECS)
                .filter(|secs| *secs < MAX_LAG_SECS)
        };
        Self {
            arms: std::array::from_fn(|s| lag(input[s], endpoint[s])),
            head: lag(yaw, pan),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recorded_samples_win_over_the_estimate_of_a_delayed_copy() {
        let wave = |t: f64| (t * 1.3).sin() * 0.3;
        let series = |delay: f64| {
            let mut s = Series::new(f64::INFINITY);
            for i in 0..500 {
                let t = f64::from(i) * 0.01;
                s.push(t, wave(t - delay));
            }
            s
        };
        let (input, endpoint, still) = (series(0.0), series(0.2), Series::new(10.0));
        // A hand moving away from an arm held where it was: the best shift is the longest
        // looked for, which says the arm did not follow.
        let (mut ramp, mut held) = (Series::new(f64::INFINITY), Series::new(f64::INFINITY));
        for i in 0..500 {
            let t = f64::from(i) * 0.01;
            ramp.push(t, 0.1 * t);
            held.push(t, 0.0);
        }
        assert_eq!(
            TeleopLag::between([&ramp, &ramp], [&held, &held], &ramp, &held),
            TeleopLag::default(),
            "no lag of 1000 ms for an arm that did not follow"
        );
        let lag = TeleopLag::between([&still, &input], [&still, &endpoint], &input, &series(0.1));
        assert_eq!(lag.arms[0], None, "the left arm had no input");
        assert!((lag.arms[1].unwrap() - 0.2).abs() < 0.015, "{lag:?}");
        assert!((lag.head.unwrap() - 0.1).abs() < 0.015, "{lag:?}");
        let sample = |stage, latency_secs| {
            (
                0.0,
                LatencySample {
                    stage,
                    latency_secs,
                },
            )
        };
        let recorded = TeleopLag::recorded(&[
            sample(LatencyStage::CommandToState, 0.1),
            sample(LatencyStage::CommandToState, 0.3),
            sample(LatencyStage::CommandToState, 0.2),
            sample(LatencyStage::InputAge, 5.0),
        ])
        .unwrap();
        assert_eq!(recorded.arms, [Some(0.2); 2]);
        assert_eq!(recorded.head, None);
        assert_eq!(
            TeleopLag::recorded(&[sample(LatencyStage::InputAge, 1.0)]),
            None
        );
    }
}
