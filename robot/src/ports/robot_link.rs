//! The port that commands a robot, implemented in-process by the simulator ([`crate::SimLink`])
//! and over ROS 1 by the ROS adapter.
//!
//! The contract, so that it can be implemented over an asynchronous network link:
//! - [`RobotLink::send`] returns at once; it never waits for motion.
//! - [`RobotLink::latest_state`] is the newest state received, with no backlog.
//! - Errors say when the link is down; a caller keeps calling and the link recovers on its own.
//!
//! Over ROS 1 the types map onto Baxter's interface one to one:
//! - [`crate::JointCommand::Position`] is `baxter_core_msgs/JointCommand` with `mode` =
//!   `POSITION_MODE` (1) and `names` in Baxter's order, on `/robot/limb/<side>/joint_command`;
//!   the speed ratio is `/robot/limb/<side>/set_speed_ratio` (default 0.3).
//!   [`crate::JointCommand::Hold`] sends the measured positions (or nothing: Baxter holds after
//!   0.2 s without commands).
//! - [`crate::HeadCommand`] is `HeadPanCommand { target, speed_ratio, enable_pan_request: 1 }`.
//! - [`crate::GripperCommand`] is `EndEffectorCommand { command: "go", args: {"position": p} }`;
//!   [`RobotLink::calibrate_gripper`] is `command: "calibrate"`.
//! - [`RobotState`] gathers `/robot/joint_states`, `/robot/limb/<side>/endpoint_state`,
//!   `/robot/head/head_state` and `/robot/end_effector/<side>_gripper/state` (`calibrated`,
//!   `position` 0..100, `moving`, `gripping`).

use crate::{RobotCommand, RobotState, Side};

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
}
