//! Inverse kinematics for one 7-joint arm: damped least squares (Levenberg-Marquardt with
//! error-dependent damping), joint limits, a null-space pull toward a rest posture, warm start,
//! random restarts and an iteration and time budget.

use std::f64::consts::PI;
use std::time::{Duration, Instant};

use nalgebra::{Matrix3, Point3, SMatrix, SVector, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::model::Frame;
use crate::{ARM_DOF, ArmChain, JointPositions, Pose};

type Joints = SVector<f64, ARM_DOF>;

/// An attempt that has not cut its error by 5% in this many iterations is abandoned.
const STALL_ITERATIONS: usize = 8;
const STALL_IMPROVEMENT: f64 = 0.95;

/// An iteration that keeps more than this fraction of the previous error ends the pull.
const PULL_STALL: f64 = 0.9;

/// Below this task error (metres) the null-space pull fades out.
const NULL_SPACE_FADE_M: f64 = 0.01;

/// The gripper pointing straight down, fingers opening along the base's y axis, turned `yaw`
/// about the vertical: the grasping pose (endpoint z along base -z, endpoint x along base -x at
/// yaw 0). Of the two such poses (the fingers are symmetric) this is the one both wrists hold
/// near the middle of their roll (w2 within 0.1 rad of 0 at the ready spots); the other, endpoint
/// x along base +x, holds them 0.22 rad from the limit, which stopped the left hand short past
/// the midline. Rethink's IK example asks for the same family (quaternion y ≈ 0.89).
pub fn gripper_pointing_down(yaw: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), PI)
}

/// Where the endpoint should go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IkTarget {
    /// Only the endpoint position matters (base frame, metres); orientation is left to the
    /// null-space pull.
    Position(Point3<f64>),
    /// The endpoint's full pose in the base frame.
    Pose(Pose),
}

/// Settings of [`ArmIk`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkConfig {
    /// A solution is within this distance of the target, metres. Default 0.1 mm.
    pub position_tolerance_m: f64,
    /// A solution is within this angle of the target orientation, radians. Default 0.001.
    pub orientation_tolerance_rad: f64,
    /// Iterations per attempt. Default 60.
    pub iterations_per_attempt: usize,
    /// Further attempts from random postures after the seeded one fails (0 for teleop, where a
    /// far-away posture would make the arm jump). Default 30.
    pub restarts: usize,
    /// Wall-clock budget over all attempts. Default 5 ms.
    pub time_budget: Duration,
    /// Largest change of any joint in one iteration, radians. Default 0.4.
    pub max_step_rad: f64,
    /// Gain of the pull toward the rest posture in the null space, per iteration. Default 0.05.
    pub null_space_gain: f64,
    /// Metres that one radian of orientation error counts as. Default 0.3 (about Baxter's
    /// forearm length).
    pub orientation_weight_m: f64,
    /// Damping floor (squared) that keeps the step bounded near singularities. Default 1e-4.
    pub damping_floor: f64,
    /// Seed of the restart postures, so results repeat. Default 1.
    pub seed: u64,
    /// Restarts are tried only when the seeded descent ends farther than this from the target
    /// (metres, radians): a posture that near is kept, since a restart's lies far from the seed
    /// and the arm's way there can sweep anywhere. Default (0, 0): whenever it falls short of
    /// the tolerances. [`crate::CommandLoop`] sets its reach tolerance here.
    pub restart_beyond: (f64, f64),
}

impl Default for IkConfig {
    fn default() -> Self {
        Self {
            position_tolerance_m: 1e-4,
            orientation_tolerance_rad: 1e-3,
            iterations_per_attempt: 60,
            restarts: 30,
            time_budget: Duration::from_millis(5),
            max_step_rad: 0.4,
            null_space_gain: 0.05,
            orientation_weight_m: 0.3,
            damping_floor: 1e-4,
            seed: 1,
            restart_beyond: (0.0, 0.0),
        }
    }
}

impl IkConfig {
    /// Teleop settings: no restarts (no posture jumps) and a budget that fits a 100 Hz cycle.
    pub fn teleop() -> Self {
        Self {
            restarts: 0,
            iterations_per_attempt: 100,
            time_budget: Duration::from_millis(2),
            ..Self::default()
        }
    }
}

