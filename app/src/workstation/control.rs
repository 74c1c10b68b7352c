//! The control thread: runs one activity at a time (teleoperation, a reproduction, clearing the
//! table) through the command loop, and hands each one's result to its [`Pending`].

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Receiver;
use std::time::Duration;

use embody_robot::WarnLimiter;
use embody_robot::{
    ArmGoal, CommandLoop, CommandLoopConfig, IkTarget, MappingMode, RateMeter, SessionEntry,
    TeleopConfig, Teleoperator, head_yaw,
};

use super::SessionError;
use super::context::{Ctx, ik_budget};
use super::lag_meter::LagMeter;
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
    let mut lag = LagMeter::default();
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
            command_rate_hz: rate.per_sec(),
            input_age_secs: now - arrived,
            operator_yaw: head_yaw(&frame.head),
            lag: lag.sample(now, targets, &state, head_yaw(&frame.head)),
        }));
    }
    warnings.summarize("teleoperation");
    if let Err(e) = command_loop.hold() {
        tracing::warn!("hold: {e}");
    }
}
