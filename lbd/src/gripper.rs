//! The gripper policy, driven by where the hand is rather than by time.
//!
//! The target in [0, 1] comes from the hand's relation to the task frame of the next gripper event
//! (the object for a grasp, the box for a release) together with the gripper's current state; a hysteresis turns it into open/closed, so the gripper never
//! chatters where the target hovers around one half.
//!
//! The thesis regressed the gripper dimension of the mixture on the relations. Tried here, that
//! chattered or closed early: the approach and the lift run along the same line above the object,
//! half open and half closed, and no weighting of the mixture's components by the state separated
//! them reliably. So the policy learns where the demonstrations closed (relative to the object) and
//! opened (relative to the box), and the state says which of the two to look for.

use serde::{Deserialize, Serialize};

use nalgebra::{Matrix3, Point3, Vector3};

/// The gripper's state or command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Grip {
    /// Fingers apart (0 in the demonstration files).
    Open,
    /// Fingers together, holding the object (1 in the files).
    Closed,
}

impl Grip {
    /// The value demonstrations use: 0 open, 1 closed.
    pub fn as_value(self) -> f64 {
        match self {
            Grip::Open => 0.0,
            Grip::Closed => 1.0,
        }
    }

    /// The state a demonstration value stands for (closed from one half up).
    pub fn from_value(value: f64) -> Self {
        if value >= 0.5 {
            Grip::Closed
        } else {
            Grip::Open
        }
    }
}

/// What the gripper's target is regressed from: the thesis's experiment of time against space,
/// and of space without and with the gripper's current state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GripperControl {
    /// The mixture's gripper dimension regressed on time: the demonstrated schedule, wherever
    /// the hand is.
    Time,
    /// The mixture's gripper dimension regressed on the hand's relations to the object and the
    /// box (the thesis's), without the gripper's state: the approach and the lift pass the same
    /// places, half open and half closed.
    Relations,
    /// [`GripperPolicy`]: the relations and the gripper's current state, which says whether
    /// the grasp or the release is awaited. The default.
    #[default]
    RelationsAndState,
}

/// Thresholds of the hysteresis. The thesis's: close above 0.6, open below 0.4.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripperHysteresis {
    /// An open gripper closes when the target rises above this. Default 0.6.
    pub close_above: f64,
    /// A closed gripper opens when the target falls below this. Default 0.4.
    pub open_below: f64,
}

impl Default for GripperHysteresis {
    fn default() -> Self {
        Self {
            close_above: 0.6,
            open_below: 0.4,
        }
    }
}

impl GripperHysteresis {
    /// The command given the gripper's `current` state and the regression `target`; a NaN target
    /// keeps the current state.
    pub fn next(&self, current: Grip, target: f64) -> Grip {
        match current {
            Grip::Open if target > self.close_above => Grip::Closed,
            Grip::Closed if target < self.open_below => Grip::Open,
            unchanged => unchanged,
        }
    }
}

/// Where, relative to one task frame, the gripper changed state in the demonstrations.
///
/// The hand's position relative to the frame at each demonstration's event is summarised as a
/// Gaussian, widened by a tolerance so that a reproduction that passes a few millimetres off the
/// demonstrated spot still acts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripperEvent {
    /// Mean hand position relative to the frame at the event, metres.
    pub mean: Vector3<f64>,
    /// Covariance of that position over the demonstrations, plus the tolerance squared.
    pub covariance: Matrix3<f64>,
}

impl GripperEvent {
    /// The event from the hand's positions relative to the frame at each demonstration's event,
    /// widened by `tolerance_m` (one standard deviation, metres). `None` without positions.
    pub fn from_relations(relations: &[Vector3<f64>], tolerance_m: f64) -> Option<Self> {
        if relations.is_empty() {
            return None;
        }
        let n = relations.len() as f64;
        let mean = relations.iter().sum::<Vector3<f64>>() / n;
        let spread = relations
            .iter()
            .map(|r| (r - mean) * (r - mean).transpose())
            .sum::<Matrix3<f64>>()
            / n;
        Some(Self {
            mean,
            covariance: spread + Matrix3::identity() * tolerance_m * tolerance_m,
        })
    }

