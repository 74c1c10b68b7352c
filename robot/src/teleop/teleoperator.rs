//! The teleop pipeline up to the safety filter: mapping, workspace clamp and warm IK per arm.

use nalgebra::Point3;

use super::mapping::{TeleopConfig, TeleopMapping, TeleopTargets};
use super::operator::OperatorFrame;
use crate::safety::Workspace;
use crate::{
    ArmCommand, ArmIk, Baxter, IkConfig, IkError, IkTarget, JointCommand, JointPositions,
    RobotCommand, RobotState, Side,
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
    /// The target was out of reach: the arm holds. Distance and angle of the closest posture.
    pub unreachable: Option<(f64, f64)>,
}

/// One cycle's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TeleopOutput {
    /// The command to pass through the safety filter to the robot.
    pub command: RobotCommand,
    /// Per arm, left then right.
    pub status: [ArmTeleopStatus; 2],
    /// The menu was pressed and the mapping calibrated this cycle.
    pub calibrated: bool,
}

/// Operator frames in, robot commands out: [`TeleopMapping`], then IK warm-started from the
/// previous solution (or the measured joints when streaming starts).
#[derive(Clone, Debug)]
pub struct Teleoperator {
    mapping: TeleopMapping,
    ik: [ArmIk; 2],
    workspace: Workspace,
    last_solution: [Option<JointPositions>; 2],
}

impl Teleoperator {
    /// A teleoperator for `baxter`; targets are kept inside `workspace`.
    pub fn new(baxter: &Baxter, config: TeleopConfig, workspace: Workspace) -> Self {
        Self {
            mapping: TeleopMapping::new(baxter, config),
            ik: Side::BOTH.map(|s| ArmIk::new(baxter.arm(s).clone(), IkConfig::teleop())),
            workspace,
            last_solution: [None, None],
        }
    }

    /// Uses `config` for both arms' IK instead of [`IkConfig::teleop`].
    pub fn with_ik_config(mut self, config: IkConfig) -> Self {
        self.ik = self.ik.map(|ik| ArmIk::new(ik.chain().clone(), config));
        self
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
        let mut command = RobotCommand {
            head,
            ..RobotCommand::HOLD
        };
        let mut status = [ArmTeleopStatus::default(); 2];
        for side in Side::BOTH {
            let i = side as usize;
            let target = &arms[i];
            status[i].streaming = target.streaming;
            status[i].fixed_orientation = target.fixed_orientation;
            let Some(mut pose) = target.endpoint_in_base else {
                self.last_solution[i] = None;
                *command.arm_mut(side) = ArmCommand {
                    joints: JointCommand::Hold,
                    gripper: target.gripper,
                };
                continue;
            };
            let wanted = Point3::from(pose.translation.vector);
            let inside = self.workspace.clamp(&wanted);
            status[i].clamped_to_workspace = inside != wanted;
            pose.translation.vector = inside.coords;
            let seed = self.last_solution[i].unwrap_or(state.arm(side).joints);
            let joints = match self.ik[i].solve(&IkTarget::Pose(pose), &seed, &seed) {
                Ok(solution) => {
                    self.last_solution[i] = Some(solution.joints);
                    JointCommand::Position(solution.joints)
                }
                Err(IkError::Unreachable {
                    closest,
                    position_error_m,
                    orientation_error_rad,
                }) => {
                    // Not commanded, but the next cycle starts from it, so a target just out of
                    // one cycle's iterations is reached over the next few.
                    self.last_solution[i] = Some(closest);
                    status[i].unreachable = Some((position_error_m, orientation_error_rad));
                    JointCommand::Hold
                }
                Err(_) => JointCommand::Hold,
            };
            *command.arm_mut(side) = ArmCommand {
                joints,
                gripper: target.gripper,
            };
        }
        TeleopOutput {
            command,
            status,
            calibrated,
        }
    }
}
