//! Reproducing a learned task on the robot through the command loop, with the model's task
//! frames and arm, and clearing the table object after object with the sub-task protocol.

use std::time::{Duration, Instant};

use embody_lbd::{
    Grip, HandState, ReproductionPolicy, ReproductionSettings, TimeScaling, placements,
};
use embody_robot::WarnLimiter;
use embody_robot::{
    ArmGoal, CommandLoop, CommandLoopConfig, ContinuityMonitor, Goal, GripperCommand, IkConfig,
    IkTarget, JointCommand, Pose, Reach, RobotState, SafetyReport, SessionEntry, Side,
    SubtaskEvent, gripper_pointing_down,
};
use nalgebra::Point3;

use super::context::{Ctx, detected_objects, ik_budget, known_box};
use super::objects_outcome::{GripperWatch, SceneWatch};
use super::status::{Activity, ArmProgress, ReproductionProgress, StepTiming};
use super::{SessionError, arm_side, task_frames};
use crate::pacer::Pacer;

mod request;
mod result;

pub use request::{ClearTableRequest, IkChoice, ReproduceRequest};
pub use result::{ArmPath, ClearTableResult, Ending, HELD_LIMIT_SECS, ReproductionResult};

/// Counts, per arm, the steps in a row the safety filter held it short of the workspace's edge.
#[derive(Clone, Copy, Debug)]
struct HeldWatch {
    steps: [usize; 2],
    limit: usize,
}

impl HeldWatch {
    /// A watch for a loop at `rate_hz`: an arm held for [`HELD_LIMIT_SECS`] is reported.
    fn new(rate_hz: f64) -> Self {
        Self {
            steps: [0; 2],
            limit: (HELD_LIMIT_SECS * rate_hz).ceil().max(1.0) as usize,
        }
    }

    /// Counts one cycle's `safety` report for `sides`; the first of them held for the limit.
    fn observe(&mut self, safety: &SafetyReport, sides: &[Side]) -> Option<Side> {
        let mut reached = None;
        for &side in sides {
            let count = &mut self.steps[side as usize];
            *count = if safety.arm(side).outside_workspace {
                *count + 1
            } else {
                0
            };
            if *count >= self.limit && reached.is_none() {
                reached = Some(side);
            }
        }
        reached
    }
}

/// States the reproduction's continuity check can fall behind by: 5 s of Baxter's 100 Hz.
const STATE_QUEUE: usize = 500;

/// Longest wait, on the session's clock, for an object let go of in the last steps to land
/// before the outcome is told: a cube dropped from 20 cm lands in 0.2 s, bounces within 0.5 s.
const LANDING_WAIT_SECS: f64 = 2.0;

fn resolve_goal(ctx: &Ctx, request: &ReproduceRequest) -> Result<Point3<f64>, SessionError> {
    request.goal.or_else(|| known_box(ctx)).ok_or_else(|| {
        SessionError::Request(
            "the robot does not know where the box `p_f` is: give its position".to_owned(),
        )
    })
}

