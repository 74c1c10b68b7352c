//! Implementations of [`crate::RobotLink`], one per file.

mod sim_link;

pub use sim_link::{RealTimeSim, SimLink};
