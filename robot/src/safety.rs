//! The safety filter that sits between every command source (teleop, reproduction) and the
//! robot: joint limits, a workspace box, a per-cycle joint change from the velocity limits,
//! rejection of non-finite values and a watchdog.

use nalgebra::Point3;

use crate::{
    ArmChain, ArmCommand, Baxter, GripperCommand, HeadCommand, JointCommand, JointPositions,
    RobotCommand, RobotState, Side,
};

/// An axis-aligned box in the base frame that the gripper endpoints must stay in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Workspace {
    /// Lowest corner, metres.
    pub min: Point3<f64>,
    /// Highest corner, metres.
    pub max: Point3<f64>,
}

impl Workspace {
    /// Whether `point` lies inside (boundary included).
    pub fn contains(&self, point: &Point3<f64>) -> bool {
        (0..3).all(|i| point[i] >= self.min[i] && point[i] <= self.max[i])
    }

    /// The nearest point inside the box, so a target outside slides along the boundary.
    pub fn clamp(&self, point: &Point3<f64>) -> Point3<f64> {
        Point3::from(
            point
                .coords
                .zip_zip_map(&self.min.coords, &self.max.coords, |v, lo, hi| {
                    v.clamp(lo, hi)
                }),
        )
    }
}

impl Default for Workspace {
    /// In front of and beside Baxter, from just above the sim's table (top at z = -0.2 m) up to
    /// 1 m.
    fn default() -> Self {
        Self {
            min: Point3::new(0.0, -1.2, -0.195),
            max: Point3::new(1.3, 1.2, 1.0),
        }
    }
}

/// Settings of [`SafetyFilter`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafetyConfig {
    /// The box the endpoints must stay in.
    pub workspace: Workspace,
    /// Joint changes per cycle are limited to velocity limit × this × the cycle time. Default 1
    /// (Baxter's own velocity limits).
    pub velocity_scale: f64,
    /// Longest cycle time credited to the rate limit, seconds, so a late cycle cannot make a
    /// jump. Default 0.02.
    pub max_cycle_secs: f64,
    /// A command source silent for longer than this makes the arms hold, seconds. Default 0.1
    /// (Baxter itself holds after 0.2 s without commands).
    pub watchdog_timeout_secs: f64,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        Self {
            workspace: Workspace::default(),
            velocity_scale: 1.0,
            max_cycle_secs: 0.02,
            watchdog_timeout_secs: 0.1,
        }
    }
}

/// What the filter did to one arm's command.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ArmSafety {
    /// How many joint targets were clamped into their limits.
    pub clamped_joints: u8,
    /// The change from the last target was larger than one cycle allows and was cut.
    pub rate_limited: bool,
    /// The target put the endpoint outside the workspace: the last good target was kept.
    pub outside_workspace: bool,
    /// The command held NaN or infinite values: the last good target was kept.
    pub non_finite: bool,
}

impl ArmSafety {
    /// Whether the command went through untouched.
    pub fn is_clean(&self) -> bool {
        *self == Self::default()
    }
}

/// What the filter did in one cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SafetyReport {
    /// The left arm.
    pub left: ArmSafety,
    /// The right arm.
    pub right: ArmSafety,
    /// The head target was clamped into the pan range, or dropped for not being finite.
    pub head_adjusted: bool,
    /// The watchdog fired: the source stalled and both arms hold.
    pub watchdog: bool,
}

impl SafetyReport {
    /// One arm's part.
    pub fn arm(&self, side: Side) -> &ArmSafety {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    fn arm_mut(&mut self, side: Side) -> &mut ArmSafety {
        match side {
            Side::Left => &mut self.left,
            Side::Right => &mut self.right,
        }
    }
}

/// The filter. Keeps the last good target per arm and when the source last spoke.
#[derive(Clone, Debug)]
pub struct SafetyFilter {
    arms: [ArmChain; 2],
    head_limits: (f64, f64),
    config: SafetyConfig,
    last_good: [Option<JointPositions>; 2],
    last_command_secs: Option<f64>,
    holding: bool,
}

impl SafetyFilter {
    /// A filter for `baxter`'s limits with `config`.
    pub fn new(baxter: &Baxter, config: SafetyConfig) -> Self {
        Self {
            arms: [
                baxter.arm(Side::Left).clone(),
                baxter.arm(Side::Right).clone(),
            ],
            head_limits: baxter.head_pan_limits(),
            config,
            last_good: [None, None],
            last_command_secs: None,
            holding: false,
        }
    }

