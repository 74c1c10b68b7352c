//! A hand's orientation as a demonstration holds it, as a unit quaternion (`qx, qy, qz, qw`) or
//! a rotation vector (`rx, ry, rz`, axis times angle in radians), both in the base frame.
//!
//! Each rotation has more than one such value: `q` and `-q`, and every rotation vector whose
//! angle differs by a whole turn. Samples are averaged (the alignment's mean onto the reference)
//! and fitted by one mixture, so a demonstration keeps one branch for all of them: the one
//! nearest the gripper pointing down ([`grasp_reference`]), Baxter's grasping pose. Its rotation
//! vector has an angle of π, where the usual branch (angles up to π) jumps to the opposite vector
//! at the smallest tilt; the nearest branch is continuous for every orientation within a half
//! turn of pointing down.

use std::f64::consts::{PI, TAU};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// How far a quaternion's norm may be from 1 (the alignment's averages shorten it slightly).
pub const UNIT_TOLERANCE: f64 = 0.01;

/// How an orientation is written: its columns' suffixes and how many there are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OrientationForm {
    /// A unit quaternion: columns `<arm>_qx`, `<arm>_qy`, `<arm>_qz`, `<arm>_qw`.
    Quaternion,
    /// A rotation vector, axis times angle (rad): columns `<arm>_rx`, `<arm>_ry`, `<arm>_rz`.
    RotationVector,
}

/// The gripper pointing straight down, fingers opening along the base's y axis (a half turn
/// about the base's y axis, as the robot's teleoperation and reproduction hold it): the branch
/// every orientation is kept nearest to.
pub fn grasp_reference() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), PI)
}

impl OrientationForm {
    /// The suffixes of its columns, in order.
    pub fn suffixes(self) -> &'static [&'static str] {
        match self {
            Self::Quaternion => &["qx", "qy", "qz", "qw"],
            Self::RotationVector => &["rx", "ry", "rz"],
        }
    }

    /// Number of values.
    pub fn width(self) -> usize {
        self.suffixes().len()
    }

    /// `rotation` in this form, on the branch nearest [`grasp_reference`].
    pub fn values(self, rotation: &UnitQuaternion<f64>) -> Vec<f64> {
        let q = rotation.as_ref().coords;
        let mut values = match self {
            Self::Quaternion => vec![q.x, q.y, q.z, q.w],
            Self::RotationVector => rotation.scaled_axis().as_slice().to_vec(),
        };
        self.to_reference_branch(&mut values);
        values
    }

    /// Moves `values` (of this form) to the branch nearest [`grasp_reference`], the same
    /// rotation.
    pub fn to_reference_branch(self, values: &mut [f64]) {
        let reference = grasp_reference();
        match self {
            Self::Quaternion => {
                let r = reference.as_ref().coords;
                let dot = values[0] * r.x + values[1] * r.y + values[2] * r.z + values[3] * r.w;
                if dot < 0.0 {
                    values.iter_mut().for_each(|v| *v = -*v);
                }
            }
            Self::RotationVector => {
                let r = Vector3::new(values[0], values[1], values[2]);
                let angle = r.norm();
                if angle == 0.0 {
                    return;
                }
                let axis = r / angle;
                let target = reference.scaled_axis();
                // Equivalent vectors lie on the axis a whole turn apart; the nearest to the
                // reference's is the whole turns k that bring the angle nearest its projection.
                let k = ((axis.dot(&target) - angle) / TAU).round();
                let nearest = axis * (angle + k * TAU);
                values.copy_from_slice(nearest.as_slice());
            }
        }
    }

    /// The rotation `values` (of this form) stand for: a quaternion normalised (a regression's
    /// mean is shorter than a unit), a rotation vector of any angle. `None` for a quaternion too
    /// short to have a direction.
    pub fn rotation(self, values: &[f64]) -> Option<UnitQuaternion<f64>> {
        match self {
            Self::Quaternion => {
                let q = Quaternion::new(values[3], values[0], values[1], values[2]);
                UnitQuaternion::try_new(q, 1e-9)
            }
            Self::RotationVector => Some(UnitQuaternion::from_scaled_axis(Vector3::new(
                values[0], values[1], values[2],
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn yawed_down(yaw: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * grasp_reference()
    }

    #[test]
    fn both_forms_return_the_rotation_they_were_given() {
        for form in [OrientationForm::Quaternion, OrientationForm::RotationVector] {
            for yaw in [-2.5, -0.4, 0.0, 0.3, 2.9] {
                let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.2);
                let q = tilt * yawed_down(yaw);
                let back = form.rotation(&form.values(&q)).unwrap();
                assert!(back.angle_to(&q) < 1e-12, "{form:?} at yaw {yaw}");
            }
        }
    }

    #[test]
    fn the_branch_is_continuous_through_pointing_down() {
        // Tilting either way about y from pointing down: the usual rotation vector jumps from
        // near +π x to near -π x; the kept branch moves by the tilt.
        let form = OrientationForm::RotationVector;
        let tilted = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a);
        let a = form.values(&(tilted(0.01) * grasp_reference()));
        let b = form.values(&(tilted(-0.01) * grasp_reference()));
        let step = Vector3::from_column_slice(&a) - Vector3::from_column_slice(&b);
        assert!(step.norm() < 0.1, "{a:?} {b:?}");
        let q = OrientationForm::Quaternion;
        let minus = yawed_down(0.1).as_ref().coords * -1.0;
        let mut values = vec![minus.x, minus.y, minus.z, minus.w];
        q.to_reference_branch(&mut values);
        assert_eq!(values, q.values(&yawed_down(0.1)));
        assert!(q.rotation(&[0.0; 4]).is_none());
    }
}
