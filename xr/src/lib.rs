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
//! What the operator sees: the camera plane, head-locked (a projection layer in VIEW space) and
//! filling each eye's field of view, turned by the capture-time head pan minus the head's yaw
//! now (so it does not swim while Baxter's head catches up); a mono feed goes to both eyes at
//! infinity, a stereo feed one stream per eye. Over it, a row of status lights ([`HudStatus`]),
//! toggled by the operator (A or X on Index and Touch controllers) or the app.
//!
//! Bare hands, where the runtime offers `XR_EXT_hand_tracking`: the palm's pose (through a One
//! Euro filter) drives the arm, a pinch closes the gripper, a fist held half a second toggles
//! streaming ([`HandConfig`]); [`InputChoice`] picks controllers, hands, or controllers while
//! they are located and hands otherwise.
//!
//! The controllers: grip pose, grip, trigger, pad or thumbstick click, menu and a haptic output
//! per hand, with suggested bindings for the Vive (the thesis's), Index, Touch and the KHR simple
//! controller; poses at the predicted display time in STAGE (LOCAL without one).
//!
//! ```no_run
//! use std::sync::Arc;
//!
//! use embody_robot::{
//!     Baxter, CommandLoop, CommandLoopConfig, RobotLink, SimBaxter, SimConfig, SimLink,
//!     TeleopConfig, Teleoperator, Workspace,
//! };
//! use embody_xr::{HeadsetConfig, HudStatus, XrHeadset};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let headset = match XrHeadset::start(HeadsetConfig::default()) {
//!     Ok(headset) => headset,
//!     Err(e) => {
//!         eprintln!("no headset, desktop mode: {e}");
//!         return Ok(());
//!     }
//! };
//! let baxter = Baxter::embedded()?;
//! let mut teleop = Teleoperator::new(&baxter, TeleopConfig::for_baxter(&baxter), Workspace::default());
//! let link = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
//! let state = link.latest_state().ok_or("no state")?;
//! let mut command_loop = CommandLoop::new(Arc::new(link), &baxter, CommandLoopConfig::default());
//! // In the app's 100 Hz loop: the newest operator frame in, status and haptics out.
//! if let Some(frame) = headset.latest_operator_frame() {
//!     let previews = teleop.preview(&frame, &state, &mut command_loop);
//!     let out = teleop.step(&frame, &state);
//!     let report = command_loop.cycle(Some(&out.goal), frame.t);
//!     headset.pulse_limited_targets(&out.status, &report.reach, &previews);
//!     let hud = HudStatus::from_teleop(&out.status, &report.reach, &previews, false, [None; 5]);
//!     headset.set_status(hud);
//!     headset.set_head_yaw_zero(teleop.mapping().config().head_yaw_zero);
//! }
//! // Camera frames go in with `headset.set_camera(feed)` as they are decoded.
//! # Ok(())
//! # }
//! ```
//!
//! [`OperatorFrame`]: embody_robot::OperatorFrame

mod camera;
mod convert;
pub mod doctor;
mod error;
mod frame;
mod hand_gestures;
mod hands;
mod headset;
mod hud;
mod input;
mod lifecycle;
mod one_euro;
mod runtime;
mod session;
mod swapchain;
pub mod testing;
mod vulkan;

pub use camera::CameraFeed;
pub use error::XrError;
pub use frame::{CameraShown, FrameInputs, FrameReport, FrameTimings, SessionEnd, Step};
pub use hand_gestures::GestureConfig;
pub use hands::{ArmInput, HAND_JOINTS, HandConfig, InputChoice, TrackedHand};
pub use headset::{HeadsetConfig, HeadsetStatus, XrHeadset};
pub use hud::{HUD_STAGES, HudStatus};
pub use input::HapticPulse;
pub use lifecycle::SessionState;
pub use one_euro::OneEuroConfig;
pub use runtime::RuntimeInfo;
pub use session::{SessionConfig, XrSession};
