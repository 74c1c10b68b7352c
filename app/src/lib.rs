//! Embody's workstation as a library, shared by the `embody` binary, its front ends and their
//! tests: the [`workstation`] session every front end drives, the headless [`mission`], and the wiring from the robot
//! model and simulator to the renderer.

pub mod baxter_meshes;
pub mod camera_feed;
pub mod gui;
pub mod headset_bridge;
pub mod headset_preview;
pub mod lag;
pub mod mission;
pub mod pacer;
pub mod preview_overlay;
pub mod robot_scene;
mod series;
pub mod sim_cameras;
mod sim_room;
pub mod theme;
pub mod workstation;
