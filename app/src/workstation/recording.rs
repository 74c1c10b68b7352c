//! Recording a session on its own thread: the robot's states at the recorder's rate to MCAP and
//! the thesis's CSV beside it, while the operator teleoperates; beside them, each on its own
//! channel, every new camera image, the detections (10 Hz), and what the control thread hands
//! over (the operator's input, the commands sent, the sub-task events).

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::thread::JoinHandle;
use std::time::Duration;

use embody_robot::{Recorder, RecorderConfig, SessionEntry};
use nalgebra::Point3;

use super::control::Ctx;
use super::status::RecordingStatus;
use super::{SessionError, SessionEvent, reproduction};
use crate::pacer::Pacer;

/// A recording to make.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordRequest {
    /// The MCAP file (the CSV goes beside it).
    pub file: PathBuf,
    /// The object's initial position; `None` takes the first object the robot detects.
    pub object: Option<Point3<f64>>,
    /// The box's position; `None` takes the box the robot knows (the simulator's).
    pub goal: Option<Point3<f64>>,
    /// Samples per second. Default 100.
    pub rate_hz: f64,
}

impl RecordRequest {
    /// Record to `file` at 100 Hz, object and box from the robot.
    pub fn new(file: PathBuf) -> Self {
        Self {
            file,
            object: None,
            goal: None,
            rate_hz: 100.0,
        }
    }
}

/// A recording thread; stopping it finishes the files.
pub(super) struct RecordingThread {
    stop: Arc<AtomicBool>,
    thread: JoinHandle<()>,
}

impl RecordingThread {
    /// Resolves the request's positions and starts recording.
    pub(super) fn start(
        ctx: &Arc<Ctx>,
        request: &RecordRequest,
        events: Sender<SessionEvent>,
    ) -> Result<Self, SessionError> {
        let object = match request.object {
            Some(p) => p,
            None => *reproduction::detected_objects(ctx)?
                .first()
                .ok_or_else(|| {
                    SessionError::Request(
                        "no object detected: give its position (--p-o)".to_owned(),
                    )
                })?,
        };
        let goal = request
            .goal
            .or_else(|| reproduction::known_box(ctx))
            .ok_or_else(|| {
                SessionError::Request(
                    "the robot does not know where the box is: give its position (--p-f)"
                        .to_owned(),
                )
            })?;
        let period = Duration::try_from_secs_f64(1.0 / request.rate_hz)
            .ok()
            .filter(|p| !p.is_zero())
            .ok_or_else(|| {
                SessionError::Request("the rate must be a positive number".to_owned())
            })?;
        if ctx.is_recording() {
            return Err(SessionError::Busy {
                running: "a recording",
            });
        }
        let recorder = Recorder::create(&request.file, RecorderConfig::new(object, goal))
            .map_err(|e| SessionError::Recording(e.to_string()))?;
        *ctx.recorder.lock() = Some(recorder);
        tracing::info!(file = %request.file.display(), "recording");
        let stop = Arc::new(AtomicBool::new(false));
        let thread = {
            let (ctx, stop, file) = (Arc::clone(ctx), Arc::clone(&stop), request.file.clone());
            std::thread::Builder::new()
                .name("embody-recording".to_owned())
                .spawn(move || {
                    let sampled = sample(&ctx, period, &stop, file);
                    let recorder = ctx.recorder.lock().take();
                    let result = sampled.and_then(|()| {
                        recorder
                            .ok_or_else(|| {
                                SessionError::Recording("the recorder is gone".to_owned())
                            })?
                            .finish()
                            .map_err(|e| SessionError::Recording(e.to_string()))
                    });
                    *ctx.board.recording.lock() = None;
                    if let Err(e) = &result {
                        ctx.board.report(e.clone());
                    }
                    let _ = events.send(SessionEvent::Recorded(result));
                })
                .map_err(|e| SessionError::Recording(format!("starting the thread: {e}")))?
        };
        Ok(Self { stop, thread })
    }

    /// Stops and waits until the files are finished (the result arrives as an event).
    pub(super) fn finish(self) {
        self.stop.store(true, Ordering::Relaxed);
        if self.thread.join().is_err() {
            tracing::error!("the recording thread panicked");
        }
    }
}

/// How often the detections are recorded.
const DETECTIONS_PERIOD: Duration = Duration::from_millis(100);

fn sample(
    ctx: &Ctx,
    period: Duration,
    stop: &AtomicBool,
    file: PathBuf,
) -> Result<(), SessionError> {
    let mut pacer = Pacer::new(period);
    let mut first = None;
    let mut last_stamp = None;
    let mut samples = 0;
    let cameras = ctx.robot.cameras().ok().cloned();
    let names = cameras
        .as_ref()
        .map(|c| c.camera_names())
        .unwrap_or_default();
    let mut camera_stamps = vec![None; names.len()];
    let mut detections_at = std::time::Instant::now();
    while !stop.load(Ordering::Relaxed) {
        pacer.wait();
        if let Some(cameras) = &cameras {
            for (name, seen) in names.iter().zip(&mut camera_stamps) {
                if let Some(frame) = cameras.latest_frame(name)
                    && *seen != Some(frame.stamp_secs)
                {
                    *seen = Some(frame.stamp_secs);
                    ctx.record(SessionEntry::Camera {
                        camera: name.clone(),
                        frame,
                    });
                }
            }
        }
        if detections_at.elapsed() >= DETECTIONS_PERIOD
            && let Ok(detector) = ctx.robot.detector()
        {
            detections_at = std::time::Instant::now();
            ctx.record(SessionEntry::Detections(detector.detected_objects()));
        }
        let Some(state) = ctx.robot.link().latest_state() else {
            continue;
        };
        if last_stamp == Some(state.stamp_secs) {
            continue;
        }
        last_stamp = Some(state.stamp_secs);
        let recorded = ctx
            .recorder
            .lock()
            .as_ref()
            .map(|recorder| recorder.record(&state));
        match recorded {
            Some(Ok(())) => {}
            Some(Err(e)) => return Err(SessionError::Recording(e.to_string())),
            None => return Err(SessionError::Recording("the recorder is gone".to_owned())),
        }
        samples += 1;
        let start = *first.get_or_insert(state.stamp_secs);
        *ctx.board.recording.lock() = Some(RecordingStatus {
            file: file.clone(),
            samples,
            secs: state.stamp_secs - start,
        });
    }
    Ok(())
}
