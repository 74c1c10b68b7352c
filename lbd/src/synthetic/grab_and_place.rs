//! A seeded generator of grab-and-place demonstrations, for the `demo` command, tests and benches.
//!
//! Each demonstration moves the hand in minimum-jerk segments: from a start point to above the
//! object, down onto it, a pause while the gripper closes, up, across to above the box, down, and a
//! pause while the gripper opens. Demonstrations differ in speed, in a smooth sideways offset of
//! the long transfers, in the positions of the object and the box, and in sensor noise. It is the
//! task generator ([`SyntheticTask`]) for the default task with the thesis's timing.

use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::generator::{SyntheticTask, SyntheticTaskError};
use super::region::Region;
use crate::demonstration::{Demonstration, DemonstrationError};
use crate::task::Task;

/// Where one demonstration starts and where its object and box are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskSetup {
    /// The hand's start position.
    pub start: Point3<f64>,
    /// The object's initial position `p_o` (where the hand grasps).
    pub object: Point3<f64>,
    /// The box position `p_f` (where the hand releases).
    pub goal: Point3<f64>,
}

/// How the synthetic set is made. Defaults give 8 demonstrations of about 14.5 s at 100 Hz
/// (about 11.6k samples), reachable by Baxter's right arm over a table.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntheticSettings {
    /// Number of demonstrations. Default 8.
    pub demonstrations: usize,
    /// Seed of every random draw. Default 1.
    pub seed: u64,
    /// Sample rate in Hz. Default 100.
    pub sample_rate_hz: f64,
    /// Hand start positions. Default around (0.6, -0.3, 0.25) m, 3 cm each way.
    pub start_region: Region,
    /// Object positions. Default x 0.55-0.75, y -0.35 to -0.05, z -0.05 m.
    pub object_region: Region,
    /// Box positions. Default x 0.45-0.65, y -0.75 to -0.5, z 0 m.
    pub goal_region: Region,
    /// Height above the object and the box where descents start, metres. Default 0.12.
    pub approach_height_m: f64,
    /// Speed factors are drawn from this range; durations divide by them. Default 0.8-1.0.
    pub speed_range: (f64, f64),
    /// Standard deviation of the sideways bulge of the two long transfers, metres. Default 0.03.
    pub path_offset_m: f64,
    /// Standard deviation of the position noise per sample, metres. Default 0.001.
    pub noise_m: f64,
}

impl Default for SyntheticSettings {
    fn default() -> Self {
        Self {
            demonstrations: 8,
            seed: 1,
            sample_rate_hz: 100.0,
            start_region: Region {
                min: Point3::new(0.57, -0.33, 0.22),
                max: Point3::new(0.63, -0.27, 0.28),
            },
            object_region: Region {
                min: Point3::new(0.55, -0.35, -0.05),
                max: Point3::new(0.75, -0.05, -0.05),
            },
            goal_region: Region {
                min: Point3::new(0.45, -0.75, 0.0),
                max: Point3::new(0.65, -0.5, 0.0),
            },
            approach_height_m: 0.12,
            speed_range: (0.8, 1.0),
            path_offset_m: 0.03,
            noise_m: 0.001,
        }
    }
}

