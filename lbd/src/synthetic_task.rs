//! A seeded generator of demonstrations of any one-arm [`Task`], for tests and benches: for each
//! of the task's gripper events in turn, the hand goes over the event's place (its frame plus an
//! offset), down onto it, waits while the gripper closes or opens, and goes up again, in
//! minimum-jerk segments. Demonstrations differ in speed, in a sideways bulge of the transfers,
//! in the frames' positions, and in sensor noise.

use nalgebra::{DMatrix, Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::demonstration::{Demonstration, DemonstrationError};
use crate::gripper::Grip;
use crate::synthetic::{Region, minimum_jerk};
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
    /// Hand start positions.
    pub start_region: Region,
    /// Each task frame's positions, in the task's order.
    pub frame_regions: Vec<Region>,
    /// Per gripper event, where the hand is relative to the event's frame, metres.
    pub event_offsets_m: Vec<Vector3<f64>>,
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
    /// The regions or offsets do not match the task's frames or events.
    #[error("{found} {what} for a task with {expected}")]
    Mismatch {
        /// Regions or offsets.
        what: &'static str,
        /// How many were given.
        found: usize,
        /// How many the task has.
        expected: usize,
    },
    /// A spread is negative or not finite, or a rate not positive.
    #[error("synthetic setting `{0}` is out of range")]
    OutOfRange(&'static str),
    /// The samples broke a rule of demonstrations (a non-finite region corner).
    #[error(transparent)]
    Demonstration(#[from] DemonstrationError),
}

/// Height of each of the stack's objects (A, B and C), metres: 5 cm cubes.
const STACK_OBJECT_HEIGHT_M: f64 = 0.05;

impl SyntheticTask {
    /// Stacking (`assets/tasks/stack.toml`: frames `a`, `b`, `c`): A, B and C stand apart in the
    /// right arm's reach; A is released one object height over B, C two over B (on A). Eight
    /// demonstrations at 50 Hz.
    pub fn stack(task: Task) -> Self {
        let region = |x: [f64; 2], y: [f64; 2]| Region {
            min: Point3::new(x[0], y[0], -0.05),
            max: Point3::new(x[1], y[1], -0.05),
        };
        let up = |objects: f64| Vector3::new(0.0, 0.0, objects * STACK_OBJECT_HEIGHT_M);
        Self {
            task,
            demonstrations: 8,
            seed: 1,
            sample_rate_hz: 50.0,
            start_region: Region {
                min: Point3::new(0.57, -0.33, 0.22),
                max: Point3::new(0.63, -0.27, 0.28),
            },
            frame_regions: vec![
                region([0.55, 0.65], [-0.35, -0.25]),
                region([0.5, 0.6], [-0.7, -0.6]),
                region([0.7, 0.8], [-0.3, -0.2]),
            ],
            event_offsets_m: vec![up(0.0), up(1.0), up(0.0), up(2.0)],
            approach_height_m: 0.12,
            speed_range: (0.8, 1.0),
            path_offset_m: 0.03,
            noise_m: 0.001,
        }
    }

    /// A start position and every frame's position drawn from the regions.
    pub fn random_setup(&self, rng: &mut impl Rng) -> (Point3<f64>, Vec<Point3<f64>>) {
        let start = self.start_region.sample(rng);
        (
            start,
            self.frame_regions.iter().map(|r| r.sample(rng)).collect(),
        )
    }

    /// The whole set, named `1`, `2`, ….
    pub fn generate(&self) -> Result<Vec<Demonstration>, SyntheticTaskError> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        (1..=self.demonstrations)
            .map(|n| {
                let (start, frames) = self.random_setup(&mut rng);
                self.demonstration(&n.to_string(), start, &frames, &mut rng)
            })
            .collect()
    }

    fn check(&self, frames: usize) -> Result<(), SyntheticTaskError> {
        let mismatch = |what, found, expected| {
            (found != expected).then_some(SyntheticTaskError::Mismatch {
                what,
                found,
                expected,
            })
        };
        let events = self.task.arm().events.len();
        if let Some(e) = mismatch("frame positions", frames, self.task.frames().len())
            .or_else(|| mismatch("event offsets", self.event_offsets_m.len(), events))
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
        ];
        match checks.iter().find(|(_, ok)| !ok) {
            Some((name, _)) => Err(SyntheticTaskError::OutOfRange(name)),
            None => Ok(()),
        }
    }

    /// One demonstration from `start` with the frames at `frames` (in the task's order), with
    /// speed, bulge and noise drawn from `rng`.
    pub fn demonstration(
        &self,
        name: &str,
        start: Point3<f64>,
        frames: &[Point3<f64>],
        rng: &mut impl Rng,
    ) -> Result<Demonstration, SyntheticTaskError> {
        self.check(frames.len())?;
        let up = Vector3::z() * self.approach_height_m;
        // (to, seconds, gripper, bulges)
        let mut segments: Vec<(Point3<f64>, f64, f64, bool)> = Vec::new();
        let mut grip = Grip::Open;
        for ((event, &frame), offset) in self
            .task
            .arm()
            .events
            .iter()
            .zip(&self.task.event_frames())
            .zip(&self.event_offsets_m)
        {
            let place = frames[frame] + offset;
            let before = grip.as_value();
            grip = event.grip.result();
            segments.extend([
                (place + up, 3.0, before, true),
                (place, 1.5, before, false),
                (place, 1.0, grip.as_value(), false),
                (place + up, 1.5, grip.as_value(), false),
            ]);
        }
        let (lo, hi) = self.speed_range;
        let speed = if hi > lo {
            rng.random_range(lo..hi)
        } else {
            lo
        };
        let spread =
            |name, sd| Normal::new(0.0, sd).map_err(|_| SyntheticTaskError::OutOfRange(name));
        let offset = spread("path_offset_m", self.path_offset_m)?;
        let noise = spread("noise_m", self.noise_m)?;
        let dt = 1.0 / self.sample_rate_hz;
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut from = start;
        for &(to, secs, grip, bulges) in &segments {
            let bulge = if bulges {
                Vector3::new(
                    offset.sample(rng),
                    offset.sample(rng),
                    offset.sample(rng).abs(),
                )
            } else {
                Vector3::zeros()
            };
            let samples = ((secs / speed) / dt).round().max(1.0) as usize;
            for k in 0..samples {
                let s = k as f64 / samples as f64;
                let hand = from
                    + (to - from) * minimum_jerk(s)
                    + bulge * (std::f64::consts::PI * s).sin()
                    + Vector3::from_fn(|_, _| noise.sample(rng));
                let mut row = vec![hand.x, hand.y, hand.z, grip];
                row.extend(frames.iter().flat_map(|f| [f.x, f.y, f.z]));
                rows.push(row);
            }
            from = to;
        }
        let columns = self.task.columns();
        let time = (0..rows.len()).map(|i| i as f64 * dt).collect();
        let values = DMatrix::from_fn(rows.len(), columns.len(), |r, c| rows[r][c]);
        Ok(Demonstration::of_task(
            &self.task, name, columns, time, values,
        )?)
    }
}
