//! What a reproduction did: how it ended, its frames and paths, and what became of the task.

use embody_robot::{Discontinuity, RecordedFrame, Side};
use nalgebra::Point3;

use super::super::objects_outcome::TaskOutcome;
use super::super::status::StepTiming;

/// How a reproduction's sequence ended.
///
/// A discontinuity in the robot's states ends it as [`Ending::Interrupted`] with the arm
/// holding; it continues only when asked, by a new request made with
/// [`ReproduceRequest::resuming`]. An ending rather than a paused activity: while the operator
/// looks at the robot (calibrates the gripper, puts the object back, teleoperates) the control
/// thread is free, and a resume is an ordinary request that can be refused like any other.
#[derive(Clone, Debug, PartialEq)]
pub enum Ending {
    /// The policy reached the end of the demonstrations.
    Finished,
    /// Stopped by the operator.
    Stopped,
    /// Ran past the timeout.
    TimedOut,
    /// The robot's states broke off (it was gone, its joints jumped, its gripper lost its
    /// calibration): the arm holds.
    Interrupted(Discontinuity),
    /// The safety filter held this arm for [`HELD_LIMIT_SECS`]: every posture on its way to the
    /// IK's put the hand outside the workspace box (the IK found another branch of the arm). It
    /// would not get there by waiting; the arms hold.
    HeldOutside(Side),
}

/// How long the safety filter may hold an arm short of the workspace's edge before the
/// reproduction ends: a passing clamp lasts a step or two, an arm whose way out leaves the box
/// stays held.
pub const HELD_LIMIT_SECS: f64 = 2.0;

impl std::fmt::Display for Ending {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Finished => f.write_str("finished"),
            Self::Stopped => f.write_str("stopped by the operator"),
            Self::TimedOut => f.write_str("timed out"),
            Self::Interrupted(cause) => write!(f, "interrupted: {cause}; the arm holds"),
            Self::HeldOutside(side) => write!(
                f,
                "ended: the {} arm's way to its target leaves the workspace box (held \
                 {HELD_LIMIT_SECS} s by the safety filter); the arms hold",
                side.name()
            ),
        }
    }
}

/// A finished reproduction.
#[derive(Clone, Debug, PartialEq)]
pub struct ReproductionResult {
    /// How the sequence ended.
    pub ending: Ending,
    /// The task's frames used, in the task's order.
    pub frames: Vec<RecordedFrame>,
    /// The frame of the task's first gripper event (grab-and-place's object).
    pub object: Point3<f64>,
    /// The frame of its last (grab-and-place's box).
    pub goal: Point3<f64>,
    /// Steps run.
    pub steps: usize,
    /// Each arm the task uses, in the task's order of arms.
    pub arms: Vec<ArmPath>,
    /// What happened to the task.
    pub task: TaskOutcome,
    /// The time input reached (a step index of the aligned demonstrations): where
    /// [`ReproduceRequest::resuming`] continues.
    pub time_input: f64,
    /// Per step: where its computation's wall time went.
    pub timings: Vec<StepTiming>,
}

/// One arm's path in a reproduction.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmPath {
    /// Which arm.
    pub side: Side,
    /// Per step: the hand target and the hand, base frame (for plots).
    pub trace: Vec<(Point3<f64>, Point3<f64>)>,
    /// Where the hand ended, base frame.
    pub hand: Option<Point3<f64>>,
}

impl ReproductionResult {
    /// Whether the task succeeded: the sequence finished and every object the task moves ended
    /// where it goes, grasped once and released once, never dropped ([`TaskOutcome::succeeded`]).
    pub fn succeeded(&self) -> bool {
        self.ending == Ending::Finished && self.task.succeeded()
    }

    /// Any hand's closest approach to `spot` over the steps, metres (infinite with no step).
    pub fn closest_approach_m(&self, spot: Point3<f64>) -> f64 {
        self.arms
            .iter()
            .flat_map(|arm| &arm.trace)
            .map(|(_, hand)| (hand - spot).norm())
            .fold(f64::INFINITY, f64::min)
    }

    /// Why it did not succeed, for the operator; `None` when it did.
    pub fn failure(&self) -> Option<String> {
        if self.ending != Ending::Finished {
            return Some(format!("the reproduction {}", self.ending));
        }
        self.task.failure()
    }
}

/// A finished clearing of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearTableResult {
    /// Each object's reproduction, in order.
    pub objects: Vec<ReproductionResult>,
    /// The table was clear at the end: no object left to detect, and none still held.
    pub clear: bool,
}
