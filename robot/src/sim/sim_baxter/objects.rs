//! The objects under the grippers in the kinematic world: caught between closing pads (also from
//! the other gripper, a handover), carried, let go to fall onto what is below; and put down by
//! hand (in either world).

use nalgebra::{UnitQuaternion, Vector3};

use super::SimBaxter;
use crate::sim::gripper::SimGripper;
use crate::sim::scene::{ObjectSupport, SceneState};
use crate::{PointMass, Pose, Side};

/// The point between the finger pads, in the endpoint frame: the pads' centres lie 15 mm
/// behind the fingertip frame (URDF collision geometry of the tips).
const GRASP_POINT_IN_ENDPOINT: Vector3<f64> = Vector3::new(0.0, 0.0, -0.015);

/// How much wider than the gap an object may be and still be caught, metres: the fingers stop
/// where they first meet it, and as the arm settles the object turns a little and its width
/// across the pads grows by a tenth of a millimetre (the handover's left hand, closing on the cube
/// the right holds, never caught it with no give, 2026-12-25).
const PAD_GIVE_M: f64 = 0.001;

impl SimBaxter {
    /// Closing grippers catch an object between their pads, also one the other gripper holds;
    /// opening ones let go, and an object the other gripper also holds stays in it.
    pub(super) fn step_grasps(&mut self) {
        for side in Side::BOTH {
            let endpoint = self.endpoint(side);
            let gripper = &mut self.arms[side as usize].gripper;
            let holding = (0..self.scene.objects.len())
                .find(|&i| self.scene.objects[i].support == ObjectSupport::Held(side));
            let also_holding = (0..self.scene.objects.len())
                .find(|&i| self.also_held[i].is_some_and(|(s, _)| s == side));
            match (gripper.is_closing(), holding.or(also_holding)) {
                (false, Some(i)) if also_holding == Some(i) => self.also_held[i] = None,
                (false, Some(i)) => match self.also_held[i].take() {
                    Some((other, local)) => {
                        self.scene.objects[i].support = ObjectSupport::Held(other);
                        self.held_in_endpoint[i] = Some(local);
                    }
                    None => {
                        let object = &mut self.scene.objects[i];
                        let (_, _, yaw) = object.pose_in_base.rotation.euler_angles();
                        object.pose_in_base.rotation =
                            UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
                        object.support = ObjectSupport::Falling;
                        self.fall_speed[i] = 0.0;
                        self.held_in_endpoint[i] = None;
                    }
                },
                (true, None) => {
                    let gap = SimGripper::gap_at(gripper.position());
                    let tolerance = self.config.grasp_tolerance_m;
                    let also_held = &self.also_held;
                    let candidate = self.scene.objects.iter().enumerate().position(|(i, o)| {
                        let local = endpoint.inverse() * o.pose_in_base;
                        let offset = local.translation.vector - GRASP_POINT_IN_ENDPOINT;
                        // Free, or held by the other gripper alone.
                        let takeable = match o.support {
                            ObjectSupport::Held(holder) => holder != side && also_held[i].is_none(),
                            _ => true,
                        };
                        offset.norm() <= tolerance
                            && width_across_fingers(&local, &o.size) <= gap + PAD_GIVE_M
                            && takeable
                    });
                    if let Some(i) = candidate {
                        let local = endpoint.inverse() * self.scene.objects[i].pose_in_base;
                        let width = width_across_fingers(&local, &self.scene.objects[i].size);
                        gripper.block_at(SimGripper::position_for_gap(width));
                        // Fingers that stop on an object with no holding force lift nothing.
                        if gripper.is_gripping() && gripper.holding_force_n() > 0.0 {
                            if matches!(self.scene.objects[i].support, ObjectSupport::Held(_)) {
                                self.also_held[i] = Some((side, local));
                            } else {
                                self.scene.objects[i].support = ObjectSupport::Held(side);
                                self.held_in_endpoint[i] = Some(local);
                            }
                        }
                    }
                }
                _ => {}
            }
        }
    }