/// A solved target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSolution {
    /// The joint positions, within limits.
    pub joints: JointPositions,
    /// Remaining distance to the target, metres.
    pub position_error_m: f64,
    /// Remaining orientation error, radians (0 for position-only targets).
    pub orientation_error_rad: f64,
    /// Iterations used over all attempts.
    pub iterations: usize,
}

/// Why no solution was returned. The caller decides what to do (teleop holds and signals).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IkError {
    /// The target was not reached within the budget; `closest` is the best posture found.
    #[error(
        "target unreachable: closest is {position_error_m:.4} m and {orientation_error_rad:.4} rad away"
    )]
    Unreachable {
        /// The best posture found, within limits.
        closest: JointPositions,
        /// Its distance to the target, metres.
        position_error_m: f64,
        /// Its orientation error, radians.
        orientation_error_rad: f64,
    },
    /// The target or the seed holds NaN or infinite values.
    #[error("IK input is not finite")]
    NonFinite,
}

/// The IK solver of one arm. Holds its chain, so solving allocates nothing.
#[derive(Clone, Debug)]
pub struct ArmIk {
    chain: ArmChain,
    config: IkConfig,
    rng: ChaCha8Rng,
}

struct Attempt {
    joints: Joints,
    position_error: f64,
    orientation_error: f64,
    iterations: usize,
}

impl Attempt {
    fn cost(&self, orientation_weight: f64) -> f64 {
        self.position_error + orientation_weight * self.orientation_error
    }
}

impl ArmIk {
    /// A solver for `chain` with `config`.
    pub fn new(chain: ArmChain, config: IkConfig) -> Self {
        let rng = ChaCha8Rng::seed_from_u64(config.seed);
        Self { chain, config, rng }
    }

    /// The arm's chain.
    pub fn chain(&self) -> &ArmChain {
        &self.chain
    }

    /// The settings.
    pub fn config(&self) -> &IkConfig {
        &self.config
    }

    /// Joint positions that put the endpoint on `target`, starting from `seed` (the current
    /// joints for a warm start) and pulled toward `rest` (the current or neutral posture).
    pub fn solve(
        &mut self,
        target: &IkTarget,
        seed: &JointPositions,
        rest: &JointPositions,
    ) -> Result<IkSolution, IkError> {
        self.solve_with(target, seed, rest, self.config.restarts)
    }

    /// As [`Self::solve`], from `seed` alone, with no restarts: for an arm already following a
    /// stream of targets, where a restart's posture lies in another of the arm's families of
    /// solutions and its way there sweeps the hand through the workspace.
    pub fn solve_seeded(
        &mut self,
        target: &IkTarget,
        seed: &JointPositions,
        rest: &JointPositions,
    ) -> Result<IkSolution, IkError> {
        self.solve_with(target, seed, rest, 0)
    }

    fn solve_with(
        &mut self,
        target: &IkTarget,
        seed: &JointPositions,
        rest: &JointPositions,
        restarts: usize,
    ) -> Result<IkSolution, IkError> {
        let finite_target = match target {
            IkTarget::Position(p) => p.coords.iter().all(|v| v.is_finite()),
            IkTarget::Pose(pose) => {
                pose.translation.vector.iter().all(|v| v.is_finite())
                    && pose.rotation.coords.iter().all(|v| v.is_finite())
            }
        };
        if !finite_target || !seed.is_finite() || !rest.is_finite() {
            return Err(IkError::NonFinite);
        }
        let deadline = Instant::now() + self.config.time_budget;
        let goal = Goal::new(target);
        let rest = self.chain.clamp(rest.as_vector());
        let seed = self.chain.clamp(seed.as_vector());
        let mut best = self.attempt(&goal, seed, &rest, deadline);
        let mut iterations = best.iterations;
        let (near_m, near_rad) = self.config.restart_beyond;
        let restarts = if best.position_error <= near_m && best.orientation_error <= near_rad {
            0
        } else {
            restarts
        };
        for _ in 0..restarts {
            if self.converged(&best) || Instant::now() >= deadline {
                break;
            }
            let start = self.random_posture();
            let next = self.attempt(&goal, start, &rest, deadline);
            iterations += next.iterations;
            let weight = self.config.orientation_weight_m;
            if next.cost(weight) < best.cost(weight) {
                best = next;
            }
        }
        let joints = JointPositions::from_vector(best.joints);
        if self.converged(&best) {
            Ok(IkSolution {
                joints,
                position_error_m: best.position_error,
                orientation_error_rad: best.orientation_error,
                iterations,
            })
        } else {
            Err(IkError::Unreachable {
                closest: joints,
                position_error_m: best.position_error,
                orientation_error_rad: best.orientation_error,
            })
        }
    }

