//! The control thread: runs one activity at a time (teleoperation, a reproduction, clearing the
//! table) through the command loop, and hands each one's result to its [`Pending`].

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Receiver;
use std::time::{Duration, Instant};

use embody_robot::WarnLimiter;
use embody_robot::{
    ARM_DOF, ArmGoal, CommandLoop, CommandLoopConfig, CycleReport, IkTarget, JointCommand,
    LatencyStage, MappingMode, RateMeter, RobotState, SessionEntry, Side, TeleopConfig,
    Teleoperator, head_yaw,
};
use nalgebra::Vector1;

use super::SessionError;
use super::context::{Ctx, ik_budget};
use super::latency::ResponseMeter;
use super::pending::Resolver;
use super::reproduction::{
    self, ClearTableRequest, ClearTableResult, Ending, ReproduceRequest, ReproductionResult,
};
use super::status::{Activity, TeleopStatus};
use crate::pacer::Pacer;

/// What the control thread is asked to do, with where its result goes.
pub(super) enum ControlRequest {
    Teleoperate,
    Reproduce(ReproduceRequest, Resolver<ReproductionResult>),
    ClearTable(ClearTableRequest, Resolver<ClearTableResult>),
}

/// Teleoperation's period: Baxter's command rate, 100 Hz.
const TELEOP_PERIOD: Duration = Duration::from_millis(10);

/// Runs requests one after another until the session drops its sender.
pub(super) fn run(ctx: Arc<Ctx>, requests: Receiver<ControlRequest>, busy: Arc<AtomicBool>) {
    while let Ok(request) = requests.recv() {
        // Each result is delivered once the session is idle again, so that whoever waited for
        // it can start the next activity at once.
        let deliver: Box<dyn FnOnce()> = match request {
            ControlRequest::Teleoperate => {
                teleoperate(&ctx);
                Box::new(|| ())
            }
            ControlRequest::Reproduce(request, resolver) => {
                let result = hold_on_error(
                    &ctx,
                    reproduction::reproduce(&ctx, &request, &|progress| {
                        ctx.set_activity(Activity::Reproducing(progress))
                    }),
                );
                if let Ok(reproduced) = &result {
                    ctx.record_outcome(reproduced.succeeded());
                }
                *ctx.interrupted.lock() = result
                    .as_ref()
                    .ok()
                    .filter(|r| matches!(r.ending, Ending::Interrupted(_)))
                    .cloned();
                Box::new(move || resolver.resolve(result))
            }
            ControlRequest::ClearTable(request, resolver) => {
                ctx.set_activity(Activity::ClearingTable {
                    done: 0,
                    current: None,
                });
                let result = hold_on_error(&ctx, reproduction::clear_table(&ctx, &request));
                Box::new(move || resolver.resolve(result))
            }
        };
        ctx.set_activity(Activity::Idle);
        ctx.stop.store(false, Ordering::Relaxed);
        busy.store(false, Ordering::Release);
        deliver();
    }
}

/// An activity's result; after an error the arms hold.
fn hold_on_error<T>(ctx: &Ctx, result: Result<T, SessionError>) -> Result<T, SessionError> {
    if result.is_err()
        && let Err(e) = ctx.robot.link().send(&embody_robot::RobotCommand::HOLD)
    {
        tracing::warn!("hold: {e}");
    }
    result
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
    let mut response = Responses::default();
    let mut last_arrival = None;
    while !ctx.stop_requested() {
        pacer.wait();
        let now = ctx.clock_secs();
        let frame = ctx.operator_at(now);
        let (Some((frame, arrived)), Some(state)) = (frame, ctx.robot.link().latest_state()) else {
            // No operator yet, or no robot: the watchdog holds whatever was streaming.
            command_loop.cycle(None, now);
            continue;
        };
        response.observed(ctx, now, &state);
        let previews = teleop.preview(&frame, &state, &mut command_loop);
        // The command's own path from here: the previews (of the arms not streaming) are not.
        let read = Instant::now();
        let mut out = teleop.step(&frame, &state);
        out.goal.stamp_secs = arrived;
        let mapped = read.elapsed();
        let report = command_loop.cycle(Some(&out.goal), now);
        time_command(ctx, &report, now - arrived, mapped);
        response.sent(now, &state, &report);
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
            ctx.board.set_error(e.into());
        }
        let targets = out.goal.arms.map(|arm| match arm {
            ArmGoal::Endpoint(IkTarget::Position(p)) => Some(p),
            ArmGoal::Endpoint(IkTarget::Pose(pose)) => Some(pose.translation.vector.into()),
            ArmGoal::Hold | ArmGoal::Joints(_) => None,
        });
        ctx.set_activity(Activity::Teleoperating(TeleopStatus {
            arms: out.status,
            reach: report.reach,
            targets,
            previews,
            command_rate_hz: rate.per_sec(),
            input_age_secs: now - arrived,
            operator_yaw: head_yaw(&frame.head),
        }));
    }
    warnings.summarize("teleoperation");
    if let Err(e) = command_loop.hold() {
        tracing::warn!("hold: {e}");
    }
}

/// Times the command path of a cycle that followed the operator's goal: the input's age when
/// read, reading to IK solved (the mapping's `mapped` and the IK), IK to the wire.
fn time_command(ctx: &Ctx, report: &CycleReport, input_age_secs: f64, mapped: Duration) {
    let followed = report.sent.is_some()
        && !report.stale_goal
        && !report.safety.watchdog
        && report.discontinuity.is_none();
    if !followed {
        return;
    }
    ctx.measured(LatencyStage::InputAge, input_age_secs);
    ctx.measured(
        LatencyStage::InputToIk,
        mapped.as_secs_f64() + report.timing.ik_secs,
    );
    ctx.measured(LatencyStage::IkToWire, report.timing.command_secs);
}

/// Each arm's and the head's commands waiting for the robot's state to show them.
#[derive(Default)]
struct Responses {
    arms: [ResponseMeter<ARM_DOF>; 2],
    head: ResponseMeter<1>,
}

impl Responses {
    /// The commands on the wire at `now`, from the joints of `state`.
    fn sent(&mut self, now: f64, state: &RobotState, report: &CycleReport) {
        let Some(sent) = &report.sent else { return };
        for side in Side::BOTH {
            if let JointCommand::Position(q) = sent.arm(side).joints {
                self.arms[side as usize].sent(
                    now,
                    state.arm(side).joints.as_vector(),
                    q.as_vector(),
                );
            }
        }
        if let Some(head) = sent.head {
            self.head
                .sent(now, &Vector1::new(state.head.pan), &Vector1::new(head.pan));
        }
    }

    /// The state at `now`: the response of each command it shows.
    fn observed(&mut self, ctx: &Ctx, now: f64, state: &RobotState) {
        for side in Side::BOTH {
            let joints = state.arm(side).joints;
            for secs in self.arms[side as usize].observed(now, joints.as_vector()) {
                ctx.measured(LatencyStage::CommandToState, secs);
            }
        }
        for secs in self.head.observed(now, &Vector1::new(state.head.pan)) {
            ctx.measured(LatencyStage::HeadCommandToState, secs);
        }
    }
}