    /// Held objects follow their gripper; released ones fall to the surface below.
    pub(super) fn step_objects(&mut self, dt: f64) {
        let endpoints = Side::BOTH.map(|s| self.endpoint(s));
        for i in 0..self.scene.objects.len() {
            let support = self.scene.objects[i].support;
            match support {
                ObjectSupport::Held(side) => {
                    if let Some(local) = self.held_in_endpoint[i] {
                        self.scene.objects[i].pose_in_base = endpoints[side as usize] * local;
                    }
                }
                ObjectSupport::Falling => {
                    let p = self.scene.objects[i].pose_in_base.translation.vector;
                    let bottom = p.z - self.scene.objects[i].size.z / 2.0;
                    let (surface, lands_on) = self.scene.support_below(p.x, p.y, bottom, i);
                    self.fall_speed[i] += self.config.gravity * dt;
                    let object = &mut self.scene.objects[i];
                    let rest_z = surface + object.size.z / 2.0;
                    let z = p.z - self.fall_speed[i] * dt;
                    if z <= rest_z {
                        object.pose_in_base.translation.vector.z = rest_z;
                        object.support = lands_on;
                        self.fall_speed[i] = 0.0;
                    } else {
                        object.pose_in_base.translation.vector.z = z;
                    }
                }
                _ => {}
            }
        }
    }

    /// Puts the object called `name` down at (x, y), standing on the surface under it (a
    /// gripper holding it lets go of it first); `false` if there is no such object.
    pub fn place_object(&mut self, name: &str, position_xy: [f64; 2]) -> bool {
        let Some(i) = self.scene.objects.iter().position(|o| o.name == name) else {
            return false;
        };
        let [x, y] = position_xy;
        let (surface, support) = self.scene.surface_below(x, y);
        let object = &mut self.scene.objects[i];
        object.pose_in_base = Pose::translation(x, y, surface + object.size.z / 2.0);
        object.support = support;
        let pose = object.pose_in_base;
        self.fall_speed[i] = 0.0;
        self.held_in_endpoint[i] = None;
        self.also_held[i] = None;
        self.place_physical_object(i, &pose);
        true
    }

    /// Moves the container to stand with its bottom's centre at (x, y) on the table; whatever lay
    /// in it falls onto what is under it now (in the physical world, the box moves at once, as
    /// if lifted away).
    pub fn place_container(&mut self, position_xy: [f64; 2]) {
        let [x, y] = position_xy;
        let from = self.scene.container;
        let bottom = &mut self.scene.container.bottom_center_in_base;
        bottom.x = x;
        bottom.y = y;
        self.move_physical_container(&from);
        for (i, object) in self.scene.objects.iter_mut().enumerate() {
            if object.support == ObjectSupport::Container {
                object.support = ObjectSupport::Falling;
                self.fall_speed[i] = 0.0;
            }
        }
    }

    /// The scene now.
    pub fn scene(&self) -> &SceneState {
        &self.scene
    }

    /// What each gripper carries, `[left, right]`: its object's mass and centre. In the
    /// physical world an object is held while both pads of a gripping hand touch it, as the
    /// world's contacts tell (see `physical`); an object the hand grips that still rests on
    /// the table counts all its weight.
    pub fn held_loads(&self) -> [Option<PointMass>; 2] {
        let mut loads = [None, None];
        let objects = self.scene.objects.iter().zip(&self.config.scene.objects);
        for (object, made_of) in objects {
            if let ObjectSupport::Held(side) = object.support {
                loads[side as usize] = Some(PointMass {
                    mass_kg: made_of.material.mass_of(&object.size),
                    centre: object.centre(),
                });
            }
        }
        loads
    }

    /// Gravity, m/s², along the base frame's −z.
    pub fn gravity_mps2(&self) -> f64 {
        self.config.gravity
    }
}

/// The extent of a box of `size`, posed `local` in the endpoint frame, along the endpoint's y
/// axis (the direction the fingers close in).
fn width_across_fingers(local: &Pose, size: &Vector3<f64>) -> f64 {
    let y_in_object = local.rotation.inverse() * Vector3::y();
    y_in_object.abs().dot(size)
}

#[cfg(test)]
mod tests {
    use super::super::test_rig::{
        arm_to, grasp_and_lift, grasp_from_above, right_to, run, sim, sim_in, sim_with_cubes,
        with_right_gripper,
    };
    use super::*;
    use crate::{ArmCommand, GripperCommand, RobotCommand, SimWorld};

    #[test]
    fn the_load_a_hand_carries_is_its_lifted_objects_in_either_world() {
        for world in [SimWorld::Kinematic, SimWorld::Physics] {
            let mut sim = sim_in(world);
            sim.calibrate_gripper(Side::Right);
            assert_eq!(sim.held_loads(), [None, None], "{world:?}");
            let start = grasp_and_lift(&mut sim, "cube", 0.0, 3.0);
            let cube = sim.scene().object("cube").unwrap().clone();
            assert!(cube.centre().z > start.z + 0.1, "{world:?}: {cube:?}");
            let made_of = sim.config.scene.objects.iter().find(|o| o.name == "cube");
            let made_of = made_of.unwrap().material;
            let [None, Some(load)] = sim.held_loads() else {
                panic!("{world:?}: {:?}", sim.held_loads());
            };
            assert_eq!(load.mass_kg, made_of.mass_of(&cube.size), "{world:?}");
            assert_eq!(load.centre, cube.centre(), "{world:?}");
        }
    }