    fn converged(&self, attempt: &Attempt) -> bool {
        attempt.position_error <= self.config.position_tolerance_m
            && attempt.orientation_error <= self.config.orientation_tolerance_rad
    }

    fn random_posture(&mut self) -> Joints {
        let (lower, upper) = (self.chain.lower_limits(), self.chain.upper_limits());
        Joints::from_fn(|i, _| self.rng.random_range(lower[i]..=upper[i]))
    }

    /// One damped least-squares descent from `q`, abandoned when it stalls: a restart gets the
    /// time, or, with none (teleoperation), the next cycle goes on from where it stopped instead
    /// of spending every iteration against a limit.
    fn attempt(&self, goal: &Goal, mut q: Joints, rest: &Joints, deadline: Instant) -> Attempt {
        let config = &self.config;
        let weight = if goal.orientation.is_some() {
            config.orientation_weight_m
        } else {
            0.0
        };
        let mut jacobian = SMatrix::<f64, 6, ARM_DOF>::zeros();
        let mut result = Attempt {
            joints: q,
            position_error: f64::INFINITY,
            orientation_error: f64::INFINITY,
            iterations: 0,
        };
        let mut best_cost = f64::INFINITY;
        let mut last_improvement = 0;
        let mut previous_cost = f64::INFINITY;
        let mut pull_enabled = true;
        for iteration in 0..=config.iterations_per_attempt {
            let tip = self.chain.forward_frame_with_jacobian(&q, &mut jacobian);
            let (position_error, rotation_error) = goal.error(&tip);
            result = Attempt {
                joints: q,
                position_error: position_error.norm(),
                orientation_error: rotation_error.norm(),
                iterations: iteration,
            };
            // An attempt that stopped improving (a local minimum, or a limit in the way) is
            // abandoned early.
            let cost = result.cost(weight);
            if cost < STALL_IMPROVEMENT * best_cost {
                best_cost = cost;
                last_improvement = iteration;
            }
            if self.converged(&result)
                || iteration == config.iterations_per_attempt
                || iteration - last_improvement >= STALL_ITERATIONS
                || Instant::now() >= deadline
            {
                break;
            }
            // Orientation rows are weighted so that metres and radians are comparable; for a
            // position-only target their weight is zero and the damping keeps the system regular.
            let mut error = SVector::<f64, 6>::zeros();
            error.fixed_rows_mut::<3>(0).copy_from(&position_error);
            error
                .fixed_rows_mut::<3>(3)
                .copy_from(&(rotation_error * weight));
            jacobian.fixed_rows_mut::<3>(3).scale_mut(weight);
            let damping = 0.5 * error.norm_squared() + config.damping_floor;
            // The pull fades out near the target: with damping it leaks into the task and would
            // hold the solution just short of the tolerance.
            // Near a singularity or a limit the leak can stall the descent: once an iteration
            // gains little, the pull is dropped for the rest of the attempt.
            if cost > PULL_STALL * previous_cost {
                pull_enabled = false;
            }
            previous_cost = cost;
            let fade = if pull_enabled {
                (error.norm() / NULL_SPACE_FADE_M).min(1.0)
            } else {
                0.0
            };
            let pull = (rest - q) * (config.null_space_gain * fade);
            let mut step = damped_step(&jacobian, &error, &pull, damping);
            // Joints pushed against a limit are taken out, so the others do the work.
            let mut blocked = false;
            for i in 0..ARM_DOF {
                let at_lower = q[i] <= self.chain.lower_limits()[i] + 1e-9 && step[i] < 0.0;
                let at_upper = q[i] >= self.chain.upper_limits()[i] - 1e-9 && step[i] > 0.0;
                if at_lower || at_upper {
                    jacobian.column_mut(i).fill(0.0);
                    blocked = true;
                }
            }
            if blocked {
                let mut free_pull = pull;
                for i in 0..ARM_DOF {
                    if jacobian.column(i).iter().all(|v| *v == 0.0) {
                        free_pull[i] = 0.0;
                    }
                }
                step = damped_step(&jacobian, &error, &free_pull, damping);
            }
            let largest = step.amax();
            if largest > config.max_step_rad {
                step *= config.max_step_rad / largest;
            }
            q = self.chain.clamp(&(q + step));
        }
        result
    }
}

