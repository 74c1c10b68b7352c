//! Reproductions against an ideal follower, for tests, benches and the trajectory a model gives.

use nalgebra::Point3;

use super::error::ReproductionError;
use super::reproduction::ReproductionPolicy;
use super::step::{HandState, ReproductionStep, TaskStep};
use crate::gripper::Grip;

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
