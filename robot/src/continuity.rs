//! Whether the robot is still the robot a task was started on: every state it sends is checked
//! against the one before. A robot gone for longer than the command timeout, a joint that moved
//! farther than its velocity limit allows (a restart at the neutral pose, a second publisher, an
//! encoder fault), or a gripper that lost its calibration is a discontinuity: what was planned
//! from the old state no longer holds.

use std::time::Duration;

use crate::{ARM_DOF, Baxter, RobotState, Side};

/// When a change between states counts as a discontinuity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuityLimits {
    /// No state for longer than this: the robot is gone. Default 0.5 s, the ROS adapter's
    /// command timeout (`RosLinkConfig::send_timeout`): past it the adapter stops streaming
    /// and Baxter holds, so commands no longer reach the arm.
    pub silence: Duration,
    /// A joint may move up to its velocity limit times the time between two states, times this
    /// factor, plus [`Self::joint_slack_rad`]. Default 1.5.
    pub velocity_factor: f64,
    /// Added to every joint's allowance, radians: stamps that jitter, measurement noise.
    /// Default 0.05 rad (Baxter's fastest joint moves 0.04 rad in one 10 ms state period).
    pub joint_slack_rad: f64,
}

impl Default for ContinuityLimits {
    fn default() -> Self {
        Self {
            silence: Duration::from_millis(500),
            velocity_factor: 1.5,
            joint_slack_rad: 0.05,
        }
    }
}

/// What broke the robot's continuity.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Discontinuity {
    /// No state arrived for longer than the limit (the robot, its node or the network is gone),
    /// or two successive states are that far apart in the robot's time.
    #[error(
        "the robot sent no state for {silent_secs:.2} s (more than the {limit_secs:.2} s command timeout)"
    )]
    Silent {
        /// How long nothing came, seconds.
        silent_secs: f64,
        /// The limit, seconds.
        limit_secs: f64,
    },
    /// A joint moved farther between two states than its velocity limit allows.
    #[error(
        "{joint} jumped {jump_rad:.3} rad in {interval_secs:.3} s (at most {allowed_rad:.3} rad is possible): \
         no commanded motion explains it"
    )]
    JointJump {
        /// Baxter's name of the joint (`right_s0`).
        joint: &'static str,
        /// How far it moved, radians.
        jump_rad: f64,
        /// How far it could have moved, radians.
        allowed_rad: f64,
        /// The robot's time between the two states, seconds.
        interval_secs: f64,
    },
    /// A gripper that was calibrated reports that it is not (the gripper or the robot restarted).
    #[error("the {side:?} gripper lost its calibration")]
    GripperLostCalibration {
        /// Which gripper.
        side: Side,
    },
}

/// Checks each state against the one before. Feed it every state the robot sends
/// ([`crate::StateStream`]), and ask [`Self::check_silence`] when none came. Arrivals and
/// silence are on the caller's clock, in seconds (the command loop's).
#[derive(Clone, Debug)]
pub struct ContinuityMonitor {
    limits: ContinuityLimits,
    velocity_limits: [[f64; ARM_DOF]; 2],
    last: Option<RobotState>,
    /// When the last state arrived, seconds on the caller's clock.
    last_arrival_secs: f64,
}

impl ContinuityMonitor {
    /// A monitor for `baxter` with `limits`, counting silence from `now_secs`.
    pub fn new(baxter: &Baxter, limits: ContinuityLimits, now_secs: f64) -> Self {
        Self {
            limits,
            velocity_limits: Side::BOTH.map(|side| {
                let v = baxter.arm(side).velocity_limits();
                std::array::from_fn(|i| v[i])
            }),
            last: None,
            last_arrival_secs: now_secs,
        }
    }

    /// The limits.
    pub fn limits(&self) -> &ContinuityLimits {
        &self.limits
    }

    /// Forgets the states seen so far: the next state is the new reference (after a gap of the
    /// caller's own making, or when the operator resumes).
    pub fn rebase(&mut self, now_secs: f64) {
        self.last = None;
        self.last_arrival_secs = now_secs;
    }

