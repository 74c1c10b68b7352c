//! One object's story in the simulator's scene, watched step by step: its grasps and releases,
//! whether it came to rest away from where it goes (a drop), was moved before its first grasp (a
//! knock) or left a gripper that had not opened (a slip).

use embody_robot::{ObjectSupport, RobotState, Side};
use nalgebra::Point3;

/// An object moved more than this before its first grasp was knocked, metres (more than a
/// settling object shifts: under a millimetre).
pub const KNOCK_M: f64 = 0.01;

/// A gripper moved this far from where it let go of an object, percent, tells how: opened
/// (a release) or closed on (the object slipped out).
const GRIPPER_TELLS_PERCENT: f64 = 1.0;

/// Watches one object's support in the simulator's scene, once per step.
#[derive(Debug, Default)]
pub(super) struct SupportWatch {
    held: bool,
    /// The side holding it.
    holder: Option<Side>,
    pub(super) grasps: usize,
    pub(super) releases: usize,
    /// Let go of and not yet at rest.
    in_flight: bool,
    pub(super) dropped: bool,
    /// Where it stood when first seen.
    start: Option<Point3<f64>>,
    pub(super) knocked: bool,
    /// Let go of by this side's gripper at this position, percent, not yet told whether it
    /// opened or the object slipped.
    let_go: Option<(Side, f64)>,
    pub(super) slips: usize,
}

impl SupportWatch {
    /// Takes the object's support and centre now (`None`: the object is gone from the scene),
    /// and the robot's state where there is one (to tell a slip from a release).
    pub(super) fn observe(
        &mut self,
        object: Option<(ObjectSupport, Point3<f64>)>,
        robot: Option<&RobotState>,
    ) {
        let support = object.map(|(s, _)| s);
        if let Some((_, centre)) = object {
            let start = *self.start.get_or_insert(centre);
            self.knocked |= self.grasps == 0 && (centre - start).norm() > KNOCK_M;
        }
        if let (Some((side, at)), Some(robot)) = (self.let_go, robot) {
            let now = robot.arm(side).gripper.position;
            if now < at - GRIPPER_TELLS_PERCENT {
                self.slips += 1;
                self.let_go = None;
            } else if now > at + GRIPPER_TELLS_PERCENT {
                self.let_go = None;
            }
        }
        let held = matches!(support, Some(ObjectSupport::Held(_)));
        if held && !self.held {
            self.grasps += 1;
        }
        if !held && self.held {
            self.releases += 1;
            self.in_flight = true;
            self.let_go = self
                .holder
                .zip(robot)
                .map(|(side, r)| (side, r.arm(side).gripper.position));
        }
        self.held = held;
        self.holder = match support {
            Some(ObjectSupport::Held(side)) => Some(side),
            _ => None,
        };
        if self.in_flight {
            match support {
                Some(ObjectSupport::Table | ObjectSupport::Floor) => {
                    self.dropped = true;
                    self.in_flight = false;
                }
                Some(ObjectSupport::Container | ObjectSupport::OnObject) => self.in_flight = false,
                _ => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embody_robot::{Baxter, SimBaxter, SimConfig, SimWorld};

    #[test]
    fn a_knock_before_the_grasp_and_a_slip_from_a_closed_gripper_are_told() {
        let sim = SimBaxter::new(
            Baxter::embedded().unwrap(),
            SimConfig {
                world: SimWorld::Kinematic,
                ..SimConfig::default()
            },
        );
        let gripper_at = |position: f64| {
            let mut state = sim.state();
            state.right.gripper.position = position;
            state
        };
        let mut watch = SupportWatch::default();
        let at = |x: f64| Point3::new(x, -0.2, -0.175);
        let held = ObjectSupport::Held(Side::Right);
        // Pushed 5 mm, then 15 mm by the closing pads: a knock.
        watch.observe(
            Some((ObjectSupport::Table, at(0.65))),
            Some(&gripper_at(100.0)),
        );
        watch.observe(
            Some((ObjectSupport::Table, at(0.655))),
            Some(&gripper_at(70.0)),
        );
        assert!(!watch.knocked);
        watch.observe(
            Some((ObjectSupport::Table, at(0.665))),
            Some(&gripper_at(58.0)),
        );
        assert!(watch.knocked);
        // Held, then gone from the gripper while it closes on: a slip, a release, a drop.
        watch.observe(Some((held, at(0.665))), Some(&gripper_at(58.0)));
        watch.observe(
            Some((ObjectSupport::Falling, at(0.665))),
            Some(&gripper_at(58.0)),
        );
        watch.observe(
            Some((ObjectSupport::Falling, at(0.665))),
            Some(&gripper_at(55.0)),
        );
        watch.observe(
            Some((ObjectSupport::Table, at(0.665))),
            Some(&gripper_at(40.0)),
        );
        assert_eq!((watch.grasps, watch.releases, watch.slips), (1, 1, 1));
        assert!(watch.dropped);
        // Grasped again and let go by opening: a release, no slip.
        watch.observe(Some((held, at(0.665))), Some(&gripper_at(57.0)));
        watch.observe(
            Some((ObjectSupport::Falling, at(0.665))),
            Some(&gripper_at(59.0)),
        );
        watch.observe(
            Some((ObjectSupport::Falling, at(0.665))),
            Some(&gripper_at(61.0)),
        );
        assert_eq!((watch.grasps, watch.releases, watch.slips), (2, 2, 1));
    }
}