    /// The settings.
    pub fn config(&self) -> &SafetyConfig {
        &self.config
    }

    /// How long the velocity limits (times the scale) take to move `side`'s arm from `from` to
    /// `to`, seconds: the slowest joint's time.
    pub fn travel_secs(&self, side: Side, from: &JointPositions, to: &JointPositions) -> f64 {
        let speed = self.arms[side as usize].velocity_limits() * self.config.velocity_scale;
        (to.as_vector() - from.as_vector())
            .zip_map(&speed, |d, v| d.abs() / v)
            .max()
    }

    /// Makes `command` safe to send at time `now_secs`, given the latest robot `state`.
    pub fn filter(
        &mut self,
        command: &RobotCommand,
        state: &RobotState,
        now_secs: f64,
    ) -> (RobotCommand, SafetyReport) {
        let cycle_secs = match self.last_command_secs {
            Some(last) if now_secs.is_finite() => {
                (now_secs - last).clamp(0.0, self.config.max_cycle_secs)
            }
            _ => self.config.max_cycle_secs,
        };
        if now_secs.is_finite() {
            self.last_command_secs = Some(now_secs);
        }
        self.holding = false;
        let mut report = SafetyReport::default();
        let mut safe = *command;
        for side in Side::BOTH {
            let arm = safe.arm_mut(side);
            *arm = self.filter_arm(side, arm, state, cycle_secs, report.arm_mut(side));
        }
        if let Some(head) = command.head {
            let (lo, hi) = self.head_limits;
            safe.head =
                (head.pan.is_finite() && head.speed_ratio.is_finite()).then(|| HeadCommand {
                    pan: head.pan.clamp(lo, hi),
                    speed_ratio: head.speed_ratio.clamp(0.0, 1.0),
                });
            report.head_adjusted = safe.head != Some(head);
        }
        (safe, report)
    }

    /// Called every cycle of the command loop: once the source has been silent past the timeout,
    /// returns a command that holds both arms (once; the arms then stay held).
    pub fn watchdog(&mut self, now_secs: f64) -> Option<RobotCommand> {
        let stalled = match self.last_command_secs {
            Some(last) => now_secs - last > self.config.watchdog_timeout_secs,
            None => false,
        };
        if !stalled || self.holding {
            return None;
        }
        self.holding = true;
        self.last_good = [None, None];
        Some(RobotCommand::HOLD)
    }

