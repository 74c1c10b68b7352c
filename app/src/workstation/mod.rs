//! The workstation session: the one layer every front end (the desktop panel, the headset, the
//! command line) drives. It owns the robot (the in-process simulator or a Baxter over ROS 1) and
//! everything done with it: teleoperation, recording, training, reproduction, clearing the
//! table, stop.
//!
//! Commands return at once. What is going on is a [`SessionStatus`] snapshot of latest-value
//! slots ([`Session::status`]); what finished arrives as a typed [`SessionEvent`]
//! ([`Session::next_event`]); errors are [`SessionError`] values a panel can show. Nothing here
//! prints.
//!
//! Threads: the control thread runs one activity at a time through the robot's command loop;
//! recording and training each run on their own thread beside it, so a demonstration can be
//! recorded while it is teleoperated.

mod connect;
mod control;
mod error;
mod outcome;
mod placements;
mod recording;
mod reproduction;
mod status;
mod task_frames;
mod training;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use embody_lbd::{ArmName, Training};
use embody_robot::{Baxter, Clock, OperatorFrame, Recording, Robot, RobotState, Side};
use nalgebra::Point3;
use parking_lot::Mutex;

pub use connect::{RobotChoice, RosChoice, SimChoice, SimTime};
pub use error::SessionError;
pub use outcome::{Evidence, Goes, ObjectOutcome, TaskOutcome};
pub use placements::{Destination, Placement, placements};
pub use recording::RecordRequest;
pub use reproduction::{
    ArmPath, ClearTableRequest, ClearTableResult, Ending, HELD_LIMIT_SECS, IkChoice,
    ReproduceRequest, ReproductionResult,
};
pub use status::{
    Activity, ArmProgress, RecordingStatus, ReproductionProgress, SessionStatus, StepTiming,
    TeleopStatus,
};
pub use training::TrainRequest;

use control::{ControlRequest, Ctx};
use recording::RecordingThread;

/// Something a session finished.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum SessionEvent {
    /// A recording's files are finished.
    Recorded(Result<Recording, SessionError>),
    /// A training ended.
    Trained(Result<Arc<Training>, SessionError>),
    /// A reproduction ended (the arm holds).
    Reproduced(Result<ReproductionResult, SessionError>),
    /// Clearing the table ended (the arm holds).
    TableCleared(Result<ClearTableResult, SessionError>),
}

/// One session with one robot. Dropping it stops what runs (the arms hold) and finishes a
/// recording, so nothing recorded is lost.
pub struct Session {
    ctx: Arc<Ctx>,
    requests: Option<Sender<ControlRequest>>,
    events_tx: Sender<SessionEvent>,
    events: Mutex<Receiver<SessionEvent>>,
    /// An activity was accepted and has not ended.
    busy: Arc<AtomicBool>,
    recording: Mutex<Option<RecordingThread>>,
    control: Option<JoinHandle<()>>,
    _connected: connect::Connected,
}

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("robot", &self.ctx.robot)
            .finish_non_exhaustive()
    }
}

impl Session {
    /// Starts a session with the robot `choice` names. Over ROS it returns at once and connects
    /// in the background ([`Self::status`] tells; [`Self::wait_for_state`] waits).
    pub fn start(choice: &RobotChoice) -> Result<Self, SessionError> {
        let baxter = Baxter::embedded()
            .map_err(|e| SessionError::Connect(format!("Embody's Baxter description: {e}")))?;
        let connected = connect::connect(choice, &baxter)?;
        let ctx = Arc::new(Ctx::new(
            connected.robot.clone(),
            baxter,
            connected.clock.clone(),
        ));
        let (requests, received) = mpsc::channel();
        let (events_tx, events) = mpsc::channel();
        let busy = Arc::new(AtomicBool::new(false));
        let control = {
            let (ctx, events, busy) = (Arc::clone(&ctx), events_tx.clone(), Arc::clone(&busy));
            std::thread::Builder::new()
                .name("embody-control".to_owned())
                .spawn(move || control::run(ctx, received, events, busy))
                .map_err(|e| SessionError::Connect(format!("starting the control thread: {e}")))?
        };
        Ok(Self {
            ctx,
            requests: Some(requests),
            events_tx,
            events: Mutex::new(events),
            busy,
            recording: Mutex::new(None),
            control: Some(control),
            _connected: connected,
        })
    }

    /// The robot and what it offers.
    pub fn robot(&self) -> &Robot {
        &self.ctx.robot
    }

    /// The session's clock: what its loops pace on and its goals and operator frames are
    /// stamped with (see [`SimTime`]). A scripted operator sleeps on it.
    pub fn clock(&self) -> &Clock {
        &self.ctx.clock
    }

    /// The robot's model.
    pub fn baxter(&self) -> &Baxter {
        &self.ctx.baxter
    }

