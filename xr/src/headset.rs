//! [`XrHeadset`]: the XR frame loop on its own thread, between latest-value slots.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use embody_robot::{ArmPreview, ArmTeleopStatus, OperatorFrame, Reach, Side};
use parking_lot::Mutex;

use crate::camera::CameraFeed;
use crate::error::XrError;
use crate::frame::{CameraShown, FrameInputs, SessionEnd, Step};
use crate::hands::{ArmInput, HandConfig, InputChoice, TrackedHand};
use crate::hud::HudStatus;
use crate::input::HapticPulse;
use crate::lifecycle::SessionState;
use crate::runtime::RuntimeInfo;
use crate::session::{SessionConfig, XrSession};

const THREAD_NAME: &str = "embody-xr";

/// A callback for each operator frame, on the XR thread: keep it short (store, send).
pub type OperatorCallback = Box<dyn FnMut(&OperatorFrame) + Send>;
/// A callback for each camera frame the headset shows for the first time, on the XR thread.
pub type CameraShownCallback = Box<dyn FnMut(&CameraShown) + Send>;

/// Settings of the headset.
pub struct HeadsetConfig {
    /// The session's settings.
    pub session: SessionConfig,
    /// After a loss, how long to wait before trying again (default 3 s).
    pub retry_interval: Duration,
    /// How long dropping the headset waits for the runtime to stop the session (default 2 s).
    pub stop_timeout: Duration,
    /// Called with each operator frame (besides the slot [`XrHeadset::latest_operator_frame`]).
    pub on_operator_frame: Option<OperatorCallback>,
    /// Called with each camera frame's way into the headset, when first shown.
    pub on_camera_shown: Option<CameraShownCallback>,
}

impl Default for HeadsetConfig {
    fn default() -> Self {
        Self {
            session: SessionConfig::default(),
            retry_interval: Duration::from_secs(3),
            stop_timeout: Duration::from_secs(2),
            on_operator_frame: None,
            on_camera_shown: None,
        }
    }
}

/// Where the headset is, for the panel and the doctor.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HeadsetStatus {
    /// The runtime and headset of the current (or last) session.
    pub runtime: Option<RuntimeInfo>,
    /// The Vulkan adapter the runtime chose.
    pub adapter: Option<String>,
    /// The current session's state (`None` between sessions).
    pub state: Option<SessionState>,
    /// The furthest state any session reached.
    pub furthest_state: Option<SessionState>,
    /// Frames run, all sessions together.
    pub frames: u64,
    /// Sessions created so far (more than one after a loss and a retry).
    pub sessions: u32,
    /// Both controllers were located in the last focused frame.
    pub controllers_located: bool,
    /// The runtime tracks bare hands.
    pub hand_tracking: bool,
    /// What drove each arm (left, right) in the last focused frame.
    pub driving: [Option<ArmInput>; 2],
    /// Why the last session ended or could not start, if it did.
    pub last_error: Option<String>,
    /// The loop has stopped: the runtime (or the app) asked to leave XR, or a new session
    /// cannot be made on this machine ([`Self::last_error`] says why).
    pub exited: bool,
}

/// The slots between the app and the XR thread.
#[derive(Default)]
struct Shared {
    stop: AtomicBool,
    exit_requested: AtomicBool,
    simulate_instance_loss: AtomicBool,
    hud_visible: Mutex<Option<bool>>,
    input: Mutex<Option<InputChoice>>,
    hand_config: Mutex<Option<HandConfig>>,
    hands: Mutex<[Option<TrackedHand>; 2]>,
    camera: Mutex<Option<CameraFeed>>,
    hud: Mutex<HudStatus>,
    head_yaw_zero_rad: Mutex<f64>,
    haptics: Mutex<[Option<HapticPulse>; 2]>,
    operator: Mutex<Option<OperatorFrame>>,
    status: Mutex<HeadsetStatus>,
}

/// The headset: an OpenXR session driven on its own thread (`embody-xr`). Stops on drop.
pub struct XrHeadset {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

impl XrHeadset {
    /// Starts the thread and waits until its first session exists; fails (and stops) when none
    /// can be made: no loader, runtime, headset, extension, or a runtime that refuses.
    pub fn start(config: HeadsetConfig) -> Result<Self, XrError> {
        let shared = Arc::new(Shared::default());
        let (ready, first) = std::sync::mpsc::sync_channel(1);
        let thread_shared = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name(THREAD_NAME.to_owned())
            .spawn(move || run(config, &thread_shared, ready))
            .map_err(|e| XrError::Thread {
                name: THREAD_NAME,
                reason: e.to_string(),
            })?;
        let outcome = first.recv().unwrap_or_else(|_| {
            Err(XrError::Thread {
                name: THREAD_NAME,
                reason: "ended before its first session".to_owned(),
            })
        });
        let headset = Self {
            shared,
            thread: Some(thread),
        };
        outcome.map(|()| headset)
    }

