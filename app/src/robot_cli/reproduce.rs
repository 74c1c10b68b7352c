//! `embody reproduce` (the thesis's `reproduceTaskManually`) and `embody clear-table`: the
//! reproduction loop against the robot. Ctrl-C stops and the arm holds.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use embody::pacer::Pacer;
use embody_lbd::{Grip, Model, ReproductionPolicy, ReproductionSettings};
use embody_robot::{
    ArmCommand, ArmIk, Baxter, GripperCommand, IkConfig, IkError, IkTarget, JointCommand,
    LinkError, ObjectSupport, Pose, RobotCommand, RobotState, SafetyConfig, SafetyFilter, Side,
    SubtaskEvent, gripper_pointing_down,
};
use nalgebra::Point3;

use super::{Robot, RobotTarget};
use crate::lbd::args::PositionArg;

/// `--ik`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum IkChoice {
    /// Embody's own solver, in this process.
    Embody,
    /// Baxter's `IKService` (as the thesis did; over ROS only).
    Robot,
}

/// Options shared by `reproduce` and `clear-table`.
#[derive(Args, Clone, Debug)]
pub struct LoopOptions {
    /// Commands per second.
    #[arg(long, default_value_t = 10.0)]
    rate: f64,
    /// Which inverse kinematics turns the hand targets into joints.
    #[arg(long, value_enum, default_value_t = IkChoice::Embody)]
    ik: IkChoice,
    /// Longest reproduction, seconds.
    #[arg(long, default_value_t = 120.0)]
    timeout: f64,
    #[command(flatten)]
    target: RobotTarget,
}

/// `embody reproduce MODEL --p-o X,Y,Z --p-f X,Y,Z [--rate 10]` or `--detect`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// The model file.
    model: PathBuf,
    /// The object's position.
    #[arg(
        long = "p-o",
        allow_hyphen_values = true,
        required_unless_present = "detect"
    )]
    object: Option<PositionArg>,
    /// The box's position.
    #[arg(long = "p-f", allow_hyphen_values = true)]
    goal: PositionArg,
    /// Take the object's position from `find_object_2d` (the first object seen).
    #[arg(long, conflicts_with = "object")]
    detect: bool,
    #[command(flatten)]
    options: LoopOptions,
}

/// `embody clear-table MODEL --p-f X,Y,Z`: every detected object into the box.
#[derive(Args)]
pub struct ClearTableArgs {
    /// The model file.
    model: PathBuf,
    /// The box's position.
    #[arg(long = "p-f", allow_hyphen_values = true)]
    goal: PositionArg,
    /// Most objects to move.
    #[arg(long, default_value_t = 10)]
    max_objects: usize,
    #[command(flatten)]
    options: LoopOptions,
}

/// How a reproduction ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ending {
    Finished,
    Stopped,
    TimedOut,
}

/// Runs `embody reproduce`.
pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let ReproduceArgs {
        model,
        object,
        goal,
        detect,
        options,
    } = args;
    let stop = super::stop_on_ctrl_c()?;
    let model = read_model(&model)?;
    let robot = super::connect(&options.target, "/embody_reproduce", true)?;
    let object = match (object, detect) {
        (Some(p), _) => p.0,
        (None, _) => detected_objects(&robot, &stop)?
            .first()
            .copied()
            .context("no object detected")?,
    };
    let ending = reproduce_once(&robot, &model, object, goal.0, &options, &stop)?;
    let hand = robot
        .link
        .latest_state()
        .map(|s| s.right.endpoint_in_base.translation.vector);
    match hand {
        Some(p) => println!(
            "reproduction {ending:?}, hand at {:.3},{:.3},{:.3}",
            p.x, p.y, p.z
        ),
        None => println!("reproduction {ending:?}"),
    }
    Ok(())
}

/// Runs `embody clear-table`: object after object through the sub-task protocol.
pub fn clear_table(args: ClearTableArgs) -> anyhow::Result<()> {
    let ClearTableArgs {
        model,
        goal,
        max_objects,
        options,
    } = args;
    let stop = super::stop_on_ctrl_c()?;
    let model = read_model(&model)?;
    let robot = super::connect(&options.target, "/embody_clear_table", true)?;
    for done in 0..max_objects {
        let objects = detected_objects(&robot, &stop)?;
        let Some(&object) = objects.first() else {
            println!("the table is clear after {done} sub-tasks");
            return Ok(());
        };
        tracing::info!(?object, left = objects.len(), "next object");
        announce(&robot, SubtaskEvent::Start(object));
        match reproduce_once(&robot, &model, object, goal.0, &options, &stop)? {
            Ending::Finished => announce(&robot, SubtaskEvent::Done),
            ending => anyhow::bail!("stopped at object {}: {ending:?}", done + 1),
        }
    }
    println!("{max_objects} sub-tasks done (the most asked for)");
    Ok(())
}

fn read_model(path: &Path) -> anyhow::Result<Model> {
    Model::read(path).with_context(|| format!("reading the model {}", path.display()))
}

fn announce(robot: &Robot, event: SubtaskEvent) {
    if let Some(ros) = &robot.ros
        && let Err(e) = ros.announce_subtask(event)
    {
        tracing::warn!("sub-task event {event:?} not sent: {e}");
    }
}