    #[test]
    fn the_left_gripper_takes_an_object_the_right_holds() {
        let mut sim = sim();
        sim.calibrate_gripper(Side::Right);
        sim.calibrate_gripper(Side::Left);
        grasp_from_above(&mut sim, "cube");
        // The right hand holds it up in front of the robot; the left comes beside it, 15 mm to
        // its left: both grasp points within the tolerance of the cube's centre.
        let meet = [0.7, 0.06, 0.05];
        let right = arm_to(&sim, Side::Right, meet, Some(GripperCommand::CLOSE));
        let beside = [meet[0], meet[1] + 0.01, meet[2]];
        let both = |left: ArmCommand, right: ArmCommand| RobotCommand {
            left,
            right,
            ..RobotCommand::HOLD
        };
        run(&mut sim, &both(ArmCommand::HOLD, right), 3.0);
        // Over there by way of a point above its own side: from the neutral posture the solver
        // does not find the point in front in one go.
        let on_the_way = arm_to(&sim, Side::Left, [0.65, 0.25, 0.1], None);
        run(&mut sim, &both(on_the_way, right), 3.0);
        let left = arm_to(&sim, Side::Left, beside, Some(GripperCommand::OPEN));
        run(&mut sim, &both(left, right), 3.0);
        let support = |sim: &SimBaxter| sim.scene().object("cube").unwrap().support;
        assert_eq!(support(&sim), ObjectSupport::Held(Side::Right));
        let closed = |arm: ArmCommand| ArmCommand {
            gripper: Some(GripperCommand::CLOSE),
            ..arm
        };
        run(&mut sim, &both(closed(left), right), 0.5);
        assert!(sim.state().left.gripper.gripping, "the left holds it too");
        assert_eq!(support(&sim), ObjectSupport::Held(Side::Right));
        let opened = |arm: ArmCommand| ArmCommand {
            gripper: Some(GripperCommand::OPEN),
            ..arm
        };
        run(&mut sim, &both(closed(left), opened(right)), 0.5);
        assert_eq!(
            support(&sim),
            ObjectSupport::Held(Side::Left),
            "it stays in the left"
        );
        // It goes where the left hand goes, and falls when the left opens.
        let away = arm_to(
            &sim,
            Side::Left,
            [0.6, 0.25, 0.05],
            Some(GripperCommand::CLOSE),
        );
        run(&mut sim, &both(away, opened(right)), 3.0);
        let cube = sim
            .scene()
            .object("cube")
            .unwrap()
            .pose_in_base
            .translation
            .vector;
        let hand = sim.state().left.endpoint_in_base.translation.vector;
        assert!((cube - hand).norm() < 0.03, "cube {cube} hand {hand}");
        run(&mut sim, &both(opened(away), opened(right)), 2.0);
        assert_eq!(support(&sim), ObjectSupport::Table);
    }

    #[test]
    fn with_no_holding_force_the_fingers_stop_on_the_cube_but_do_not_lift_it() {
        let mut sim = sim();
        sim.calibrate_gripper(Side::Right);
        sim.set_gripper_holding_force(Side::Right, 0.0);
        let (cube, _) = grasp_from_above(&mut sim, "cube");
        assert!(sim.state().right.gripper.gripping);
        let lift = right_to(&sim, cube.x, cube.y, cube.z + 0.15, None);
        run(&mut sim, &lift, 2.0);
        let object = sim.scene().object("cube").unwrap();
        assert_ne!(object.support, ObjectSupport::Held(Side::Right));
        assert!((object.pose_in_base.translation.z - cube.z).abs() < 1e-3);
    }