/// `z + Jᵀ (J Jᵀ + λ² I)⁻¹ (e - J z)`: the damped least-squares step toward `error` plus the
/// part of `pull` that does not disturb the task.
fn damped_step(
    jacobian: &SMatrix<f64, 6, ARM_DOF>,
    error: &SVector<f64, 6>,
    pull: &Joints,
    damping: f64,
) -> Joints {
    let mut normal = jacobian * jacobian.transpose();
    for i in 0..6 {
        normal[(i, i)] += damping;
    }
    let residual = error - jacobian * pull;
    match normal.cholesky() {
        Some(cholesky) => pull + jacobian.transpose() * cholesky.solve(&residual),
        // Only reachable with non-finite input, which `solve` rejects; no step is the safe answer.
        None => Joints::zeros(),
    }
}

/// The target, prepared once per solve.
struct Goal {
    position: Vector3<f64>,
    orientation: Option<Matrix3<f64>>,
}

impl Goal {
    fn new(target: &IkTarget) -> Self {
        match target {
            IkTarget::Position(p) => Self {
                position: p.coords,
                orientation: None,
            },
            IkTarget::Pose(pose) => Self {
                position: pose.translation.vector,
                orientation: Some(pose.rotation.to_rotation_matrix().into_inner()),
            },
        }
    }

    /// Position error and rotation error (axis times angle, base frame) from `tip` to the goal.
    fn error(&self, tip: &Frame) -> (Vector3<f64>, Vector3<f64>) {
        let position = self.position - tip.translation;
        let rotation = match &self.orientation {
            Some(goal) => rotation_log(&(goal * tip.rotation.transpose())),
            None => Vector3::zeros(),
        };
        (position, rotation)
    }
}

