//! What a session's threads share: the robot, its model and clock, the status slots, the
//! operator's newest frame and the recording in progress; and what they all read of the world.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use embody_robot::{
    Baxter, Clock, EpisodeLabel, LatencySample, LatencyStage, OperatorFrame, Recorder, Robot,
    SessionEntry,
};
use nalgebra::Point3;
use parking_lot::Mutex;

use super::SessionError;
use super::desk::DeskOperator;
use super::latency::LatencyBoard;
use super::learned::Learned;
use super::library::DemoLibrary;
use super::reproduction::ReproductionResult;
use super::status::{Activity, StatusBoard};

/// What a session's threads share.
pub(super) struct Ctx {
    pub(super) robot: Robot,
    pub(super) baxter: Baxter,
    pub(super) board: Arc<StatusBoard>,
    /// Set by [`super::Session::stop`]; the running activity ends and the arms hold.
    pub(super) stop: AtomicBool,
    /// The newest operator frame and when it arrived on the session clock.
    pub(super) operator: Mutex<Option<(OperatorFrame, f64)>>,
    /// The desk's virtual operator, and whether it drives teleoperation (else the frames
    /// handed to [`super::Session::operator_frame`] do).
    pub(super) desk: Mutex<DeskOperator>,
    pub(super) desk_drives: AtomicBool,
    /// The scripted operator demonstrates: its frames drive, whatever the desk says.
    pub(super) scripted: AtomicBool,
    /// Set by [`super::Session::stop`]: the scripted operator's run ends, between its
    /// activities too.
    pub(super) script_stop: AtomicBool,
    /// The recording in progress: every thread hands it what it saw or sent.
    pub(super) recorder: Mutex<Option<Recorder>>,
    /// The label of the recording in progress, as last recorded.
    pub(super) label: Mutex<EpisodeLabel>,
    /// The session's one clock: goals, operator frames, the loops' pace.
    pub(super) clock: Clock,
    /// The demonstrations folder the session records into and trains on; copied on write, so
    /// a front end's snapshot stays as it was.
    pub(super) library: Mutex<Arc<DemoLibrary>>,
    /// The last training and the model reproductions use.
    pub(super) learned: Mutex<Learned>,
    /// The reproduction a discontinuity interrupted, which Resume continues.
    pub(super) interrupted: Mutex<Option<ReproductionResult>>,
    /// The last 10 s of each stage of the operator's path.
    pub(super) latency: LatencyBoard,
}

impl Ctx {
    pub(super) fn new(robot: Robot, baxter: Baxter, clock: Clock) -> Self {
        let desk = DeskOperator::new(embody_robot::TeleopConfig::for_baxter(&baxter).scale);
        Self {
            robot,
            baxter,
            board: Arc::default(),
            stop: AtomicBool::new(false),
            operator: Mutex::new(None),
            desk: Mutex::new(desk),
            desk_drives: AtomicBool::new(false),
            scripted: AtomicBool::new(false),
            script_stop: AtomicBool::new(false),
            recorder: Mutex::new(None),
            label: Mutex::default(),
            clock,
            library: Mutex::new(Arc::new(DemoLibrary::default())),
            learned: Mutex::default(),
            interrupted: Mutex::new(None),
            latency: LatencyBoard::default(),
        }
    }

    /// The operator frame teleoperation takes at `now_secs`, with when it arrived: the desk's,
    /// made now from its newest input, while it drives; else the newest one handed over.
    pub(super) fn operator_at(&self, now_secs: f64) -> Option<(OperatorFrame, f64)> {
        if self.desk_drives.load(Ordering::Relaxed) && !self.scripted.load(Ordering::Relaxed) {
            Some((self.desk.lock().frame(now_secs), now_secs))
        } else {
            *self.operator.lock()
        }
    }

    /// Whether the running activity is to end: stopped, or the scripted operator's run that
    /// started it was.
    pub(super) fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
            || (self.scripted.load(Ordering::Relaxed) && self.script_stop.load(Ordering::Relaxed))
    }

    /// Seconds on the session's clock: what goals are stamped with.
    pub(super) fn clock_secs(&self) -> f64 {
        self.clock.now_secs()
    }

    pub(super) fn set_activity(&self, activity: Activity) {
        self.board.set_activity(activity);
    }

    /// Whether a recording is in progress.
    pub(super) fn is_recording(&self) -> bool {
        self.recorder.lock().is_some()
    }

    /// A latency of `stage` measured now: into the figures and the recording in progress.
    pub(super) fn measured(&self, stage: LatencyStage, latency_secs: f64) {
        let sample = LatencySample {
            stage,
            latency_secs,
        };
        self.latency.add(sample);
        self.record(SessionEntry::Latency(sample));
    }

    /// Labels the recording in progress, if any, with a reproduction's outcome: an episode that
    /// succeeded or failed (the last label recorded counts).
    pub(super) fn record_outcome(&self, succeeded: bool) {
        if !self.is_recording() {
            return;
        }
        let label = {
            let mut label = self.label.lock();
            label.success = Some(succeeded);
            label.clone()
        };
        self.record(SessionEntry::Label(label));
    }

    /// Hands `entry` to the recording in progress, if any.
    pub(super) fn record(&self, entry: SessionEntry) {
        if let Some(recorder) = self.recorder.lock().as_ref()
            && let Err(e) = recorder.record_entry(entry)
        {
            self.board.report(SessionError::Recording(e.to_string()));
        }
    }
}

/// IK's budget on the lockstep clock: far above what its iterations take.
const LOCKSTEP_IK_BUDGET: Duration = Duration::from_secs(1);

/// IK's time budget for a loop on `ctx`'s clock that gets `wall` in real time. The robot waits
/// for the loop on the lockstep clock, so a wall-clock budget would only make what the arm does
/// depend on the machine's load: there the iterations bound IK.
pub(super) fn ik_budget(ctx: &Ctx, wall: Duration) -> Duration {
    if ctx.clock.is_lockstep() {
        LOCKSTEP_IK_BUDGET
    } else {
        wall
    }
}

/// How long to wait for the first detections.
const DETECTION_WAIT: Duration = Duration::from_secs(2);

/// The objects the robot detects, waiting up to 2 s for the first.
pub(super) fn detected_objects(ctx: &Ctx) -> Result<Vec<Point3<f64>>, SessionError> {
    let detector = ctx.robot.detector()?;
    let deadline = Instant::now() + DETECTION_WAIT;
    loop {
        let objects: Vec<_> = detector
            .detected_objects()
            .iter()
            .map(|o| o.position_in_base)
            .collect();
        if !objects.is_empty() || Instant::now() > deadline || ctx.stop_requested() {
            return Ok(objects);
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The box's position as the robot knows it (the simulator's container).
pub(super) fn known_box(ctx: &Ctx) -> Option<Point3<f64>> {
    ctx.robot
        .scene()
        .map(|scene| scene.container.bottom_center_in_base)
}
