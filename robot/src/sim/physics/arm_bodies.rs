//! One arm's kinematic bodies, shaped after the URDF's visual geometry: the two fingers (the
//! tip's pad with the finger's bar above it), placed by the gap between the pads; the hand with
//! the gripper's base; the wrist and the forearm. The engine moves them where the arm is each
//! step, and they push what they touch.

use nalgebra::{Isometry3, Translation3};
use rapier3d_f64::prelude::{
    ColliderBuilder, ColliderHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle, Vector,
};

use super::convert::to_rapier;
use crate::{Pose, Side};

/// Half the thickness of a pad across the fingers, metres (URDF: 6.5 mm).
const PAD_HALF_THICKNESS_M: f64 = 0.00325;
/// Half a pad's length along the endpoint's z, metres (URDF: 37 mm).
const PAD_HALF_LENGTH_M: f64 = 0.0185;
/// The pads' centres along the endpoint's z, metres (URDF: 15 mm behind the tip frame).
const PAD_CENTRE_Z_M: f64 = -0.015;
/// The finger's bar above its pad (URDF: 10 × 13.5 × 112.7 mm): its inner face 1 mm outside the
/// pad's, from the pad's top to the gripper's base.
const BAR_HALF_SIZE_M: [f64; 3] = [0.005, 0.00675, 0.03675];
const BAR_CENTRE_Z_M: f64 = -0.07025;
const BAR_INSET_M: f64 = 0.001;
/// Radius of the wrist's and the forearm's capsules, metres (URDF visuals: 6 cm cylinders).
const ARM_RADIUS_M: f64 = 0.06;

/// Half a pad's width along the endpoint's x, metres: the left gripper's tips are 42 mm
/// paddles, the right's 16 mm rods in the URDF.
fn pad_half_width_m(side: Side) -> f64 {
    match side {
        Side::Left => 0.021,
        Side::Right => 0.008,
    }
}

/// Where an arm's links are, base frame (from the forward kinematics of its joints).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ArmPoses {
    /// The endpoint (`*_gripper`): between the fingertips, z pointing out of the gripper.
    pub endpoint: Pose,
    /// The `*_hand` link.
    pub hand: Pose,
    /// The `*_lower_forearm` link (after w1): the wrist's capsule runs along its x to the hand.
    pub lower_forearm: Pose,
    /// The `*_upper_forearm` link (after w0): the forearm's capsule runs along its z to w1.
    pub upper_forearm: Pose,
    /// The gap between the finger pads, metres.
    pub gap_m: f64,
}

/// The engine's handles of one arm's bodies.
#[derive(Clone, Debug)]
pub(super) struct ArmBodies {
    fingers: [RigidBodyHandle; 2],
    /// The pad of each finger: what squeezes an object.
    pub pads: [ColliderHandle; 2],
    hand: RigidBodyHandle,
    wrist: RigidBodyHandle,
    forearm: RigidBodyHandle,
}

/// A finger's pose: the endpoint moved half the gap along its y, outward (`sign` ±1).
fn finger_pose(poses: &ArmPoses, sign: f64) -> Pose {
    poses.endpoint * Translation3::new(0.0, sign * poses.gap_m / 2.0, 0.0)
}

impl ArmBodies {
    /// The bodies of `side`'s arm, at `poses`; colliders carry `user_data` (what the world's
    /// lookup of contacts reads).
    pub(super) fn insert(
        world: &mut PhysicsWorld,
        side: Side,
        poses: &ArmPoses,
        friction: f64,
        user_data: u128,
    ) -> Self {
        let kinematic =
            |pose: &Pose| RigidBodyBuilder::kinematic_position_based().pose(to_rapier(pose));
        let mut finger = |sign: f64| {
            let body = world.insert_body(kinematic(&finger_pose(poses, sign)));
            let pad = ColliderBuilder::cuboid(
                pad_half_width_m(side),
                PAD_HALF_THICKNESS_M,
                PAD_HALF_LENGTH_M,
            )
            .translation(Vector::new(
                0.0,
                sign * PAD_HALF_THICKNESS_M,
                PAD_CENTRE_Z_M,
            ))
            .friction(friction)
            .user_data(user_data);
            let pad = world.insert_collider(pad, Some(body));
            let [bx, by, bz] = BAR_HALF_SIZE_M;
            let bar = ColliderBuilder::cuboid(bx, by, bz)
                .translation(Vector::new(0.0, sign * (BAR_INSET_M + by), BAR_CENTRE_Z_M))
                .user_data(user_data);
            world.insert_collider(bar, Some(body));
            (body, pad)
        };
        let (f0, p0) = finger(1.0);
        let (f1, p1) = finger(-1.0);
        let hand = world.insert_body(kinematic(&poses.hand));
        // The hand (URDF: 4 cm radius, 46.4 mm behind its frame) and the gripper's base
        // (2.9 cm radius, 5 cm long, 2.5 cm in front of the hand's frame).
        let cylinder_z = |half: f64, radius: f64, z: f64| {
            ColliderBuilder::cylinder(half, radius)
                .position(to_rapier(&Isometry3::new(
                    nalgebra::Vector3::new(0.0, 0.0, z),
                    nalgebra::Vector3::x() * std::f64::consts::FRAC_PI_2,
                )))
                .user_data(user_data)
        };
        world.insert_collider(cylinder_z(0.0232, 0.04, -0.0232), Some(hand));
        world.insert_collider(cylinder_z(0.025, 0.029, 0.025), Some(hand));
        let capsule = |to: Vector| {
            ColliderBuilder::capsule_from_endpoints(Vector::ZERO, to, ARM_RADIUS_M)
                .user_data(user_data)
        };
        let wrist = world.insert_body(kinematic(&poses.lower_forearm));
        // w2 lies 0.116 m along the lower forearm's x, the hand 0.114 m beyond it.
        world.insert_collider(capsule(Vector::new(0.229_525, 0.0, 0.0)), Some(wrist));
        let forearm = world.insert_body(kinematic(&poses.upper_forearm));
        // w1 lies at (0.01, 0, 0.2707) in the upper forearm's frame.
        world.insert_collider(capsule(Vector::new(0.01, 0.0, 0.2707)), Some(forearm));
        Self {
            fingers: [f0, f1],
            pads: [p0, p1],
            hand,
            wrist,
            forearm,
        }
    }

    /// Where the bodies go by the end of the next step.
    pub(super) fn drive(&self, world: &mut PhysicsWorld, poses: &ArmPoses) {
        let targets = [
            (self.fingers[0], finger_pose(poses, 1.0)),
            (self.fingers[1], finger_pose(poses, -1.0)),
            (self.hand, poses.hand),
            (self.wrist, poses.lower_forearm),
            (self.forearm, poses.upper_forearm),
        ];
        for (handle, pose) in targets {
            if let Some(body) = world.bodies.get_mut(handle) {
                body.set_next_kinematic_position(to_rapier(&pose));
            }
        }
    }
}
