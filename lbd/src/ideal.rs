//! A model reproduced against an ideal follower (the hand reaches each target by the next step,
//! the gripper does as commanded), with what the command line writes of it: the trajectory CSV
//! and the judgement of its events.

use std::path::Path;

use nalgebra::Point3;

use crate::atomic_file::write_atomically;
use crate::demonstration::csv_table;
use crate::events_outcome::EventsOutcome;
use crate::model::Model;
use crate::policy::{
    ReproductionError, ReproductionPolicy, ReproductionSettings, ReproductionStep, reproduce_ideal,
};

/// Most steps of one reproduction, per demonstrated sample: at 10 Hz commands on 100 Hz
/// demonstrations this allows ten times the demonstrated duration for adaptive time scaling.
const MAX_STEPS_PER_SAMPLE: usize = 1;

/// A reproduction of a task of one arm against an ideal follower.
#[derive(Clone, Debug, PartialEq)]
pub struct IdealReproduction {
    /// The steps, in order.
    pub steps: Vec<ReproductionStep>,
    /// Per step, each frame's own prediction of the hand (the hand path's first), base frame.
    pub frames: Vec<Vec<Point3<f64>>>,
    /// The task frames' positions it ran for, in the task's order.
    pub origins: Vec<Point3<f64>>,
    /// Where the hand started.
    pub start: Point3<f64>,
    /// Commands per second.
    pub rate_hz: f64,
}

impl IdealReproduction {
    /// Runs `model`'s policy for its task frames at `origins` (in the task's order: the object
    /// and the box for grab-and-place), from `start` or, without one, where the model starts.
    pub fn run(
        model: &Model,
        origins: &[Point3<f64>],
        start: Option<Point3<f64>>,
        settings: ReproductionSettings,
    ) -> Result<Self, ReproductionError> {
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
            .collect::<Result<_, ReproductionError>>()?;
        Ok(Self {
            steps,
            frames,
            origins: origins.to_vec(),
            start,
            rate_hz: settings.rate_hz,
        })
    }

    /// Its gripper events against where `model`'s demonstrations did them.
    pub fn outcome(&self, model: &Model) -> EventsOutcome {
        let policy = model.gripper_policy();
        EventsOutcome::of(&self.steps, self.start, policy.events(), &self.origins)
    }

    /// The trajectory as CSV: `t,x,y,z,grip` (the commands), then the time input, the gripper
    /// target, each frame's prediction of the hand (`<frame>_prediction_x`, …), and the hand's
    /// orientation (`qx,qy,qz,qw`, base frame) when `model`'s task records it.
    pub fn to_csv(&self, model: &Model) -> String {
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
        let rows = self
            .steps
            .iter()
            .zip(&self.frames)
            .enumerate()
            .map(|(i, (step, frames))| {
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
                row
            })
            .collect::<Vec<_>>();
        csv_table(header.iter().map(String::as_str), rows)
    }

    /// Writes [`Self::to_csv`] to `path` atomically.
    pub fn write_csv(&self, model: &Model, path: &Path) -> std::io::Result<()> {
        write_atomically(path, self.to_csv(model).as_bytes())
    }
}