/// Runs `request` until it finishes, is stopped or times out. The arms hold at the end.
pub(super) fn reproduce(
    ctx: &Ctx,
    request: &ReproduceRequest,
    report: &dyn Fn(ReproductionProgress),
) -> Result<ReproductionResult, SessionError> {
    let task = &request.model.task;
    let sides: Vec<Side> = task.arms().iter().map(|arm| arm_side(arm.name)).collect();
    let frames = task_frames::resolve(ctx, task, &request.frames, request.object, request.goal)?;
    let origins: Vec<Point3<f64>> = frames.iter().map(|f| f.position_in_base).collect();
    let event_frame = |i: Option<&usize>| i.and_then(|&i| origins.get(i)).copied();
    let (Some(object), Some(goal)) = (
        event_frame(task.event_frames(0).first()).or(origins.first().copied()),
        event_frame(task.event_frames(sides.len() - 1).last()).or(origins.last().copied()),
    ) else {
        return Err(SessionError::Request(format!(
            "the task `{}` has no frames",
            task.name()
        )));
    };
    let ik_service = match request.ik {
        IkChoice::Embody => None,
        IkChoice::Robot => Some(ctx.robot.ik_service()?.clone()),
    };
    let settings = ReproductionSettings {
        rate_hz: request.rate_hz,
        time_scaling: if request.adaptive {
            ReproductionSettings::default().time_scaling
        } else {
            TimeScaling::Demonstrated
        },
        gripper: request.gripper,
        ..ReproductionSettings::default()
    };
    let mut policy = ReproductionPolicy::new(&request.model, &origins, settings)
        .map_err(|e| SessionError::Reproduction(e.to_string()))?;
    policy
        .start_at(request.start_at)
        .map_err(|e| SessionError::Request(format!("the start: {e}")))?;
    let period = Duration::try_from_secs_f64(1.0 / request.rate_hz)
        .ok()
        .filter(|p| !p.is_zero())
        .ok_or_else(|| SessionError::Request("the rate must be a positive number".to_owned()))?;
    // One solve per arm and step of a slow loop: room for the restarts even when the machine is
    // loaded.
    let loop_config = CommandLoopConfig {
        ik: IkConfig {
            time_budget: ik_budget(ctx, Duration::from_millis(20)),
            ..IkConfig::default()
        },
        ..CommandLoopConfig::at_rate(request.rate_hz)
    };
    let mut command_loop = CommandLoop::new(ctx.robot.link().clone(), &ctx.baxter, loop_config);
    command_loop.watch_continuity(
        ctx.robot.state_stream()?.stream_states(STATE_QUEUE),
        ContinuityMonitor::new(&ctx.baxter, request.continuity, ctx.clock_secs()),
    );
    // The simulator's objects this reproduction is for, so its outcome can be told; else what
    // the grippers tell, each release against where its placement lets go.
    let placements = placements(task);
    let mut watch = ctx
        .robot
        .scene()
        .map(|scene| SceneWatch::new(&scene, task, &origins, &placements));
    let mut grippers: Vec<GripperWatch> = sides
        .iter()
        .enumerate()
        .map(|(a, &side)| {
            let spots = placements
                .iter()
                .filter(|p| p.arm == a)
                .filter_map(|p| origins.get(p.released_at).copied())
                .collect();
            GripperWatch::new(side, spots)
        })
        .collect();
    let mut arms: Vec<ArmPath> = sides
        .iter()
        .map(|&side| ArmPath {
            side,
            trace: Vec::new(),
            hand: None,
        })
        .collect();
    let length = request.model.aligned_length.max(1) as f64;
    let start = ctx.clock_secs();
    let mut pacer = Pacer::on_clock(&ctx.clock, period);
    let mut warnings = WarnLimiter::default();
    let mut time_input = policy.time_input();
    let mut timings = Vec::new();
    let mut steps = 0;
    let mut held = HeldWatch::new(request.rate_hz);
    // What each arm's gripper was last sent, in the task's order of arms.
    let mut sent_grips: Vec<Option<Grip>> = vec![None; sides.len()];
    let ending = loop {
        if ctx.stop_requested() {
            break Ending::Stopped;
        }
        if ctx.clock_secs() - start > request.timeout.as_secs_f64() {
            break Ending::TimedOut;
        }
        pacer.wait();
        let t0 = Instant::now();
        let Some(state) = ctx.robot.link().latest_state() else {
            warnings.warn_message("no robot state; waiting".to_owned());
            continue;
        };
        let t1 = Instant::now();
        let hands: Vec<HandState> = sides
            .iter()
            .map(|&side| HandState {
                hand_in_base: hand_of(&state, side),
                grip: grip_of(&state, side),
            })
            .collect();
        let step = policy
            .step_arms(&hands)
            .map_err(|e| SessionError::Reproduction(e.to_string()))?;
        let t2 = Instant::now();
        let mut goal_now = Goal::hold(ctx.clock_secs());
        for (a, (&side, command)) in sides.iter().zip(&step.arms).enumerate() {
            // The hand turns as the demonstrations did when the task records its orientation,
            // and points down, the grasping pose of teleoperation, when it does not. The target
            // is kept inside the workspace box as teleoperation keeps it: a regression that dips
            // below the demonstrated grasp into the table then slides along the box's floor,
            // where the demonstrations grasped, instead of leaving the safety filter to hold the
            // arm wherever it was when the target left the box.
            let target = loop_config.workspace.clamp(&command.target.position);
            policy.sent_target(a, target);
            let rotation = command
                .orientation
                .unwrap_or_else(|| gripper_pointing_down(0.0));
            let pose = Pose::from_parts(target.coords.into(), rotation);
            *goal_now.arm_mut(side) = match &ik_service {
                None => ArmGoal::Endpoint(IkTarget::Pose(pose)),
                Some(service) => {
                    match service.solve_ik_on_robot(side, &pose, &state.arm(side).joints) {
                        Ok(solution) => ArmGoal::Joints(solution.joints),
                        Err(e) => {
                            warnings.warn_message(format!(
                                "the robot's IK for the {} arm: {e}; the arm holds",
                                side.name()
                            ));
                            ArmGoal::Hold
                        }
                    }
                }
            };
            // A close under way finishes: fingers still moving shut read as open (short of half
            // way, holding nothing), and with the hand already past the close spot the policy
            // took the close back at 80 %, the fingers opening again around the object. The
            // policy still reads the fingers as they are, so the other arm's events wait for a
            // grip that holds.
            let closing = sent_grips[a] == Some(Grip::Closed) && state.arm(side).gripper.moving;
            let grip = if closing { Grip::Closed } else { command.grip };
            goal_now.grippers[side as usize] = Some(match grip {
                Grip::Closed => GripperCommand::CLOSE,
                Grip::Open => GripperCommand::OPEN,
            });
            sent_grips[a] = Some(grip);
        }
        let t3 = Instant::now();
        let cycle = command_loop.cycle(Some(&goal_now), goal_now.stamp_secs);
        if let Some(sent) = cycle.sent {
            // An arm out of reach of its target holds where it last reached one, and its lag
            // counts from there: else the time input would stop for a target the arm is never
            // sent toward, and with it every later target that it could reach.
            for (a, &side) in sides.iter().enumerate() {
                if let (Reach::Unreachable { .. }, JointCommand::Position(q)) =
                    (cycle.reach[side as usize], sent.arm(side).joints)
                {
                    let held_at = ctx.baxter.endpoint_in_base(side, &q).translation.vector;
                    policy.sent_target(a, held_at.into());
                }
            }
            ctx.record(SessionEntry::Command(sent));
        }
        if let Some(cause) = cycle.discontinuity {
            ctx.board.report(SessionError::Discontinuity(cause.clone()));
            break Ending::Interrupted(cause);
        }
        time_input = step.time_input;
        if let Some(side) = held.observe(&cycle.safety, &sides) {
            let ending = Ending::HeldOutside(side);
            ctx.board
                .report(SessionError::Reproduction(ending.to_string()));
            break ending;
        }
        for gripper in &mut grippers {
            gripper.observe(&state);
        }
        if let Some(e) = &cycle.link_error {
            warnings.warn_message(format!("{e}; the arms hold"));
        }
        if let Some(watch) = watch.as_mut()
            && let Some(scene) = ctx.robot.scene()
        {
            watch.observe(&scene, Some(&state));
        }
        steps += 1;
        let mut progress = [None; 2];
        for (((path, command), hand), sent_grip) in
            arms.iter_mut().zip(&step.arms).zip(&hands).zip(&sent_grips)
        {
            let side = path.side;
            let reach = cycle.reach[side as usize];
            if let Reach::Unreachable {
                position_error_m, ..
            } = reach
            {
                warnings.warn_message(format!(
                    "a {} arm target {:.0} mm out of reach: the arm holds at its last reachable \
                     posture",
                    side.name(),
                    position_error_m * 1e3
                ));
            }
            path.trace
                .push((command.target.position, hand.hand_in_base));
            let commanded = cycle
                .sent
                .as_ref()
                .and_then(|sent| match sent.arm(side).joints {
                    JointCommand::Position(q) => Some(
                        ctx.baxter
                            .endpoint_in_base(side, &q)
                            .translation
                            .vector
                            .into(),
                    ),
                    JointCommand::Hold => None,
                });
            progress[side as usize] = Some(ArmProgress {
                grip: sent_grip.unwrap_or(command.grip),
                hand: hand.hand_in_base,
                target: command.target.position,
                commanded,
                reach,
                orientation: command.orientation,
            });
        }
        let timing = StepTiming {
            state_read_secs: t1.duration_since(t0).as_secs_f64(),
            policy_secs: t2.duration_since(t1).as_secs_f64(),
            ik_secs: t3.duration_since(t2).as_secs_f64() + cycle.timing.ik_secs,
            command_secs: cycle.timing.command_secs,
        };
        timings.push(timing);
        report(ReproductionProgress {
            step: steps,
            fraction: step.time_input / length,
            arms: progress,
            timing,
        });
        if step.finished {
            break Ending::Finished;
        }
    };
    warnings.summarize("reproduction");
    if let Err(e) = command_loop.hold() {
        tracing::warn!("hold: {e}");
    }
    // In the box means resting inside its walls: an object released in the last steps is
    // judged where it lands, not in the air (a slow arm's reproduction ended as its cube left
    // the gripper over the box, and was told "not in the box").
    if let Some(watch) = watch.as_mut() {
        let until = ctx.clock_secs() + LANDING_WAIT_SECS;
        while ctx.clock_secs() < until
            && let Some(scene) = ctx.robot.scene()
            && watch.any_falling(&scene)
        {
            pacer.wait();
            if let Some(scene) = ctx.robot.scene() {
                watch.observe(&scene, ctx.robot.link().latest_state().as_ref());
            }
        }
    }
    let task = match watch {
        Some(watch) => watch.finish(ctx.robot.scene().as_ref()),
        None => GripperWatch::finish(&grippers),
    };
    if let Some(state) = ctx.robot.link().latest_state() {
        for path in &mut arms {
            path.hand = Some(hand_of(&state, path.side));
        }
    }
    Ok(ReproductionResult {
        ending,
        frames,
        object,
        goal,
        steps,
        arms,
        task,
        time_input,
        timings,
    })
}

