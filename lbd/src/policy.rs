//! Reproduction: from the robot's current state to the next command, by GMR and the optimal
//! controller, with the gripper driven by where the hand is rather than by time.
//!
//! Each step advances the time input (the demonstration's step index) and asks the mixture for
//! the hand as seen from every task frame at that time; the controller fuses those into one target.
//! Time advances per step, never by the wall clock, so a slow iteration slows the reproduction down
//! instead of skipping part of it. With adaptive time scaling it also advances only as fast as the
//! arm actually converges, so a slow arm never skips the grasp.

use std::ops::Range;

use nalgebra::{Matrix3, Point3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::controller::{ControllerError, FramePrediction, HandTarget, fuse_frames};
use crate::dataset::DatasetLayout;
use crate::gmm::Gmm;
use crate::gmr::{Gmr, GmrCovariance, GmrError, Prediction};
use crate::gripper::{EventOrder, Grip, GripperControl, GripperHysteresis, GripperPolicy};
use crate::model::Model;
use crate::orientation::OrientationForm;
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
    /// The number of arms' states given does not match the task's arms.
    #[error("{found} arms' states given, the task has {expected} arms")]
    Arms {
        /// States given.
        found: usize,
        /// Arms of the task.
        expected: usize,
    },
    /// A position or setting is NaN or infinite, or a rate is not positive.
    #[error("{what} is not a finite, valid value")]
    NotFinite {
        /// Which value.
        what: &'static str,
    },
}

/// The hand path of a model for given frame origins: the fused target of each arm at any time
/// input. One regression from time gives every arm's frames at once; each arm's target fuses its
/// own.
#[derive(Clone, Debug)]
pub struct TaskRegression {
    path: PathRegression,
    /// Origin of every arm's frames, arm after arm, each arm's hand path (zero) first.
    origins: Vec<Point3<f64>>,
    frames: Vec<FramePrediction>,
    /// Each arm's frames among `frames`.
    arms: Vec<Range<usize>>,
    /// Each arm's target from the last [`Self::targets_at`].
    targets: Vec<HandTarget>,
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
    /// each arm's hand path, arm after arm) at `origins` in the base frame (`[p_o, p_f]` for
    /// grab-and-place).
    pub fn new(
        gmm: &Gmm,
        layout: &DatasetLayout,
        origins: &[Point3<f64>],
        covariance: GmrCovariance,
    ) -> Result<Self, ReproductionError> {
        let outputs = layout.spatial_columns();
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
        let outputs = layout.spatial_columns();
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
        let arm_frames: Vec<usize> = (0..layout.arm_count())
            .map(|a| layout.arm_frames(a).len())
            .collect();
        let expected = arm_frames.iter().map(|n| n.saturating_sub(1)).sum();
        if origins.len() != expected {
            return Err(ReproductionError::Origins {
                found: origins.len(),
                expected,
            });
        }
        for o in origins {
            check_point(o, "a frame origin")?;
        }
        let mut given = origins.iter().copied();
        let mut all = Vec::with_capacity(expected + arm_frames.len());
        let mut arms = Vec::with_capacity(arm_frames.len());
        for &n in &arm_frames {
            let first = all.len();
            all.push(Point3::origin());
            all.extend(given.by_ref().take(n.saturating_sub(1)));
            arms.push(first..all.len());
        }
        let frames = all
            .iter()
            .map(|&origin| FramePrediction {
                origin,
                relative_mean: Vector3::zeros(),
                covariance: Matrix3::identity(),
            })
            .collect();
        let resting = HandTarget {
            position: Point3::origin(),
            covariance: Matrix3::identity(),
        };
        Ok(Self {
            path,
            origins: all,
            frames,
            targets: vec![resting; arms.len()],
            arms,
        })
    }

    /// The first arm's fused hand target at time input `time` (a step index of the aligned
    /// demonstrations).
    pub fn target_at(&mut self, time: f64) -> Result<HandTarget, ReproductionError> {
        Ok(self.targets_at(time)?[0])
    }

    /// Every arm's fused hand target at time input `time`, in the task's order of arms.
    pub fn targets_at(&mut self, time: f64) -> Result<&[HandTarget], ReproductionError> {
        let Self {
            path,
            frames,
            arms,
            targets,
            ..
        } = self;
        let (mean, covariance) = path.predict(time)?;
        for (f, frame) in frames.iter_mut().enumerate() {
            let r = 3 * f;
            frame.relative_mean = Vector3::new(mean[r], mean[r + 1], mean[r + 2]);
            frame.covariance = covariance.fixed_view::<3, 3>(r, r).into_owned();
        }
        for (target, range) in targets.iter_mut().zip(arms.iter()) {
            *target = fuse_frames(&frames[range.clone()])?;
        }
        Ok(targets)
    }

