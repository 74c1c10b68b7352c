//! `embody lbd reproduce`.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use embody_lbd::{
    Model, ReproductionOutcome, ReproductionPolicy, ReproductionSettings, ReproductionStep,
    TaskRegression, TimeScaling, csv_table, reproduce_ideal, write_atomically,
};
use nalgebra::Point3;
use serde_json::json;

use super::Output;
use super::args::PositionArg;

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

/// `embody lbd reproduce model.json --p-o X,Y,Z --p-f X,Y,Z [--start X,Y,Z] [--rate 10] --out traj.csv`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// The model file.
    model: PathBuf,
    /// The object's position.
    #[arg(long = "p-o", allow_hyphen_values = true)]
    object: PositionArg,
    /// The box's position.
    #[arg(long = "p-f", allow_hyphen_values = true)]
    goal: PositionArg,
    /// The hand's start; default where the model starts.
    #[arg(long, allow_hyphen_values = true)]
    start: Option<PositionArg>,
    #[command(flatten)]
    options: ReproductionOptions,
    /// The trajectory CSV to write.
    #[arg(long)]
    out: PathBuf,
}

/// Most steps of one reproduction, per demonstrated sample: at 10 Hz commands on 100 Hz
/// demonstrations this allows ten times the demonstrated duration for adaptive time scaling.
const MAX_STEPS_PER_SAMPLE: usize = 1;

/// A reproduction against an ideal follower and what came of it.
pub struct Reproduction {
    pub steps: Vec<ReproductionStep>,
    pub frames: Vec<Vec<Point3<f64>>>,
    pub outcome: ReproductionOutcome,
    pub rate_hz: f64,
}

/// Runs the model's policy for the object at `object` and the box at `goal`, from `start` or the
/// model's own start.
pub fn reproduce(
    model: &Model,
    object: Point3<f64>,
    goal: Point3<f64>,
    start: Option<Point3<f64>>,
    options: &ReproductionOptions,
) -> anyhow::Result<Reproduction> {
    let settings = options.settings();
    let origins = [object, goal];
    let start = match start {
        Some(s) => s,
        None => {
            TaskRegression::of_model(model, &origins, settings.covariance)?
                .target_at(0.0)?
                .position
        }
    };
    let mut policy = ReproductionPolicy::new(model, &origins, settings)?;
    let max_steps = model.aligned_length * MAX_STEPS_PER_SAMPLE;
    let steps = reproduce_ideal(&mut policy, start, max_steps)?;
    // Each frame's own prediction along the way, for plots and the trajectory file.
    let mut task = policy.task().clone();
    let frames = steps
        .iter()
        .map(|s| {
            task.target_at(s.time_input)?;
            Ok(task.frame_predictions().collect())
        })
        .collect::<anyhow::Result<_>>()?;
    let outcome = ReproductionOutcome::of(&steps, start, object, goal);
    Ok(Reproduction {
        steps,
        frames,
        outcome,
        rate_hz: settings.rate_hz,
    })
}

impl Reproduction {
    /// The trajectory as CSV: `t,x,y,z,grip` (the commands), then the time input, the gripper
    /// target, and each frame's prediction of the hand.
    pub fn write_csv(&self, model: &Model, path: &Path) -> anyhow::Result<()> {
        let mut header = vec![
            "t".to_owned(),
            "x".into(),
            "y".into(),
            "z".into(),
            "grip".into(),
            "time_input".into(),
            "grip_target".into(),
        ];
        for frame in &model.layout.frames {
            for axis in ["x", "y", "z"] {
                header.push(format!("{}_prediction_{axis}", frame.name));
            }
        }
        // Frame names come from the model file: the csv crate quotes what needs it.
        let mut rows = Vec::with_capacity(self.steps.len());
        for (i, (step, frames)) in self.steps.iter().zip(&self.frames).enumerate() {
            let p = step.target.position;
            let mut row = vec![
                i as f64 / self.rate_hz,
                p.x,
                p.y,
                p.z,
                step.grip.as_value(),
                step.time_input,
                step.grip_target,
            ];
            row.extend(frames.iter().flat_map(|f| [f.x, f.y, f.z]));
            rows.push(row);
        }
        let text = csv_table(header.iter().map(String::as_str), rows);
        write_atomically(path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))
    }
}

pub fn run(args: ReproduceArgs) -> anyhow::Result<Output> {
    let ReproduceArgs {
        model,
        object,
        goal,
        start,
        options,
        out,
    } = args;
    let model = Model::read(&model)?;
    let reproduction = reproduce(&model, object.0, goal.0, start.map(|s| s.0), &options)?;
    reproduction.write_csv(&model, &out)?;
    let o = &reproduction.outcome;
    let text = format!(
        "{} steps at {} Hz written to {}\ngrasp {} from the object, release {} from the box, end {:.4} m from the box: {}\n",
        o.steps,
        reproduction.rate_hz,
        out.display(),
        distance_text(o.grasp_error_m),
        distance_text(o.release_error_m),
        o.final_error_m,
        if o.success { "success" } else { "FAILED" }
    );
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
