//! A seeded generator of demonstrations of any [`Task`] of one or two arms, for tests and benches:
//! for each of the task's gripper events in turn, the acting hand goes over the event's place (its
//! frame plus an offset), down onto it, waits while the gripper closes or opens, and goes up
//! again, in minimum-jerk segments. Demonstrations differ in speed, in a sideways bulge of the
//! transfers, in the frames' positions, and in sensor noise. The thesis's grab-and-place
//! ([`crate::SyntheticSettings`]) is one such set.
//!
//! With two arms the events come in a given order across arms, one phase each, while the other
//! arm holds still. An arm whose next event is at the frame of the one acting goes there first
//! (the right hand brings the object to the handover point before the left comes to take it), and
//! an arm that has just acted at a frame where another arm acts next stays there until it has
//! (the left hand keeps still, holding, while the right one opens).

use nalgebra::{Point3, Vector3};
use rand::Rng;

use super::region::Region;
use crate::demonstration::DemonstrationError;
use crate::task::Task;

/// How a synthetic set of a task's demonstrations is made.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntheticTask {
    /// The task.
    pub task: Task,
    /// Number of demonstrations.
    pub demonstrations: usize,
    /// Seed of every random draw.
    pub seed: u64,
    /// Samples per second.
    pub sample_rate_hz: f64,
    /// Each arm's hand start positions, in the task's order of arms.
    pub start_regions: Vec<Region>,
    /// Each task frame's positions, in the task's order.
    pub frame_regions: Vec<Region>,
    /// Per gripper event (every arm's, arm after arm), where the hand is relative to the event's
    /// frame, metres.
    pub event_offsets_m: Vec<Vector3<f64>>,
    /// Per gripper event (every arm's, arm after arm), seconds of the transfer to over its place.
    pub transfer_s: Vec<f64>,
    /// Per gripper event (every arm's, arm after arm), the hand's turn about the base's z axis
    /// from pointing down at its place, radians; the hand turns on the transfer there. Empty:
    /// every hand points straight down throughout. Written only for arms that record their
    /// orientation.
    pub event_yaws_rad: Vec<f64>,
    /// The order of the events across arms: for each in turn, the index of its arm. Empty for a
    /// task of one arm: its events in turn.
    pub order: Vec<usize>,
    /// Whether a hand rises again after its last event.
    pub rise_after_last: bool,
    /// Seconds a hand holds still on a place before its gripper acts (0: it acts on arrival).
    pub settle_s: f64,
    /// Height above an event's place where the descent starts, metres.
    pub approach_height_m: f64,
    /// Speed factors are drawn from this range; durations divide by them.
    pub speed_range: (f64, f64),
    /// Standard deviation of the sideways bulge of the transfers, metres.
    pub path_offset_m: f64,
    /// Standard deviation of the position noise per sample, metres.
    pub noise_m: f64,
}

