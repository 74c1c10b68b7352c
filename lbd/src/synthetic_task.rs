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

use nalgebra::{DMatrix, Point3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::demonstration::{Demonstration, DemonstrationError};
use crate::orientation::grasp_reference;
use crate::synthetic::{Region, minimum_jerk};
use crate::task::Task;

/// Seconds of the descent from over a place onto it.
const DESCENT_S: f64 = 1.5;
/// Seconds the hand waits at a place while its gripper closes or opens.
const ACTION_S: f64 = 1.0;
/// Seconds of the rise back over the place.
const RISE_S: f64 = 1.5;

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

    /// The whole set, named `1`, `2`, ….
    pub fn generate(&self) -> Result<Vec<Demonstration>, SyntheticTaskError> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        (1..=self.demonstrations)
            .map(|n| {
                let (starts, frames) = self.random_setup(&mut rng);
                self.demonstration(&n.to_string(), &starts, &frames, &mut rng)
            })
            .collect()
    }

    /// The order of events across arms, checked.
    fn event_order(&self) -> Result<Vec<usize>, SyntheticTaskError> {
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

    fn check(&self, starts: usize, frames: usize) -> Result<Vec<usize>, SyntheticTaskError> {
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

    /// One demonstration with each hand starting at its entry of `starts` and the frames at
    /// `frames` (in the task's order), with speed, bulge and noise drawn from `rng`.
    pub fn demonstration(
        &self,
        name: &str,
        starts: &[Point3<f64>],
        frames: &[Point3<f64>],
        rng: &mut impl Rng,
    ) -> Result<Demonstration, SyntheticTaskError> {
        let order = self.check(starts.len(), frames.len())?;
        let (lo, hi) = self.speed_range;
        let speed = if hi > lo {
            rng.random_range(lo..hi)
        } else {
            lo
        };
        let dt = 1.0 / self.sample_rate_hz;
        let plans = Planner::new(self, starts, frames, speed, dt).plan(&order);
        let spread =
            |name, sd| Normal::new(0.0, sd).map_err(|_| SyntheticTaskError::OutOfRange(name));
        let offset = spread("path_offset_m", self.path_offset_m)?;
        let noise = spread("noise_m", self.noise_m)?;
        // Each arm's samples in its columns' order (position, orientation, gripper), arm after
        // arm: one arm's draws are those of the one-arm generator.
        let mut arm_rows: Vec<Vec<Vec<f64>>> = Vec::with_capacity(plans.len());
        for (a, (plan, &start)) in plans.iter().zip(starts).enumerate() {
            let form = self.task.arms()[a].orientation();
            let mut rows = Vec::new();
            let mut from = start;
            let mut from_yaw = 0.0;
            for segment in plan {
                let bulge = if segment.bulges {
                    Vector3::new(
                        offset.sample(rng),
                        offset.sample(rng),
                        offset.sample(rng).abs(),
                    )
                } else {
                    Vector3::zeros()
                };
                for k in 0..segment.samples {
                    let s = k as f64 / segment.samples as f64;
                    let hand = from
                        + (segment.to - from) * minimum_jerk(s)
                        + bulge * (std::f64::consts::PI * s).sin()
                        + Vector3::from_fn(|_, _| noise.sample(rng));
                    let mut row = vec![hand.x, hand.y, hand.z];
                    if let Some(form) = form {
                        let yaw = from_yaw + (segment.yaw - from_yaw) * minimum_jerk(s);
                        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
                        row.extend(form.values(&(turn * grasp_reference())));
                    }
                    row.push(segment.grip);
                    rows.push(row);
                }
                from = segment.to;
                from_yaw = segment.yaw;
            }
            arm_rows.push(rows);
        }
        // The planner ends every arm's plan at the same sample.
        let samples = arm_rows.iter().map(Vec::len).min().unwrap_or(0);
        let columns = self.task.columns();
        let frame_values: Vec<f64> = frames.iter().flat_map(|f| [f.x, f.y, f.z]).collect();
        let values = DMatrix::from_row_iterator(
            samples,
            columns.len(),
            (0..samples).flat_map(|r| {
                arm_rows
                    .iter()
                    .flat_map(move |rows| rows[r].iter().copied())
                    .chain(frame_values.iter().copied())
            }),
        );
        let time = (0..samples).map(|i| i as f64 * dt).collect();
        Ok(Demonstration::of_task(
            &self.task, name, columns, time, values,
        )?)
    }
}

/// One minimum-jerk segment of an arm's nominal motion.
#[derive(Clone, Copy, Debug)]
struct Segment {
    to: Point3<f64>,
    /// The hand's turn from pointing down at its end, radians.
    yaw: f64,
    samples: usize,
    grip: f64,
    /// Whether it bulges sideways (the transfers do).
    bulges: bool,
}

/// An arm while its motion is planned.
struct ArmPlan {
    segments: Vec<Segment>,
    at: Point3<f64>,
    /// The hand's turn from pointing down where it is, radians.
    yaw: f64,
    grip: f64,
    /// Samples planned so far.
    clock: usize,
    /// Its next event (an index among its own).
    next: usize,
    /// At the place of its next event.
    arrived: bool,
    /// Waits there, after acting, until the event of this index in the order is done.
    rise_after: Option<usize>,
}

/// Plans every arm's segments for one demonstration, in samples.
struct Planner<'a> {
    settings: &'a SyntheticTask,
    /// Per event (arm after arm): its frame and its place.
    events: Vec<(usize, Point3<f64>)>,
    /// Index of each arm's first event among `events`.
    first_event: Vec<usize>,
    /// The demonstration's speed factor: durations divide by it.
    speed: f64,
    /// Seconds per sample.
    dt: f64,
    arms: Vec<ArmPlan>,
}

