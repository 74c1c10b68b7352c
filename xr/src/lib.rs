//! `embody-xr`: the headset. An OpenXR session on a Vulkan device that the runtime creates
//! (`XR_KHR_vulkan_enable2`) and wgpu shares, so `embody-render`'s camera plane draws straight
//! into the swapchain images; the controllers become [`OperatorFrame`]s for the teleop mapping.
//!
//! - [`XrHeadset`]: the frame loop on its own thread. The app fills latest-value slots (camera
//!   frames, the head-up status, haptic pulses) and takes [`OperatorFrame`]s from a slot or a
//!   callback; the session's lifecycle (begin, end, loss and retry, exit) is handled inside.
//!   Dropping it ends the session.
//! - [`XrSession`]: one session, one frame per [`XrSession::step`], for tests and benchmarks.
//! - [`doctor`]: what this machine offers for the headset, each item with its reason.
//!
//! A machine without a loader, runtime, headset or the Vulkan extension gets an [`XrError`]
//! whose message names the cause in one line; the app goes on in desktop mode.
//!
//! [`OperatorFrame`]: embody_robot::OperatorFrame

mod camera;
mod convert;
pub mod doctor;
mod error;
mod headset;
mod hud;
mod input;
mod lifecycle;
mod runtime;
mod session;
mod swapchain;
pub mod testing;
mod vulkan;

pub use camera::CameraFeed;
pub use error::XrError;
pub use headset::{HeadsetConfig, HeadsetStatus, XrHeadset};
pub use hud::HudStatus;
pub use input::HapticPulse;
pub use lifecycle::SessionState;
pub use runtime::RuntimeInfo;
pub use session::{FrameInputs, FrameReport, SessionConfig, SessionEnd, Step, XrSession};
