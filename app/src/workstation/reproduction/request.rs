//! What a reproduction is asked to do: the model, its frames, the rate and the IK.

use std::sync::Arc;
use std::time::Duration;

use embody_lbd::{GripperControl, Model};
use embody_robot::ContinuityLimits;
use nalgebra::Point3;

use super::ReproductionResult;

/// Which inverse kinematics turns the hand targets into joints.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum IkChoice {
    /// Embody's own solver, in this process.
    #[default]
    Embody,
    /// The robot's IK service (Baxter's `IKService`, as the thesis did).
    Robot,
}

/// A reproduction to run: the model's task with its arm, its frames given here or found by the
/// robot.
#[derive(Clone, Debug)]
pub struct ReproduceRequest {
    /// The model.
    pub model: Arc<Model>,
    /// Grab-and-place's object (`p_o`); `None` takes the first object the robot detects.
    pub object: Option<Point3<f64>>,
    /// Grab-and-place's box (`p_f`); `None` takes the box the robot knows (the simulator's).
    pub goal: Option<Point3<f64>>,
    /// Positions of the task's frames by name; a frame not given here (nor as `object` or
    /// `goal`) is detected (in the detector's order) or taken from what the robot knows, as its
    /// source says.
    pub frames: Vec<(String, Point3<f64>)>,
    /// Policy steps per second. Default 10 (the thesis).
    pub rate_hz: f64,
    /// Adaptive time scaling (the time input advances only as fast as the hand converges).
    /// Default on.
    pub adaptive: bool,
    /// Which IK. Default Embody's.
    pub ik: IkChoice,
    /// Longest run. Default 120 s.
    pub timeout: Duration,
    /// What counts as a discontinuity in the robot's states (it stops the reproduction).
    /// Default [`ContinuityLimits::default`].
    pub continuity: ContinuityLimits,
    /// The time input (a step index of the aligned demonstrations) to start from. Default 0,
    /// the start; [`Self::resuming`] continues an interrupted reproduction.
    pub start_at: f64,
    /// What the gripper's target comes from. Default the hand's relations and the gripper's
    /// state ([`GripperControl::RelationsAndState`]).
    pub gripper: GripperControl,
}

impl ReproduceRequest {
    /// Defaults for `model`, object and box from the robot.
    pub fn new(model: Arc<Model>) -> Self {
        Self {
            model,
            object: None,
            goal: None,
            frames: Vec::new(),
            rate_hz: 10.0,
            adaptive: true,
            ik: IkChoice::Embody,
            timeout: Duration::from_secs(120),
            continuity: ContinuityLimits::default(),
            start_at: 0.0,
            gripper: GripperControl::default(),
        }
    }

    /// This request, continuing `interrupted` where it stopped: its frames, from the time input
    /// it had reached. The hand goes from wherever it is now to the demonstrations
    /// at that point, so ask for it only once the robot is as the reproduction left it (or as
    /// the operator wants it).
    pub fn resuming(self, interrupted: &ReproductionResult) -> Self {
        Self {
            frames: interrupted
                .frames
                .iter()
                .map(|f| (f.name.clone(), f.position_in_base))
                .collect(),
            start_at: interrupted.time_input,
            ..self
        }
    }
}

/// Clearing the table.
#[derive(Clone, Debug)]
pub struct ClearTableRequest {
    /// How each object is reproduced (its `object` is ignored: each comes from detection).
    pub reproduction: ReproduceRequest,
    /// Most objects to move.
    pub max_objects: usize,
}