impl<'a> Planner<'a> {
    fn new(
        settings: &'a SyntheticTask,
        starts: &[Point3<f64>],
        frames: &[Point3<f64>],
        speed: f64,
        dt: f64,
    ) -> Self {
        let task = &settings.task;
        let mut events = Vec::with_capacity(task.event_count());
        let mut first_event = Vec::with_capacity(task.arms().len());
        for a in 0..task.arms().len() {
            first_event.push(events.len());
            for frame in task.event_frames(a) {
                let offset = settings.event_offsets_m[events.len()];
                events.push((frame, frames[frame] + offset));
            }
        }
        let arms = starts
            .iter()
            .map(|&at| ArmPlan {
                segments: Vec::new(),
                at,
                yaw: 0.0,
                grip: 0.0,
                clock: 0,
                next: 0,
                arrived: false,
                rise_after: None,
            })
            .collect();
        Self {
            settings,
            events,
            first_event,
            speed,
            dt,
            arms,
        }
    }

    /// Index among `events` of arm `a`'s next event, if it has one.
    fn next_event(&self, a: usize) -> Option<usize> {
        let arm = &self.arms[a];
        let count = self.settings.task.arms()[a].events.len();
        (arm.next < count).then(|| self.first_event[a] + arm.next)
    }

    fn push(&mut self, a: usize, to: Point3<f64>, seconds: f64, grip: f64, bulges: bool) {
        let samples = ((seconds / self.speed) / self.dt).round().max(1.0) as usize;
        let arm = &mut self.arms[a];
        arm.segments.push(Segment {
            to,
            yaw: arm.yaw,
            samples,
            grip,
            bulges,
        });
        arm.clock += samples;
        arm.at = to;
        arm.grip = grip;
    }

    fn rise(&mut self, a: usize) {
        let over = self.arms[a].at + Vector3::z() * self.settings.approach_height_m;
        let grip = self.arms[a].grip;
        self.push(a, over, RISE_S, grip, false);
    }

    /// Arm `a` goes over the place of its next event and down onto it.
    fn approach(&mut self, a: usize) {
        let Some(e) = self.next_event(a) else {
            return;
        };
        if self.arms[a].rise_after.take().is_some() {
            self.rise(a);
        }
        let place = self.events[e].1;
        let up = Vector3::z() * self.settings.approach_height_m;
        let grip = self.arms[a].grip;
        self.arms[a].yaw = self.settings.event_yaws_rad.get(e).copied().unwrap_or(0.0);
        self.push(a, place + up, self.settings.transfer_s[e], grip, true);
        self.push(a, place, DESCENT_S, grip, false);
        if self.settings.settle_s > 0.0 {
            self.push(a, place, self.settings.settle_s, grip, false);
        }
        self.arms[a].arrived = true;
    }

    /// Every arm holds still until the one furthest on.
    fn sync(&mut self) {
        let now = self.arms.iter().map(|a| a.clock).max().unwrap_or(0);
        for arm in &mut self.arms {
            if arm.clock < now {
                arm.segments.push(Segment {
                    to: arm.at,
                    yaw: arm.yaw,
                    samples: now - arm.clock,
                    grip: arm.grip,
                    bulges: false,
                });
                arm.clock = now;
            }
        }
    }

