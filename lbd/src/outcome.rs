//! What a reproduction did, in the terms a grab-and-place task is judged by, and any task by its
//! gripper events.

use nalgebra::Point3;
use serde::Serialize;

use crate::gripper::{Grip, TaskGripperEvent};
use crate::policy::{ReproductionStep, TaskStep};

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

/// A reproduction's gripper events, measured against where the demonstrations did them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EventsOutcome {
    /// Steps run.
    pub steps: usize,
    /// Times the gripper command changed.
    pub gripper_changes: usize,
    /// Per task event, in order: the distance (m) of the hand, when the change was commanded,
    /// from where the demonstrations did the event (its frame plus the mean relation); `None`
    /// when the reproduction never got to it.
    pub event_errors_m: Vec<Option<f64>>,
    /// Whether the reproduction reached the end of the demonstrations.
    pub finished: bool,
    /// The gripper changed exactly as the task's events, in order, each within 1 cm of where the
    /// demonstrations did it, and the reproduction finished.
    pub success: bool,
}

/// The hand before step `i` (the one the command at `i` was computed from).
fn hand_before(steps: &[ReproductionStep], start: Point3<f64>, i: usize) -> Point3<f64> {
    i.checked_sub(1)
        .and_then(|p| steps.get(p))
        .map_or(start, |s| s.target.position)
}

/// The steps at which the gripper command changed, from open, with what it changed to.
fn grip_changes(steps: &[ReproductionStep]) -> Vec<(usize, Grip)> {
    let mut grip = Grip::Open;
    let mut changes = Vec::new();
    for (i, step) in steps.iter().enumerate() {
        if step.grip != grip {
            changes.push((i, step.grip));
            grip = step.grip;
        }
    }
    changes
}

impl EventsOutcome {
    /// Measures `steps` (from `start`) against the task's `events` with its frames at
    /// `frames_in_base`.
    pub fn of(
        steps: &[ReproductionStep],
        start: Point3<f64>,
        events: &[TaskGripperEvent],
        frames_in_base: &[Point3<f64>],
    ) -> Self {
        let changes = grip_changes(steps);
        let event_errors_m: Vec<Option<f64>> = events
            .iter()
            .zip(&changes)
            .map(|(event, &(i, g))| {
                let origin = frames_in_base.get(event.frame)?;
                let place = origin + event.place.mean;
                (g == event.result).then(|| (hand_before(steps, start, i) - place).norm())
            })
            .chain(std::iter::repeat(None))
            .take(events.len())
            .collect();
        let finished = steps.last().is_some_and(|s| s.finished);
        let success = changes.len() == events.len()
            && event_errors_m
                .iter()
                .all(|e| e.is_some_and(|e| e < SUCCESS_RADIUS_M))
            && finished;
        Self {
            steps: steps.len(),
            gripper_changes: changes.len(),
            event_errors_m,
            finished,
            success,
        }
    }
}

/// A reproduction of a task of any number of arms: each arm's gripper events as an
/// [`EventsOutcome`], and their order across arms against the demonstrations'.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ArmsOutcome {
    /// Each arm's events, in the task's order of arms.
    pub arms: Vec<EventsOutcome>,
    /// Whether the gripper changes came one at a time in the demonstrations' order across arms
    /// (the handover's left grasp before the right's release).
    pub in_order: bool,
    /// Every arm succeeded and the changes came in order.
    pub success: bool,
}

impl ArmsOutcome {
    /// Measures `steps` (every hand from its entry of `starts`) against each arm's `events`,
    /// the demonstrations' `order` of events across arms (for each event, its arm), with the
    /// task's frames at `frames_in_base`.
    pub fn of(
        steps: &[TaskStep],
        starts: &[Point3<f64>],
        events: &[Vec<TaskGripperEvent>],
        order: &[usize],
        frames_in_base: &[Point3<f64>],
    ) -> Self {
        let mut changes: Vec<(usize, usize)> = Vec::new();
        let arms: Vec<EventsOutcome> = events
            .iter()
            .zip(starts)
            .enumerate()
            .map(|(a, (events, &start))| {
                let own: Vec<ReproductionStep> = steps
                    .iter()
                    .filter_map(|s| Some(s.arms.get(a)?.in_step(s.time_input, s.finished)))
                    .collect();
                let mut grip = Grip::Open;
                for (i, step) in own.iter().enumerate() {
                    if step.grip != grip {
                        changes.push((i, a));
                        grip = step.grip;
                    }
                }
                EventsOutcome::of(&own, start, events, frames_in_base)
            })
            .collect();
        changes.sort_unstable();
        let in_order = changes.len() == order.len()
            && changes.iter().map(|&(_, a)| a).eq(order.iter().copied())
            && changes.windows(2).all(|w| w[0].0 < w[1].0);
        let success = in_order && arms.len() == starts.len() && arms.iter().all(|o| o.success);
        Self {
            arms,
            in_order,
            success,
        }
    }
}

impl ReproductionOutcome {
    /// Measures `steps` (from the start position `start`) against the object and the box.
    pub fn of(
        steps: &[ReproductionStep],
        start: Point3<f64>,
        object: Point3<f64>,
        goal: Point3<f64>,
    ) -> Self {
        // The command at step i was computed from the hand at the previous step's target.
        let hand_before = |i: usize| hand_before(steps, start, i);
        let changes = grip_changes(steps);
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