    /// Replaces the camera feed shown.
    pub fn set_camera(&self, feed: CameraFeed) {
        *self.shared.camera.lock() = Some(feed);
    }

    /// Replaces the head-up status.
    pub fn set_status(&self, status: HudStatus) {
        *self.shared.hud.lock() = status;
    }

    /// The head yaw that maps to head pan 0 (from the teleop mapping's calibration), radians:
    /// the camera plane is placed relative to it.
    pub fn set_head_yaw_zero(&self, yaw_rad: f64) {
        *self.shared.head_yaw_zero_rad.lock() = yaw_rad;
    }

    /// Shows or hides the head-up status (the operator can toggle it too).
    pub fn set_hud_visible(&self, visible: bool) {
        *self.shared.hud_visible.lock() = Some(visible);
    }

    /// Picks what drives the arms (the panel's choice) from the next frame on.
    pub fn set_input(&self, input: InputChoice) {
        *self.shared.input.lock() = Some(input);
    }

    /// Replaces the bare hands' settings (gestures, filter) from the next frame on.
    pub fn set_hand_config(&self, config: HandConfig) {
        *self.shared.hand_config.lock() = Some(config);
    }

    /// The bare hands tracked in the last focused frame (left, right), for drawing.
    pub fn latest_hands(&self) -> [Option<TrackedHand>; 2] {
        *self.shared.hands.lock()
    }

    /// Vibrates one controller at the next focused frame.
    pub fn pulse(&self, side: Side, pulse: HapticPulse) {
        self.shared.haptics.lock()[side as usize] = Some(pulse);
    }

    /// Buzzes each hand whose target this cycle was out of reach or moved into the workspace,
    /// or whose preview (the arm not streaming) is.
    pub fn pulse_limited_targets(
        &self,
        arms: &[ArmTeleopStatus; 2],
        reach: &[Reach; 2],
        previews: &[Option<ArmPreview>; 2],
    ) {
        for side in Side::BOTH {
            let i = side as usize;
            if matches!(reach[i], Reach::Unreachable { .. })
                || arms[i].clamped_to_workspace
                || previews[i].is_some_and(|p| p.limited())
            {
                self.pulse(side, HapticPulse::TARGET_LIMITED);
            }
        }
    }

    /// The latest operator frame (head and hands), if a focused frame has produced one.
    pub fn latest_operator_frame(&self) -> Option<OperatorFrame> {
        *self.shared.operator.lock()
    }

    /// Where the headset is.
    pub fn status(&self) -> HeadsetStatus {
        self.shared.status.lock().clone()
    }

    /// Asks the runtime to end the session (as `xrRequestExitSession`); the loop stops once
    /// the runtime says EXITING.
    pub fn request_exit(&self) {
        self.shared.exit_requested.store(true, Ordering::Release);
    }

    /// Makes the thread act as if the runtime had answered `XR_ERROR_INSTANCE_LOST`: tear down
    /// everything, wait the retry interval, start over. For tests of the recovery path, which
    /// an in-process runtime cannot be made to take on demand.
    #[doc(hidden)]
    pub fn simulate_instance_loss(&self) {
        self.shared
            .simulate_instance_loss
            .store(true, Ordering::Release);
    }
}

impl Drop for XrHeadset {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Release);
        if let Some(thread) = self.thread.take()
            && thread.join().is_err()
        {
            tracing::error!("the XR thread panicked");
        }
    }
}

/// Sleeps up to `duration`, waking early when the headset stops.
fn sleep_unless_stopped(shared: &Shared, duration: Duration) {
    let until = Instant::now() + duration;
    while !shared.stop.load(Ordering::Acquire) {
        let left = until.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return;
        }
        std::thread::sleep(left.min(Duration::from_millis(20)));
    }
}

