//! The headset beside the desktop panel (`embody --xr`): the headset's operator frames go to the
//! session's teleoperation, and the session's camera, teleop state and recording go back to the
//! headset (camera plane, head-up status, haptic pulses), on a thread of its own at 100 Hz.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use embody_render::{CameraPlaneSettings, DecodedFrame};
use embody_robot::{LatencySample, LatencyStage};
use embody_xr::{
    CameraFeed, HandConfig, HeadsetConfig, HeadsetStatus, HudStatus, InputChoice, TrackedHand,
    XrError, XrHeadset,
};
use parking_lot::Mutex;

use crate::camera_feed;
use crate::headset_preview::{HeadsetPreview, PreviewJob};
use crate::pacer::Pacer;
use crate::workstation::{Activity, Session};

/// The stages of the head-up status's bars, in its order (`embody_xr::HUD_STAGES`).
const HUD_BARS: [LatencyStage; embody_xr::HUD_STAGES.len()] = [
    LatencyStage::InputAge,
    LatencyStage::InputToIk,
    LatencyStage::IkToWire,
    LatencyStage::CommandToState,
    LatencyStage::CameraToHeadsetShown,
];

/// How often the head-up status, haptics and camera are brought up to date.
const PERIOD: Duration = Duration::from_millis(10);

/// What the panel shows of the headset.
#[derive(Clone, Debug, Default)]
pub struct BridgeStatus {
    /// The headset's own status.
    pub headset: HeadsetStatus,
    /// The camera shown, if any.
    pub camera: Option<String>,
    /// Why the camera cannot be shown, if it cannot.
    pub camera_error: Option<String>,
    /// The bare hands the headset tracks (left, right), stage frame.
    pub hands: [Option<TrackedHand>; 2],
}

#[derive(Default)]
struct Shared {
    stop: AtomicBool,
    /// The camera the operator chose in the panel.
    camera: Mutex<Option<String>>,
    /// What the operator chose to drive the arms, until the headset takes it.
    input: Mutex<Option<InputChoice>>,
    /// The bare hands' settings the operator chose, until the headset takes them.
    hand_config: Mutex<Option<HandConfig>>,
    status: Mutex<BridgeStatus>,
}

/// The headset and its thread; stops both on drop.
pub struct HeadsetBridge {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

impl HeadsetBridge {
    /// Opens the headset and starts teleoperating from it; fails (the panel goes on in desktop
    /// mode) when no OpenXR session can be made here, naming why.
    pub fn start(session: Arc<Session>) -> Result<Self, XrError> {
        let frames_to = Arc::clone(&session);
        let latency_to = Arc::clone(&session);
        let headset = XrHeadset::start(HeadsetConfig {
            on_operator_frame: Some(Box::new(move |frame| frames_to.operator_frame(*frame))),
            on_camera_shown: Some(Box::new(move |shown| {
                for (stage, latency_secs) in [
                    (
                        LatencyStage::CameraToHeadsetUpload,
                        shown.capture_to_upload_secs,
                    ),
                    (
                        LatencyStage::CameraToHeadsetShown,
                        shown.capture_to_shown_secs,
                    ),
                ] {
                    latency_to.latency_measured(LatencySample {
                        stage,
                        latency_secs,
                    });
                }
            })),
            ..HeadsetConfig::default()
        })?;
        let shared = Arc::new(Shared::default());
        let thread_shared = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("embody-headset-bridge".to_owned())
            .spawn(move || bridge(&session, &headset, &thread_shared))
            .map_err(|e| XrError::Thread {
                name: "embody-headset-bridge",
                reason: e.to_string(),
            })?;
        Ok(Self {
            shared,
            thread: Some(thread),
        })
    }

    /// The camera to show (the panel's choice); `None` takes the robot's first.
    pub fn set_camera(&self, camera: Option<String>) {
        *self.shared.camera.lock() = camera;
    }

    /// What drives the arms: controllers, bare hands, or controllers while they are located.
    pub fn set_input(&self, input: InputChoice) {
        *self.shared.input.lock() = Some(input);
    }

    /// The bare hands' settings: gestures and the palm's filter.
    pub fn set_hand_config(&self, config: HandConfig) {
        *self.shared.hand_config.lock() = Some(config);
    }

    /// Where the headset is.
    pub fn status(&self) -> BridgeStatus {
        self.shared.status.lock().clone()
    }
}

impl Drop for HeadsetBridge {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Release);
        if let Some(thread) = self.thread.take()
            && thread.join().is_err()
        {
            tracing::error!("the headset bridge panicked");
        }
    }
}