    #[test]
    fn grasps_carries_and_drops_into_the_container_or_onto_the_table() {
        let mut sim = sim();
        sim.calibrate_gripper(Side::Right);
        let (cube, _) = grasp_from_above(&mut sim, "cube");
        assert_eq!(
            sim.scene().object("cube").unwrap().support,
            ObjectSupport::Held(Side::Right)
        );
        assert!(sim.state().right.gripper.gripping);
        assert!(
            sim.state().right.gripper.position > 40.0,
            "stopped on the 4 cm cube"
        );

        // Lift, release over the table: it falls back onto the table.
        let lift = right_to(&sim, cube.x, cube.y, cube.z + 0.15, None);
        run(&mut sim, &lift, 2.0);
        let held_z = sim
            .scene()
            .object("cube")
            .unwrap()
            .pose_in_base
            .translation
            .z;
        assert!(held_z > cube.z + 0.1);
        let release = with_right_gripper(&lift, GripperCommand::OPEN);
        run(&mut sim, &release, 1.0);
        let cube_now = sim.scene().object("cube").unwrap();
        assert_eq!(cube_now.support, ObjectSupport::Table);
        assert!((cube_now.pose_in_base.translation.z - cube.z).abs() < 1e-9);

        // Grasp again, carry over the container, release: it lands inside.
        let p = cube_now.pose_in_base.translation.vector;
        let down = right_to(&sim, p.x, p.y, p.z - 0.015, Some(GripperCommand::OPEN));
        run(&mut sim, &down, 2.0);
        let grab = with_right_gripper(&down, GripperCommand::CLOSE);
        run(&mut sim, &grab, 0.5);
        let bin = sim.scene().container.bottom_center_in_base;
        let over = right_to(&sim, bin.x, bin.y, bin.z + 0.25, None);
        run(&mut sim, &over, 3.0);
        let drop = with_right_gripper(&over, GripperCommand::OPEN);
        run(&mut sim, &drop, 1.0);
        assert!(
            sim.scene().is_in_container("cube"),
            "{:?}",
            sim.scene().object("cube")
        );
    }

    #[test]
    fn an_object_released_over_another_lands_on_it() {
        let mut sim = sim_with_cubes([0.65, -0.2], [0.6, -0.32]);
        sim.calibrate_gripper(Side::Right);
        let b = sim.scene().object("b").unwrap().clone();
        grasp_from_above(&mut sim, "a");
        // Over b, a's bottom 2 cm above b's top; let go.
        let bp = b.pose_in_base.translation.vector;
        let over = right_to(&sim, bp.x, bp.y, b.top_z() + 0.025 + 0.02 - 0.015, None);
        run(&mut sim, &over, 3.0);
        let release = with_right_gripper(&over, GripperCommand::OPEN);
        run(&mut sim, &release, 1.0);
        let a = sim.scene().object("a").unwrap();
        assert_eq!(a.support, ObjectSupport::OnObject, "{a:?}");
        assert!((a.pose_in_base.translation.z - (b.top_z() + 0.025)).abs() < 1e-9);
        assert!(b.footprint_holds(a.pose_in_base.translation.x, a.pose_in_base.translation.y));
    }

    #[test]
    fn an_object_let_go_onto_one_in_the_box_is_in_the_box_too() {
        let mut sim = sim_with_cubes([0.65, -0.2], [0.7, -0.1]);
        let bin = sim.scene().container.bottom_center_in_base;
        assert!(sim.place_object("a", [bin.x, bin.y]));
        assert!(!sim.scene().is_in_container("b"));
        // b let go of 10 cm above a.
        assert!(sim.place_object("b", [bin.x + 0.005, bin.y]));
        let b = sim
            .scene
            .objects
            .iter_mut()
            .find(|o| o.name == "b")
            .unwrap();
        b.pose_in_base.translation.vector.z += 0.1;
        b.support = ObjectSupport::Falling;
        for _ in 0..100 {
            sim.step(0.01);
        }
        let scene = sim.scene();
        assert_eq!(scene.object("b").unwrap().support, ObjectSupport::OnObject);
        assert!(scene.is_on("b", "a"));
        assert!(scene.is_in_container("a") && scene.is_in_container("b"));
    }

    #[test]
    fn objects_and_the_box_are_put_down_by_hand() {
        let mut sim = sim();
        assert!(!sim.place_object("no such", [0.6, -0.1]));
        // Onto the table, then into the box (it stands on the box's floor).
        assert!(sim.place_object("cube", [0.7, -0.1]));
        let cube = sim.scene().object("cube").unwrap().clone();
        assert_eq!(cube.support, ObjectSupport::Table);
        assert!((cube.pose_in_base.translation.z - (-0.2 + 0.025)).abs() < 1e-12);
        let bin = sim.scene().container.bottom_center_in_base;
        assert!(sim.place_object("cube", [bin.x, bin.y]));
        assert!(sim.scene().is_in_container("cube"));
        // The box moves away from under it: the cube falls onto the table.
        sim.place_container([0.5, -0.6]);
        let moved = sim.scene().container.bottom_center_in_base;
        assert_eq!((moved.x, moved.y, moved.z), (0.5, -0.6, bin.z));
        for _ in 0..100 {
            sim.step(0.01);
        }
        let cube = sim.scene().object("cube").unwrap();
        assert_eq!(cube.support, ObjectSupport::Table);
        assert!((cube.pose_in_base.translation.z - (-0.2 + 0.025)).abs() < 1e-9);
    }
}
