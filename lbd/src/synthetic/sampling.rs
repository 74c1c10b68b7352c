//! Sampling a demonstration from the planned motion: the hand along each segment, with a
//! sideways bulge, sensor noise and the grip.

use nalgebra::{DMatrix, Point3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::generator::{SyntheticTask, SyntheticTaskError};
use super::planner::Planner;
use crate::demonstration::Demonstration;
use crate::orientation::grasp_reference;

/// Minimum-jerk progress at normalised time `s` in [0, 1].
fn minimum_jerk(s: f64) -> f64 {
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

impl SyntheticTask {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gripper::Grip;
    use crate::task::Task;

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
