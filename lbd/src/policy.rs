//! Reproduction: from the robot's current state to the next command, by GMR and the optimal
//! controller, with the gripper driven by where the hand is rather than by time.
//!
//! Each step advances the time input (the demonstration's step index) and asks the mixture for
//! the hand as seen from every task frame at that time; the controller fuses those into one target.
//! Time advances per step, never by the wall clock, so a slow iteration slows the reproduction down
//! instead of skipping part of it. With adaptive time scaling it also advances only as fast as the
//! arm actually converges, so a slow arm never skips the grasp.

use nalgebra::{Matrix3, Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::controller::{ControllerError, FramePrediction, HandTarget, fuse_frames};
use crate::dataset::DatasetLayout;
use crate::gmm::Gmm;
use crate::gmr::{Gmr, GmrCovariance, GmrError, Prediction};
use crate::gripper::{Grip, GripperControl, GripperHysteresis, GripperPolicy};
use crate::model::Model;
use crate::pca::Reduction;
use crate::reduced_gmr::{ReducedGmr, ReducedPrediction};

/// How the time input advances.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "mode")]
pub enum TimeScaling {
    /// At the demonstrated pace, whatever the arm does (the thesis).
    Demonstrated,
    /// At the demonstrated pace while the hand is within `tolerance_m` of the last target, and
    /// slower in proportion as it lags further behind.
    Adaptive {
        /// Tracking error (metres) below which time runs at full pace.
        tolerance_m: f64,
    },
}

/// Settings of a reproduction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReproductionSettings {
    /// Commands per second. Default 10 (the thesis).
    pub rate_hz: f64,
    /// How the time input advances. Default adaptive with a 2 cm tolerance.
    pub time_scaling: TimeScaling,
    /// The gripper's thresholds. Default close above 0.6, open below 0.4.
    pub hysteresis: GripperHysteresis,
    /// The regression's covariance formula. Default the law of total covariance.
    pub covariance: GmrCovariance,
    /// What the gripper's target comes from. Default the relations and the gripper's state.
    pub gripper: GripperControl,
}

impl Default for ReproductionSettings {
    fn default() -> Self {
        Self {
            rate_hz: 10.0,
            time_scaling: TimeScaling::Adaptive { tolerance_m: 0.02 },
            hysteresis: GripperHysteresis::default(),
            covariance: GmrCovariance::TotalCovariance,
            gripper: GripperControl::default(),
        }
    }
}

/// Why a reproduction could not start or step.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum ReproductionError {
    /// The model's mixture does not support the regressions.
    #[error("regression: {0}")]
    Regression(#[from] GmrError),
    /// The controller could not fuse the frames.
    #[error("controller: {0}")]
    Controller(#[from] ControllerError),
    /// The number of frame origins does not match the task's frames (or, for a
    /// [`TaskRegression`], the layout's frames after the hand path).
    #[error("{found} frame origins given, the task has {expected} frames")]
    Origins {
        /// Origins given.
        found: usize,
        /// Origins expected.
        expected: usize,
    },
    /// A position or setting is NaN or infinite, or a rate is not positive.
    #[error("{what} is not a finite, valid value")]
    NotFinite {
        /// Which value.
        what: &'static str,
    },
}

/// The hand path of a model for given frame origins: the fused target at any time input.
#[derive(Clone, Debug)]
pub struct TaskRegression {
    path: PathRegression,
    /// Origin of every frame, the hand path's (zero) first.
    origins: Vec<Point3<f64>>,
    frames: Vec<FramePrediction>,
}

/// Every frame's relative hand position from time: in the mixture's own space, or in a reduced
/// one and mapped back.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // One per task regression, never in a collection.
enum PathRegression {
    Full(Gmr, Prediction),
    Reduced(ReducedGmr, ReducedPrediction),
}

impl PathRegression {
    /// Mean and covariance of the frame columns at `time`.
    fn predict(
        &mut self,
        time: f64,
    ) -> Result<(&nalgebra::DVector<f64>, &nalgebra::DMatrix<f64>), GmrError> {
        match self {
            Self::Full(gmr, out) => {
                gmr.predict(&[time], out)?;
                Ok((out.mean(), out.covariance()))
            }
            Self::Reduced(gmr, out) => {
                gmr.predict(&[time], out)?;
                Ok((out.mean(), out.covariance()))
            }
        }
    }
}

fn check_point(p: &Point3<f64>, what: &'static str) -> Result<(), ReproductionError> {
    if p.coords.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ReproductionError::NotFinite { what })
    }
}

impl TaskRegression {
    /// The regression of every frame's relative hand position on time, for the task frames (after
    /// the hand path) at `origins` in the base frame (`[p_o, p_f]` for grab-and-place).
    pub fn new(
        gmm: &Gmm,
        layout: &DatasetLayout,
        origins: &[Point3<f64>],
        covariance: GmrCovariance,
    ) -> Result<Self, ReproductionError> {
        let outputs = layout.frame_columns(0..layout.frames.len());
        let path = Gmr::new(gmm, &[layout.time], &outputs, covariance)?;
        let prediction = path.prediction();
        Self::along(PathRegression::Full(path, prediction), layout, origins)
    }

