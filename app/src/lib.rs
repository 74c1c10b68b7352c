//! The workstation's wiring, shared by the `embody` binary and its tests: what connects the robot
//! model and simulator to the renderer.

pub mod pacer;
pub mod robot_scene;
pub mod sim_camera;
pub mod theme;