/// Settings the generator cannot work with.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum SyntheticTaskError {
    /// The regions, offsets or durations do not match the task's arms, frames or events.
    #[error("{found} {what} for a task with {expected}")]
    Mismatch {
        /// Regions or offsets.
        what: &'static str,
        /// How many were given.
        found: usize,
        /// How many the task has.
        expected: usize,
    },
    /// The order does not list each arm's events once.
    #[error("the order of events must list every arm's events, each once")]
    Order,
    /// A spread is negative or not finite, or a rate not positive.
    #[error("synthetic setting `{0}` is out of range")]
    OutOfRange(&'static str),
    /// The samples broke a rule of demonstrations (a non-finite region corner).
    #[error(transparent)]
    Demonstration(#[from] DemonstrationError),
}

/// Height of each of the stack's objects (A, B and C), metres: 5 cm cubes.
const STACK_OBJECT_HEIGHT_M: f64 = 0.05;

/// The right arm's start positions over the table, metres.
fn right_start_region() -> Region {
    Region {
        min: Point3::new(0.57, -0.33, 0.22),
        max: Point3::new(0.63, -0.27, 0.28),
    }
}

/// A region of table positions at height `z`.
fn table_region(x: [f64; 2], y: [f64; 2], z: [f64; 2]) -> Region {
    Region {
        min: Point3::new(x[0], y[0], z[0]),
        max: Point3::new(x[1], y[1], z[1]),
    }
}

impl SyntheticTask {
    /// Stacking (`assets/tasks/stack.toml`: frames `a`, `b`, `c`): A, B and C stand apart in the
    /// right arm's reach; A is released one object height over B, C two over B (on A). Eight
    /// demonstrations at 50 Hz.
    pub fn stack(task: Task) -> Self {
        let table = [-0.05, -0.05];
        let up = |objects: f64| Vector3::new(0.0, 0.0, objects * STACK_OBJECT_HEIGHT_M);
        Self {
            task,
            demonstrations: 8,
            seed: 1,
            sample_rate_hz: 50.0,
            start_regions: vec![right_start_region()],
            frame_regions: vec![
                table_region([0.55, 0.65], [-0.35, -0.25], table),
                table_region([0.5, 0.6], [-0.7, -0.6], table),
                table_region([0.7, 0.8], [-0.3, -0.2], table),
            ],
            event_offsets_m: vec![up(0.0), up(1.0), up(0.0), up(2.0)],
            transfer_s: vec![3.0; 4],
            event_yaws_rad: Vec::new(),
            order: Vec::new(),
            rise_after_last: true,
            settle_s: 0.0,
            approach_height_m: 0.12,
            speed_range: (0.8, 1.0),
            path_offset_m: 0.03,
            noise_m: 0.001,
        }
    }

    /// The handover (`assets/tasks/handover.toml`: arms right then left, frames `p_o`, `p_h`,
    /// `p_f`): the right hand grasps the object on the table on its side, brings it to the
    /// handover point in front of the robot, the left hand closes beside it
    /// ([`Self::HANDOVER_LEFT_OFFSET_M`] to its left), the right opens, and the left releases it
    /// over the box on its side. Eight demonstrations at 50 Hz.
    pub fn handover(task: Task) -> Self {
        let beside = Vector3::new(0.0, Self::HANDOVER_LEFT_OFFSET_M, 0.0);
        Self {
            task,
            demonstrations: 8,
            seed: 1,
            sample_rate_hz: 50.0,
            start_regions: vec![
                right_start_region(),
                table_region([0.57, 0.63], [0.27, 0.33], [0.22, 0.28]),
            ],
            frame_regions: vec![
                table_region([0.6, 0.7], [-0.35, -0.2], [-0.05, -0.05]),
                table_region([0.65, 0.75], [-0.05, 0.05], [0.1, 0.2]),
                table_region([0.5, 0.6], [0.45, 0.6], [0.0, 0.0]),
            ],
            event_offsets_m: vec![Vector3::zeros(), Vector3::zeros(), beside, Vector3::zeros()],
            transfer_s: vec![3.0; 4],
            event_yaws_rad: Vec::new(),
            order: vec![0, 1, 0, 1],
            rise_after_last: true,
            // Each hand stays on a place for a while, as at the handover point both do.
            settle_s: 1.0,
            approach_height_m: 0.12,
            speed_range: (0.8, 1.0),
            path_offset_m: 0.03,
            noise_m: 0.001,
        }
    }

    /// Where the left hand takes the object at the handover, from the right hand (the handover
    /// point), metres: both hands' grasp points lie within the simulator's 2 cm of the object's
    /// centre.
    pub const HANDOVER_LEFT_OFFSET_M: f64 = 0.015;

    /// Each arm's start position and every frame's position drawn from the regions.
    pub fn random_setup(&self, rng: &mut impl Rng) -> (Vec<Point3<f64>>, Vec<Point3<f64>>) {
        let starts = self.start_regions.iter().map(|r| r.sample(rng)).collect();
        (
            starts,
            self.frame_regions.iter().map(|r| r.sample(rng)).collect(),
        )
    }

    /// The order of events across arms, checked.
    pub(super) fn event_order(&self) -> Result<Vec<usize>, SyntheticTaskError> {
        let arms = self.task.arms();
        if self.order.is_empty() && arms.len() == 1 {
            return Ok(vec![0; self.task.event_count()]);
        }
        let each_once = arms
            .iter()
            .enumerate()
            .all(|(a, arm)| self.order.iter().filter(|&&o| o == a).count() == arm.events.len());
        if each_once && self.order.len() == self.task.event_count() {
            Ok(self.order.clone())
        } else {
            Err(SyntheticTaskError::Order)
        }
    }

    pub(super) fn check(
        &self,
        starts: usize,
        frames: usize,
    ) -> Result<Vec<usize>, SyntheticTaskError> {
        let mismatch = |what, found, expected| {
            (found != expected).then_some(SyntheticTaskError::Mismatch {
                what,
                found,
                expected,
            })
        };
        let events = self.task.event_count();
        if let Some(e) = mismatch("frame positions", frames, self.task.frames().len())
            .or_else(|| mismatch("start positions", starts, self.task.arms().len()))
            .or_else(|| mismatch("event offsets", self.event_offsets_m.len(), events))
            .or_else(|| mismatch("transfer durations", self.transfer_s.len(), events))
            .or_else(|| {
                let yaws = self.event_yaws_rad.len();
                (yaws != 0)
                    .then(|| mismatch("event yaws", yaws, events))
                    .flatten()
            })
        {
            return Err(e);
        }
        let (lo, hi) = self.speed_range;
        let checks = [
            ("sample_rate_hz", self.sample_rate_hz > 0.0),
            ("speed_range", lo > 0.0 && hi >= lo && hi.is_finite()),
            ("path_offset_m", self.path_offset_m >= 0.0),
            ("noise_m", self.noise_m >= 0.0),
            ("approach_height_m", self.approach_height_m.is_finite()),
            (
                "settle_s",
                self.settle_s >= 0.0 && self.settle_s.is_finite(),
            ),
            (
                "transfer_s",
                self.transfer_s.iter().all(|s| *s > 0.0 && s.is_finite()),
            ),
            (
                "event_yaws_rad",
                self.event_yaws_rad.iter().all(|y| y.is_finite()),
            ),
        ];
        match checks.iter().find(|(_, ok)| !ok) {
            Some((name, _)) => Err(SyntheticTaskError::OutOfRange(name)),
            None => self.event_order(),
        }
    }
}