/// The rotation vector (axis times angle) of a rotation matrix, accurate near 0 and π.
fn rotation_log(rotation: &Matrix3<f64>) -> Vector3<f64> {
    let rotation = nalgebra::Rotation3::from_matrix_unchecked(*rotation);
    UnitQuaternion::from_rotation_matrix(&rotation).scaled_axis()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Baxter, Side};

    /// Debug builds are tens of times slower: give the tests time, so they test correctness only.
    fn patient(config: IkConfig) -> IkConfig {
        IkConfig {
            time_budget: Duration::from_secs(2),
            ..config
        }
    }

    fn random_joints(chain: &ArmChain, rng: &mut ChaCha8Rng) -> JointPositions {
        let (lo, hi) = (chain.lower_limits(), chain.upper_limits());
        JointPositions::from_vector(Joints::from_fn(|i, _| rng.random_range(lo[i]..=hi[i])))
    }

    #[test]
    fn round_trips_poses_within_limits() {
        let baxter = Baxter::embedded().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for side in Side::BOTH {
            let chain = baxter.arm(side).clone();
            let mut ik = ArmIk::new(chain.clone(), patient(IkConfig::default()));
            let mut solved = 0;
            for _ in 0..40 {
                let truth = random_joints(&chain, &mut rng);
                let target = chain.forward(truth.as_vector());
                let neutral = Baxter::neutral(side);
                if let Ok(s) = ik.solve(&IkTarget::Pose(target), &neutral, &neutral) {
                    solved += 1;
                    assert!(chain.within_limits(s.joints.as_vector(), 0.0));
                    let reached = chain.forward(s.joints.as_vector());
                    assert!((reached.translation.vector - target.translation.vector).norm() < 1e-4);
                    assert!(reached.rotation.angle_to(&target.rotation) < 1e-3);
                }
            }
            assert!(solved >= 36, "{side:?}: {solved}/40");
        }
    }

    #[test]
    fn no_restart_is_tried_for_a_seeded_descent_that_ends_near_enough() {
        let baxter = Baxter::embedded().unwrap();
        let chain = baxter.arm(Side::Right).clone();
        let seed = Baxter::neutral(Side::Right);
        // Out of reach, 3 m to the side: the seeded descent ends far short of it, and none of
        // the attempts gets there.
        let far = IkTarget::Position(Point3::new(0.5, -3.0, 0.0));
        // No iterations: each attempt ends where it starts, so the closest posture tells which
        // attempts ran (the seed's is the neutral posture itself).
        let config = patient(IkConfig {
            iterations_per_attempt: 0,
            ..IkConfig::default()
        });
        let closest =
            |config: IkConfig| match ArmIk::new(chain.clone(), config).solve(&far, &seed, &seed) {
                Err(IkError::Unreachable { closest, .. }) => closest,
                other => panic!("{other:?}"),
            };
        assert_ne!(closest(config), seed, "a restart's posture is closer");
        let near_enough = IkConfig {
            restart_beyond: (10.0, 10.0),
            ..config
        };
        assert_eq!(closest(near_enough), seed);
        // An arm following a stream tries none.
        let seeded = ArmIk::new(chain.clone(), config).solve_seeded(&far, &seed, &seed);
        assert!(
            matches!(seeded, Err(IkError::Unreachable { closest, .. }) if closest == seed),
            "{seeded:?}"
        );
    }

    #[test]
    fn warm_start_from_nearby_joints_converges() {
        let baxter = Baxter::embedded().unwrap();
        let chain = baxter.arm(Side::Right).clone();
        let mut ik = ArmIk::new(chain.clone(), patient(IkConfig::teleop()));
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..30 {
            let truth = random_joints(&chain, &mut rng);
            let seed = JointPositions::from_vector(chain.clamp(
                &(truth.as_vector() + Joints::from_fn(|_, _| rng.random_range(-0.05..0.05))),
            ));
            let target = IkTarget::Pose(chain.forward(truth.as_vector()));
            let solution = ik.solve(&target, &seed, &seed).unwrap();
            assert!((solution.joints.as_vector() - seed.as_vector()).amax() < 0.5);
        }
    }

    #[test]
    fn position_only_pointing_down_over_the_table() {
        let baxter = Baxter::embedded().unwrap();
        let mut ik = ArmIk::new(baxter.arm(Side::Left).clone(), patient(IkConfig::default()));
        let neutral = Baxter::neutral(Side::Left);
        for x in [0.5, 0.65, 0.8] {
            for y in [0.0, 0.2, 0.4] {
                for z in [-0.18, 0.0, 0.15] {
                    let pose =
                        Pose::from_parts(Vector3::new(x, y, z).into(), gripper_pointing_down(0.0));
                    let s = ik.solve(&IkTarget::Pose(pose), &neutral, &neutral);
                    assert!(s.is_ok(), "pointing down at {x} {y} {z}: {s:?}");
                    let p = IkTarget::Position(Point3::new(x, y, z));
                    assert!(ik.solve(&p, &neutral, &neutral).is_ok());
                }
            }
        }
    }

    #[test]
    fn unreachable_and_non_finite_targets_are_reported() {
        let baxter = Baxter::embedded().unwrap();
        let chain = baxter.arm(Side::Left).clone();
        let mut ik = ArmIk::new(chain.clone(), patient(IkConfig::default()));
        let neutral = Baxter::neutral(Side::Left);
        let far = IkTarget::Position(Point3::new(3.0, 0.0, 0.0));
        match ik.solve(&far, &neutral, &neutral) {
            Err(IkError::Unreachable {
                closest,
                position_error_m,
                ..
            }) => {
                assert!(position_error_m > 1.5);
                assert!(chain.within_limits(closest.as_vector(), 0.0));
            }
            other => panic!("expected unreachable, got {other:?}"),
        }
        let nan = IkTarget::Position(Point3::new(f64::NAN, 0.0, 0.0));
        assert_eq!(ik.solve(&nan, &neutral, &neutral), Err(IkError::NonFinite));
    }
}