    /// Waits up to `timeout` for the robot's first state.
    pub fn wait_for_state(&self, timeout: Duration) -> Result<RobotState, SessionError> {
        let start = Instant::now();
        loop {
            if let Some(state) = self.ctx.robot.link().latest_state() {
                return Ok(state);
            }
            if start.elapsed() > timeout {
                return Err(SessionError::NoRobotState {
                    waited_secs: timeout.as_secs_f64(),
                });
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Everything a front end draws, now.
    pub fn status(&self) -> SessionStatus {
        let board = &self.ctx.board;
        SessionStatus {
            link: self.ctx.robot.status().link_status(),
            state: self.ctx.robot.link().latest_state(),
            activity: board.activity.lock().clone(),
            training: *board.training.lock(),
            recording: board.recording.lock().clone(),
            last_error: board.last_error.lock().clone(),
        }
    }

    /// The next finished thing, waiting up to `timeout`.
    pub fn next_event(&self, timeout: Duration) -> Option<SessionEvent> {
        self.events.lock().recv_timeout(timeout).ok()
    }

    /// Where the robot sees objects (base frame).
    pub fn known_objects(&self) -> Result<Vec<Point3<f64>>, SessionError> {
        reproduction::detected_objects(&self.ctx)
    }

    /// Where the robot knows the box to be (the simulator's container), if it does.
    pub fn known_box(&self) -> Option<Point3<f64>> {
        reproduction::known_box(&self.ctx)
    }

    /// Starts teleoperation from the frames given to [`Self::operator_frame`], until
    /// [`Self::stop`].
    pub fn teleoperate(&self) -> Result<(), SessionError> {
        self.run(ControlRequest::Teleoperate)
    }

    /// The operator's newest frame (from the headset, the desktop operator or a trace); the
    /// latest one counts.
    pub fn operator_frame(&self, frame: OperatorFrame) {
        *self.ctx.operator.lock() = Some((frame, self.ctx.clock_secs()));
    }

    /// Starts a reproduction; its result arrives as [`SessionEvent::Reproduced`].
    pub fn reproduce(&self, request: ReproduceRequest) -> Result<(), SessionError> {
        self.run(ControlRequest::Reproduce(request))
    }

    /// Starts clearing the table; the result arrives as [`SessionEvent::TableCleared`].
    pub fn clear_table(&self, request: ClearTableRequest) -> Result<(), SessionError> {
        self.run(ControlRequest::ClearTable(request))
    }

    /// Whether an activity (teleoperation, a reproduction, clearing the table) was accepted and
    /// has not ended; a new one is refused meanwhile.
    pub fn is_busy(&self) -> bool {
        self.busy.load(Ordering::Acquire)
    }

    /// Stops the running activity; the arms hold.
    pub fn stop(&self) {
        if self.busy.load(Ordering::Acquire) {
            self.ctx.stop.store(true, Ordering::Relaxed);
        }
    }

    /// Starts recording; [`Self::stop_recording`] finishes the files.
    pub fn start_recording(&self, request: &RecordRequest) -> Result<(), SessionError> {
        let mut recording = self.recording.lock();
        if recording.is_some() {
            return Err(SessionError::Busy {
                running: "a recording",
            });
        }
        *recording = Some(RecordingThread::start(
            &self.ctx,
            request,
            self.events_tx.clone(),
        )?);
        Ok(())
    }

    /// Stops recording and waits until the files are finished; the result arrives as
    /// [`SessionEvent::Recorded`].
    pub fn stop_recording(&self) -> Result<(), SessionError> {
        let thread = self
            .recording
            .lock()
            .take()
            .ok_or(SessionError::NotRunning { what: "recording" })?;
        thread.finish();
        Ok(())
    }

    /// Starts training in the background; the result arrives as [`SessionEvent::Trained`].
    pub fn train(&self, request: TrainRequest) -> Result<(), SessionError> {
        training::spawn(&self.ctx, request, self.events_tx.clone())
    }

    /// Trains on the calling thread (the command line has nothing else to do meanwhile); the
    /// progress still shows in [`Self::status`].
    pub fn train_here(&self, request: &TrainRequest) -> Result<Training, SessionError> {
        training::run(&self.ctx, request)
    }

    fn run(&self, request: ControlRequest) -> Result<(), SessionError> {
        if self.busy.swap(true, Ordering::AcqRel) {
            return Err(SessionError::Busy {
                running: self.ctx.board.activity.lock().name(),
            });
        }
        let sent = self
            .requests
            .as_ref()
            .is_some_and(|r| r.send(request).is_ok());
        if !sent {
            self.busy.store(false, Ordering::Release);
            return Err(SessionError::Connect(
                "the control thread has stopped".to_owned(),
            ));
        }
        Ok(())
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        self.stop();
        if let Some(recording) = self.recording.lock().take() {
            recording.finish();
        }
        drop(self.requests.take());
        if let Some(control) = self.control.take()
            && control.join().is_err()
        {
            tracing::error!("the control thread panicked");
        }
    }
}

/// The robot's arm that a task's arm names.
pub fn arm_side(arm: ArmName) -> Side {
    match arm {
        ArmName::Right => Side::Right,
        ArmName::Left => Side::Left,
    }
}