    /// [`Self::new`] for a mixture fitted in a reduced space: the regression runs there and
    /// maps back, with the same frames and shapes.
    pub fn reduced(
        reduction: &Reduction,
        layout: &DatasetLayout,
        origins: &[Point3<f64>],
        covariance: GmrCovariance,
    ) -> Result<Self, ReproductionError> {
        let outputs = layout.frame_columns(0..layout.frames.len());
        let path = ReducedGmr::new(reduction, &[layout.time], &outputs, covariance)?;
        let prediction = path.prediction();
        Self::along(PathRegression::Reduced(path, prediction), layout, origins)
    }

    /// The model's regression: [`Self::reduced`] when it has a reduction, [`Self::new`] when not.
    pub fn of_model(
        model: &Model,
        origins: &[Point3<f64>],
        covariance: GmrCovariance,
    ) -> Result<Self, ReproductionError> {
        match &model.reduction {
            Some(reduction) => Self::reduced(reduction, &model.layout, origins, covariance),
            None => Self::new(&model.gmm, &model.layout, origins, covariance),
        }
    }

    fn along(
        path: PathRegression,
        layout: &DatasetLayout,
        origins: &[Point3<f64>],
    ) -> Result<Self, ReproductionError> {
        let expected = layout.frames.len().saturating_sub(1);
        if origins.len() != expected {
            return Err(ReproductionError::Origins {
                found: origins.len(),
                expected,
            });
        }
        for o in origins {
            check_point(o, "a frame origin")?;
        }
        let origins: Vec<Point3<f64>> = std::iter::once(Point3::origin())
            .chain(origins.iter().copied())
            .collect();
        let frames = origins
            .iter()
            .map(|&origin| FramePrediction {
                origin,
                relative_mean: Vector3::zeros(),
                covariance: Matrix3::identity(),
            })
            .collect();
        Ok(Self {
            path,
            origins,
            frames,
        })
    }

    /// The fused hand target at time input `time` (a step index of the aligned demonstrations).
    pub fn target_at(&mut self, time: f64) -> Result<HandTarget, ReproductionError> {
        let Self { path, frames, .. } = self;
        let (mean, covariance) = path.predict(time)?;
        for (f, frame) in frames.iter_mut().enumerate() {
            let r = 3 * f;
            frame.relative_mean = Vector3::new(mean[r], mean[r + 1], mean[r + 2]);
            frame.covariance = covariance.fixed_view::<3, 3>(r, r).into_owned();
        }
        Ok(fuse_frames(frames)?)
    }

    /// Each frame's own prediction of the hand (`x̂_i + p_i`) from the last [`Self::target_at`].
    pub fn frame_predictions(&self) -> impl Iterator<Item = Point3<f64>> + '_ {
        self.frames.iter().map(|f| f.origin + f.relative_mean)
    }

    /// The frame origins, the hand path's (zero) first.
    pub fn origins(&self) -> &[Point3<f64>] {
        &self.origins
    }
}

/// One step's command and what produced it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReproductionStep {
    /// The time input the target was regressed at (a step index of the aligned demonstrations).
    pub time_input: f64,
    /// The hand target.
    pub target: HandTarget,
    /// The gripper policy's target in [0, 1] at the current hand position and gripper state.
    pub grip_target: f64,
    /// The gripper command.
    pub grip: Grip,
    /// True once the time input has reached the end of the demonstrations (and, with adaptive
    /// scaling, the hand has caught up).
    pub finished: bool,
}

/// The reproduction policy: call [`Self::step`] at `rate_hz` with the robot's current state.
#[derive(Clone, Debug)]
pub struct ReproductionPolicy {
    task: TaskRegression,
    /// Every task frame's position, in the task's order.
    frames_in_base: Vec<Point3<f64>>,
    gripper: GripperPolicy,
    /// The regression of the gripper dimension for [`GripperControl::Time`] and
    /// [`GripperControl::Relations`], with its buffers.
    grip_regression: Option<(Gmr, Prediction)>,
    settings: ReproductionSettings,
    time_input: f64,
    last_time_input: f64,
    /// Time-input steps per command at the demonstrated pace.
    pace: f64,
    last_target: Option<Point3<f64>>,
}