    /// Each frame's own prediction of the hand (`x̂_i + p_i`) from the last [`Self::target_at`],
    /// every arm's, arm after arm.
    pub fn frame_predictions(&self) -> impl Iterator<Item = Point3<f64>> + '_ {
        self.frames.iter().map(|f| f.origin + f.relative_mean)
    }

    /// The frame origins, every arm's, arm after arm, each arm's hand path (zero) first.
    pub fn origins(&self) -> &[Point3<f64>] {
        &self.origins
    }

    /// Arm `arm`'s frame origins, its hand path (zero) first.
    ///
    /// # Panics
    /// If the task has no arm `arm`.
    pub fn arm_origins(&self, arm: usize) -> &[Point3<f64>] {
        &self.origins[self.arms[arm].clone()]
    }

    /// Number of arms.
    pub fn arm_count(&self) -> usize {
        self.arms.len()
    }
}

/// One step's command and what produced it, for a task of one arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReproductionStep {
    /// The time input the target was regressed at (a step index of the aligned demonstrations).
    pub time_input: f64,
    /// The hand target.
    pub target: HandTarget,
    /// The hand orientation regressed at the time input, when the task records one.
    pub orientation: Option<UnitQuaternion<f64>>,
    /// The gripper policy's target in [0, 1] at the current hand position and gripper state.
    pub grip_target: f64,
    /// The gripper command.
    pub grip: Grip,
    /// True once the time input has reached the end of the demonstrations (and, with adaptive
    /// scaling, the hand has caught up).
    pub finished: bool,
}

/// An arm's state as a step reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandState {
    /// The hand's position in the base frame.
    pub hand_in_base: Point3<f64>,
    /// The gripper's state.
    pub grip: Grip,
}

/// One arm's command of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmStep {
    /// The hand target.
    pub target: HandTarget,
    /// The hand orientation regressed at the time input, when the task records one.
    pub orientation: Option<UnitQuaternion<f64>>,
    /// The gripper policy's target in [0, 1] at the arm's hand position and gripper state.
    pub grip_target: f64,
    /// The gripper command.
    pub grip: Grip,
}

impl ArmStep {
    /// This arm's command as the step of a task of one arm.
    pub fn in_step(&self, time_input: f64, finished: bool) -> ReproductionStep {
        ReproductionStep {
            time_input,
            target: self.target,
            orientation: self.orientation,
            grip_target: self.grip_target,
            grip: self.grip,
            finished,
        }
    }
}

/// One step's commands for every arm of the task, and what produced them.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskStep {
    /// The time input the targets were regressed at, one for all arms.
    pub time_input: f64,
    /// Each arm's command, in the task's order of arms.
    pub arms: Vec<ArmStep>,
    /// True once the time input has reached the end of the demonstrations (and, with adaptive
    /// scaling, every hand has caught up).
    pub finished: bool,
}

/// What one arm's gripper follows.
#[derive(Clone, Debug)]
struct ArmGripper {
    policy: GripperPolicy,
    /// The regression of the arm's gripper dimension for [`GripperControl::Time`] and
    /// [`GripperControl::Relations`], with its buffers.
    regression: Option<(Gmr, Prediction)>,
}

/// The regression of one arm's hand orientation on time, with its buffers.
#[derive(Clone, Debug)]
struct ArmOrientation {
    form: OrientationForm,
    gmr: Gmr,
    prediction: Prediction,
}

impl ArmOrientation {
    /// The orientation at time input `time`: the regression's mean, normalised as a quaternion
    /// or taken as a rotation vector. The mean of rotations near each other is near each of
    /// them; components that disagree by a half turn would average to nothing, and a mean too
    /// short to normalise is an error rather than an arbitrary rotation.
    fn at(&mut self, time: f64) -> Result<UnitQuaternion<f64>, ReproductionError> {
        self.gmr.predict_mean(&[time], &mut self.prediction)?;
        self.form
            .rotation(self.prediction.mean().as_slice())
            .ok_or(ReproductionError::NotFinite {
                what: "the regressed orientation",
            })
    }
}

