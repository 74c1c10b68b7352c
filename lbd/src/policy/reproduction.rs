//! The reproduction policy: from the robot's current state to the next command.

use nalgebra::{Point3, UnitQuaternion};

use super::error::{ReproductionError, check_point};
use super::regression::TaskRegression;
use super::settings::{ReproductionSettings, TimeScaling};
use super::step::{ArmStep, HandState, ReproductionStep, TaskStep};
use crate::gmr::{Gmr, Prediction};
use crate::gripper::{EventOrder, Grip, GripperControl, GripperPolicy};
use crate::model::Model;
use crate::orientation::OrientationForm;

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

    /// Where arm `arm` was sent for the last step's target, where the robot moved it (kept it
    /// inside its workspace, or held it where it last reached one when the target is out of
    /// its reach): the pace follows the hand's lag behind what it was sent, or the time input
    /// would stop for a target the arm is never sent.
    pub fn sent_target(&mut self, arm: usize, position: Point3<f64>) {
        if let Some(target) = self.last_targets.get_mut(arm) {
            *target = position;
        }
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
                // Slowing in proportion (tolerance / lag) let the target run ever further ahead
                // of a slow arm, whose hand cut the corner into the object's side; stopping
                // at twice the tolerance keeps it within reach of where the hand is.
                TimeScaling::Adaptive { tolerance_m } => {
                    (2.0 - error / tolerance_m).clamp(0.0, 1.0)
                }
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
