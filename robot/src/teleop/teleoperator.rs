//! The teleop pipeline up to the command loop: the mapping, and each hand's target kept inside
//! the workspace box, as a [`Goal`] for the [`crate::CommandLoop`] (which solves the IK).

use nalgebra::Point3;

use super::mapping::{TeleopConfig, TeleopMapping, TeleopTargets};
use super::operator::OperatorFrame;
use crate::safety::Workspace;
use crate::{ArmGoal, Baxter, Goal, IkTarget, RobotState, Side};

/// How one arm's teleop went this cycle, for the panel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ArmTeleopStatus {
    /// Streaming is on.
    pub streaming: bool,
    /// The orientation is fixed pointing down.
    pub fixed_orientation: bool,
    /// The target was moved into the workspace box.
    pub clamped_to_workspace: bool,
}

/// One cycle's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TeleopOutput {
    /// The goal for the command loop, stamped with the frame's time.
    pub goal: Goal,
    /// Per arm, left then right.
    pub status: [ArmTeleopStatus; 2],
    /// The menu was pressed and the mapping calibrated this cycle.
    pub calibrated: bool,
}

/// Operator frames in, goals out.
#[derive(Clone, Debug)]
pub struct Teleoperator {
    mapping: TeleopMapping,
    workspace: Workspace,
}

impl Teleoperator {
    /// A teleoperator for `baxter`; targets are kept inside `workspace`.
    pub fn new(baxter: &Baxter, config: TeleopConfig, workspace: Workspace) -> Self {
        Self {
            mapping: TeleopMapping::new(baxter, config),
            workspace,
        }
    }

    /// The mapping (its settings and calibration).
    pub fn mapping(&self) -> &TeleopMapping {
        &self.mapping
    }

    /// Runs one cycle on `frame` with the latest `state`.
    pub fn step(&mut self, frame: &OperatorFrame, state: &RobotState) -> TeleopOutput {
        let TeleopTargets {
            head,
            arms,
            calibrated,
        } = self.mapping.map(frame, state);
        let mut goal = Goal {
            head,
            ..Goal::hold(frame.t)
        };
        let mut status = [ArmTeleopStatus::default(); 2];
        for side in Side::BOTH {
            let i = side as usize;
            let target = &arms[i];
            status[i].streaming = target.streaming;
            status[i].fixed_orientation = target.fixed_orientation;
            goal.grippers[i] = target.gripper;
            let Some(mut pose) = target.endpoint_in_base else {
                continue;
            };
            let wanted = Point3::from(pose.translation.vector);
            let inside = self.workspace.clamp(&wanted);
            status[i].clamped_to_workspace = inside != wanted;
            pose.translation.vector = inside.coords;
            *goal.arm_mut(side) = ArmGoal::Endpoint(IkTarget::Pose(pose));
        }
        TeleopOutput {
            goal,
            status,
            calibrated,
        }
    }
}
