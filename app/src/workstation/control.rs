//! The control thread: runs one activity at a time (teleoperation, a reproduction, clearing the
//! table) through the command loop, and reports each one's result as an event.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender};
use std::time::Duration;

use embody_robot::WarnLimiter;
use embody_robot::{
    ArmGoal, Baxter, Clock, CommandLoop, CommandLoopConfig, IkTarget, MappingMode, OperatorFrame,
    RateMeter, Recorder, Robot, SessionEntry, TeleopConfig, Teleoperator,
};
use parking_lot::Mutex;

use super::reproduction::{self, ClearTableRequest, ReproduceRequest};
use super::status::{Activity, StatusBoard, TeleopStatus};
use super::{SessionError, SessionEvent};
use crate::pacer::Pacer;

/// What a session's threads share.
pub(super) struct Ctx {
    pub(super) robot: Robot,
    pub(super) baxter: Baxter,
    pub(super) board: StatusBoard,
    /// Set by [`super::Session::stop`]; the running activity ends and the arms hold.
    pub(super) stop: AtomicBool,
    /// The newest operator frame and when it arrived on the session clock.
    pub(super) operator: Mutex<Option<(OperatorFrame, f64)>>,
    /// The recording in progress: every thread hands it what it saw or sent.
    pub(super) recorder: Mutex<Option<Recorder>>,
    /// The session's one clock: goals, operator frames, the loops' pace.
    pub(super) clock: Clock,
}

impl Ctx {
    pub(super) fn new(robot: Robot, baxter: Baxter, clock: Clock) -> Self {
        Self {
            robot,
            baxter,
            board: StatusBoard::default(),
            stop: AtomicBool::new(false),
            operator: Mutex::new(None),
            recorder: Mutex::new(None),
            clock,
        }
    }

    pub(super) fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Seconds on the session's clock: what goals are stamped with.
    pub(super) fn clock_secs(&self) -> f64 {
        self.clock.now_secs()
    }

    pub(super) fn set_activity(&self, activity: Activity) {
        *self.board.activity.lock() = activity;
    }

    /// Whether a recording is in progress.
    pub(super) fn is_recording(&self) -> bool {
        self.recorder.lock().is_some()
    }

    /// Hands `entry` to the recording in progress, if any.
    pub(super) fn record(&self, entry: SessionEntry) {
        if let Some(recorder) = self.recorder.lock().as_ref()
            && let Err(e) = recorder.record_entry(entry)
        {
            self.board
                .report(super::SessionError::Recording(e.to_string()));
        }
    }
}

/// What the control thread is asked to do.
pub(super) enum ControlRequest {
    Teleoperate,
    Reproduce(ReproduceRequest),
    ClearTable(ClearTableRequest),
}

/// Teleoperation's period: Baxter's command rate, 100 Hz.
const TELEOP_PERIOD: Duration = Duration::from_millis(10);

/// Runs requests one after another until the session drops its sender.
pub(super) fn run(
    ctx: Arc<Ctx>,
    requests: Receiver<ControlRequest>,
    events: Sender<SessionEvent>,
    busy: Arc<AtomicBool>,
) {
    while let Ok(request) = requests.recv() {
        let event = match request {
            ControlRequest::Teleoperate => {
                teleoperate(&ctx);
                None
            }
            ControlRequest::Reproduce(request) => {
                let result = reproduction::reproduce(&ctx, &request, &|progress| {
                    ctx.set_activity(Activity::Reproducing(progress))
                });
                Some(SessionEvent::Reproduced(finish(&ctx, result)))
            }
            ControlRequest::ClearTable(request) => {
                ctx.set_activity(Activity::ClearingTable {
                    done: 0,
                    current: None,
                });
                let result = reproduction::clear_table(&ctx, &request);
                Some(SessionEvent::TableCleared(finish(&ctx, result)))
            }
        };
        ctx.set_activity(Activity::Idle);
        ctx.stop.store(false, Ordering::Relaxed);
        busy.store(false, Ordering::Release);
        if let Some(event) = event {
            // The receiver goes with the session; nothing is left to tell then.
            let _ = events.send(event);
        }
    }
}

/// An activity's result; an error is also the status's last error.
fn finish<T>(ctx: &Ctx, result: Result<T, SessionError>) -> Result<T, SessionError> {
    if let Err(e) = &result {
        ctx.board.report(e.clone());
        if let Err(e) = ctx.robot.link().send(&embody_robot::RobotCommand::HOLD) {
            tracing::warn!("hold: {e}");
        }
    }
    result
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

/// Operator frames through the teleop mapping and the command loop at 100 Hz, until stopped.
fn teleoperate(ctx: &Ctx) {
    let config = TeleopConfig {
        mode: MappingMode::Relative,
        ..TeleopConfig::for_baxter(&ctx.baxter)
    };
    let mut loop_config = CommandLoopConfig::at_rate(1.0 / TELEOP_PERIOD.as_secs_f64());
    loop_config.ik.time_budget = ik_budget(ctx, loop_config.ik.time_budget);
    let mut teleop = Teleoperator::new(&ctx.baxter, config, loop_config.workspace);
    let mut command_loop = CommandLoop::new(ctx.robot.link().clone(), &ctx.baxter, loop_config);
    let rate = RateMeter::new();
    let mut warnings = WarnLimiter::default();
    let mut pacer = Pacer::on_clock(&ctx.clock, TELEOP_PERIOD);
    // A frame from before this teleoperation (a grip held then) must not engage it.
    *ctx.operator.lock() = None;
    ctx.set_activity(Activity::Teleoperating(TeleopStatus::default()));
    let mut last_arrival = None;
    while !ctx.stop_requested() {
        pacer.wait();
        let now = ctx.clock_secs();
        let frame = *ctx.operator.lock();
        let (Some((frame, arrived)), Some(state)) = (frame, ctx.robot.link().latest_state()) else {
            // No operator yet, or no robot: the watchdog holds whatever was streaming.
            command_loop.cycle(None, now);
            continue;
        };
        let mut out = teleop.step(&frame, &state);
        out.goal.stamp_secs = arrived;
        let report = command_loop.cycle(Some(&out.goal), now);
        if last_arrival != Some(arrived) {
            last_arrival = Some(arrived);
            ctx.record(SessionEntry::Operator(frame));
        }
        if let Some(sent) = report.sent {
            rate.tick();
            ctx.record(SessionEntry::Command(sent));
        }
        if let Some(e) = report.link_error {
            warnings.warn_message(format!("{e}; the arms hold"));
            *ctx.board.last_error.lock() = Some(e.into());
        }
        ctx.set_activity(Activity::Teleoperating(TeleopStatus {
            arms: out.status,
            reach: report.reach,
            targets: out.goal.arms.map(|arm| match arm {
                ArmGoal::Endpoint(IkTarget::Position(p)) => Some(p),
                ArmGoal::Endpoint(IkTarget::Pose(pose)) => Some(pose.translation.vector.into()),
                ArmGoal::Hold | ArmGoal::Joints(_) => None,
            }),
            command_rate_hz: rate.per_sec(),
            input_age_secs: now - arrived,
        }));
    }
    warnings.summarize("teleoperation");
    if let Err(e) = command_loop.hold() {
        tracing::warn!("hold: {e}");
    }
}