/// Objects on the table, base frame: from `find_object_2d` over ROS, from the scene in the
/// in-process simulator. Waits up to 2 s for the first detections.
fn detected_objects(robot: &Robot, stop: &AtomicBool) -> anyhow::Result<Vec<Point3<f64>>> {
    let deadline = Instant::now() + Duration::from_secs(2);
    loop {
        let objects: Vec<Point3<f64>> = match (&robot.ros, robot.link.scene()) {
            (Some(ros), _) => ros
                .detected_objects()
                .iter()
                .map(|o| o.position_in_base)
                .collect(),
            (None, Some(scene)) => scene
                .objects
                .iter()
                .filter(|o| o.support == ObjectSupport::Table)
                .map(|o| o.pose_in_base.translation.vector.into())
                .collect(),
            (None, None) => Vec::new(),
        };
        if !objects.is_empty() || Instant::now() > deadline || stop.load(Ordering::Relaxed) {
            return Ok(objects);
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn grip_of(state: &RobotState) -> Grip {
    let gripper = state.right.gripper;
    if gripper.gripping || gripper.position < 50.0 {
        Grip::Closed
    } else {
        Grip::Open
    }
}

/// The reproduction loop with the right arm, at `options.rate`, until the policy finishes,
/// Ctrl-C, or the timeout. The arm holds at the end.
fn reproduce_once(
    robot: &Robot,
    model: &Model,
    object: Point3<f64>,
    goal: Point3<f64>,
    options: &LoopOptions,
    stop: &AtomicBool,
) -> anyhow::Result<Ending> {
    anyhow::ensure!(
        options.ik == IkChoice::Embody || robot.ros.is_some(),
        "--ik robot needs a robot over ROS"
    );
    let settings = ReproductionSettings {
        rate_hz: options.rate,
        ..ReproductionSettings::default()
    };
    let mut policy = ReproductionPolicy::new(model, &[object, goal], settings)?;
    let baxter = Baxter::embedded().context("Embody's Baxter description")?;
    // One solve per 100 ms step: room for the restarts even when the machine is loaded.
    let ik_config = IkConfig {
        time_budget: Duration::from_millis(20),
        ..IkConfig::default()
    };
    let mut ik = ArmIk::new(baxter.arm(Side::Right).clone(), ik_config);
    let mut safety = SafetyFilter::new(&baxter, SafetyConfig::default());
    let period = Duration::try_from_secs_f64(1.0 / options.rate).context("--rate")?;
    let start = Instant::now();
    let mut pacer = Pacer::new(period);
    let ending = loop {
        if stop.load(Ordering::Relaxed) {
            break Ending::Stopped;
        }
        if start.elapsed().as_secs_f64() > options.timeout {
            break Ending::TimedOut;
        }
        pacer.wait();
        let Some(state) = robot.link.latest_state() else {
            continue;
        };
        let hand: Point3<f64> = state.right.endpoint_in_base.translation.vector.into();
        let step = policy.step(hand, grip_of(&state))?;
        // The model gives positions; the gripper points down, the grasping pose of teleoperation.
        let target = step.target.position;
        let pose = Pose::from_parts(target.coords.into(), gripper_pointing_down(0.0));
        let joints = match (options.ik, &robot.ros) {
            (IkChoice::Robot, Some(ros)) => ros
                .solve_ik_on_robot(Side::Right, &pose, &state.right.joints)
                .map(|s| s.joints)
                .map_err(|e| e.to_string()),
            _ => match ik.solve(
                &IkTarget::Pose(pose),
                &state.right.joints,
                &state.right.joints,
            ) {
                Ok(solution) => Ok(solution.joints),
                // Out of reach: the closest posture (within limits), as near as the arm gets.
                Err(IkError::Unreachable {
                    closest,
                    position_error_m,
                    ..
                }) => {
                    tracing::debug!("target {position_error_m:.3} m out of reach");
                    Ok(closest)
                }
                Err(e) => Err(e.to_string()),
            },
        };
        let joints = match joints {
            Ok(q) => JointCommand::Position(q),
            Err(e) => {
                tracing::warn!("IK: {e}; holding this step");
                JointCommand::Hold
            }
        };
        let gripper = match step.grip {
            Grip::Closed => GripperCommand::CLOSE,
            Grip::Open => GripperCommand::OPEN,
        };
        let command = RobotCommand {
            right: ArmCommand {
                joints,
                gripper: Some(gripper),
            },
            ..RobotCommand::HOLD
        };
        let t = start.elapsed().as_secs_f64();
        let (safe, _) = safety.filter(&command, &state, t);
        match robot.link.send(&safe) {
            Ok(()) => {}
            Err(e @ LinkError::Down { .. }) => tracing::warn!("{e}; the arm holds"),
            Err(e) => tracing::warn!("{e}"),
        }
        if step.finished {
            break Ending::Finished;
        }
    };
    if let Err(e) = robot.link.send(&RobotCommand::HOLD) {
        tracing::warn!("hold: {e}");
    }
    Ok(ending)
}
