//! What a reproduction did, in the terms a grab-and-place task is judged by.

use nalgebra::Point3;
use serde::Serialize;

use crate::gripper::Grip;
use crate::policy::ReproductionStep;

/// A reproduction's grasp and release, measured against the object and the box.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ReproductionOutcome {
    /// Steps run.
    pub steps: usize,
    /// Times the gripper command changed.
    pub gripper_changes: usize,
    /// Distance (m) from the object of the hand when the close was commanded.
    pub grasp_error_m: Option<f64>,
    /// Distance (m) from the box of the hand when the open was commanded.
    pub release_error_m: Option<f64>,
    /// Distance (m) from the box of the last target.
    pub final_error_m: f64,
    /// Whether the reproduction reached the end of the demonstrations.
    pub finished: bool,
    /// Closed exactly once within 1 cm of the object, opened exactly once within 1 cm of the box,
    /// ended open within 1 cm of the box.
    pub success: bool,
}

/// Distance within which a grasp or release counts as on target, metres.
const SUCCESS_RADIUS_M: f64 = 0.01;

impl ReproductionOutcome {
    /// Measures `steps` (from the start position `start`) against the object and the box.
    pub fn of(
        steps: &[ReproductionStep],
        start: Point3<f64>,
        object: Point3<f64>,
        goal: Point3<f64>,
    ) -> Self {
        // The command at step i was computed from the hand at the previous step's target.
        let hand_before = |i: usize| {
            i.checked_sub(1)
                .and_then(|p| steps.get(p))
                .map_or(start, |s| s.target.position)
        };
        let mut grip = Grip::Open;
        let mut changes = Vec::new();
        for (i, step) in steps.iter().enumerate() {
            if step.grip != grip {
                changes.push((i, step.grip));
                grip = step.grip;
            }
        }
        let grasp_error_m = changes
            .iter()
            .find(|(_, g)| *g == Grip::Closed)
            .map(|&(i, _)| (hand_before(i) - object).norm());
        let release_error_m = changes
            .iter()
            .find(|(_, g)| *g == Grip::Open)
            .map(|&(i, _)| (hand_before(i) - goal).norm());
        let last = steps.last();
        let final_error_m = last.map_or(f64::INFINITY, |s| (s.target.position - goal).norm());
        let finished = last.is_some_and(|s| s.finished);
        let within = |e: Option<f64>| e.is_some_and(|e| e < SUCCESS_RADIUS_M);
        let success = changes.len() == 2
            && changes[0].1 == Grip::Closed
            && within(grasp_error_m)
            && within(release_error_m)
            && final_error_m < SUCCESS_RADIUS_M
            && finished;
        Self {
            steps: steps.len(),
            gripper_changes: changes.len(),
            grasp_error_m,
            release_error_m,
            final_error_m,
            finished,
            success,
        }
    }
}
