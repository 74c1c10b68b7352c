//! `embody reproduce` (the thesis's `reproduceTaskManually`) and `embody clear-table`: a learned
//! task on the robot through the session. Ctrl-C stops and the arm holds.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use embody::workstation::{
    ClearTableRequest, Ending, Evidence, IkChoice, ReproduceRequest, ReproductionResult,
};
use embody_lbd::Model;

use super::RobotTarget;
use crate::cli::learning::args::PositionArg;

/// `--ik`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum IkArg {
    /// Embody's own solver, in this process.
    Embody,
    /// The robot's IK service (Baxter's `IKService`, as the thesis did).
    Robot,
}

/// Options shared by `reproduce` and `clear-table`.
#[derive(Args, Clone, Debug)]
pub struct LoopOptions {
    /// The box's position (default: where the robot knows it, in the simulator).
    #[arg(long = "p-f", allow_hyphen_values = true)]
    goal: Option<PositionArg>,
    /// Commands per second.
    #[arg(long, default_value_t = 10.0)]
    rate: f64,
    /// Which inverse kinematics turns the hand targets into joints.
    #[arg(long, value_enum, default_value_t = IkArg::Embody)]
    ik: IkArg,
    /// Longest reproduction, seconds.
    #[arg(long, default_value_t = 120.0)]
    timeout: f64,
    #[command(flatten)]
    target: RobotTarget,
}

impl LoopOptions {
    fn request(&self, model: Model) -> anyhow::Result<ReproduceRequest> {
        Ok(ReproduceRequest {
            goal: self.goal.map(|p| p.0),
            rate_hz: self.rate,
            ik: match self.ik {
                IkArg::Embody => IkChoice::Embody,
                IkArg::Robot => IkChoice::Robot,
            },
            timeout: Duration::try_from_secs_f64(self.timeout).context("--timeout")?,
            ..ReproduceRequest::new(Arc::new(model))
        })
    }
}

/// `embody reproduce MODEL [--p-o X,Y,Z | --detect] [--p-f X,Y,Z] [--rate 10]`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// The model file.
    model: PathBuf,
    /// The object's position (default: the first object the robot detects).
    #[arg(long = "p-o", allow_hyphen_values = true)]
    object: Option<PositionArg>,
    /// Take the object's position from the robot's detection (the default without `--p-o`).
    #[arg(long, conflicts_with = "object")]
    detect: bool,
    /// Continue an interrupted reproduction from this time input (as its message says).
    #[arg(long, value_name = "T", default_value_t = 0.0)]
    resume_at: f64,
    #[command(flatten)]
    options: LoopOptions,
}

/// `embody clear-table MODEL [--p-f X,Y,Z]`: every detected object into the box.
#[derive(Args)]
pub struct ClearTableArgs {
    /// The model file.
    model: PathBuf,
    /// Most objects to move.
    #[arg(long, default_value_t = 10)]
    max_objects: usize,
    #[command(flatten)]
    options: LoopOptions,
}

/// Runs `embody reproduce`; exits non-zero unless the task succeeded (the sequence finished,
/// the object was grasped and ended in the box), with the reason.
pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let ReproduceArgs {
        model: model_path,
        object,
        detect: _,
        resume_at,
        options,
    } = args;
    let stop = super::stop_on_ctrl_c()?;
    let request = ReproduceRequest {
        object: object.map(|p| p.0),
        start_at: resume_at,
        ..options.request(read_model(&model_path)?)?
    };
    let session = options.target.session("/embody_reproduce", true, None)?;
    let reproduced = session.reproduce(request)?;
    let result = super::wait_for(&session, &stop, &reproduced)?;
    println!("{}", summary(&result));
    if let Some(failure) = result.failure() {
        if matches!(result.ending, Ending::Interrupted(_)) {
            let (o, f) = (result.object, result.goal);
            eprintln!(
                "to continue from where it stopped: embody reproduce {} --resume-at {:.1} \
                 --p-o {:.3},{:.3},{:.3} --p-f {:.3},{:.3},{:.3} (and the robot options)",
                model_path.display(),
                result.time_input,
                o.x,
                o.y,
                o.z,
                f.x,
                f.y,
                f.z
            );
        }
        anyhow::bail!("the task did not succeed: {failure}");
    }
    Ok(())
}

/// Runs `embody clear-table`: object after object through the sub-task protocol.
pub fn clear_table(args: ClearTableArgs) -> anyhow::Result<()> {
    let ClearTableArgs {
        model,
        max_objects,
        options,
    } = args;
    let stop = super::stop_on_ctrl_c()?;
    let request = ClearTableRequest {
        reproduction: options.request(read_model(&model)?)?,
        max_objects,
    };
    let session = options.target.session("/embody_clear_table", true, None)?;
    let cleared = session.clear_table(request)?;
    let result = super::wait_for(&session, &stop, &cleared)?;
    for (i, object) in result.objects.iter().enumerate() {
        println!("object {}: {}", i + 1, summary(object));
    }
    if result.clear {
        println!(
            "the table is clear after {} sub-tasks",
            result.objects.len()
        );
    } else {
        let why = result
            .objects
            .iter()
            .enumerate()
            .find_map(|(i, o)| Some(format!(": object {}: {}", i + 1, o.failure()?)))
            .unwrap_or_default();
        anyhow::bail!(
            "the table is not clear after {} sub-tasks{why}",
            result.objects.len()
        );
    }
    Ok(())
}

fn read_model(path: &Path) -> anyhow::Result<Model> {
    Model::read(path).with_context(|| format!("reading the model {}", path.display()))
}

/// `reproduction finished, right hand at x,y,z; object grasped, in the box (the simulator's scene)`.
fn summary(result: &ReproductionResult) -> String {
    let mut text = format!("reproduction {}", result.ending);
    for arm in &result.arms {
        if let Some(p) = arm.hand {
            let side = arm.side.name();
            text += &format!(", {side} hand at {:.3},{:.3},{:.3}", p.x, p.y, p.z);
        }
    }
    let task = &result.task;
    text += &format!(
        "; object {}, {} ({})",
        if task.grasped {
            "grasped"
        } else {
            "not grasped"
        },
        if task.placed {
            "in the box"
        } else {
            "not in the box"
        },
        match task.evidence {
            Evidence::Scene => "the simulator's scene",
            Evidence::Gripper => "the gripper's state",
        }
    );
    text
}