fn bridge(session: &Session, headset: &XrHeadset, shared: &Shared) {
    let mut pacer = Pacer::new(PERIOD);
    let preview = HeadsetPreview::start(session.baxter());
    // The newest frame sent to the headset: a frame drawn with its previews after a newer one
    // went without is not sent.
    let mut sent_stamp = None;
    let mut shown_stamp = None;
    let mut intrinsics = None;
    let mut camera_error = None;
    while !shared.stop.load(Ordering::Acquire) && !headset.status().exited {
        pacer.wait();
        if let Some(input) = shared.input.lock().take() {
            headset.set_input(input);
        }
        if let Some(config) = shared.hand_config.lock().take() {
            headset.set_hand_config(config);
        }
        let status = session.status();
        let recording = status.recording.is_some();
        let hud = match &status.activity {
            Activity::Teleoperating(teleop) => {
                headset.pulse_limited_targets(&teleop.arms, &teleop.reach, &teleop.previews);
                let latency = HUD_BARS.map(|stage| {
                    let figures = status.latency.stage(stage)?;
                    Duration::try_from_secs_f64(figures.median_secs).ok()
                });
                HudStatus::from_teleop(
                    &teleop.arms,
                    &teleop.reach,
                    &teleop.previews,
                    recording,
                    latency,
                )
            }
            _ => HudStatus {
                recording,
                ..HudStatus::default()
            },
        };
        headset.set_status(hud);
        let camera = session.robot().cameras().ok().and_then(|cameras| {
            let chosen = shared.camera.lock().clone();
            let name = chosen.or_else(|| cameras.camera_names().first().cloned())?;
            Some((cameras.latest_frame(&name), name))
        });
        if let Some((Some(frame), _)) = &camera
            && shown_stamp != Some(frame.stamp_secs)
        {
            shown_stamp = Some(frame.stamp_secs);
            let pan = status.state.as_ref().map_or(0.0, |s| s.head.pan);
            let previews = match (&status.activity, &status.state) {
                (Activity::Teleoperating(teleop), Some(state))
                    if teleop.previews.iter().any(Option::is_some) =>
                {
                    Some((teleop.previews, *state))
                }
                _ => None,
            };
            match (decoded(frame, pan, &mut intrinsics), &preview, previews) {
                (Ok((image, intrinsics)), Some(preview), Some((previews, state))) => {
                    preview.submit(PreviewJob {
                        image,
                        intrinsics,
                        frame_id: frame.frame_id.clone(),
                        state,
                        previews,
                    });
                }
                (Ok((image, intrinsics)), ..) => {
                    send(headset, image, intrinsics, &mut sent_stamp);
                    camera_error = None;
                }
                (Err(e), ..) => camera_error = Some(e),
            }
        }
        match preview.as_ref().and_then(HeadsetPreview::take_drawn) {
            Some(Ok((image, intrinsics))) => {
                send(headset, image, intrinsics, &mut sent_stamp);
                camera_error = None;
            }
            Some(Err(e)) => camera_error = Some(e),
            None => {}
        }
        *shared.status.lock() = BridgeStatus {
            headset: headset.status(),
            camera: camera.map(|(_, name)| name),
            camera_error: camera_error.clone(),
            hands: headset.latest_hands(),
        };
    }
    if !shared.stop.load(Ordering::Acquire) {
        tracing::info!("the headset session ended; the desktop panel goes on");
    }
}

/// `frame` decoded for the headset, with the camera's calibration (kept from the last frame
/// that carried one).
fn decoded(
    frame: &embody_robot::CameraFrame,
    head_pan: f64,
    intrinsics: &mut Option<embody_render::CameraIntrinsics>,
) -> Result<(DecodedFrame, embody_render::CameraIntrinsics), String> {
    if let Some(info) = &frame.info {
        *intrinsics = Some(camera_feed::intrinsics_of(info).map_err(|e| e.to_string())?);
    }
    let image: DecodedFrame = camera_feed::encoded_frame(frame, head_pan)
        .map_err(|e| e.to_string())?
        .decode()
        .map_err(|e| e.to_string())?;
    let intrinsics = intrinsics
        .or_else(|| camera_feed::uncalibrated(image.image.dimensions()).ok())
        .ok_or("the camera's image has no size")?;
    Ok((image, intrinsics))
}

/// Shows `image` in the headset unless a newer frame was shown already.
fn send(
    headset: &XrHeadset,
    image: DecodedFrame,
    intrinsics: embody_render::CameraIntrinsics,
    sent_stamp: &mut Option<f64>,
) {
    if sent_stamp.is_some_and(|sent| sent > image.stamp_secs) {
        return;
    }
    *sent_stamp = Some(image.stamp_secs);
    headset.set_camera(CameraFeed {
        frames: [Some(Arc::new(image)), None],
        intrinsics,
        plane: CameraPlaneSettings::default(),
    });
}