/// The reproduction policy: call [`Self::step`] (one arm) or [`Self::step_arms`] (any) at
/// `rate_hz` with the robot's current state.
///
/// Both arms of a two-arm task follow one time input, which advances, with adaptive scaling, as
/// fast as the arm further from its last target allows: the arms stay in the phase the
/// demonstrations had them in together. Each arm's gripper follows its own events, and with
/// [`GripperControl::RelationsAndState`] waits for the other arm's events that came before
/// ([`EventOrder`]).
#[derive(Clone, Debug)]
pub struct ReproductionPolicy {
    task: TaskRegression,
    /// Every task frame's position, in the task's order.
    frames_in_base: Vec<Point3<f64>>,
    grippers: Vec<ArmGripper>,
    /// Each arm's orientation regression, for the arms that record one.
    orientations: Vec<Option<ArmOrientation>>,
    order: EventOrder,
    settings: ReproductionSettings,
    time_input: f64,
    last_time_input: f64,
    /// Time-input steps per command at the demonstrated pace.
    pace: f64,
    /// Each arm's last target; empty before the first step.
    last_targets: Vec<Point3<f64>>,
    /// Each arm's events passed, and the step's commands: buffers kept between steps.
    passed: Vec<usize>,
    commands: Vec<ArmStep>,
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
        let arms = model.task.arms().len();
        let relation_origins: Vec<Point3<f64>> = (0..arms)
            .flat_map(|a| model.task.relation_frames(a))
            .map(|f| origins[f])
            .collect();
        let task = TaskRegression::of_model(model, &relation_origins, settings.covariance)?;
        // Each gripper regressed on time, or on its hand seen from each of its relation frames
        // (the arm's frames after its hand path).
        let layout = &model.layout;
        let grippers = (0..arms)
            .map(|a| {
                let frames = layout.arm_frames(a);
                let inputs = match settings.gripper {
                    GripperControl::Time => Some(vec![layout.time]),
                    GripperControl::Relations => Some(
                        frames[1..]
                            .iter()
                            .flat_map(|f| [f.column, f.column + 1, f.column + 2])
                            .collect(),
                    ),
                    GripperControl::RelationsAndState => None,
                };
                let regression = inputs
                    .map(|inputs| {
                        let outputs = [layout.arm_grip(a)];
                        Gmr::new(&model.gmm, &inputs, &outputs, settings.covariance).map(|gmr| {
                            let prediction = gmr.prediction();
                            (gmr, prediction)
                        })
                    })
                    .transpose()?;
                Ok(ArmGripper {
                    policy: model.arm_gripper_policy(a),
                    regression,
                })
            })
            .collect::<Result<Vec<_>, ReproductionError>>()?;
        let orientations = (0..arms)
            .map(|a| {
                layout
                    .arm_orientation(a)
                    .map(|o| {
                        let outputs: Vec<usize> = (o.column..o.column + o.form.width()).collect();
                        let gmr =
                            Gmr::new(&model.gmm, &[layout.time], &outputs, settings.covariance)?;
                        Ok(ArmOrientation {
                            form: o.form,
                            prediction: gmr.prediction(),
                            gmr,
                        })
                    })
                    .transpose()
            })
            .collect::<Result<Vec<_>, ReproductionError>>()?;
        Ok(Self {
            task,
            frames_in_base: origins.to_vec(),
            grippers,
            orientations,
            order: EventOrder::new(&model.event_order, arms),
            settings,
            time_input: 0.0,
            last_time_input: (model.aligned_length - 1) as f64,
            pace: 1.0 / (settings.rate_hz * model.sample_period_s),
            last_targets: Vec::with_capacity(arms),
            passed: vec![0; arms],
            commands: Vec::with_capacity(arms),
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
        self.last_targets.clear();
        for gripper in &mut self.grippers {
            gripper.policy.restart();
        }
        Ok(())
    }

    /// The time input the last step reached.
    pub fn time_input(&self) -> f64 {
        self.time_input
    }

    /// Number of arms the policy commands.
    pub fn arm_count(&self) -> usize {
        self.grippers.len()
    }

    /// The next command of a task of one arm, given the hand's current position and the
    /// gripper's current state; for a task of two arms, [`Self::step_arms`].
    pub fn step(
        &mut self,
        hand_in_base: Point3<f64>,
        grip: Grip,
    ) -> Result<ReproductionStep, ReproductionError> {
        let (time_input, finished) = self.advance(&[HandState { hand_in_base, grip }])?;
        Ok(self.commands[0].in_step(time_input, finished))
    }

    /// The next commands, given every arm's current state in the task's order of arms.
    pub fn step_arms(&mut self, arms: &[HandState]) -> Result<TaskStep, ReproductionError> {
        let (time_input, finished) = self.advance(arms)?;
        Ok(TaskStep {
            time_input,
            arms: self.commands.clone(),
            finished,
        })
    }

    /// Advances the time input and fills `commands`; the time input and whether it is finished.
    fn advance(&mut self, arms: &[HandState]) -> Result<(f64, bool), ReproductionError> {
        if arms.len() != self.grippers.len() {
            return Err(ReproductionError::Arms {
                found: arms.len(),
                expected: self.grippers.len(),
            });
        }
        for arm in arms {
            check_point(&arm.hand_in_base, "the hand position")?;
        }
        // The arm furthest behind its last target sets the pace.
        let error = arms
            .iter()
            .zip(&self.last_targets)
            .map(|(arm, target)| (arm.hand_in_base - target).norm())
            .fold(0.0, f64::max);
        if !self.last_targets.is_empty() {
            let scale = match self.settings.time_scaling {
                TimeScaling::Demonstrated => 1.0,
                TimeScaling::Adaptive { tolerance_m } => (tolerance_m / error).min(1.0),
            };
            self.time_input = (self.time_input + self.pace * scale).min(self.last_time_input);
        }
        let targets = self.task.targets_at(self.time_input)?;
        self.commands.clear();
        self.commands
            .extend(targets.iter().zip(arms).map(|(&target, arm)| ArmStep {
                target,
                orientation: None,
                grip_target: arm.grip.as_value(),
                grip: arm.grip,
            }));
        for (command, orientation) in self.commands.iter_mut().zip(&mut self.orientations) {
            if let Some(orientation) = orientation {
                command.orientation = Some(orientation.at(self.time_input)?);
            }
        }

        let hysteresis = &self.settings.hysteresis;
        for (passed, (gripper, arm)) in self
            .passed
            .iter_mut()
            .zip(self.grippers.iter_mut().zip(arms))
        {
            *passed = gripper.policy.passed(arm.grip);
        }
        for (a, (gripper, arm)) in self.grippers.iter_mut().zip(arms).enumerate() {
            let (hand_in_base, grip) = (arm.hand_in_base, arm.grip);
            let (grip_target, command) = match (&mut gripper.regression, self.settings.gripper) {
                (Some((gmr, prediction)), GripperControl::Time) => {
                    gmr.predict_mean(&[self.time_input], prediction)?;
                    let target = prediction.mean()[0];
                    (target, hysteresis.next(grip, target))
                }
                (Some((gmr, prediction)), _) => {
                    let relations: Vec<f64> = self.task.arm_origins(a)[1..]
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
                (None, _) if !self.order.allows(a, self.passed[a], &self.passed) => {
                    (grip.as_value(), grip)
                }
                (None, _) => {
                    gripper
                        .policy
                        .command(hysteresis, grip, &hand_in_base, &self.frames_in_base)
                }
            };
            self.commands[a].grip_target = grip_target;
            self.commands[a].grip = command;
        }

        let caught_up = match self.settings.time_scaling {
            TimeScaling::Demonstrated => true,
            TimeScaling::Adaptive { tolerance_m } => error <= tolerance_m,
        };
        self.last_targets.clear();
        self.last_targets
            .extend(self.commands.iter().map(|c| c.target.position));
        Ok((
            self.time_input,
            self.time_input >= self.last_time_input && caught_up,
        ))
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

/// [`reproduce_ideal`] for any number of arms: every hand starts at its entry of `starts` (in
/// the task's order of arms), reaches each target by the next step, and its gripper does as
/// commanded.
pub fn reproduce_ideal_arms(
    policy: &mut ReproductionPolicy,
    starts: &[Point3<f64>],
    max_steps: usize,
) -> Result<Vec<TaskStep>, ReproductionError> {
    let mut arms: Vec<HandState> = starts
        .iter()
        .map(|&hand_in_base| HandState {
            hand_in_base,
            grip: Grip::Open,
        })
        .collect();
    let mut steps = Vec::new();
    for _ in 0..max_steps {
        let step = policy.step_arms(&arms)?;
        for (arm, command) in arms.iter_mut().zip(&step.arms) {
            arm.hand_in_base = command.target.position;
            arm.grip = command.grip;
        }
        let finished = step.finished;
        steps.push(step);
        if finished {
            break;
        }
    }
    Ok(steps)
}
