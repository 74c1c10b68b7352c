//! Implementations of [`crate::RobotLink`], one per file.

#[cfg(feature = "ros")]
mod ros_link;
mod sim_link;

#[cfg(feature = "ros")]
pub use ros_link::{RobotIkError, RosLink, RosLinkConfig, SubtaskEvent};
pub use sim_link::{RealTimeSim, SimLink};
