//! What happened to the task's object during a reproduction, where the robot can tell (the
//! simulator knows its objects): watched step by step, told at the end.

use embody_robot::ObjectSupport;

/// What happened to the task, where the robot can tell (the simulator knows its objects).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TaskOutcome {
    /// The object was held by the gripper at some point.
    pub grasped: bool,
    /// The object ended in the box.
    pub in_box: bool,
    /// Times a gripper took hold of the object.
    pub grasps: usize,
    /// Times it let go of it.
    pub releases: usize,
    /// After being let go it came to rest outside the box (on the table, on the floor).
    pub dropped: bool,
}

impl TaskOutcome {
    /// The grab-and-place succeeded: the object ended in the box, grasped once, released once,
    /// never dropped on the way.
    pub fn succeeded(&self) -> bool {
        self.in_box && self.grasps == 1 && self.releases == 1 && !self.dropped
    }
}

/// Watches one object's support, once per step.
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
