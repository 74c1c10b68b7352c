//! The simulated Baxter: arms and head under position control with Baxter's velocity limits and
//! response lag, electric grippers, a table scene with objects and an open container (from a
//! scene file if given), and the thesis's Xtion on its head, which the detections see through.

mod adapter;
mod cameras;
mod gripper;
mod ik_service;
mod scene;
mod scene_file;
mod servo;
mod sim_baxter;

pub use adapter::{SimLink, SimStepping};
pub use cameras::{HeadMountedCamera, XTION_CAMERA, XTION_FRAME, thesis_xtion_rotation};
pub use gripper::{CLOSED_GAP_M, SimGripper};
pub use scene::{
    Container, ObjectColor, ObjectConfig, ObjectSupport, SceneConfig, SceneObject, SceneState,
    Table,
};
pub use scene_file::SceneFileError;
pub use servo::ServoConfig;
pub use sim_baxter::{SimBaxter, SimConfig};
