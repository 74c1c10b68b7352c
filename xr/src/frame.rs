//! What one frame of a session takes and gives: its inputs, its report and timings, and how a
//! step ended.

use std::time::Duration;

use embody_robot::OperatorFrame;
use image::RgbaImage;

use crate::camera::CameraFeed;
use crate::hands::{ArmInput, TrackedHand};
use crate::hud::HudStatus;
use crate::input::HapticPulse;

/// What one frame shows and does, filled from the app's latest values.
#[derive(Clone, Debug, Default)]
pub struct FrameInputs {
    /// The camera feed; `None` draws black.
    pub camera: Option<CameraFeed>,
    /// The head-up status.
    pub hud: HudStatus,
    /// The head yaw that maps to head pan 0 (the teleop mapping's calibration), radians.
    pub head_yaw_zero_rad: f64,
    /// Vibrations to start this frame, left and right (only while FOCUSED).
    pub haptics: [Option<HapticPulse>; 2],
    /// Read both eyes' swapchain images back after drawing (tests; slow).
    pub capture: bool,
}

/// What a frame did.
#[derive(Clone, Debug)]
pub struct FrameReport {
    /// Head and hands at the predicted display time (only while FOCUSED and the head is tracked).
    pub operator: Option<OperatorFrame>,
    /// The head's yaw this frame from the pan zero, radians, positive to the left: what the
    /// camera plane was placed against (`None` when the head was not tracked).
    pub head_yaw_rad: Option<f64>,
    /// Both controllers' poses were located this frame.
    pub controllers_located: bool,
    /// The runtime asked for the frame to be drawn, and a projection layer was submitted.
    pub rendered: bool,
    /// Where the frame's time outside `xrWaitFrame` went.
    pub timings: FrameTimings,
    /// The predicted display period.
    pub display_period: Duration,
    /// How far ahead of the moment the views were located the runtime predicted them (the
    /// predicted display time minus then); `None` without `XR_KHR_convert_timespec_time`.
    pub prediction_horizon: Option<Duration>,
    /// Both eyes' images as drawn, when asked for.
    pub captured: Option<[RgbaImage; 2]>,
    /// The camera frame this frame showed for the first time, if one.
    pub camera_shown: Option<CameraShown>,
    /// Each bare hand tracked this frame (left, right), whether it drives or not.
    pub hands: [Option<TrackedHand>; 2],
    /// What drove each arm this frame (left, right).
    pub driving: [Option<ArmInput>; 2],
}

/// A camera frame's way into the headset, from its capture stamp (seconds since the Unix
/// epoch, as the robot stamps it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraShown {
    /// The frame's capture stamp.
    pub stamp_secs: f64,
    /// From capture to its upload into the renderer, seconds.
    pub capture_to_upload_secs: f64,
    /// From capture to the predicted display time of the first frame that showed it, seconds.
    pub capture_to_shown_secs: f64,
}

/// Time spent in one frame outside `xrWaitFrame`, by part.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameTimings {
    /// `xrBeginFrame`, locating the views and the head, syncing and reading the controllers.
    pub locate_and_input: Duration,
    /// Acquiring and waiting for the swapchain images: waiting for the compositor.
    pub image_wait: Duration,
    /// Uploading a new camera frame, recording and submitting both eyes' draws, releasing.
    pub draw: Duration,
    /// `xrEndFrame` with the projection layer.
    pub end_frame: Duration,
}

impl FrameTimings {
    /// All of it: the frame's time outside `xrWaitFrame`.
    pub fn total(&self) -> Duration {
        self.locate_and_input + self.image_wait + self.draw + self.end_frame
    }
}

/// Why a session ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SessionEnd {
    /// The runtime (or the app, through [`crate::XrSession::request_exit`]) asked the app to leave XR.
    Exiting,
    /// The session is being lost (LOSS_PENDING): tear down and retry later.
    LossPending,
    /// The instance is being lost: tear down and retry later.
    InstanceLossPending,
}

/// The result of one [`crate::XrSession::step`].
#[derive(Clone, Debug)]
pub enum Step {
    /// The session is not running (IDLE, or between end and exit): no frame was waited.
    NotRunning,
    /// A frame ran (boxed: a report is large next to the other variants).
    Frame(Box<FrameReport>),
    /// The session ended; drop it.
    Ended(SessionEnd),
}
