//! `embody lbd reproduce`.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use embody_lbd::{
    EventsOutcome, Model, ReproductionOutcome, ReproductionPolicy, ReproductionSettings,
    ReproductionStep, Task, TimeScaling, csv_table, reproduce_ideal, write_atomically,
};
use nalgebra::Point3;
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

/// Most steps of one reproduction, per demonstrated sample: at 10 Hz commands on 100 Hz
/// demonstrations this allows ten times the demonstrated duration for adaptive time scaling.
const MAX_STEPS_PER_SAMPLE: usize = 1;

/// A reproduction against an ideal follower.
pub struct Reproduction {
    pub steps: Vec<ReproductionStep>,
    pub frames: Vec<Vec<Point3<f64>>>,
    pub start: Point3<f64>,
    pub rate_hz: f64,
}

/// Runs the model's policy for its task frames at `origins` (in the task's order: the object and
/// the box for grab-and-place), from `start` or the model's own start.
pub fn reproduce(
    model: &Model,
    origins: &[Point3<f64>],
    start: Option<Point3<f64>>,
    options: &ReproductionOptions,
) -> anyhow::Result<Reproduction> {
    let settings = options.settings();
    let mut policy = ReproductionPolicy::new(model, origins, settings)?;
    let start = match start {
        Some(s) => s,
        None => policy.task().clone().target_at(0.0)?.position,
    };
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
    Ok(Reproduction {
        steps,
        frames,
        start,
        rate_hz: settings.rate_hz,
    })
}

impl Reproduction {
    /// The grab-and-place measures: the grasp against `object`, the release against `goal`.
    pub fn outcome(&self, object: Point3<f64>, goal: Point3<f64>) -> ReproductionOutcome {
        ReproductionOutcome::of(&self.steps, self.start, object, goal)
    }

    /// The trajectory as CSV: `t,x,y,z,grip` (the commands), then the time input, the gripper
    /// target, each frame's prediction of the hand, and the hand's orientation (`qx,qy,qz,qw`,
    /// base frame) when the task records it.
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
        let oriented = model.layout.arm_orientation(0).is_some();
        if oriented {
            header.extend(["qx", "qy", "qz", "qw"].map(str::to_owned));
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
            if let Some(q) = step.orientation.filter(|_| oriented) {
                row.extend([q.i, q.j, q.k, q.w]);
            }
            rows.push(row);
        }
        let text = csv_table(header.iter().map(String::as_str), rows);
        write_atomically(path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))
    }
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
    let origins = frame_positions(
        &model.task,
        &frames,
        object.map(|p| p.0),
        goal.map(|p| p.0),
        |i| {
            let name = &model.task.frames()[i].name;
            anyhow::bail!("give the position of the frame `{name}` (--frame {name}=X,Y,Z)")
        },
    )?;
    let reproduction = reproduce(&model, &origins, start.map(|s| s.0), &options)?;
    reproduction.write_csv(&model, &out)?;
    if model.task != Task::grab_and_place() {
        return Ok(events_output(&model, &origins, &reproduction, &out));
    }
    let o = &reproduction.outcome(origins[0], origins[1]);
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

/// What a reproduction of a task other than the default did, event by event.
fn events_output(
    model: &Model,
    origins: &[Point3<f64>],
    reproduction: &Reproduction,
    out: &Path,
) -> Output {
    let policy = model.gripper_policy();
    let o = EventsOutcome::of(
        &reproduction.steps,
        reproduction.start,
        policy.events(),
        origins,
    );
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
    Output {
        text,
        json: json!({"outcome": o, "out": out}),
        failure: (!o.success).then(|| {
            "the reproduction FAILED (the trajectory is written for a look at why)".to_owned()
        }),
    }
}

/// A distance in metres, or why there is none.
pub fn distance_text(d: Option<f64>) -> String {
    d.map_or("never".to_owned(), |d| format!("{d:.4} m"))
}