/// Every detected object into the box, one reproduction after another, announced through the
/// sub-task protocol.
pub(super) fn clear_table(
    ctx: &Ctx,
    request: &ClearTableRequest,
) -> Result<ClearTableResult, SessionError> {
    let subtasks = ctx.robot.subtasks()?.clone();
    let goal = resolve_goal(ctx, &request.reproduction)?;
    let mut objects = Vec::new();
    while objects.len() < request.max_objects && !ctx.stop_requested() {
        let Some(&object) = detected_objects(ctx)?.first() else {
            return Ok(ClearTableResult {
                objects,
                clear: true,
            });
        };
        tracing::info!(?object, "next object");
        subtasks.announce_subtask(SubtaskEvent::Start(object))?;
        ctx.record(SessionEntry::Subtask(SubtaskEvent::Start(object)));
        let one = ReproduceRequest {
            object: Some(object),
            goal: Some(goal),
            ..request.reproduction.clone()
        };
        let done = objects.len();
        let result = reproduce(ctx, &one, &|progress| {
            ctx.set_activity(Activity::ClearingTable {
                done,
                current: Some(progress),
            })
        })?;
        let succeeded = result.succeeded();
        objects.push(result);
        if !succeeded {
            break;
        }
        subtasks.announce_subtask(SubtaskEvent::Done)?;
        ctx.record(SessionEntry::Subtask(SubtaskEvent::Done));
    }
    // An object the last reproduction never let go of is not on the table for the detector,
    // nor in the box.
    let last_succeeded = objects.last().is_none_or(ReproductionResult::succeeded);
    Ok(ClearTableResult {
        clear: last_succeeded && detected_objects(ctx)?.is_empty(),
        objects,
    })
}

