//! What is sent to the robot: modelled on Baxter's `JointCommand` (position mode),
//! `HeadPanCommand` and `EndEffectorCommand` (`go` with a position 0..100).
//!
//! Teleoperation and reproduction produce the same [`RobotCommand`].

use crate::JointPositions;

/// What one arm's joints should do this cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointCommand {
    /// Stay where the arm is now (the link holds the measured position; Baxter itself holds
    /// after 0.2 s without commands).
    Hold,
    /// Move to these joint positions (Baxter's `JointCommand` in `POSITION_MODE`), at the
    /// link's speed ratio.
    Position(JointPositions),
}

/// A gripper `go` command (`EndEffectorCommand` `go` with `{"position": ..}`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GripperCommand {
    /// Target finger position in percent: 0 closed, 100 open.
    pub position: f64,
}

impl GripperCommand {
    /// Close fully (stops on an object in between).
    pub const CLOSE: Self = Self { position: 0.0 };
    /// Open fully.
    pub const OPEN: Self = Self { position: 100.0 };

    /// Whether this closes the gripper (below half way).
    pub fn is_closing(self) -> bool {
        self.position < 50.0
    }
}

/// One arm's part of a command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmCommand {
    /// The joints.
    pub joints: JointCommand,
    /// A gripper move, if one is asked for this cycle (`None` leaves the gripper as it is).
    pub gripper: Option<GripperCommand>,
}

impl ArmCommand {
    /// Hold the joints, leave the gripper.
    pub const HOLD: Self = Self {
        joints: JointCommand::Hold,
        gripper: None,
    };
}

/// A head pan move (Baxter's `HeadPanCommand` with `enable_pan_request` = enable).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadCommand {
    /// Target pan angle, radians, within ±1.3963.
    pub pan: f64,
    /// Fraction of the head's maximum speed, 0..1.
    pub speed_ratio: f64,
}

/// Everything sent to the robot in one cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotCommand {
    /// The left arm and gripper.
    pub left: ArmCommand,
    /// The right arm and gripper.
    pub right: ArmCommand,
    /// The head, if it should move.
    pub head: Option<HeadCommand>,
}

impl RobotCommand {
    /// Hold both arms, leave grippers and head.
    pub const HOLD: Self = Self {
        left: ArmCommand::HOLD,
        right: ArmCommand::HOLD,
        head: None,
    };

    /// One arm's part.
    pub fn arm(&self, side: crate::Side) -> &ArmCommand {
        match side {
            crate::Side::Left => &self.left,
            crate::Side::Right => &self.right,
        }
    }

    /// One arm's part, mutable.
    pub fn arm_mut(&mut self, side: crate::Side) -> &mut ArmCommand {
        match side {
            crate::Side::Left => &mut self.left,
            crate::Side::Right => &mut self.right,
        }
    }
}