    /// Every arm's segments for the events in `order` (for each, its arm).
    fn plan(mut self, order: &[usize]) -> Vec<Vec<Segment>> {
        let task = &self.settings.task;
        for (g, &a) in order.iter().enumerate() {
            let Some(e) = self.next_event(a) else {
                continue;
            };
            let frame = self.events[e].0;
            self.sync();
            // Arms whose next event is at the same frame go there first.
            for b in (0..self.arms.len()).filter(|&b| b != a) {
                let there = self
                    .next_event(b)
                    .is_some_and(|eb| self.events[eb].0 == frame);
                if there && !self.arms[b].arrived {
                    self.approach(b);
                    self.sync();
                }
            }
            if !self.arms[a].arrived {
                self.approach(a);
            }
            self.sync();
            let own = e - self.first_event[a];
            let result = task.arms()[a].events[own].grip.result().as_value();
            let place = self.arms[a].at;
            self.push(a, place, ACTION_S, result, false);
            self.arms[a].arrived = false;
            self.arms[a].next += 1;
            // An arm waiting on this event holds still until it is done, then rises.
            let waiting: Vec<usize> = (0..self.arms.len())
                .filter(|&b| self.arms[b].rise_after == Some(g))
                .collect();
            if !waiting.is_empty() {
                self.sync();
            }
            for b in waiting {
                self.arms[b].rise_after = None;
                self.rise(b);
            }
            let handed_on = order.get(g + 1).is_some_and(|&b| {
                b != a
                    && self
                        .next_event(b)
                        .is_some_and(|eb| self.events[eb].0 == frame)
            });
            if handed_on {
                self.arms[a].rise_after = Some(g + 1);
            } else if self.next_event(a).is_some() || self.settings.rise_after_last {
                self.rise(a);
            }
        }
        for a in 0..self.arms.len() {
            if self.arms[a].rise_after.take().is_some() {
                self.rise(a);
            }
        }
        self.sync();
        self.arms.into_iter().map(|a| a.segments).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gripper::Grip;

    fn handover() -> SyntheticTask {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/handover.toml");
        SyntheticTask {
            demonstrations: 2,
            sample_rate_hz: 20.0,
            ..SyntheticTask::handover(Task::read(&path).unwrap())
        }
    }

    /// The samples where arm `a`'s gripper changes, and to what.
    fn changes(demo: &Demonstration, a: usize) -> Vec<(usize, Grip)> {
        (1..demo.len())
            .filter(|&i| demo.arm_grip(a, i) != demo.arm_grip(a, i - 1))
            .map(|i| (i, Grip::from_value(demo.arm_grip(a, i))))
            .collect()
    }

    #[test]
    fn the_left_hand_takes_the_object_before_the_right_lets_go() {
        let synthetic = handover();
        for demo in synthetic.generate().unwrap() {
            let (right, left) = (changes(&demo, 0), changes(&demo, 1));
            assert_eq!(
                right.iter().map(|c| c.1).collect::<Vec<_>>(),
                [Grip::Closed, Grip::Open]
            );
            assert_eq!(
                left.iter().map(|c| c.1).collect::<Vec<_>>(),
                [Grip::Closed, Grip::Open]
            );
            // Right grasps, left grasps, right releases, left releases.
            assert!(right[0].0 < left[0].0 && left[0].0 < right[1].0 && right[1].0 < left[1].0);
            let (object, handover, goal) = (
                demo.frame_in_base(0),
                demo.frame_in_base(1),
                demo.frame_in_base(2),
            );
            let near = |p: Point3<f64>, q: Point3<f64>| (p - q).norm() < 0.01;
            assert!(near(demo.arm_hand_in_base(0, right[0].0), object));
            // Both hands at the handover point from the left's grasp to the right's release.
            for i in left[0].0..right[1].0 {
                assert!(near(demo.arm_hand_in_base(0, i), handover), "sample {i}");
                let beside = handover + Vector3::y() * SyntheticTask::HANDOVER_LEFT_OFFSET_M;
                assert!(near(demo.arm_hand_in_base(1, i), beside), "sample {i}");
            }
            // The right is already there when the left comes down to it.
            let arrived = (0..left[0].0)
                .rev()
                .find(|&i| !near(demo.arm_hand_in_base(0, i), handover))
                .unwrap();
            let left_away = (0..left[0].0)
                .rev()
                .find(|&i| (demo.arm_hand_in_base(1, i) - handover).norm() > 0.1)
                .unwrap();
            assert!(arrived < left_away, "{arrived} {left_away}");
            assert!(near(demo.arm_hand_in_base(1, left[1].0), goal));
        }
    }

    #[test]
    fn an_order_that_misses_an_event_is_refused() {
        let mut synthetic = handover();
        synthetic.order = vec![0, 1, 0];
        assert_eq!(synthetic.generate(), Err(SyntheticTaskError::Order));
        synthetic.order = vec![0, 1, 0, 1];
        synthetic.start_regions.pop();
        assert!(matches!(
            synthetic.generate(),
            Err(SyntheticTaskError::Mismatch {
                what: "start positions",
                ..
            })
        ));
    }
}
