//! `embody reproduce` (the thesis's `reproduceTaskManually`) and `embody clear-table`: a learned
//! task on the robot through the session. Ctrl-C stops and the arm holds.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use embody::workstation::{
    ClearTableRequest, IkChoice, ReproduceRequest, ReproductionResult, SessionEvent,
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

/// Runs `embody reproduce`; exits non-zero unless the task succeeded (the sequence finished and,
/// where the robot can tell, the object was grasped and ended in the box).
pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let ReproduceArgs {
        model,
        object,
        detect: _,
        options,
    } = args;
    let stop = super::stop_on_ctrl_c()?;
    let request = ReproduceRequest {
        object: object.map(|p| p.0),
        ..options.request(read_model(&model)?)?
    };
    let session = options.target.session("/embody_reproduce", true)?;
    session.reproduce(request)?;
    let result = super::wait_for(&session, &stop, |event| match event {
        SessionEvent::Reproduced(result) => Some(result),
        _ => None,
    })?;
    println!("{}", summary(&result));
    anyhow::ensure!(
        result.succeeded(),
        "the task did not succeed: {}",
        summary(&result)
    );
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
    let session = options.target.session("/embody_clear_table", true)?;
    session.clear_table(request)?;
    let result = super::wait_for(&session, &stop, |event| match event {
        SessionEvent::TableCleared(result) => Some(result),
        _ => None,
    })?;
    for (i, object) in result.objects.iter().enumerate() {
        println!("object {}: {}", i + 1, summary(object));
    }
    if result.clear {
        println!(
            "the table is clear after {} sub-tasks",
            result.objects.len()
        );
    } else {
        anyhow::bail!(
            "the table is not clear after {} sub-tasks",
            result.objects.len()
        );
    }
    Ok(())
}

fn read_model(path: &Path) -> anyhow::Result<Model> {
    Model::read(path).with_context(|| format!("reading the model {}", path.display()))
}

/// `reproduction Finished, hand at x,y,z` and the task's outcome where the robot knows it.
fn summary(result: &ReproductionResult) -> String {
    let mut text = format!("reproduction {:?}", result.ending);
    if let Some(p) = result.hand {
        text += &format!(", hand at {:.3},{:.3},{:.3}", p.x, p.y, p.z);
    }
    if let Some(task) = result.task {
        text += &format!(
            "; object {}, {}",
            if task.grasped {
                "grasped"
            } else {
                "not grasped"
            },
            if task.in_box {
                "in the box"
            } else {
                "not in the box"
            }
        );
    }
    text
}