/// Settings the generator cannot work with.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum SyntheticError {
    /// A setting is out of its range.
    #[error("synthetic setting `{name}` = {value} is out of range")]
    OutOfRange {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The generated samples broke a rule of demonstrations (a non-finite region corner).
    #[error(transparent)]
    Demonstration(#[from] DemonstrationError),
    /// The task generator refused the settings.
    #[error(transparent)]
    Task(SyntheticTaskError),
}

impl From<SyntheticTaskError> for SyntheticError {
    fn from(e: SyntheticTaskError) -> Self {
        match e {
            SyntheticTaskError::Demonstration(e) => Self::Demonstration(e),
            other => Self::Task(other),
        }
    }
}

impl SyntheticSettings {
    /// A setup drawn from the regions: a start, an object and a box position.
    pub fn random_setup(&self, rng: &mut impl Rng) -> TaskSetup {
        TaskSetup {
            start: self.start_region.sample(rng),
            object: self.object_region.sample(rng),
            goal: self.goal_region.sample(rng),
        }
    }

    /// The whole synthetic set, named `1`, `2`, ….
    pub fn demonstrations(&self) -> Result<Vec<Demonstration>, SyntheticError> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        (1..=self.demonstrations)
            .map(|n| {
                let setup = self.random_setup(&mut rng);
                self.demonstration(&n.to_string(), &setup, &mut rng)
            })
            .collect()
    }

    fn check(&self) -> Result<(), SyntheticError> {
        let (lo, hi) = self.speed_range;
        let checks = [
            (
                "sample_rate_hz",
                self.sample_rate_hz,
                self.sample_rate_hz > 0.0,
            ),
            ("speed_range.0", lo, lo > 0.0),
            ("speed_range.1", hi, hi >= lo),
            (
                "path_offset_m",
                self.path_offset_m,
                self.path_offset_m >= 0.0,
            ),
            ("noise_m", self.noise_m, self.noise_m >= 0.0),
            (
                "approach_height_m",
                self.approach_height_m,
                self.approach_height_m.is_finite(),
            ),
        ];
        for (name, value, ok) in checks {
            if !ok || !value.is_finite() {
                return Err(SyntheticError::OutOfRange { name, value });
            }
        }
        Ok(())
    }

    /// The task generator's settings for these: the default task, the object grasped at `p_o`
    /// and released at `p_f` with no offset, the carry half a second longer than the approach,
    /// no rise after the release.
    pub fn task(&self) -> SyntheticTask {
        SyntheticTask {
            task: Task::grab_and_place(),
            demonstrations: self.demonstrations,
            seed: self.seed,
            sample_rate_hz: self.sample_rate_hz,
            start_regions: vec![self.start_region],
            frame_regions: vec![self.object_region, self.goal_region],
            event_offsets_m: vec![Vector3::zeros(); 2],
            transfer_s: vec![3.0, 3.5],
            event_yaws_rad: Vec::new(),
            order: Vec::new(),
            rise_after_last: false,
            settle_s: 0.0,
            approach_height_m: self.approach_height_m,
            speed_range: self.speed_range,
            path_offset_m: self.path_offset_m,
            noise_m: self.noise_m,
        }
    }

    /// One demonstration of `setup`, with speed, bulge and noise drawn from `rng`.
    pub fn demonstration(
        &self,
        name: &str,
        setup: &TaskSetup,
        rng: &mut impl Rng,
    ) -> Result<Demonstration, SyntheticError> {
        self.check()?;
        Ok(self
            .task()
            .demonstration(name, &[setup.start], &[setup.object, setup.goal], rng)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::align::GripperEvents;

    #[test]
    fn the_default_set_is_the_size_the_method_expects() {
        let demos = SyntheticSettings::default().demonstrations().unwrap();
        assert_eq!(demos.len(), 8);
        let samples: usize = demos.iter().map(Demonstration::len).sum();
        assert!((10_500..12_500).contains(&samples), "{samples} samples");
        for d in &demos {
            let events: Vec<usize> = GripperEvents::find(d).samples_of(0).collect();
            let [close, open] = events[..] else {
                panic!("{events:?}: one grasp and one release")
            };
            // The hand is on the object when the gripper closes and over the box when it opens.
            assert!((d.hand_in_base(close) - d.object_in_base()).norm() < 0.01);
            assert!((d.hand_in_base(open) - d.box_in_base()).norm() < 0.01);
            assert!((d.hand_in_base(d.len() - 1) - d.box_in_base()).norm() < 0.01);
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_set() {
        let settings = SyntheticSettings {
            demonstrations: 2,
            ..Default::default()
        };
        assert_eq!(settings.demonstrations(), settings.demonstrations());
        let bad = SyntheticSettings {
            noise_m: f64::NAN,
            ..settings.clone()
        };
        assert!(matches!(
            bad.demonstrations(),
            Err(SyntheticError::OutOfRange {
                name: "noise_m",
                ..
            })
        ));
        let other = SyntheticSettings {
            seed: 2,
            ..settings.clone()
        };
        assert_ne!(settings.demonstrations(), other.demonstrations());
    }
}