    /// How much the hand at `relative` (to the frame) looks like the event: 1 at the mean,
    /// `exp(-d²/2)` at Mahalanobis distance `d`; 0 for a covariance that is not positive definite.
    pub fn likeness(&self, relative: &Vector3<f64>) -> f64 {
        let Some(cholesky) = self.covariance.cholesky() else {
            return 0.0;
        };
        let d = relative - self.mean;
        (-0.5 * d.dot(&cholesky.solve(&d))).exp()
    }
}

/// One of a task's gripper events as the demonstrations showed it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskGripperEvent {
    /// The gripper's state after it (closed after a grasp).
    pub result: Grip,
    /// The task frame (an index into the task's frames) the place is relative to.
    pub frame: usize,
    /// Where the hand was, relative to that frame.
    pub place: GripperEvent,
}

/// The gripper's target from the hand's relation to the task frame of the event it waits for.
///
/// The events come in the task's order, close and open in turn. The gripper waits for the first
/// event it has not yet passed: an open gripper waiting to grasp has as target how much the
/// hand's relation to the event's frame looks like the demonstrated grasps; a closed gripper
/// waiting to release, one minus how much it looks like the releases. An event counts as passed
/// once the gripper's state is the one the event leads to, so the state, not a timer, says which
/// relation matters: hovering over the object before and after the grasp looks the same. After
/// the last event the gripper keeps its state. With the thesis's two events (grasp at the object,
/// release at the box) this is the rule of the thesis's reproduction.
#[derive(Clone, Debug, PartialEq)]
pub struct GripperPolicy {
    events: Vec<TaskGripperEvent>,
    /// The event waited for.
    next: usize,
}

impl GripperPolicy {
    /// The policy for `events` in order, waiting for the first.
    pub fn new(events: Vec<TaskGripperEvent>) -> Self {
        Self { events, next: 0 }
    }

    /// Waits for the first event again (the state then says which is next).
    pub fn restart(&mut self) {
        self.next = 0;
    }

    /// The events, in order.
    pub fn events(&self) -> &[TaskGripperEvent] {
        &self.events
    }

    /// The target in [0, 1] (1 closed) for the gripper `current`ly in that state, with the hand
    /// at `hand_in_base` and the task frames at `frames_in_base`; it passes the events the state
    /// shows done.
    pub fn target(
        &mut self,
        current: Grip,
        hand_in_base: &Point3<f64>,
        frames_in_base: &[Point3<f64>],
    ) -> f64 {
        self.passed(current);
        let Some(event) = self.events.get(self.next) else {
            return current.as_value();
        };
        let Some(origin) = frames_in_base.get(event.frame) else {
            return current.as_value();
        };
        let likeness = event.place.likeness(&(hand_in_base - origin));
        match event.result {
            Grip::Closed => likeness,
            Grip::Open => 1.0 - likeness,
        }
    }

    /// How many of the events a gripper `current`ly in that state has passed: it passes those
    /// its state shows done.
    pub fn passed(&mut self, current: Grip) -> usize {
        while self
            .events
            .get(self.next)
            .is_some_and(|e| e.result == current)
        {
            self.next += 1;
        }
        self.next
    }

    /// The target and the command that follows from it through `hysteresis`.
    pub fn command(
        &mut self,
        hysteresis: &GripperHysteresis,
        current: Grip,
        hand_in_base: &Point3<f64>,
        frames_in_base: &[Point3<f64>],
    ) -> (f64, Grip) {
        let target = self.target(current, hand_in_base, frames_in_base);
        (target, hysteresis.next(current, target))
    }
}

/// The order of a task's events across its arms, as the demonstrations did them: an arm's event
/// waits until the other arms have done every event that came before it. Where the hand is says
/// what an event is, not when: at the handover point the right hand is where it releases from the
/// moment it arrives, and only the left's grasp, done, says that it may let go.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EventOrder {
    /// Per arm, per event of it: how many events of each arm come before it.
    before: Vec<Vec<Vec<usize>>>,
}

impl EventOrder {
    /// The order of `order` (for each event in turn, the index of its arm) over `arms` arms.
    pub fn new(order: &[usize], arms: usize) -> Self {
        let mut before = vec![Vec::new(); arms];
        let mut done = vec![0; arms];
        for &arm in order {
            if let Some(events) = before.get_mut(arm) {
                events.push(done.clone());
                done[arm] += 1;
            }
        }
        Self { before }
    }

