//! The simulator's world under a rigid-body engine (rapier, in f64 as the rest of the crate):
//! the table, the floor and the box (its floor and four walls) fixed; each object a dynamic body
//! with its mass, friction and restitution; gravity; each arm's fingers, hand, wrist and forearm
//! kinematic bodies moved where the arm is. Stepped once per simulator step, with the same
//! inputs in the same order: deterministic.

mod arm_bodies;
mod convert;

use rapier3d_f64::prelude::{
    ColliderBuilder, ColliderHandle, IntegrationParameters, PhysicsWorld, RigidBodyBuilder,
    RigidBodyHandle, Vector,
};

use arm_bodies::ArmBodies;
pub(crate) use arm_bodies::ArmPoses;
use convert::{from_rapier, to_rapier};

use super::scene::{Container, Material, SceneState};
use crate::{Pose, Side};

/// Friction of the finger pads (a simulator choice: rubber-faced pads, about twice wood's).
const PAD_FRICTION: f64 = 0.8;

/// What a collider belongs to, as its `user_data` tells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Part {
    /// The table.
    Table,
    /// The floor under it.
    Floor,
    /// The box's floor or walls.
    Container,
    /// The scene's object of this index.
    Object(usize),
    /// A part of this arm (a finger, the hand, the wrist, the forearm).
    Arm(Side),
}

impl Part {
    fn user_data(self) -> u128 {
        match self {
            Self::Table => 1,
            Self::Floor => 2,
            Self::Container => 3,
            Self::Arm(side) => 4 + side as u128,
            Self::Object(i) => 16 + i as u128,
        }
    }

    fn from_user_data(data: u128) -> Option<Self> {
        Some(match data {
            1 => Self::Table,
            2 => Self::Floor,
            3 => Self::Container,
            4 => Self::Arm(Side::Left),
            5 => Self::Arm(Side::Right),
            16.. => Self::Object(usize::try_from(data - 16).ok()?),
            _ => return None,
        })
    }
}

/// The rigid-body world behind a [`crate::SimBaxter`] on [`crate::SimWorld::Physics`].
pub(crate) struct RigidWorld {
    world: PhysicsWorld,
    objects: Vec<(RigidBodyHandle, ColliderHandle)>,
    container: RigidBodyHandle,
    /// The container as it was built, to move its body by the difference.
    container_at: Pose,
    arms: [ArmBodies; 2],
}

impl std::fmt::Debug for RigidWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RigidWorld")
            .field("bodies", &self.world.bodies.len())
            .field("colliders", &self.world.colliders.len())
            .finish_non_exhaustive()
    }
}

/// A fixed box of `size` centred at `pose`.
fn fixed_cuboid(pose: &Pose, size: &nalgebra::Vector3<f64>, part: Part) -> ColliderBuilder {
    ColliderBuilder::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0)
        .position(to_rapier(pose))
        .friction(Material::WOOD.friction)
        .restitution(Material::WOOD.restitution)
        .user_data(part.user_data())
}

impl RigidWorld {
    /// The world of `scene` (its objects made of `materials`, one each, in order), the arms at
    /// `arms`, stepping `dt` seconds at a time under `gravity` (m/s², down).
    pub(crate) fn new(
        scene: &SceneState,
        materials: &[Material],
        arms: &[ArmPoses; 2],
        gravity: f64,
        dt: f64,
    ) -> Self {
        let mut world = PhysicsWorld {
            gravity: Vector::new(0.0, 0.0, -gravity),
            integration_parameters: IntegrationParameters {
                dt,
                // Objects of a few centimetres: the solver's tolerances scale with this.
                length_unit: 0.05,
                ..IntegrationParameters::default()
            },
            ..PhysicsWorld::default()
        };
        let table = &scene.table;
        world.insert_collider(
            fixed_cuboid(&table.pose_in_base(), &table.size, Part::Table),
            None,
        );
        // The floor: a slab as wide as the room the robot stands in.
        let floor_size = nalgebra::Vector3::new(10.0, 10.0, 0.1);
        let floor_at = Pose::translation(0.0, 0.0, scene.floor_z - floor_size.z / 2.0);
        world.insert_collider(fixed_cuboid(&floor_at, &floor_size, Part::Floor), None);
        let container_at = Pose::identity();
        let container = world.insert_body(RigidBodyBuilder::fixed().pose(to_rapier(&container_at)));
        for (pose, size) in scene.container.parts() {
            world.insert_collider(fixed_cuboid(&pose, &size, Part::Container), Some(container));
        }
        let objects = scene
            .objects
            .iter()
            .zip(materials)
            .enumerate()
            .map(|(i, (object, material))| {
                let s = object.size;
                // Awake always: a kinematic finger closing on a body at rest must move it.
                let body = RigidBodyBuilder::dynamic()
                    .pose(to_rapier(&object.pose_in_base))
                    .can_sleep(false)
                    .ccd_enabled(true);
                let collider = ColliderBuilder::cuboid(s.x / 2.0, s.y / 2.0, s.z / 2.0)
                    .mass(material.mass_of(&s))
                    .friction(material.friction)
                    .restitution(material.restitution)
                    .user_data(Part::Object(i).user_data());
                world.insert(body, collider)
            })
            .collect();
        let arms = Side::BOTH.map(|side| {
            ArmBodies::insert(
                &mut world,
                side,
                &arms[side as usize],
                PAD_FRICTION,
                Part::Arm(side).user_data(),
            )
        });
        Self {
            world,
            objects,
            container,
            container_at,
            arms,
        }
    }

