//! ROS 1 plumbing shared by the adapter, the sim node and the recorder.

pub mod msg;