    /// Whether event `event` of arm `arm` may happen with each arm having passed `passed[b]` of
    /// its events; an event the order does not list waits for nothing.
    pub fn allows(&self, arm: usize, event: usize, passed: &[usize]) -> bool {
        self.before
            .get(arm)
            .and_then(|events| events.get(event))
            .is_none_or(|needed| {
                needed
                    .iter()
                    .zip(passed)
                    .enumerate()
                    .all(|(b, (&need, &done))| b == arm || done >= need)
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switches_only_past_the_far_threshold() {
        let h = GripperHysteresis::default();
        assert_eq!(h.next(Grip::Open, 0.55), Grip::Open);
        assert_eq!(h.next(Grip::Open, 0.61), Grip::Closed);
        assert_eq!(h.next(Grip::Closed, 0.45), Grip::Closed);
        assert_eq!(h.next(Grip::Closed, 0.39), Grip::Open);
        assert_eq!(h.next(Grip::Closed, f64::NAN), Grip::Closed);
        assert_eq!(Grip::from_value(Grip::Closed.as_value()), Grip::Closed);
    }

    fn policy() -> GripperPolicy {
        let grasp = [
            Vector3::new(0.0, 0.0, 0.001),
            Vector3::new(0.0, 0.0, -0.001),
        ];
        let release = [
            Vector3::new(0.002, 0.0, 0.0),
            Vector3::new(-0.002, 0.0, 0.0),
        ];
        let event = |result, frame, relations: &[Vector3<f64>]| TaskGripperEvent {
            result,
            frame,
            place: GripperEvent::from_relations(relations, 0.01).unwrap(),
        };
        GripperPolicy::new(vec![
            event(Grip::Closed, 0, &grasp),
            event(Grip::Open, 1, &release),
        ])
    }

    #[test]
    fn the_state_says_which_relation_matters() {
        let mut p = policy();
        let h = GripperHysteresis::default();
        let (object, goal) = (Point3::new(0.6, -0.2, 0.0), Point3::new(0.5, -0.6, 0.1));
        let frames = [object, goal];
        let above = object + Vector3::new(0.0, 0.0, 0.1);
        let mut command = |grip, hand: Point3<f64>| p.command(&h, grip, &hand, &frames).1;
        // Open over the object: close only on it.
        assert_eq!(command(Grip::Open, above), Grip::Open);
        assert_eq!(command(Grip::Open, object), Grip::Closed);
        // Closed and lifting over the object, the same place as the approach: stay closed.
        assert_eq!(command(Grip::Closed, object), Grip::Closed);
        assert_eq!(command(Grip::Closed, above), Grip::Closed);
        // Closed at the box: open; open at the box, every event passed: stay open.
        assert_eq!(command(Grip::Closed, goal), Grip::Open);
        assert_eq!(command(Grip::Open, goal), Grip::Open);
        assert_eq!(command(Grip::Open, object), Grip::Open);
        let mut fresh = policy();
        assert!((fresh.target(Grip::Open, &object, &frames) - 1.0).abs() < 1e-12);
        // A gripper that starts closed waits for the release.
        let mut closed = policy();
        assert!(closed.target(Grip::Closed, &goal, &frames) < 1e-12);
    }

    #[test]
    fn an_event_waits_for_the_other_arms_events_before_it() {
        // The handover: right closes, left closes, right opens, left opens.
        let order = EventOrder::new(&[0, 1, 0, 1], 2);
        assert!(order.allows(0, 0, &[0, 0]));
        assert!(
            !order.allows(1, 0, &[0, 0]),
            "the left waits for the right's grasp"
        );
        assert!(order.allows(1, 0, &[1, 0]));
        assert!(
            !order.allows(0, 1, &[1, 0]),
            "the right keeps it until the left holds it"
        );
        assert!(order.allows(0, 1, &[1, 1]));
        assert!(!order.allows(1, 1, &[1, 1]) && order.allows(1, 1, &[2, 1]));
        assert!(
            order.allows(0, 2, &[2, 2]),
            "past the last event nothing waits"
        );
        let one_arm = EventOrder::new(&[0, 0], 1);
        assert!(one_arm.allows(0, 1, &[1]));
    }

    #[test]
    fn the_tolerance_sets_the_reach_of_an_event() {
        let event = GripperEvent::from_relations(&[Vector3::zeros()], 0.01).unwrap();
        let one_sigma = event.likeness(&Vector3::new(0.01, 0.0, 0.0));
        assert!((one_sigma - (-0.5_f64).exp()).abs() < 1e-12);
        assert_eq!(GripperEvent::from_relations(&[], 0.01), None);
    }
}