    fn filter_arm(
        &mut self,
        side: Side,
        command: &ArmCommand,
        state: &RobotState,
        cycle_secs: f64,
        report: &mut ArmSafety,
    ) -> ArmCommand {
        let slot = side as usize;
        let chain = &self.arms[slot];
        let gripper = match command.gripper {
            Some(g) if g.position.is_finite() => Some(GripperCommand {
                position: g.position.clamp(0.0, 100.0),
            }),
            Some(_) => {
                report.non_finite = true;
                None
            }
            None => None,
        };
        let hold_last = |last: Option<JointPositions>| ArmCommand {
            joints: last.map_or(JointCommand::Hold, JointCommand::Position),
            gripper,
        };
        let JointCommand::Position(target) = command.joints else {
            self.last_good[slot] = None;
            return ArmCommand {
                joints: JointCommand::Hold,
                gripper,
            };
        };
        if !target.is_finite() {
            report.non_finite = true;
            return hold_last(self.last_good[slot]);
        }
        let clamped = chain.clamp(target.as_vector());
        report.clamped_joints = (0..7)
            .filter(|&i| clamped[i] != target.as_vector()[i])
            .count() as u8;

        let from = self.last_good[slot].unwrap_or(state.arm(side).joints);
        let max_step = chain.velocity_limits() * (self.config.velocity_scale * cycle_secs);
        let step = clamped - from.as_vector();
        let limited_step = step.zip_map(&max_step, |d, m| d.clamp(-m, m));
        report.rate_limited = limited_step != step;
        let next = from.as_vector() + limited_step;

        let endpoint = Point3::from(chain.forward(&next).translation.vector);
        if !self.config.workspace.contains(&endpoint) {
            report.outside_workspace = true;
            return hold_last(self.last_good[slot]);
        }
        let next = JointPositions::from_vector(next);
        self.last_good[slot] = Some(next);
        ArmCommand {
            joints: JointCommand::Position(next),
            gripper,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> (Baxter, SafetyFilter, RobotState) {
        let baxter = Baxter::embedded().unwrap();
        let anywhere = Workspace {
            min: Point3::new(-5.0, -5.0, -5.0),
            max: Point3::new(5.0, 5.0, 5.0),
        };
        let filter = SafetyFilter::new(
            &baxter,
            SafetyConfig {
                workspace: anywhere,
                ..SafetyConfig::default()
            },
        );
        let state = RobotState::at_rest(&baxter, 0.0);
        (baxter, filter, state)
    }

    fn position(cmd: &ArmCommand) -> JointPositions {
        match cmd.joints {
            JointCommand::Position(p) => p,
            JointCommand::Hold => panic!("expected a position"),
        }
    }

    fn left(target: JointPositions) -> RobotCommand {
        RobotCommand {
            left: ArmCommand {
                joints: JointCommand::Position(target),
                gripper: None,
            },
            ..RobotCommand::HOLD
        }
    }

    #[test]
    fn clamps_limits_and_rate() {
        let (_, mut filter, state) = setup();
        let mut far = Baxter::neutral(Side::Left).to_array();
        far[3] = 5.0; // e1 beyond its 2.618 limit
        let (safe, report) = filter.filter(&left(JointPositions::from_array(far)), &state, 0.0);
        assert_eq!(report.left.clamped_joints, 1);
        assert!(report.left.rate_limited);
        let moved = position(&safe.left).to_array()[3] - Baxter::neutral(Side::Left).to_array()[3];
        // One 0.02 s cycle at e1's 1.5 rad/s.
        assert!((moved - 0.03).abs() < 1e-12, "{moved}");
        // Walking on, it reaches the limit and no further.
        let mut now = 0.0;
        for _ in 0..200 {
            now += 0.01;
            filter.filter(&left(JointPositions::from_array(far)), &state, now);
        }
        let (safe, _) = filter.filter(&left(JointPositions::from_array(far)), &state, now + 0.01);
        assert_eq!(position(&safe.left).to_array()[3], 2.618);
    }

    #[test]
    fn non_finite_and_outside_workspace_keep_the_last_good_target() {
        let (baxter, mut filter, state) = setup();
        let neutral = Baxter::neutral(Side::Left);
        let (first, _) = filter.filter(&left(neutral), &state, 0.0);
        let mut bad = neutral.to_array();
        bad[0] = f64::NAN;
        let (safe, report) = filter.filter(&left(JointPositions::from_array(bad)), &state, 0.01);
        assert!(report.left.non_finite);
        assert_eq!(safe.left, first.left);

        // Shoulder down hard: the endpoint would go below the workspace floor (into the table).
        let mut filter = SafetyFilter::new(
            &baxter,
            SafetyConfig {
                workspace: Workspace {
                    min: Point3::new(0.0, -1.2, 0.1),
                    ..Workspace::default()
                },
                ..SafetyConfig::default()
            },
        );
        let (_, report) = filter.filter(&left(neutral), &state, 0.0);
        assert!(report.left.outside_workspace, "neutral is below z = 0.1");
        assert_eq!(
            filter.filter(&left(neutral), &state, 0.01).0.left.joints,
            JointCommand::Hold
        );
    }

    #[test]
    fn watchdog_holds_once_after_the_timeout() {
        let (_, mut filter, state) = setup();
        filter.filter(&left(Baxter::neutral(Side::Left)), &state, 1.0);
        assert_eq!(filter.watchdog(1.05), None);
        assert_eq!(filter.watchdog(1.11), Some(RobotCommand::HOLD));
        assert_eq!(filter.watchdog(1.2), None);
        // A new command after the hold starts from the measured joints again.
        let (safe, report) = filter.filter(&left(Baxter::neutral(Side::Left)), &state, 1.3);
        assert!(report.left.is_clean());
        assert_eq!(position(&safe.left), Baxter::neutral(Side::Left));
    }

    #[test]
    fn head_is_clamped_and_nan_dropped() {
        let (_, mut filter, state) = setup();
        let cmd = RobotCommand {
            head: Some(HeadCommand {
                pan: 3.0,
                speed_ratio: 2.0,
            }),
            ..RobotCommand::HOLD
        };
        let (safe, report) = filter.filter(&cmd, &state, 0.0);
        assert!(report.head_adjusted);
        assert_eq!(
            safe.head,
            Some(HeadCommand {
                pan: 1.3963,
                speed_ratio: 1.0
            })
        );
        let nan = RobotCommand {
            head: Some(HeadCommand {
                pan: f64::NAN,
                speed_ratio: 0.5,
            }),
            ..RobotCommand::HOLD
        };
        assert_eq!(filter.filter(&nan, &state, 0.01).0.head, None);
    }
}
