//! The objects in the physical world ([`SimWorld::Physics`]): the arms' bodies follow the joints,
//! the world steps, and the grippers feel what they touch. A gripper stops where both its pads
//! touch one object and then squeezes it with its holding force; it holds that object while the
//! pads touch it, and closes on when it slips out. An object's support is told from what it
//! touches.
//!
//! [`SimWorld::Physics`]: crate::SimWorld::Physics

use super::SimBaxter;
use crate::sim::gripper::SimGripper;
use crate::sim::physics::{ArmPoses, Part, RigidWorld};
use crate::sim::scene::{Material, ObjectSupport, SceneState};
use crate::{Baxter, Pose, RobotState, Side};

/// The pads' squeeze past the contact at most, metres (half the gap a pad gives way by).
const MAX_SQUEEZE_M: f64 = 0.004;
/// How fast the squeeze follows the force it lacks, metres per newton per step (about a
/// tenth of a stiff rubber pad's compliance: it settles in ten steps or so).
const SQUEEZE_GAIN_M_PER_N: f64 = 2e-5;
/// Steps the pads may lose the object for before the gripper counts it gone (the contact
/// flickers while the object settles between them).
const LOST_AFTER_STEPS: u32 = 3;
/// The simulator's step at start, seconds (each step passes its own).
const FIRST_DT_SECS: f64 = 0.01;

/// What one gripper holds in the physical world.
#[derive(Clone, Copy, Debug, Default)]
struct Grip {
    object: Option<usize>,
    /// How far each pad presses past where it touched, metres.
    squeeze_m: f64,
    steps_lost: u32,
}

/// The physical world of a [`SimBaxter`] and what its grippers hold.
#[derive(Debug)]
pub(super) struct Physical {
    world: RigidWorld,
    grips: [Grip; 2],
    /// Per arm: the model's indices of the hand, lower forearm and upper forearm links.
    links: [[usize; 3]; 2],
}

/// The model's link indices of `side`'s hand, lower forearm and upper forearm.
fn arm_links(baxter: &Baxter, side: Side) -> [usize; 3] {
    let prefix = match side {
        Side::Left => "left",
        Side::Right => "right",
    };
    ["hand", "lower_forearm", "upper_forearm"].map(|link| {
        baxter
            .model()
            .link_index(&format!("{prefix}_{link}"))
            // Baxter::from_model checked the arm chains, which run through these links.
            .unwrap_or_default()
    })
}

impl Physical {
    /// The world of `scene`, its objects made of `materials`, the robot in `state`.
    pub(super) fn new(
        baxter: &Baxter,
        scene: &SceneState,
        materials: &[Material],
        state: &RobotState,
        gravity: f64,
    ) -> Self {
        let links = Side::BOTH.map(|side| arm_links(baxter, side));
        let grips = [Grip::default(); 2];
        let arms = arm_poses(baxter, state, &links, &grips);
        Self {
            world: RigidWorld::new(scene, materials, &arms, gravity, FIRST_DT_SECS),
            grips,
            links,
        }
    }
}

/// Where each arm's bodies go for `state`: the pads at the gripper's gap, less the squeeze.
fn arm_poses(
    baxter: &Baxter,
    state: &RobotState,
    links: &[[usize; 3]; 2],
    grips: &[Grip; 2],
) -> [ArmPoses; 2] {
    let poses = baxter.link_poses(state);
    let at = |i: usize| poses.get(i).copied().unwrap_or_else(Pose::identity);
    Side::BOTH.map(|side| {
        let arm = state.arm(side);
        let [hand, lower, upper] = links[side as usize];
        let gap = SimGripper::gap_at(arm.gripper.position) - 2.0 * grips[side as usize].squeeze_m;
        ArmPoses {
            endpoint: arm.endpoint_in_base,
            hand: at(hand),
            lower_forearm: at(lower),
            upper_forearm: at(upper),
            gap_m: gap,
        }
    })
}

impl SimBaxter {
    /// One step of the physical world: the arms' bodies to where the joints are now, the world
    /// stepped, the grippers' grips and the objects' poses and supports read back.
    pub(super) fn step_physics(&mut self, dt: f64) {
        let state = self.state();
        let Some(physical) = self.physical.as_mut() else {
            return;
        };
        let arms = arm_poses(&self.baxter, &state, &physical.links, &physical.grips);
        physical.world.step(&arms, dt);
        for side in Side::BOTH {
            let gripper = &mut self.arms[side as usize].gripper;
            let grip = &mut physical.grips[side as usize];
            update_grip(
                &physical.world,
                side,
                gripper,
                grip,
                self.scene.objects.len(),
            );
        }
        for i in 0..self.scene.objects.len() {
            if let Some(pose) = physical.world.object_pose(i) {
                self.scene.objects[i].pose_in_base = pose;
            }
            let held_by = Side::BOTH.into_iter().filter(|&side| {
                physical.grips[side as usize].object == Some(i)
                    && self.arms[side as usize].gripper.is_gripping()
            });
            let previous = self.scene.objects[i].support;
            let support = match held_by.collect::<Vec<_>>()[..] {
                [side] => ObjectSupport::Held(side),
                // Both hands on it (a handover): the one that had it keeps it.
                [first, _] => match previous {
                    ObjectSupport::Held(side) => ObjectSupport::Held(side),
                    _ => ObjectSupport::Held(first),
                },
                _ => resting_support(&self.scene, &physical.world, i),
            };
            self.scene.objects[i].support = support;
        }
    }

