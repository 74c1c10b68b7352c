//! What happened to the task's objects during a reproduction, watched step by step and told at
//! the end: from the simulator's scene where the robot has one ([`SceneWatch`]), else from the
//! gripper's state ([`GripperWatch`]). Each object goes where the task's gripper events put it
//! ([`embody_lbd::placements`]).

mod gripper_watch;
mod outcome;
mod scene_watch;
mod support_watch;

pub(in crate::workstation) use gripper_watch::GripperWatch;
pub use outcome::{Evidence, Goes, ObjectOutcome, TaskOutcome};
pub(in crate::workstation) use scene_watch::SceneWatch;
pub use support_watch::KNOCK_M;
