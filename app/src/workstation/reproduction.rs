//! Reproducing a learned task on the robot through the command loop, with the model's task
//! frames and arm, and clearing the table object after object with the sub-task protocol.

use std::sync::Arc;
use std::time::{Duration, Instant};

use embody_lbd::{
    Grip, GripperControl, HandState, Model, ReproductionPolicy, ReproductionSettings, TimeScaling,
    placements,
};
use embody_robot::WarnLimiter;
use embody_robot::{
    ArmGoal, CommandLoop, CommandLoopConfig, ContinuityLimits, ContinuityMonitor, Discontinuity,
    Goal, GripperCommand, IkConfig, IkTarget, JointCommand, Pose, Reach, RecordedFrame, RobotState,
    SafetyReport, SessionEntry, Side, SubtaskEvent, gripper_pointing_down,
};
use nalgebra::Point3;

use super::context::{Ctx, detected_objects, ik_budget, known_box};
use super::objects_outcome::{GripperWatch, SceneWatch, TaskOutcome};
use super::status::{Activity, ArmProgress, ReproductionProgress, StepTiming};
use super::{SessionError, arm_side, task_frames};
use crate::pacer::Pacer;

/// Which inverse kinematics turns the hand targets into joints.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum IkChoice {
    /// Embody's own solver, in this process.
    #[default]
    Embody,
    /// The robot's IK service (Baxter's `IKService`, as the thesis did).
    Robot,
}

/// A reproduction to run: the model's task with its arm, its frames given here or found by the
/// robot.
#[derive(Clone, Debug)]
pub struct ReproduceRequest {
    /// The model.
    pub model: Arc<Model>,
    /// Grab-and-place's object (`p_o`); `None` takes the first object the robot detects.
    pub object: Option<Point3<f64>>,
    /// Grab-and-place's box (`p_f`); `None` takes the box the robot knows (the simulator's).
    pub goal: Option<Point3<f64>>,
    /// Positions of the task's frames by name; a frame not given here (nor as `object` or
    /// `goal`) is detected (in the detector's order) or taken from what the robot knows, as its
    /// source says.
    pub frames: Vec<(String, Point3<f64>)>,
    /// Policy steps per second. Default 10 (the thesis).
    pub rate_hz: f64,
    /// Adaptive time scaling (the time input advances only as fast as the hand converges).
    /// Default on.
    pub adaptive: bool,
    /// Which IK. Default Embody's.
    pub ik: IkChoice,
    /// Longest run. Default 120 s.
    pub timeout: Duration,
    /// What counts as a discontinuity in the robot's states (it stops the reproduction).
    /// Default [`ContinuityLimits::default`].
    pub continuity: ContinuityLimits,
    /// The time input (a step index of the aligned demonstrations) to start from. Default 0,
    /// the start; [`Self::resuming`] continues an interrupted reproduction.
    pub start_at: f64,
    /// What the gripper's target comes from. Default the hand's relations and the gripper's
    /// state ([`GripperControl::RelationsAndState`]).
    pub gripper: GripperControl,
}

impl ReproduceRequest {
    /// Defaults for `model`, object and box from the robot.
    pub fn new(model: Arc<Model>) -> Self {
        Self {
            model,
            object: None,
            goal: None,
            frames: Vec::new(),
            rate_hz: 10.0,
            adaptive: true,
            ik: IkChoice::Embody,
            timeout: Duration::from_secs(120),
            continuity: ContinuityLimits::default(),
            start_at: 0.0,
            gripper: GripperControl::default(),
        }
    }

    /// This request, continuing `interrupted` where it stopped: its frames, from the time input
    /// it had reached. The hand goes from wherever it is now to the demonstrations
    /// at that point, so ask for it only once the robot is as the reproduction left it (or as
    /// the operator wants it).
    pub fn resuming(self, interrupted: &ReproductionResult) -> Self {
        Self {
            frames: interrupted
                .frames
                .iter()
                .map(|f| (f.name.clone(), f.position_in_base))
                .collect(),
            start_at: interrupted.time_input,
            ..self
        }
    }
}

/// How a reproduction's sequence ended.
///
/// A discontinuity in the robot's states ends it as [`Ending::Interrupted`] with the arm
/// holding; it continues only when asked, by a new request made with
/// [`ReproduceRequest::resuming`]. An ending rather than a paused activity: while the operator
/// looks at the robot (calibrates the gripper, puts the object back, teleoperates) the control
/// thread is free, and a resume is an ordinary request that can be refused like any other.
#[derive(Clone, Debug, PartialEq)]
pub enum Ending {
    /// The policy reached the end of the demonstrations.
    Finished,
    /// Stopped by the operator.
    Stopped,
    /// Ran past the timeout.
    TimedOut,
    /// The robot's states broke off (it was gone, its joints jumped, its gripper lost its
    /// calibration): the arm holds.
    Interrupted(Discontinuity),
    /// The safety filter held this arm for [`HELD_LIMIT_SECS`]: every posture on its way to the
    /// IK's put the hand outside the workspace box (the IK found another branch of the arm). It
    /// would not get there by waiting; the arms hold.
    HeldOutside(Side),
}