    /// Object `i` put down at `pose` in the physical world: the grippers let go of it.
    pub(super) fn place_physical_object(&mut self, i: usize, pose: &Pose) {
        if let Some(physical) = self.physical.as_mut() {
            physical.world.place_object(i, pose);
            for (side, grip) in Side::BOTH.into_iter().zip(&mut physical.grips) {
                if grip.object == Some(i) {
                    *grip = Grip::default();
                    self.arms[side as usize].gripper.unblock();
                }
            }
        }
    }

    /// The box moved in the physical world, from where it was (`from`) to where the scene has it.
    pub(super) fn move_physical_container(&mut self, from: &crate::Container) {
        if let Some(physical) = self.physical.as_mut() {
            physical.world.move_container(from, &self.scene.container);
        }
    }
}

/// A gripper's grip after a step: taken when both pads touch one object while closing, its
/// squeeze following the holding force, lost when the pads no longer touch it or it opens.
fn update_grip(
    world: &RigidWorld,
    side: Side,
    gripper: &mut SimGripper,
    grip: &mut Grip,
    objects: usize,
) {
    if !gripper.is_closing() {
        *grip = Grip::default();
        return;
    }
    let both = |i: usize| match world.pad_forces_n(side, i) {
        [Some(a), Some(b)] => Some((a + b) / 2.0),
        _ => None,
    };
    match grip.object {
        None => {
            if let Some(i) = (0..objects).find(|&i| both(i).is_some()) {
                gripper.block_at(gripper.position());
                *grip = Grip {
                    object: Some(i),
                    ..Grip::default()
                };
            }
        }
        Some(i) => match both(i) {
            Some(force_n) => {
                grip.steps_lost = 0;
                let lacking = gripper.holding_force_n() - force_n;
                grip.squeeze_m =
                    (grip.squeeze_m + SQUEEZE_GAIN_M_PER_N * lacking).clamp(0.0, MAX_SQUEEZE_M);
            }
            None => {
                grip.steps_lost += 1;
                if grip.steps_lost > LOST_AFTER_STEPS {
                    *grip = Grip::default();
                    gripper.unblock();
                }
            }
        },
    }
}

/// What object `i`, not held, rests on, told from what it touches: nothing (falling); the box,
/// with its centre inside the walls and below their top; another object under it; the table;
/// the floor. An object on the box's rim is not in it: it counts as on the table.
fn resting_support(scene: &SceneState, world: &RigidWorld, i: usize) -> ObjectSupport {
    let touching = world.touching(i);
    let Some(object) = scene.objects.get(i) else {
        return ObjectSupport::Falling;
    };
    let c = object.centre();
    let container = &scene.container;
    let rim_z = container.bottom_center_in_base.z + container.outer_size.z;
    let resting = touching.iter().any(|p| !matches!(p, Part::Arm(_)));
    if !resting {
        return ObjectSupport::Falling;
    }
    let on_box_or_object = touching
        .iter()
        .any(|p| matches!(p, Part::Container | Part::Object(_)));
    if on_box_or_object && container.is_inside_xy(c.x, c.y) && c.z < rim_z {
        return ObjectSupport::Container;
    }
    let on_object = touching.iter().any(|p| match p {
        Part::Object(j) => scene
            .objects
            .get(*j)
            .is_some_and(|below| below.centre().z < c.z - object.size.z / 4.0),
        _ => false,
    });
    if on_object {
        ObjectSupport::OnObject
    } else if touching.contains(&Part::Floor) {
        ObjectSupport::Floor
    } else {
        ObjectSupport::Table
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_rig::{grasp_from_above, grasp_from_above_off, right_to, run, sim_in};
    use super::*;
    use crate::{GripperCommand, SimWorld};

    fn cube(sim: &SimBaxter) -> crate::SceneObject {
        sim.scene().object("cube").unwrap().clone()
    }

    #[test]
    fn a_centred_grasp_lifts_the_cube_and_carries_it() {
        let mut sim = sim_in(SimWorld::Physics);
        sim.calibrate_gripper(Side::Right);
        let (start, _) = grasp_from_above(&mut sim, "cube");
        let gripper = sim.state().right.gripper;
        eprintln!("gripper {gripper:?} cube {:?} squeeze {:?}", cube(&sim), sim.physical.as_ref().unwrap().grips[1]);
        assert!(gripper.gripping, "{gripper:?}");
        assert_eq!(cube(&sim).support, ObjectSupport::Held(Side::Right));
        let lift = right_to(&sim, start.x, start.y + 0.1, start.z + 0.15, None);
        run(&mut sim, &lift, 3.0);
        let held = cube(&sim);
        let hand = sim.state().right.endpoint_in_base.translation.vector;
        eprintln!("held {held:?} hand {hand}");
        assert_eq!(held.support, ObjectSupport::Held(Side::Right));
        assert!(held.pose_in_base.translation.z > start.z + 0.1, "{held:?}");
    }

    #[test]
    fn a_grasp_2_5_cm_off_in_x_does_not_lift_the_cube() {
        let mut sim = sim_in(SimWorld::Physics);
        sim.calibrate_gripper(Side::Right);
        let (start, _) = grasp_from_above_off(&mut sim, "cube", 0.025);
        let lift = right_to(&sim, start.x + 0.025, start.y, start.z + 0.15, Some(GripperCommand::CLOSE));
        run(&mut sim, &lift, 3.0);
        let after = cube(&sim);
        eprintln!("after {after:?} gripper {:?}", sim.state().right.gripper);
        assert!(after.pose_in_base.translation.z < start.z + 0.01, "{after:?}");
        assert!(!matches!(after.support, ObjectSupport::Held(_)), "{after:?}");
    }
}
