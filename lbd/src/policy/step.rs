//! What one step of a reproduction gives: each arm's target and gripper command.

use nalgebra::{Point3, UnitQuaternion};

use crate::controller::HandTarget;
use crate::gripper::Grip;

/// One step's command and what produced it, for a task of one arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReproductionStep {
    /// The time input the target was regressed at (a step index of the aligned demonstrations).
    pub time_input: f64,
    /// The hand target.
    pub target: HandTarget,
    /// The hand orientation regressed at the time input, when the task records one.
    pub orientation: Option<UnitQuaternion<f64>>,
    /// The gripper policy's target in [0, 1] at the current hand position and gripper state.
    pub grip_target: f64,
    /// The gripper command.
    pub grip: Grip,
    /// True once the time input has reached the end of the demonstrations (and, with adaptive
    /// scaling, the hand has caught up).
    pub finished: bool,
}

/// An arm's state as a step reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandState {
    /// The hand's position in the base frame.
    pub hand_in_base: Point3<f64>,
    /// The gripper's state.
    pub grip: Grip,
}

/// One arm's command of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmStep {
    /// The hand target.
    pub target: HandTarget,
    /// The hand orientation regressed at the time input, when the task records one.
    pub orientation: Option<UnitQuaternion<f64>>,
    /// The gripper policy's target in [0, 1] at the arm's hand position and gripper state.
    pub grip_target: f64,
    /// The gripper command.
    pub grip: Grip,
}

impl ArmStep {
    /// This arm's command as the step of a task of one arm.
    pub fn in_step(&self, time_input: f64, finished: bool) -> ReproductionStep {
        ReproductionStep {
            time_input,
            target: self.target,
            orientation: self.orientation,
            grip_target: self.grip_target,
            grip: self.grip,
            finished,
        }
    }
}

/// One step's commands for every arm of the task, and what produced them.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskStep {
    /// The time input the targets were regressed at, one for all arms.
    pub time_input: f64,
    /// Each arm's command, in the task's order of arms.
    pub arms: Vec<ArmStep>,
    /// True once the time input has reached the end of the demonstrations (and, with adaptive
    /// scaling, every hand has caught up).
    pub finished: bool,
}