fn hand_of(state: &RobotState, side: Side) -> Point3<f64> {
    state.arm(side).endpoint_in_base.translation.vector.into()
}

fn grip_of(state: &RobotState, side: Side) -> Grip {
    if state.arm(side).gripper.is_closed() {
        Grip::Closed
    } else {
        Grip::Open
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn held(right: bool, left: bool) -> SafetyReport {
        let mut report = SafetyReport::default();
        report.right.outside_workspace = right;
        report.left.outside_workspace = left;
        report
    }

    #[test]
    fn an_arm_held_for_the_limit_in_a_row_is_reported() {
        // 10 Hz: 20 steps make the 2 s.
        let mut watch = HeldWatch::new(10.0);
        let both = [Side::Right, Side::Left];
        for _ in 0..19 {
            assert_eq!(watch.observe(&held(true, false), &both), None);
        }
        // A free step starts the count again.
        assert_eq!(watch.observe(&held(false, true), &both), None);
        for _ in 0..18 {
            assert_eq!(watch.observe(&held(true, true), &both), None);
        }
        assert_eq!(watch.observe(&held(true, true), &both), Some(Side::Left));
        // An arm the task does not use is not counted.
        let mut right_only = HeldWatch::new(10.0);
        for _ in 0..30 {
            assert_eq!(right_only.observe(&held(false, true), &[Side::Right]), None);
        }
    }
}
