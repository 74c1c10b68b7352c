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
use crate::{Baxter, FINGER_TRAVEL_M, Pose, RobotState, Side};

/// The pads' squeeze past the contact at most, metres (half the gap a pad gives way by).
const MAX_SQUEEZE_M: f64 = 0.004;
/// The squeeze the pads start pressing with where they touch, metres.
const FIRST_SQUEEZE_M: f64 = 0.0002;
/// The part of the force's shortfall the squeeze makes up each step (its stiffness read from
/// the last step: the contact's stiffness grows with the object's mass).
const SQUEEZE_GAIN: f64 = 0.3;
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
                dt,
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
    dt: f64,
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
                let squeeze = if force_n > 0.1 && grip.squeeze_m > 0.0 {
                    let ratio = (gripper.holding_force_n() / force_n).clamp(0.5, 2.0);
                    grip.squeeze_m * (1.0 + SQUEEZE_GAIN * (ratio - 1.0))
                } else {
                    grip.squeeze_m + FIRST_SQUEEZE_M
                };
                grip.squeeze_m = squeeze.clamp(0.0, MAX_SQUEEZE_M);
                // Short of the force with the pads' give used up (a cube the pads first met by
                // its edges, turning square between them): the fingers close on.
                let beyond_m = squeeze - MAX_SQUEEZE_M;
                if beyond_m > 0.0 {
                    gripper.close_on(beyond_m / FINGER_TRAVEL_M * 100.0, dt);
                }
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
    use nalgebra::Vector3;

    use super::super::test_rig::{
        arm_to, grasp_and_lift, grasp_from_above, grasp_from_above_off, right_to, run, sim_in,
        with_right_gripper,
    };
    use super::*;
    use crate::{GripperCommand, RobotCommand, SceneConfig, SceneObject, SimConfig, SimWorld};

    fn cube(sim: &SimBaxter) -> SceneObject {
        sim.scene().object("cube").unwrap().clone()
    }

    /// The cube grasped and carried to `to` (its centre), the gripper still closed.
    fn carry_cube_to(sim: &mut SimBaxter, to: Vector3<f64>) -> RobotCommand {
        sim.calibrate_gripper(Side::Right);
        // The grasp point (the cube's centre) lies 15 mm above the endpoint.
        // Straight up first: a hand moving low across the table carries the cube into the
        // box's wall.
        grasp_and_lift(sim, "cube", 0.0, 2.0);
        let over = right_to(sim, to.x, to.y, to.z + 0.1, Some(GripperCommand::CLOSE));
        run(sim, &over, 3.0);
        let there = right_to(sim, to.x, to.y, to.z - 0.015, Some(GripperCommand::CLOSE));
        run(sim, &there, 2.0);
        there
    }

    /// How far `object` is turned from standing upright, radians.
    fn tilt(object: &SceneObject) -> f64 {
        let up = object.pose_in_base.rotation * Vector3::z();
        up.angle(&Vector3::z())
    }

    #[test]
    fn a_centred_grasp_lifts_the_cube_and_carries_it() {
        let mut sim = sim_in(SimWorld::Physics);
        sim.calibrate_gripper(Side::Right);
        let (start, _) = grasp_from_above(&mut sim, "cube");
        let gripper = sim.state().right.gripper;
        assert!(gripper.gripping, "{gripper:?}");
        // It stopped on the 4 cm cube (57.6 % open at 40 mm), less the pads' squeeze.
        assert!(
            gripper.position > 50.0 && gripper.position <= 60.0,
            "{gripper:?}"
        );
        assert_eq!(cube(&sim).support, ObjectSupport::Held(Side::Right));
        // The pads press with the holding force (within a tenth, as the squeeze follows it).
        let physical = sim.physical.as_ref().unwrap();
        let [Some(a), Some(b)] = physical.world.pad_forces_n(Side::Right, 0) else {
            panic!("both pads touch the cube");
        };
        let holding = sim.state().right.gripper;
        let wanted = sim.arms[1].gripper.holding_force_n();
        assert!(
            ((a + b) / 2.0 - wanted).abs() < 0.1 * wanted,
            "{a} N and {b} N for {wanted} N ({holding:?})"
        );
        let carried = start + Vector3::new(0.0, 0.1, 0.15);
        let lift = right_to(&sim, carried.x, carried.y, carried.z - 0.015, None);
        run(&mut sim, &lift, 3.0);
        let held = cube(&sim);
        assert_eq!(held.support, ObjectSupport::Held(Side::Right));
        let off = (held.pose_in_base.translation.vector - carried).norm();
        assert!(
            off < 0.01,
            "{off} m from where the hand carried it: {held:?}"
        );
    }

    #[test]
    fn a_cube_the_pads_meet_by_its_edges_turns_square_and_is_carried() {
        let mut sim = sim_in(SimWorld::Physics);
        sim.calibrate_gripper(Side::Right);
        // Turned 0.5 rad about the vertical: 54 mm across the pads where square it is 40 mm,
        // more than the pads' give. The fingers close on as the cube turns square.
        let mut pose = cube(&sim).pose_in_base;
        pose.rotation = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.5);
        sim.scene.objects[0].pose_in_base = pose;
        sim.place_physical_object(0, &pose);
        let start = grasp_and_lift(&mut sim, "cube", 0.0, 3.0);
        let held = cube(&sim);
        assert_eq!(held.support, ObjectSupport::Held(Side::Right), "{held:?}");
        assert!(held.pose_in_base.translation.z > start.z + 0.1, "{held:?}");
        let gripper = sim.state().right.gripper;
        assert!(gripper.position <= 60.0, "squared at 40 mm: {gripper:?}");
    }

    #[test]
    fn a_grasp_2_5_cm_off_in_x_does_not_lift_the_cube() {
        let mut sim = sim_in(SimWorld::Physics);
        sim.calibrate_gripper(Side::Right);
        let start = grasp_and_lift(&mut sim, "cube", 0.025, 3.0);
        let after = cube(&sim);
        assert!(
            after.pose_in_base.translation.z < start.z + 0.01,
            "{after:?}"
        );
        assert_eq!(after.support, ObjectSupport::Table, "{after:?}");
        // Pushed by the closing pads, or slipped out of them: it moved, and the gripper closed
        // on nothing.
        let moved = (after.pose_in_base.translation.vector - start).norm();
        assert!(moved > 0.005, "{moved} m");
        let gripper = sim.state().right.gripper;
        assert!(!gripper.gripping && gripper.position < 1.0, "{gripper:?}");
    }

    #[test]
    fn opening_over_the_box_leaves_the_cube_resting_inside_the_walls() {
        let mut sim = sim_in(SimWorld::Physics);
        let bin = sim.scene().container.bottom_center_in_base;
        let over = carry_cube_to(&mut sim, Vector3::new(bin.x, bin.y, bin.z + 0.2));
        run(
            &mut sim,
            &with_right_gripper(&over, GripperCommand::OPEN),
            2.0,
        );
        let after = cube(&sim);
        assert_eq!(after.support, ObjectSupport::Container, "{after:?}");
        assert!(sim.scene().is_in_container("cube"));
        let c = after.pose_in_base.translation.vector;
        assert!(sim.scene().container.is_inside_xy(c.x, c.y), "{after:?}");
        // On the box's floor (1 cm thick), at rest: 2.5 cm up, whichever face it fell on, or
        // 2 cm.
        let floor = sim.scene().container.floor_top_z();
        assert!(c.z - floor > 0.015 && c.z - floor < 0.03, "{after:?}");
    }

    #[test]
    fn a_cube_let_go_above_the_rim_ends_where_physics_puts_it() {
        let mut sim = sim_in(SimWorld::Physics);
        let container = sim.scene().container;
        let bin = container.bottom_center_in_base;
        // Over the middle of the -y wall, the cube's bottom 20 cm above the rim.
        let rim = Vector3::new(
            bin.x,
            bin.y - (container.outer_size.y - container.wall_m) / 2.0,
            bin.z + container.outer_size.z,
        );
        let over = carry_cube_to(&mut sim, rim + Vector3::new(0.0, 0.0, 0.2 + 0.025));
        run(
            &mut sim,
            &with_right_gripper(&over, GripperCommand::OPEN),
            3.0,
        );
        let after = cube(&sim);
        let c = after.pose_in_base.translation.vector;
        // Not stood upright on the table under the release spot, through the wall (the
        // kinematic world's answer): it tipped off the rim to one side, or lies tilted on it.
        let beside_the_wall = (c.y - rim.y).abs() > 0.02 + container.wall_m / 2.0 - 1e-3;
        assert!(
            beside_the_wall || tilt(&after) > 0.2,
            "{after:?} (tilted {} rad)",
            tilt(&after)
        );
        assert!(!matches!(
            after.support,
            ObjectSupport::Falling | ObjectSupport::Held(_)
        ));
        assert_eq!(
            sim.scene().is_in_container("cube"),
            container.is_inside_xy(c.x, c.y),
            "{after:?}"
        );
    }

    #[test]
    fn the_wrist_and_hand_swept_through_a_standing_post_move_it() {
        // A 40 cm post: tall enough to stand in the way of the wrist above the hand.
        let mut scene = SceneConfig::default();
        scene.objects[0].size = Vector3::new(0.04, 0.04, 0.4);
        let mut sim = SimBaxter::new(
            crate::Baxter::embedded().unwrap(),
            SimConfig {
                scene,
                world: SimWorld::Physics,
                ..SimConfig::default()
            },
        );
        // The fingertips 7 cm above the table, on the far side; the wrist's capsule there runs
        // from the hand straight up to the lower forearm.
        let hand_at = [0.65, -0.05, -0.13];
        let to = RobotCommand {
            right: arm_to(&sim, Side::Right, hand_at, None),
            ..RobotCommand::HOLD
        };
        run(&mut sim, &to, 4.0);
        let state = sim.state();
        let physical = sim.physical.as_ref().unwrap();
        let poses = sim.baxter.link_poses(&state);
        let [hand, lower, _] = physical.links[1];
        let wrist_mid = (poses[hand].translation.vector + poses[lower].translation.vector) / 2.0;
        assert!(
            wrist_mid.z > -0.2 && wrist_mid.z < 0.2,
            "the wrist within the post's height: {wrist_mid}"
        );
        // Back 25 cm to the right, the post put down where the wrist was, then the sweep.
        let away = RobotCommand {
            right: arm_to(&sim, Side::Right, [0.65, -0.3, -0.13], None),
            ..RobotCommand::HOLD
        };
        run(&mut sim, &away, 4.0);
        assert!(sim.place_object("cube", [wrist_mid.x, wrist_mid.y]));
        run(&mut sim, &RobotCommand::HOLD, 0.5);
        let before = cube(&sim);
        assert!(tilt(&before) < 0.01, "it stands: {before:?}");
        run(&mut sim, &to, 4.0);
        let after = cube(&sim);
        let moved = (after.pose_in_base.translation.vector.xy()
            - before.pose_in_base.translation.vector.xy())
        .norm();
        assert!(
            moved > 0.03 || tilt(&after) > 0.3,
            "moved {moved} m, tilted {} rad: {after:?}",
            tilt(&after)
        );
    }

    #[test]
    fn the_same_commands_give_the_same_world() {
        let end = || {
            let mut sim = sim_in(SimWorld::Physics);
            grasp_from_above_off(&mut sim, "cube", 0.012);
            let lift = right_to(&sim, 0.6, -0.25, -0.05, Some(GripperCommand::CLOSE));
            run(&mut sim, &lift, 1.0);
            (cube(&sim).pose_in_base, sim.state())
        };
        assert_eq!(end(), end());
    }
}