    /// Checks `state`, which arrived by `arrived_secs`, against the state before it.
    pub fn observe(&mut self, state: &RobotState, arrived_secs: f64) -> Result<(), Discontinuity> {
        let previous = self.last.replace(*state);
        self.last_arrival_secs = arrived_secs;
        let Some(previous) = previous else {
            return Ok(());
        };
        // A stamp that went back (a restarted clock) allows no motion at all.
        let interval_secs = (state.stamp_secs - previous.stamp_secs).max(0.0);
        let limit_secs = self.limits.silence.as_secs_f64();
        if interval_secs > limit_secs {
            return Err(Discontinuity::Silent {
                silent_secs: interval_secs,
                limit_secs,
            });
        }
        for side in Side::BOTH {
            let (before, now) = (previous.arm(side), state.arm(side));
            let moved = now.joints.as_vector() - before.joints.as_vector();
            for (i, (jump, velocity)) in moved
                .iter()
                .zip(self.velocity_limits[side as usize])
                .enumerate()
            {
                let allowed_rad = velocity * interval_secs * self.limits.velocity_factor
                    + self.limits.joint_slack_rad;
                // A NaN jump is a jump too.
                if jump.is_nan() || jump.abs() > allowed_rad {
                    return Err(Discontinuity::JointJump {
                        joint: side.joint_names()[i],
                        jump_rad: jump.abs(),
                        allowed_rad,
                        interval_secs,
                    });
                }
            }
        }
        for side in Side::BOTH {
            if previous.arm(side).gripper.calibrated && !state.arm(side).gripper.calibrated {
                return Err(Discontinuity::GripperLostCalibration { side });
            }
        }
        Ok(())
    }

    /// Whether the robot has been silent at `now_secs` for longer than the limit.
    pub fn check_silence(&self, now_secs: f64) -> Result<(), Discontinuity> {
        let silent_secs = now_secs - self.last_arrival_secs;
        let limit_secs = self.limits.silence.as_secs_f64();
        if silent_secs > limit_secs {
            return Err(Discontinuity::Silent {
                silent_secs,
                limit_secs,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{
        JointCommand, RobotCommand, RobotLink, ServoConfig, SimBaxter, SimConfig, SimLink,
    };

    /// The right arm driven hard toward a far posture, every 10 ms state observed.
    #[test]
    fn the_fastest_commanded_motion_is_continuous() {
        let baxter = Baxter::embedded().unwrap();
        // At the full velocity limits, not Baxter's default 0.3 of them.
        let config = SimConfig {
            arm: ServoConfig {
                speed_ratio: 1.0,
                ..ServoConfig::ARM
            },
            ..SimConfig::default()
        };
        let link = SimLink::new(SimBaxter::new(baxter.clone(), config));
        link.calibrate_gripper(Side::Right).unwrap();
        let mut monitor = ContinuityMonitor::new(&baxter, ContinuityLimits::default(), 0.0);
        let begin = *link.latest_state().unwrap().right.joints.as_vector();
        let far = begin.add_scalar(1.0);
        let mut command = RobotCommand::HOLD;
        command.right.joints = JointCommand::Position(crate::JointPositions::from_vector(far));
        for i in 0..200 {
            link.send(&command).unwrap();
            link.step(0.01);
            let state = link.latest_state().unwrap();
            assert_eq!(
                monitor.observe(&state, f64::from(i) * 0.01),
                Ok(()),
                "step {i}"
            );
        }
        let moved = link.latest_state().unwrap().right.joints.as_vector() - begin;
        assert!(moved.abs().max() > 0.9, "the arm moved {moved}");
    }

    fn state_at(stamp_secs: f64) -> RobotState {
        RobotState::at_rest(&Baxter::embedded().unwrap(), stamp_secs)
    }

    #[test]
    fn a_jump_a_lost_calibration_and_silence_are_discontinuities() {
        let baxter = Baxter::embedded().unwrap();
        let mut monitor = ContinuityMonitor::new(&baxter, ContinuityLimits::default(), 0.0);
        let mut calibrated = state_at(0.0);
        calibrated.right.gripper.calibrated = true;
        monitor.observe(&calibrated, 0.0).unwrap();
        let mut jumped = state_at(0.01);
        jumped.right.gripper.calibrated = true;
        jumped.right.joints =
            crate::JointPositions::from_vector(jumped.right.joints.as_vector().add_scalar(0.5));
        let Err(Discontinuity::JointJump { joint, .. }) = monitor.observe(&jumped, 0.01) else {
            panic!("not a jump");
        };
        assert_eq!(joint, "right_s0");
        monitor.rebase(0.01);
        monitor.observe(&calibrated, 0.0).unwrap();
        assert_eq!(
            monitor.observe(&state_at(0.02), 0.02),
            Err(Discontinuity::GripperLostCalibration { side: Side::Right })
        );
        // Silence: on the caller's clock, and between the robot's stamps.
        assert!(monitor.check_silence(0.42).is_ok());
        assert!(matches!(
            monitor.check_silence(0.62),
            Err(Discontinuity::Silent { .. })
        ));
        assert!(matches!(
            monitor.observe(&state_at(0.7), 0.7),
            Err(Discontinuity::Silent { .. })
        ));
    }
}