    /// Moves the arms' bodies to `arms` over one step of `dt` seconds and steps the world.
    pub(crate) fn step(&mut self, arms: &[ArmPoses; 2], dt: f64) {
        for side in Side::BOTH {
            self.arms[side as usize].drive(&mut self.world, &arms[side as usize]);
        }
        self.world.integration_parameters.dt = dt;
        self.world.step();
    }

    /// Object `i`'s pose now, base frame.
    pub(crate) fn object_pose(&self, i: usize) -> Option<Pose> {
        let (body, _) = self.objects.get(i)?;
        Some(from_rapier(self.world.bodies.get(*body)?.position()))
    }

    /// The normal force each of `side`'s pads presses on object `i` with during the last step,
    /// newtons; `None` for a pad that does not touch it.
    pub(crate) fn pad_forces_n(&self, side: Side, i: usize) -> [Option<f64>; 2] {
        let Some(&(_, object)) = self.objects.get(i) else {
            return [None; 2];
        };
        let dt = self.world.integration_parameters.dt;
        self.arms[side as usize].pads.map(|pad| {
            self.world
                .narrow_phase
                .contact_pair(pad, object)
                .filter(|pair| pair.has_any_active_contact())
                .map(|pair| pair.total_impulse_magnitude() / dt)
        })
    }

    /// What object `i` touches now (each part once, in the engine's order).
    pub(crate) fn touching(&self, i: usize) -> Vec<Part> {
        let Some(&(_, object)) = self.objects.get(i) else {
            return Vec::new();
        };
        let mut parts = Vec::new();
        for pair in self.world.narrow_phase.contact_pairs_with(object) {
            if !pair.has_any_active_contact() {
                continue;
            }
            let other = if pair.collider1 == object {
                pair.collider2
            } else {
                pair.collider1
            };
            let part = self
                .world
                .colliders
                .get(other)
                .and_then(|c| Part::from_user_data(c.user_data));
            if let Some(part) = part
                && !parts.contains(&part)
            {
                parts.push(part);
            }
        }
        parts
    }

    /// Puts object `i` at `pose`, at rest.
    pub(crate) fn place_object(&mut self, i: usize, pose: &Pose) {
        let Some(&(handle, _)) = self.objects.get(i) else {
            return;
        };
        if let Some(body) = self.world.bodies.get_mut(handle) {
            body.set_position(to_rapier(pose), true);
            body.set_linvel(Vector::ZERO, true);
            body.set_angvel(Vector::ZERO, true);
        }
    }

    /// Moves the box to where `container` stands (it was built where the scene first had it).
    pub(crate) fn move_container(&mut self, from: &Container, to: &Container) {
        let shift = to.bottom_center_in_base - from.bottom_center_in_base;
        self.container_at = Pose::translation(shift.x, shift.y, shift.z) * self.container_at;
        if let Some(body) = self.world.bodies.get_mut(self.container) {
            body.set_position(to_rapier(&self.container_at), true);
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{UnitQuaternion, Vector3};

    use super::*;
    use crate::SceneConfig;

    /// The default scene's cube (4 × 4 × 5 cm) standing on the table, with each arm's bodies
    /// out of the way, 2 m up, except the right's upper forearm: its capsule laid along x at
    /// `height_m` over the cube's centre, swept 30 cm along +y through where the cube stands over
    /// 1 s. Returns how far the cube moved, metres, and how far it turned, radians.
    fn sweep_the_upper_forearm(height_m: f64) -> (f64, f64) {
        let scene = SceneConfig::default().initial_state();
        let materials: Vec<Material> = SceneConfig::default()
            .objects
            .iter()
            .map(|o| o.material)
            .collect();
        let cube = scene.objects[0].pose_in_base;
        let c = cube.translation.vector;
        let away = Pose::translation(0.0, 0.0, 2.0);
        let arm = |upper_forearm: Pose| ArmPoses {
            endpoint: away,
            hand: away,
            lower_forearm: away,
            upper_forearm,
            gap_m: 0.05,
        };
        // Its z (the capsule's axis, w0 to w1) along the base's x, the capsule's middle over the
        // cube when `y` is the cube's.
        let forearm_at = |y: f64| {
            Pose::from_parts(
                nalgebra::Translation3::new(c.x - 0.135, y, c.z + height_m),
                UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2),
            )
        };
        let start_y = c.y - 0.15;
        let mut world = RigidWorld::new(
            &scene,
            &materials,
            &[arm(away), arm(forearm_at(start_y))],
            9.81,
            0.01,
        );
        let dt = 0.01;
        for step in 0..=150 {
            let s = (f64::from(step) / 100.0).min(1.0);
            world.step(&[arm(away), arm(forearm_at(start_y + 0.3 * s))], dt);
        }
        let after = world.object_pose(0).unwrap();
        let moved = (after.translation.vector - c).norm();
        let turned = after.rotation.angle_to(&cube.rotation);
        (moved, turned)
    }

    #[test]
    fn the_upper_forearm_swept_through_a_standing_cube_pushes_it() {
        // Through the cube's middle: pushed along, or knocked over.
        let (moved, turned) = sweep_the_upper_forearm(0.0);
        assert!(
            moved > 0.05 || turned > 0.5,
            "moved {moved} m, turned {turned} rad"
        );
        // The same sweep 10 cm over its top (the capsule's radius is 6 cm) leaves it standing.
        let (moved, turned) = sweep_the_upper_forearm(0.025 + 0.06 + 0.1);
        assert!(
            moved < 1e-3 && turned < 1e-3,
            "moved {moved} m, turned {turned} rad"
        );
    }
}
