//! What can go wrong in a session, as values a panel can show.

use embody_robot::{Discontinuity, LinkError, Unavailable};

/// A session's error. Cheap to clone, so the status can hold the last one.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SessionError {
    /// The robot could not be set up (the model, the ROS node, the simulator's threads).
    #[error("connecting to the robot: {0}")]
    Connect(String),
    /// The robot has sent no state yet.
    #[error(
        "no state from the robot after {waited_secs:.0} s: is the robot (or `embody sim`) running on the master?"
    )]
    NoRobotState {
        /// How long the session waited.
        waited_secs: f64,
    },
    /// Another activity runs; stop it first.
    #[error("{running} is running; stop it first")]
    Busy {
        /// What runs.
        running: &'static str,
    },
    /// Nothing to stop or finish.
    #[error("no {what} is running")]
    NotRunning {
        /// What was asked to end.
        what: &'static str,
    },
    /// The robot lacks a capability the request needs.
    #[error(transparent)]
    Unavailable(#[from] Unavailable),
    /// The link refused a command.
    #[error(transparent)]
    Link(#[from] LinkError),
    /// A request's value is wrong (a rate of 0, a missing position the robot cannot supply).
    #[error("{0}")]
    Request(String),
    /// Reading or writing a file failed.
    #[error("{0}")]
    File(String),
    /// Training failed.
    #[error("training: {0}")]
    Training(String),
    /// The reproduction could not start or step.
    #[error("reproduction: {0}")]
    Reproduction(String),
    /// The robot's states broke off mid-activity (it was gone, its joints jumped, a gripper
    /// lost its calibration); the arm holds until the operator resumes.
    #[error("the robot's state broke off: {0}; the arm holds until you resume")]
    Discontinuity(Discontinuity),
    /// A command's result did not come in time.
    #[error("{what} did not finish within {waited_secs:.0} s")]
    TimedOut {
        /// What was waited for.
        what: &'static str,
        /// How long.
        waited_secs: f64,
    },
    /// The operator stopped it.
    #[error("{what} was stopped")]
    Stopped {
        /// What.
        what: &'static str,
    },
    /// The recorder failed.
    #[error("recording: {0}")]
    Recording(String),
}
