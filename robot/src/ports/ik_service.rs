//! The robot's own inverse kinematics (Baxter's `IKService`, as the thesis used it).

use crate::{IkSolution, JointPositions, Pose, Side};

/// Why the robot's IK service gave no answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RobotIkError {
    /// Not connected to the robot.
    #[error("not connected to the robot")]
    NotConnected,
    /// The call failed or took longer than the timeout.
    #[error("IK service {service}: {reason}")]
    Call {
        /// The service name.
        service: String,
        /// What went wrong.
        reason: String,
    },
    /// The service found no solution.
    #[error("IK service found no solution")]
    NoSolution,
}

/// A robot that solves IK itself.
pub trait RobotIkService: Send + Sync {
    /// Solves for `target` (the endpoint in the base frame) from `seed`. May block for the
    /// service's timeout: call it off the 100 Hz loop.
    fn solve_ik_on_robot(
        &self,
        side: Side,
        target: &Pose,
        seed: &JointPositions,
    ) -> Result<IkSolution, RobotIkError>;
}