impl ReproductionPolicy {
    /// A policy for the model's task frames at `origins`, in the task's order (`[p_o, p_f]` for
    /// grab-and-place).
    pub fn new(
        model: &Model,
        origins: &[Point3<f64>],
        settings: ReproductionSettings,
    ) -> Result<Self, ReproductionError> {
        if !(settings.rate_hz > 0.0 && settings.rate_hz.is_finite()) {
            return Err(ReproductionError::NotFinite { what: "rate_hz" });
        }
        if let TimeScaling::Adaptive { tolerance_m } = settings.time_scaling
            && !(tolerance_m > 0.0 && tolerance_m.is_finite())
        {
            return Err(ReproductionError::NotFinite {
                what: "the time-scaling tolerance",
            });
        }
        let expected = model.task.frames().len();
        if origins.len() != expected {
            return Err(ReproductionError::Origins {
                found: origins.len(),
                expected,
            });
        }
        for o in origins {
            check_point(o, "a frame origin")?;
        }
        let relation_origins: Vec<Point3<f64>> = model
            .task
            .relation_frames()
            .into_iter()
            .map(|f| origins[f])
            .collect();
        let task = TaskRegression::of_model(model, &relation_origins, settings.covariance)?;
        // The gripper regressed on time, or on the hand seen from every relation frame (the
        // layout's frames after the hand path).
        let layout = &model.layout;
        let grip_inputs = match settings.gripper {
            GripperControl::Time => Some(vec![layout.time]),
            GripperControl::Relations => Some(layout.frame_columns(1..layout.frames.len())),
            GripperControl::RelationsAndState => None,
        };
        let grip_regression = grip_inputs
            .map(|inputs| {
                Gmr::new(&model.gmm, &inputs, &[layout.grip], settings.covariance).map(|gmr| {
                    let prediction = gmr.prediction();
                    (gmr, prediction)
                })
            })
            .transpose()?;
        Ok(Self {
            task,
            frames_in_base: origins.to_vec(),
            gripper: model.gripper_policy(),
            grip_regression,
            settings,
            time_input: 0.0,
            last_time_input: (model.aligned_length - 1) as f64,
            pace: 1.0 / (settings.rate_hz * model.sample_period_s),
            last_target: None,
        })
    }

    /// Continues from `time_input` (a step index of the aligned demonstrations, clamped to
    /// them) instead of the start: to resume a reproduction that was interrupted there. The
    /// first step then targets the demonstrations at `time_input` from wherever the hand is, and
    /// the gripper waits for the first event its state does not show done.
    pub fn start_at(&mut self, time_input: f64) -> Result<(), ReproductionError> {
        if !time_input.is_finite() {
            return Err(ReproductionError::NotFinite {
                what: "the time input",
            });
        }
        self.time_input = time_input.clamp(0.0, self.last_time_input);
        self.last_target = None;
        self.gripper.restart();
        Ok(())
    }

    /// The time input the last step reached.
    pub fn time_input(&self) -> f64 {
        self.time_input
    }

    /// The next command, given the hand's current position and the gripper's current state.
    pub fn step(
        &mut self,
        hand_in_base: Point3<f64>,
        grip: Grip,
    ) -> Result<ReproductionStep, ReproductionError> {
        check_point(&hand_in_base, "the hand position")?;
        let error = self
            .last_target
            .map_or(0.0, |target| (hand_in_base - target).norm());
        if self.last_target.is_some() {
            let scale = match self.settings.time_scaling {
                TimeScaling::Demonstrated => 1.0,
                TimeScaling::Adaptive { tolerance_m } => (tolerance_m / error).min(1.0),
            };
            self.time_input = (self.time_input + self.pace * scale).min(self.last_time_input);
        }
        let target = self.task.target_at(self.time_input)?;

        let hysteresis = &self.settings.hysteresis;
        let (grip_target, command) = match (&mut self.grip_regression, self.settings.gripper) {
            (Some((gmr, prediction)), GripperControl::Time) => {
                gmr.predict_mean(&[self.time_input], prediction)?;
                let target = prediction.mean()[0];
                (target, hysteresis.next(grip, target))
            }
            (Some((gmr, prediction)), _) => {
                let relations: Vec<f64> = self.task.origins()[1..]
                    .iter()
                    .flat_map(|origin| {
                        let d = hand_in_base - origin;
                        [d.x, d.y, d.z]
                    })
                    .collect();
                gmr.predict_mean(&relations, prediction)?;
                let target = prediction.mean()[0];
                (target, hysteresis.next(grip, target))
            }
            (None, _) => {
                self.gripper
                    .command(hysteresis, grip, &hand_in_base, &self.frames_in_base)
            }
        };

        let caught_up = match self.settings.time_scaling {
            TimeScaling::Demonstrated => true,
            TimeScaling::Adaptive { tolerance_m } => error <= tolerance_m,
        };
        self.last_target = Some(target.position);
        Ok(ReproductionStep {
            time_input: self.time_input,
            target,
            grip_target,
            grip: command,
            finished: self.time_input >= self.last_time_input && caught_up,
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &ReproductionSettings {
        &self.settings
    }

    /// The task regression, for plotting each frame's prediction.
    pub fn task(&self) -> &TaskRegression {
        &self.task
    }
}

/// Runs a policy against an ideal follower (the hand reaches each target by the next step, the
/// gripper does as commanded) from `start`, until it finishes or `max_steps` pass.
pub fn reproduce_ideal(
    policy: &mut ReproductionPolicy,
    start: Point3<f64>,
    max_steps: usize,
) -> Result<Vec<ReproductionStep>, ReproductionError> {
    let mut hand = start;
    let mut grip = Grip::Open;
    let mut steps = Vec::new();
    for _ in 0..max_steps {
        let step = policy.step(hand, grip)?;
        hand = step.target.position;
        grip = step.grip;
        steps.push(step);
        if step.finished {
            break;
        }
    }
    Ok(steps)
}
