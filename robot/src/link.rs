//! The port to a robot: one trait, implemented in-process by the simulator
//! ([`crate::SimLink`]) and over ROS 1 by the ROS adapter.
//!
//! The contract, so that it can be implemented over an asynchronous network link:
//! - [`RobotLink::send`] returns at once; it never waits for motion.
//! - [`RobotLink::latest_state`] is the newest state received, with no backlog.
//! - Errors say when the link is down; a caller keeps calling and the link recovers on its own.

use crate::{RobotCommand, RobotState, SceneState, Side};

/// Why a link refused or could not deliver.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LinkError {
    /// The robot cannot be reached (no connection, node gone, simulator stopped).
    #[error("robot link is down: {reason}")]
    Down {
        /// What the link knows about why.
        reason: String,
    },
    /// A gripper `go` was sent before the gripper was calibrated (Baxter refuses it too). The
    /// arm and head parts of the command were still applied.
    #[error("the {side:?} gripper is not calibrated")]
    GripperNotCalibrated {
        /// Which gripper.
        side: Side,
    },
}

/// A Baxter, real or simulated.
pub trait RobotLink: Send + Sync {
    /// Sends one cycle's command and returns at once (Baxter `JointCommand` in position mode,
    /// `HeadPanCommand`, `EndEffectorCommand` `go`).
    fn send(&self, command: &RobotCommand) -> Result<(), LinkError>;

    /// The newest state, or `None` if none has arrived yet.
    fn latest_state(&self) -> Option<RobotState>;

    /// Starts calibrating one gripper (`EndEffectorCommand` `calibrate`); returns at once. The
    /// state's `calibrated` flag says when it is done.
    fn calibrate_gripper(&self, side: Side) -> Result<(), LinkError>;

    /// The table, container and objects, where the link knows them (the simulator does; a real
    /// robot does not).
    fn scene(&self) -> Option<SceneState> {
        None
    }
}
