//! What a command source asks of the loop each cycle.

use crate::{GripperCommand, HeadCommand, IkTarget, JointPositions, Side};

/// What one arm should do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ArmGoal {
    /// Stay where it is (no streaming).
    Hold,
    /// Put the endpoint on this target (solved by IK, warm from the last solution).
    Endpoint(IkTarget),
    /// Go to these joint positions (already solved, e.g. by the robot's IK service).
    Joints(JointPositions),
}

/// What a command source wants this cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Goal {
    /// When the source produced it, seconds on the loop's clock. A goal older than
    /// [`super::CommandLoopConfig::goal_timeout`] is not followed: the watchdog holds the arms.
    pub stamp_secs: f64,
    /// Per arm, left then right.
    pub arms: [ArmGoal; 2],
    /// Gripper moves, per arm (`None` leaves the gripper as it is).
    pub grippers: [Option<GripperCommand>; 2],
    /// A head move.
    pub head: Option<HeadCommand>,
}

impl Goal {
    /// Hold both arms, leave grippers and head.
    pub fn hold(stamp_secs: f64) -> Self {
        Self {
            stamp_secs,
            arms: [ArmGoal::Hold; 2],
            grippers: [None; 2],
            head: None,
        }
    }

    /// One arm's goal, mutable.
    pub fn arm_mut(&mut self, side: Side) -> &mut ArmGoal {
        &mut self.arms[side as usize]
    }
}
