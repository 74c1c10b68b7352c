//! What a robot offers, one small trait per capability (in the manner of openrr's `arci`):
//! commanding it ([`RobotLink`]), its cameras ([`CameraSource`]), the objects it detects
//! ([`ObjectDetector`]), the thesis's sub-task protocol ([`SubtaskProtocol`]), its own IK service
//! ([`RobotIkService`]), every state for a recorder ([`StateStream`]), the scene port of a
//! simulated world, which puts its objects down and reads them back ([`SceneSetup`]), and the
//! health of the connection ([`StatusSource`]). The adapters (the
//! in-process simulator, ROS 1) implement what they have; [`Robot`] gathers them, and a capability
//! an adapter lacks is [`Unavailable`].

mod camera;
mod detection;
mod ik_service;
mod robot;
mod robot_link;
mod scene_setup;
mod state_stream;
mod status;
mod subtasks;

pub use camera::{CameraFrame, CameraInfo, CameraSource, ImageEncoding};
pub use detection::{DetectedObject, ObjectDetector};
pub use ik_service::{RobotIkError, RobotIkService};
pub use robot::{Capability, Robot, Unavailable};
pub use robot_link::{LinkError, RobotLink};
pub use scene_setup::{Arrangement, PlacedObject, SceneSetup, SceneSetupError};
pub use state_stream::{StateFanout, StateReceiver, StateStream};
pub use status::{Connection, LinkStatus, MessageRate, RateMeter, StatusSource};
pub use subtasks::{SubtaskEvent, SubtaskProtocol};
