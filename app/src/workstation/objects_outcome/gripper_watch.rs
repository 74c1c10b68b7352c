//! The outcome as the grippers tell it, on a robot without a scene (Baxter over ROS): each hand
//! gripped, and let go with the hand over each of its spots in order.

use embody_robot::{RobotState, Side};
use nalgebra::Point3;

use super::outcome::{Evidence, TaskOutcome};

/// A release counts as over its spot within this horizontal distance of it: half the width of
/// the simulator's box (20 cm).
const RELEASE_RADIUS_M: f64 = 0.1;

/// The task's outcome as an arm's gripper tells it: it gripped something, and let go of it with
/// the hand over each release's spot, in order.
#[derive(Debug)]
pub(in crate::workstation) struct GripperWatch {
    side: Side,
    /// Where each placement is let go of, in order.
    spots: Vec<Point3<f64>>,
    gripping: bool,
    grasps: usize,
    releases: usize,
    /// Per spot: the last release matched to it was over it.
    over: Vec<bool>,
    released_elsewhere: bool,
}

impl GripperWatch {
    /// Watches `side`'s gripper let go at `spots` in order.
    pub(in crate::workstation) fn new(side: Side, spots: Vec<Point3<f64>>) -> Self {
        Self {
            side,
            over: vec![false; spots.len()],
            spots,
            gripping: false,
            grasps: 0,
            releases: 0,
            released_elsewhere: false,
        }
    }

    pub(in crate::workstation) fn observe(&mut self, state: &RobotState) {
        let arm = state.arm(self.side);
        let now = arm.gripper.gripping;
        if now && !self.gripping {
            self.grasps += 1;
        }
        if self.gripping && !now {
            // A release past the last spot is matched to the last spot.
            let i = self.releases.min(self.spots.len().saturating_sub(1));
            self.releases += 1;
            if let Some(spot) = self.spots.get(i) {
                let hand = arm.endpoint_in_base.translation.vector;
                let over_spot = (hand.xy() - spot.coords.xy()).norm() <= RELEASE_RADIUS_M;
                self.over[i] = over_spot;
                self.released_elsewhere |= !over_spot;
            }
        }
        self.gripping = now;
    }

    /// The outcome the grippers of `arms` tell together: each gripped, and let go over each of
    /// its spots. Each hand's releases count on their own, so a handover is two of them.
    pub(in crate::workstation) fn finish(arms: &[Self]) -> TaskOutcome {
        TaskOutcome {
            grasped: arms.iter().all(|a| a.spots.is_empty() || a.grasps > 0),
            placed: arms.iter().any(|a| !a.over.is_empty())
                && arms
                    .iter()
                    .all(|a| a.over.iter().all(|&o| o) && !a.gripping),
            grasps: arms.iter().map(|a| a.grasps).sum(),
            releases: arms.iter().map(|a| a.releases).sum(),
            dropped: arms.iter().any(|a| a.released_elsewhere),
            knocked: false,
            slips: 0,
            moved: arms.iter().map(|a| a.spots.len()).sum(),
            objects: Vec::new(),
            evidence: Evidence::Gripper,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embody_lbd::{Task, placements};
    use embody_robot::Pose;
    use std::path::Path;

    fn handover() -> Task {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/handover.toml");
        Task::read(&path).unwrap()
    }

    #[test]
    fn without_a_scene_each_hand_must_let_go_over_its_own_spot() {
        let baxter = embody_robot::Baxter::embedded().unwrap();
        let task = handover();
        let (meet, box_bottom) = (Point3::new(0.68, -0.01, 0.05), Point3::new(0.55, 0.4, -0.2));
        let spots = |side| match side {
            Side::Right => vec![meet],
            Side::Left => vec![box_bottom],
        };
        // Each hand closes, goes to `release` and opens there.
        let run = |release: [Point3<f64>; 2]| {
            let mut watches: Vec<GripperWatch> = [Side::Right, Side::Left]
                .into_iter()
                .map(|side| GripperWatch::new(side, spots(side)))
                .collect();
            let mut state = RobotState::at_rest(&baxter, 0.0);
            for (side, release) in [Side::Right, Side::Left].into_iter().zip(release) {
                state.arm_mut(side).gripper.gripping = true;
                watches.iter_mut().for_each(|w| w.observe(&state));
                let arm = state.arm_mut(side);
                arm.endpoint_in_base = Pose::translation(release.x, release.y, release.z);
                arm.gripper.gripping = false;
                watches.iter_mut().for_each(|w| w.observe(&state));
            }
            GripperWatch::finish(&watches)
        };
        assert_eq!(placements(&task).len(), 2);
        let done = run([meet, box_bottom]);
        assert!(done.succeeded(), "{done:?}");
        assert_eq!((done.moved, done.grasps, done.releases), (2, 2, 2));
        // The left let go at the handover point, not over the box.
        let early = run([meet, meet]);
        assert!(early.dropped && !early.succeeded(), "{early:?}");
    }
}