/// The thread: sessions one after another until stopped or told to exit.
fn run(
    mut config: HeadsetConfig,
    shared: &Shared,
    ready: std::sync::mpsc::SyncSender<Result<(), XrError>>,
) {
    let mut ready = Some(ready);
    while !shared.stop.load(Ordering::Acquire) {
        let session = match XrSession::new(&config.session) {
            Ok(session) => session,
            Err(e) => {
                if let Some(ready) = ready.take() {
                    // The caller waits on it; if it is gone nobody is left to tell.
                    let _ = ready.send(Err(e));
                    return;
                }
                let transient = e.is_transient();
                shared.status.lock().last_error = Some(e.to_string());
                if !transient {
                    // Retrying cannot help: the machine lacks what a session needs.
                    tracing::error!("XR session cannot be restarted: {e}");
                    shared.status.lock().exited = true;
                    return;
                }
                tracing::warn!("XR session not restarted: {e}; retrying");
                sleep_unless_stopped(shared, config.retry_interval);
                continue;
            }
        };
        {
            let mut status = shared.status.lock();
            status.runtime = Some(session.runtime_info().clone());
            status.adapter = Some(session.adapter_summary());
            status.sessions += 1;
            status.state = Some(session.state());
            status.hand_tracking = session.hand_tracking();
        }
        if let Some(ready) = ready.take() {
            let _ = ready.send(Ok(()));
        }
        match drive(session, &mut config, shared) {
            Ok(SessionEnd::Exiting) => {
                shared.status.lock().exited = true;
                return;
            }
            Ok(end) => {
                tracing::warn!(?end, "XR session lost; retrying");
                shared.status.lock().last_error = Some(format!("{end:?}"));
            }
            Err(e) => {
                tracing::warn!("XR session failed: {e}; retrying");
                shared.status.lock().last_error = Some(e.to_string());
            }
        }
        shared.status.lock().state = None;
        sleep_unless_stopped(shared, config.retry_interval);
    }
}

/// Runs one session until it ends; dropping it (at return) tears it down.
fn drive(
    mut session: XrSession,
    config: &mut HeadsetConfig,
    shared: &Shared,
) -> Result<SessionEnd, XrError> {
    let mut stopping_since: Option<Instant> = None;
    loop {
        if shared.simulate_instance_loss.swap(false, Ordering::AcqRel) {
            return Err(XrError::InstanceLost);
        }
        let stop = shared.stop.load(Ordering::Acquire);
        if stop || shared.exit_requested.swap(false, Ordering::AcqRel) {
            if stopping_since.is_none() && !session.request_exit()? {
                // Not running: nothing to stop cleanly.
                return Ok(SessionEnd::Exiting);
            }
            stopping_since.get_or_insert_with(Instant::now);
        }
        if stop && stopping_since.is_some_and(|t| t.elapsed() > config.stop_timeout) {
            tracing::warn!("the runtime did not stop the session in time; dropping it");
            return Ok(SessionEnd::Exiting);
        }
        if let Some(visible) = shared.hud_visible.lock().take() {
            session.set_hud_visible(visible);
        }
        if let Some(input) = shared.input.lock().take() {
            session.set_input(input);
        }
        if let Some(config) = shared.hand_config.lock().take() {
            session.set_hand_config(config);
        }
        let inputs = FrameInputs {
            camera: shared.camera.lock().clone(),
            hud: *shared.hud.lock(),
            head_yaw_zero_rad: *shared.head_yaw_zero_rad.lock(),
            haptics: std::mem::take(&mut *shared.haptics.lock()),
            capture: false,
        };
        let step = session.step(&inputs)?;
        {
            let mut status = shared.status.lock();
            status.state = Some(session.state());
            status.furthest_state = Some(match status.furthest_state {
                Some(before) => before.furthest(session.furthest_state()),
                None => session.furthest_state(),
            });
        }
        match step {
            Step::NotRunning => std::thread::sleep(Duration::from_millis(10)),
            Step::Frame(report) => {
                let mut status = shared.status.lock();
                status.frames += 1;
                if session.state() == SessionState::Focused {
                    status.controllers_located = report.controllers_located;
                    status.driving = report.driving;
                    *shared.hands.lock() = report.hands;
                }
                drop(status);
                if let (Some(shown), Some(callback)) =
                    (&report.camera_shown, config.on_camera_shown.as_mut())
                {
                    callback(shown);
                }
                if let Some(frame) = report.operator {
                    *shared.operator.lock() = Some(frame);
                    if let Some(callback) = config.on_operator_frame.as_mut() {
                        callback(&frame);
                    }
                }
            }
            Step::Ended(end) => return Ok(end),
        }
    }
}
