//! The loop's settings, and the safety filter's that follow from them.

use std::time::Duration;

use crate::{IkConfig, SafetyConfig, Workspace};

/// Settings of [`super::CommandLoop`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandLoopConfig {
    /// Cycles per second: the safety filter's per-cycle motion follows from it. Default 100
    /// (teleoperation; Baxter's command rate). Reproduction runs at its own rate, 10 Hz by
    /// default, and moves as far per cycle as that rate allows.
    pub rate_hz: f64,
    /// IK for [`ArmGoal::Endpoint`]. Default [`IkConfig::teleop`].
    pub ik: IkConfig,
    /// The box the endpoints stay in. Default [`Workspace::default`].
    pub workspace: Workspace,
    /// A goal older than this holds the arms. Default: three cycles, at least 100 ms.
    pub goal_timeout: Duration,
    /// The closest posture IK found counts as reaching its target within this distance
    /// (metres) and angle (radians). Default 1 cm and 0.1 rad: a hand that far off its target
    /// still follows it, farther the arm holds.
    pub reach_tolerance: (f64, f64),
}

impl CommandLoopConfig {
    /// The defaults for a loop at `rate_hz`.
    pub fn at_rate(rate_hz: f64) -> Self {
        let period = 1.0 / rate_hz;
        Self {
            rate_hz,
            ik: IkConfig::teleop(),
            workspace: Workspace::default(),
            goal_timeout: Duration::try_from_secs_f64(3.0 * period)
                .unwrap_or(Duration::ZERO)
                .max(Duration::from_millis(100)),
            reach_tolerance: (0.01, 0.1),
        }
    }

    /// The safety filter for a loop at this rate, in this workspace, with this watchdog.
    pub(super) fn safety(&self) -> SafetyConfig {
        let period = 1.0 / self.rate_hz;
        SafetyConfig {
            workspace: self.workspace,
            // A late cycle may catch up half a cycle, never more.
            max_cycle_secs: 1.5 * period,
            watchdog_timeout_secs: self.goal_timeout.as_secs_f64(),
            ..SafetyConfig::default()
        }
    }
}

impl Default for CommandLoopConfig {
    fn default() -> Self {
        Self::at_rate(100.0)
    }
}