/// How long the safety filter may hold an arm short of the workspace's edge before the
/// reproduction ends: a passing clamp lasts a step or two, an arm whose way out leaves the box
/// stays held.
pub const HELD_LIMIT_SECS: f64 = 2.0;

impl std::fmt::Display for Ending {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Finished => f.write_str("finished"),
            Self::Stopped => f.write_str("stopped by the operator"),
            Self::TimedOut => f.write_str("timed out"),
            Self::Interrupted(cause) => write!(f, "interrupted: {cause}; the arm holds"),
            Self::HeldOutside(side) => write!(
                f,
                "ended: the {} arm's way to its target leaves the workspace box (held \
                 {HELD_LIMIT_SECS} s by the safety filter); the arms hold",
                side.name()
            ),
        }
    }
}

/// A finished reproduction.
#[derive(Clone, Debug, PartialEq)]
pub struct ReproductionResult {
    /// How the sequence ended.
    pub ending: Ending,
    /// The task's frames used, in the task's order.
    pub frames: Vec<RecordedFrame>,
    /// The frame of the task's first gripper event (grab-and-place's object).
    pub object: Point3<f64>,
    /// The frame of its last (grab-and-place's box).
    pub goal: Point3<f64>,
    /// Steps run.
    pub steps: usize,
    /// Each arm the task uses, in the task's order of arms.
    pub arms: Vec<ArmPath>,
    /// What happened to the task.
    pub task: TaskOutcome,
    /// The time input reached (a step index of the aligned demonstrations): where
    /// [`ReproduceRequest::resuming`] continues.
    pub time_input: f64,
    /// Per step: where its computation's wall time went.
    pub timings: Vec<StepTiming>,
}

/// One arm's path in a reproduction.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmPath {
    /// Which arm.
    pub side: Side,
    /// Per step: the hand target and the hand, base frame (for plots).
    pub trace: Vec<(Point3<f64>, Point3<f64>)>,
    /// Where the hand ended, base frame.
    pub hand: Option<Point3<f64>>,
}

impl ReproductionResult {
    /// Whether the task succeeded: the sequence finished and every object the task moves ended
    /// where it goes, grasped once and released once, never dropped ([`TaskOutcome::succeeded`]).
    pub fn succeeded(&self) -> bool {
        self.ending == Ending::Finished && self.task.succeeded()
    }

    /// Any hand's closest approach to `spot` over the steps, metres (infinite with no step).
    pub fn closest_approach_m(&self, spot: Point3<f64>) -> f64 {
        self.arms
            .iter()
            .flat_map(|arm| &arm.trace)
            .map(|(_, hand)| (hand - spot).norm())
            .fold(f64::INFINITY, f64::min)
    }

    /// Why it did not succeed, for the operator; `None` when it did.
    pub fn failure(&self) -> Option<String> {
        if self.ending != Ending::Finished {
            return Some(format!("the reproduction {}", self.ending));
        }
        self.task.failure()
    }
}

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

/// Clearing the table.
#[derive(Clone, Debug)]
pub struct ClearTableRequest {
    /// How each object is reproduced (its `object` is ignored: each comes from detection).
    pub reproduction: ReproduceRequest,
    /// Most objects to move.
    pub max_objects: usize,
}

/// A finished clearing of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearTableResult {
    /// Each object's reproduction, in order.
    pub objects: Vec<ReproductionResult>,
    /// The table was clear at the end (no object left to detect).
    pub clear: bool,
}

/// States the reproduction's continuity check can fall behind by: 5 s of Baxter's 100 Hz.
const STATE_QUEUE: usize = 500;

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
        for (&side, command) in sides.iter().zip(&step.arms) {
            // The hand turns as the demonstrations did when the task records its orientation,
            // and points down, the grasping pose of teleoperation, when it does not. The target
            // is kept inside the workspace box as teleoperation keeps it: a regression that dips
            // below the demonstrated grasp into the table then slides along the box's floor,
            // where the demonstrations grasped, instead of leaving the safety filter to hold the
            // arm wherever it was when the target left the box.
            let target = loop_config.workspace.clamp(&command.target.position);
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
            goal_now.grippers[side as usize] = Some(match command.grip {
                Grip::Closed => GripperCommand::CLOSE,
                Grip::Open => GripperCommand::OPEN,
            });
        }
        let t3 = Instant::now();
        let cycle = command_loop.cycle(Some(&goal_now), goal_now.stamp_secs);
        if let Some(sent) = cycle.sent {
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
            watch.observe(&scene);
        }
        steps += 1;
        let mut progress = [None; 2];
        for ((path, command), hand) in arms.iter_mut().zip(&step.arms).zip(&hands) {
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
                grip: command.grip,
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
    Ok(ClearTableResult {
        objects,
        clear: detected_objects(ctx)?.is_empty(),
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
