//! `embody lbd reproduce`.

use std::path::PathBuf;

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use embody_lbd::{IdealReproduction, Model, ReproductionSettings, TimeScaling};
use serde_json::json;

use super::Output;
use super::args::{FrameArg, PositionArg, TaskOption, frame_positions};

/// `--time-scaling`.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum TimeScalingArg {
    /// Advance time only as fast as the arm converges (2 cm tolerance).
    Adaptive,
    /// Advance time at the demonstrated pace, as the thesis did.
    Demonstrated,
}

/// The reproduction options shared by `reproduce` and `demo`.
#[derive(Args, Clone, Debug)]
pub struct ReproductionOptions {
    /// Commands per second.
    #[arg(long, default_value_t = 10.0)]
    pub rate: f64,
    /// How the time input advances.
    #[arg(long, value_enum, default_value_t = TimeScalingArg::Adaptive)]
    pub time_scaling: TimeScalingArg,
}

impl ReproductionOptions {
    /// The policy's settings.
    pub fn settings(&self) -> ReproductionSettings {
        ReproductionSettings {
            rate_hz: self.rate,
            time_scaling: match self.time_scaling {
                TimeScalingArg::Adaptive => ReproductionSettings::default().time_scaling,
                TimeScalingArg::Demonstrated => TimeScaling::Demonstrated,
            },
            ..ReproductionSettings::default()
        }
    }
}

/// `embody lbd reproduce model.json --p-o X,Y,Z --p-f X,Y,Z [--start X,Y,Z] [--rate 10] --out
/// traj.csv`, or for another task `--task FILE --frame NAME=X,Y,Z …`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// The model file.
    model: PathBuf,
    // The model holds its task: a task file given here is only checked against it.
    #[command(flatten)]
    task: TaskOption,
    /// The object's position: the frame `p_o`.
    #[arg(long = "p-o", allow_hyphen_values = true)]
    object: Option<PositionArg>,
    /// The box's position: the frame `p_f`.
    #[arg(long = "p-f", allow_hyphen_values = true)]
    goal: Option<PositionArg>,
    /// A task frame's position, `NAME=X,Y,Z` (repeat for each frame).
    #[arg(long = "frame", value_name = "NAME=X,Y,Z", allow_hyphen_values = true)]
    frames: Vec<FrameArg>,
    /// The hand's start; default where the model starts.
    #[arg(long, allow_hyphen_values = true)]
    start: Option<PositionArg>,
    #[command(flatten)]
    options: ReproductionOptions,
    /// The trajectory CSV to write.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: ReproduceArgs) -> anyhow::Result<Output> {
    let ReproduceArgs {
        model: model_path,
        task,
        object,
        goal,
        frames,
        start,
        options,
        out,
    } = args;
    let model = Model::read(&model_path)?;
    if task.path.is_some() && task.task()? != model.task {
        anyhow::bail!(
            "{} was trained for the task `{}`, not the one of the task file",
            model_path.display(),
            model.task.name()
        );
    }
    let origins = frame_positions(&model.task, &frames, object.map(|p| p.0), goal.map(|p| p.0))?;
    let reproduction =
        IdealReproduction::run(&model, &origins, start.map(|s| s.0), options.settings())?;
    reproduction
        .write_csv(&model, &out)
        .with_context(|| format!("writing {}", out.display()))?;
    let o = reproduction.outcome(&model);
    let mut text = format!(
        "{} steps at {} Hz written to {}\n",
        o.steps,
        reproduction.rate_hz,
        out.display()
    );
    for (event, error) in model.task.arm().events.iter().zip(&o.event_errors_m) {
        text += &format!(
            "{:?} at {}: {} from where the demonstrations did it\n",
            event.grip,
            event.at,
            distance_text(*error)
        );
    }
    text += if o.success { "success\n" } else { "FAILED\n" };
    Ok(Output {
        text,
        json: json!({"outcome": o, "out": out}),
        failure: (!o.success).then(|| {
            "the reproduction FAILED (the trajectory is written for a look at why)".to_owned()
        }),
    })
}

/// A distance in metres, or why there is none.
pub fn distance_text(d: Option<f64>) -> String {
    d.map_or("never".to_owned(), |d| format!("{d:.4} m"))
}
