//! ROS 1 to Baxter: Embody's message types (generated from `assets/ros`), Baxter's names, the
//! conversions, object detection input, node sessions that survive a master restart, and the
//! simulated Baxter served as a ROS node. The adapter itself is [`RosLink`].

mod adapter;
pub(crate) mod camera;
pub(crate) mod convert;
mod master_probe;
pub mod msg;
pub mod names;
pub(crate) mod objects;
pub(crate) mod receive;
mod scene_setup;
pub(crate) mod session;
mod sim_ik_service;
mod sim_node;

pub use adapter::{RosLink, RosLinkConfig};
pub use convert::{GripperRequest, MessageError};
pub use master_probe::{MasterProbe, probe_master};
pub use objects::CameraMount;
pub use session::{DEFAULT_MASTER_URI, RosConfig};
pub use sim_node::{SIM_GRIPPER_ID, SimNode, SimNodeConfig};
