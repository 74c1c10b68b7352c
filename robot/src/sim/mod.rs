//! The simulated Baxter: arms and head under position control with Baxter's velocity limits and
//! response lag, electric grippers, and a table scene with objects and an open container.

mod adapter;
mod gripper;
mod ik_service;
mod scene;
mod servo;
mod sim_baxter;

pub use adapter::{RealTimeSim, SimLink};
pub use gripper::{CLOSED_GAP_M, SimGripper};
pub use scene::{Container, ObjectSupport, SceneConfig, SceneObject, SceneState, Table};
pub use servo::ServoConfig;
pub use sim_baxter::{SimBaxter, SimConfig};
