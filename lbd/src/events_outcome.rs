//! The judgement of a reproduction, for every task (grab-and-place included): each gripper event
//! measured from where the demonstrations did it (the event's frame plus the mean relation of
//! the hand to it), not from the frame's point, so demonstrations that grasp above an object's
//! centre or release above a box judge the reproduction by the same places.

use nalgebra::Point3;
use serde::Serialize;

use crate::gripper::{Grip, TaskGripperEvent};
use crate::policy::{ReproductionStep, TaskStep};

/// Distance from where the demonstrations did an event within which the reproduction's counts as
/// on target, metres.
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

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix3, Vector3};

    use super::*;
    use crate::controller::HandTarget;
    use crate::gripper::GripperEvent;

    fn step(at: Point3<f64>, grip: Grip, finished: bool) -> ReproductionStep {
        ReproductionStep {
            time_input: 0.0,
            target: HandTarget {
                position: at,
                covariance: Matrix3::identity(),
            },
            orientation: None,
            grip_target: grip.as_value(),
            grip,
            finished,
        }
    }

    fn event(result: Grip, frame: usize, mean: Vector3<f64>) -> TaskGripperEvent {
        TaskGripperEvent {
            result,
            frame,
            place: GripperEvent {
                mean,
                covariance: Matrix3::identity() * 1e-4,
            },
        }
    }

    /// The case: demonstrations that grasp 1 cm above the object's centre and release
    /// 4 cm above the box. A reproduction that grasps 0.7 cm and releases 0.8 cm from where they
    /// did succeeds, though it is more than 1 cm from both frames' points (which a judgement
    /// from the frames' points, grab-and-place's before, counted as FAILED).
    #[test]
    fn events_are_measured_from_where_the_demonstrations_did_them() {
        let (object, bin) = (Point3::new(0.65, -0.2, -0.05), Point3::new(0.55, -0.6, 0.0));
        let (above_object, above_box) =
            (Vector3::new(0.0, 0.0, 0.01), Vector3::new(0.0, 0.0, 0.04));
        let events = [
            event(Grip::Closed, 0, above_object),
            event(Grip::Open, 1, above_box),
        ];
        let grasp = object + above_object + Vector3::new(0.007, 0.0, 0.0);
        let release = bin + above_box + Vector3::new(0.0, 0.008, 0.0);
        let steps = [
            step(grasp, Grip::Open, false),
            step(grasp, Grip::Closed, false),
            step(release, Grip::Closed, false),
            step(release, Grip::Open, true),
        ];
        let start = Point3::new(0.6, -0.3, 0.2);
        let outcome = EventsOutcome::of(&steps, start, &events, &[object, bin]);
        assert!(outcome.success, "{outcome:?}");
        assert_eq!(outcome.gripper_changes, 2);
        let errors: Vec<f64> = outcome.event_errors_m.iter().flatten().copied().collect();
        assert_eq!(errors.len(), 2);
        assert!((errors[0] - 0.007).abs() < 1e-12 && (errors[1] - 0.008).abs() < 1e-12);
        assert!((grasp - object).norm() > SUCCESS_RADIUS_M);
        assert!((release - bin).norm() > SUCCESS_RADIUS_M);

        // The same reproduction against demonstrations that grasped and released at the frames'
        // points fails: the places, not the frames, are what it is judged by.
        let at_points = [
            event(Grip::Closed, 0, Vector3::zeros()),
            event(Grip::Open, 1, Vector3::zeros()),
        ];
        let outcome = EventsOutcome::of(&steps, start, &at_points, &[object, bin]);
        assert!(!outcome.success, "{outcome:?}");
    }

    #[test]
    fn a_missed_or_unfinished_event_fails() {
        let object = Point3::new(0.65, -0.2, -0.05);
        let events = [
            event(Grip::Closed, 0, Vector3::zeros()),
            event(Grip::Open, 0, Vector3::zeros()),
        ];
        let steps = [
            step(object, Grip::Open, false),
            step(object, Grip::Closed, true),
        ];
        let outcome = EventsOutcome::of(&steps, object, &events, &[object]);
        assert_eq!(outcome.event_errors_m, [Some(0.0), None]);
        assert!(!outcome.success);
    }
}
