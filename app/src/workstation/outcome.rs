//! What happened to the task's object during a reproduction, watched step by step and told at
//! the end: from the simulator's scene where the robot has one, else from the gripper's state.

use embody_robot::{ObjectSupport, RobotState};
use nalgebra::Point3;

/// What the task's outcome was told from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Evidence {
    /// The simulator's objects: where the object is, whether a gripper holds it.
    Scene,
    /// The gripper's state (Baxter's `EndEffectorState.gripping`) and where the hand was when
    /// it let go: all a robot without a scene tells.
    Gripper,
}

/// What happened to the task.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TaskOutcome {
    /// The object was held at some point: the simulator had it in the hand, or the gripper
    /// reported gripping.
    pub grasped: bool,
    /// The object ended in the box: the simulator's object lies in it, or the gripper let go of
    /// what it gripped with the hand over the box.
    pub in_box: bool,
    /// Times a gripper took hold of the object.
    pub grasps: usize,
    /// Times it let go of it.
    pub releases: usize,
    /// After being let go it came to rest outside the box (the scene), or it was let go with the
    /// hand away from the box (the gripper).
    pub dropped: bool,
    /// What told it.
    pub evidence: Evidence,
}

impl TaskOutcome {
    /// The grab-and-place succeeded: the object ended in the box, grasped once, released once,
    /// never dropped on the way.
    pub fn succeeded(&self) -> bool {
        self.in_box && self.grasps == 1 && self.releases == 1 && !self.dropped
    }

    /// Why the task failed, for the operator; `None` when it succeeded.
    pub fn failure(&self) -> Option<String> {
        if self.succeeded() {
            return None;
        }
        Some(if !self.grasped {
            match self.evidence {
                Evidence::Scene => "the object was never grasped".to_owned(),
                Evidence::Gripper => {
                    "the gripper never reported gripping: the object was not grasped".to_owned()
                }
            }
        } else if self.dropped {
            "the object was dropped on the way".to_owned()
        } else if !self.in_box {
            match self.evidence {
                Evidence::Scene => "the object did not end in the box".to_owned(),
                Evidence::Gripper => {
                    "the gripper did not let go of the object over the box".to_owned()
                }
            }
        } else {
            format!(
                "the object was grasped {} times and released {} times",
                self.grasps, self.releases
            )
        })
    }
}

/// Watches one object's support in the simulator's scene, once per step.
#[derive(Debug, Default)]
pub(super) struct OutcomeWatch {
    held: bool,
    grasps: usize,
    releases: usize,
    /// Let go of and not yet at rest.
    in_flight: bool,
    dropped: bool,
}

impl OutcomeWatch {
    /// Takes the object's support now (`None`: the object is gone from the scene).
    pub(super) fn observe(&mut self, support: Option<ObjectSupport>) {
        let held = matches!(support, Some(ObjectSupport::Held(_)));
        if held && !self.held {
            self.grasps += 1;
        }
        if !held && self.held {
            self.releases += 1;
            self.in_flight = true;
        }
        self.held = held;
        if self.in_flight {
            match support {
                Some(ObjectSupport::Table | ObjectSupport::Floor) => {
                    self.dropped = true;
                    self.in_flight = false;
                }
                Some(ObjectSupport::Container) => self.in_flight = false,
                _ => {}
            }
        }
    }

    /// The outcome, given the object's support at the end.
    pub(super) fn finish(mut self, support: Option<ObjectSupport>) -> TaskOutcome {
        self.observe(support);
        TaskOutcome {
            grasped: self.grasps > 0,
            in_box: support == Some(ObjectSupport::Container),
            grasps: self.grasps,
            releases: self.releases,
            dropped: self.dropped,
            evidence: Evidence::Scene,
        }
    }
}

/// A release counts as over the box within this horizontal distance of the box's position:
/// half the width of the simulator's box (20 cm).
const RELEASE_RADIUS_M: f64 = 0.1;

/// The task's outcome as the right gripper tells it: it gripped something, and let go of it with
/// the hand over the box.
#[derive(Debug, Default)]
pub(super) struct GripperWatch {
    gripping: bool,
    grasps: usize,
    releases: usize,
    released_over_box: bool,
    released_elsewhere: bool,
}

impl GripperWatch {
    pub(super) fn observe(&mut self, state: &RobotState, goal: Point3<f64>) {
        let now = state.right.gripper.gripping;
        if now && !self.gripping {
            self.grasps += 1;
        }
        if self.gripping && !now {
            self.releases += 1;
            let hand = state.right.endpoint_in_base.translation.vector;
            let over_box = (hand.xy() - goal.coords.xy()).norm() <= RELEASE_RADIUS_M;
            self.released_over_box = over_box;
            self.released_elsewhere |= !over_box;
        }
        self.gripping = now;
    }

    pub(super) fn finish(&self) -> TaskOutcome {
        TaskOutcome {
            grasped: self.grasps > 0,
            in_box: self.released_over_box && !self.gripping,
            grasps: self.grasps,
            releases: self.releases,
            dropped: self.released_elsewhere,
            evidence: Evidence::Gripper,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embody_robot::Side;

    fn outcome(supports: &[ObjectSupport]) -> TaskOutcome {
        let mut watch = OutcomeWatch::default();
        let (last, steps) = supports.split_last().unwrap();
        for s in steps {
            watch.observe(Some(*s));
        }
        watch.finish(Some(*last))
    }

    #[test]
    fn a_drop_and_a_second_grasp_are_told_apart_from_a_clean_place() {
        use ObjectSupport::{Container, Falling, Held, Table};
        let held = Held(Side::Right);
        let clean = outcome(&[Table, held, held, Falling, Container]);
        assert!(clean.succeeded(), "{clean:?}");
        // Dropped on the table on the way, picked up again, then put in the box.
        let regrasp = outcome(&[Table, held, Falling, Table, held, Falling, Container]);
        assert_eq!((regrasp.grasps, regrasp.releases), (2, 2));
        assert!(regrasp.dropped && regrasp.in_box && !regrasp.succeeded());
        // Never grasped.
        let missed = outcome(&[Table, Table]);
        assert!(!missed.grasped && !missed.succeeded());
    }
}
