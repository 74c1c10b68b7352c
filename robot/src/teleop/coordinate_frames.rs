//! The one frame change between the operator's world and Baxter's.
//!
//! OpenXR's stage frame is x right, y up, -z forward; Baxter's base frame is x forward, y left,
//! z up. So base x = -stage z, base y = -stage x, base z = stage y.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion};

use crate::Pose;

/// The rotation `base_from_stage`: a vector in the stage frame, turned into the base frame.
pub fn base_from_stage() -> UnitQuaternion<f64> {
    #[rustfmt::skip]
    let m = Matrix3::new(
        0.0, 0.0, -1.0,
        -1.0, 0.0, 0.0,
        0.0, 1.0, 0.0,
    );
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

/// The rotation `grip_from_gripper`: Baxter's gripper frame in an OpenXR grip pose.
///
/// The gripper's approach axis (z) points where the fist points (grip -z), its x axis out of
/// the thumb (grip +y), so its fingers open across the palm (grip +x). A fist pointing forward
/// with the thumb up thus points the gripper forward, fingers opening left-right.
pub fn gripper_in_hand() -> UnitQuaternion<f64> {
    #[rustfmt::skip]
    let m = Matrix3::new(
        0.0, 1.0, 0.0,
        1.0, 0.0, 0.0,
        0.0, 0.0, -1.0,
    );
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

/// The headset's yaw about the vertical, radians, positive turning left (as Baxter's head pan),
/// zero looking along stage -z. Pitch and roll do not change it.
pub fn head_yaw(head_in_stage: &Pose) -> f64 {
    let forward = head_in_stage.rotation * nalgebra::Vector3::new(0.0, 0.0, -1.0);
    (-forward.x).atan2(-forward.z)
}

/// `angle` wrapped into (-π, π].
pub fn wrap_angle(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(std::f64::consts::TAU);
    if wrapped > std::f64::consts::PI {
        wrapped - std::f64::consts::TAU
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn stage_directions_map_to_base_directions() {
        let r = base_from_stage();
        let forward_stage = Vector3::new(0.0, 0.0, -1.0);
        let left_stage = Vector3::new(-1.0, 0.0, 0.0);
        let up_stage = Vector3::new(0.0, 1.0, 0.0);
        assert!((r * forward_stage - Vector3::x()).norm() < 1e-12);
        assert!((r * left_stage - Vector3::y()).norm() < 1e-12);
        assert!((r * up_stage - Vector3::z()).norm() < 1e-12);
    }

    #[test]
    fn fist_forward_points_the_gripper_forward() {
        let gripper_in_base = base_from_stage() * UnitQuaternion::identity() * gripper_in_hand();
        assert!((gripper_in_base * Vector3::z() - Vector3::x()).norm() < 1e-12);
        // Thumb up: gripper x up, fingers open along the base's y.
        assert!((gripper_in_base * Vector3::x() - Vector3::z()).norm() < 1e-12);
        // Fist pointing down (hand pitched down by 90°): gripper points down.
        let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -FRAC_PI_2);
        let gripper_in_base = base_from_stage() * down * gripper_in_hand();
        assert!((gripper_in_base * Vector3::z() + Vector3::z()).norm() < 1e-12);
    }

    #[test]
    fn yaw_turns_left_positive_and_ignores_pitch() {
        let left = Pose::from_parts(
            Vector3::zeros().into(),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.5),
        );
        assert!((head_yaw(&left) - 0.5).abs() < 1e-12);
        let pitched = left * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.4);
        assert!((head_yaw(&pitched) - 0.5).abs() < 1e-12);
        assert!((wrap_angle(3.5) - (3.5 - std::f64::consts::TAU)).abs() < 1e-12);
    }
}
