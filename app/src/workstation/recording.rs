//! Recording a demonstration on its own thread: every state the robot sends to MCAP and the
//! thesis's CSV beside it (resampled to the request's rate from the states' stamps), while the
//! operator teleoperates.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::thread::JoinHandle;
use std::time::Duration;

use embody_robot::{Recorder, RecorderConfig, StateReceiver};
use nalgebra::Point3;

use super::control::Ctx;
use super::status::RecordingStatus;
use super::{SessionError, SessionEvent, reproduction};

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
        if !(request.rate_hz.is_finite() && request.rate_hz > 0.0) {
            return Err(SessionError::Request(
                "the rate must be a positive number".to_owned(),
            ));
        }
        let states = ctx
            .robot
            .state_stream()
            .map_err(|e| SessionError::Recording(e.to_string()))?
            .stream_states(STATE_QUEUE);
        let config = RecorderConfig {
            rate_hz: request.rate_hz,
            ..RecorderConfig::new(object, goal)
        };
        let recorder = Recorder::create(&request.file, config)
            .map_err(|e| SessionError::Recording(e.to_string()))?;
        tracing::info!(file = %request.file.display(), "recording");
        let stop = Arc::new(AtomicBool::new(false));
        let thread = {
            let (ctx, stop, file) = (Arc::clone(ctx), Arc::clone(&stop), request.file.clone());
            std::thread::Builder::new()
                .name("embody-recording".to_owned())
                .spawn(move || {
                    let result = record(&ctx, &recorder, &states, &stop, file).and_then(|()| {
                        recorder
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

/// States the recorder's queue holds before it counts one dropped: 2 s at 100 Hz.
const STATE_QUEUE: usize = 200;

fn record(
    ctx: &Ctx,
    recorder: &Recorder,
    states: &StateReceiver,
    stop: &AtomicBool,
    file: PathBuf,
) -> Result<(), SessionError> {
    let mut first = None;
    let mut samples = 0;
    let mut dropped = 0;
    let failed = |e: embody_robot::RecordError| SessionError::Recording(e.to_string());
    while !stop.load(Ordering::Relaxed) {
        if states.dropped() != dropped {
            dropped = states.dropped();
            recorder.dropped(dropped).map_err(failed)?;
        }
        let Ok(state) = states.recv_timeout(Duration::from_millis(50)) else {
            continue;
        };
        recorder.record(&state).map_err(failed)?;
        samples += 1;
        let start = *first.get_or_insert(state.stamp_secs);
        *ctx.board.recording.lock() = Some(RecordingStatus {
            file: file.clone(),
            samples,
            secs: state.stamp_secs - start,
        });
    }
    recorder.dropped(states.dropped()).map_err(failed)
}
