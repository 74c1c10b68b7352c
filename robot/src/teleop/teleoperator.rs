//! The teleop pipeline up to the command loop: the mapping, and each hand's target kept inside
//! the workspace box, as a [`Goal`] for the [`crate::CommandLoop`] (which solves the IK).

use nalgebra::Point3;

use super::mapping::{TeleopConfig, TeleopMapping, TeleopTargets};
use super::operator::OperatorFrame;
use crate::safety::Workspace;
use crate::{
    ArmGoal, ArmPreview, Baxter, CommandLoop, Goal, IkTarget, PreviewTarget, RobotState, Side,
};

/// How one arm's teleop went this cycle, for the panel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ArmTeleopStatus {
    /// Streaming is on.
    pub streaming: bool,
    /// The orientation is fixed pointing down.
    pub fixed_orientation: bool,
    /// The target was moved into the workspace box.
    pub clamped_to_workspace: bool,
    /// The grip asked to start streaming and was refused: the start was out of reach.
    pub engage_refused: bool,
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

    /// Before [`Self::step`] on the same frame: for each arm not streaming whose hand is
    /// tracked, the posture `command_loop` would command if the grip started streaming now
    /// (where the clutch would put the arm, kept inside the workspace box). A grip press then
    /// starts streaming only from a reachable preview.
    pub fn preview(
        &mut self,
        frame: &OperatorFrame,
        state: &RobotState,
        command_loop: &mut CommandLoop,
    ) -> [Option<ArmPreview>; 2] {
        Side::BOTH.map(|side| {
            let preview = if self.mapping.is_streaming(side) {
                None
            } else {
                self.mapping
                    .engage_target(side, frame, state)
                    .map(|pose| command_loop.preview(side, &self.inside_workspace(pose), state))
            };
            self.mapping
                .set_may_engage(side, preview.is_none_or(|p| p.reachable()));
            preview
        })
    }

    fn inside_workspace(&self, mut pose: crate::Pose) -> PreviewTarget {
        let wanted = Point3::from(pose.translation.vector);
        let inside = self.workspace.clamp(&wanted);
        pose.translation.vector = inside.coords;
        PreviewTarget {
            endpoint_in_base: pose,
            outside_workspace: inside != wanted,
        }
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
            status[i].engage_refused = target.engage_refused;
            goal.grippers[i] = target.gripper;
            let Some(pose) = target.endpoint_in_base else {
                continue;
            };
            let inside = self.inside_workspace(pose);
            status[i].clamped_to_workspace = inside.outside_workspace;
            *goal.arm_mut(side) = ArmGoal::Endpoint(IkTarget::Pose(inside.endpoint_in_base));
        }
        TeleopOutput {
            goal,
            status,
            calibrated,
        }
    }
}
