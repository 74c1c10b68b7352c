//! What the caller hands the recorder: robot states, and what else a session records beside them.

use super::label::EpisodeLabel;
use super::latency::LatencySample;
use crate::{CameraFrame, DetectedObject, OperatorFrame, RobotCommand, RobotState, SubtaskEvent};

/// What a session records beside the robot states, each on its own channel.
#[derive(Clone, Debug, PartialEq)]
pub enum SessionEntry {
    /// A camera image as received, on `/embody/cameras/<camera>/compressed`
    /// (`sensor_msgs/CompressedImage`; raw images are not recorded).
    Camera {
        /// The camera's name.
        camera: String,
        /// The image.
        frame: CameraFrame,
    },
    /// The operator's input, on `/embody/operator` (JSON).
    Operator(OperatorFrame),
    /// A command as sent to the robot, after the safety filter, on `/embody/commands` (JSON).
    Command(RobotCommand),
    /// The objects detected, on `/embody/detections` (JSON).
    Detections(Vec<DetectedObject>),
    /// A sub-task event, on `/embody/subtasks` (JSON).
    Subtask(SubtaskEvent),
    /// What the recording is an episode of, as the metadata record `label` (the last one
    /// counts: a reproduction's outcome comes at its end).
    Label(EpisodeLabel),
    /// A latency sample of the operator's path, on `/embody/latency` (JSON).
    Latency(LatencySample),
}

/// What the caller hands the writing thread, queued with when it was handed over (nearly
/// always a state: not boxed).
#[allow(clippy::large_enum_variant)]
pub(super) enum Item {
    State(RobotState),
    Entry(SessionEntry),
    /// States lost upstream so far (a running total).
    Dropped(u64),
}
