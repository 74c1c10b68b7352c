//! Poses between nalgebra (the crate's) and glam (rapier's), both f64.

use nalgebra::{Quaternion, Translation3, UnitQuaternion};
use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::math::{Rotation, Vector};

use crate::Pose;

/// A pose as rapier takes it.
pub(super) fn to_rapier(pose: &Pose) -> DPose3 {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion();
    DPose3::from_parts(
        Vector::new(t.x, t.y, t.z),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// A pose as the crate uses it.
pub(super) fn from_rapier(pose: &DPose3) -> Pose {
    let t = pose.translation;
    let q = pose.rotation;
    Pose::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::new_normalize(Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_goes_there_and_back() {
        let pose = Pose::from_parts(
            Translation3::new(0.1, -0.2, 0.3),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
        );
        let back = from_rapier(&to_rapier(&pose));
        assert!((back.translation.vector - pose.translation.vector).norm() < 1e-12);
        assert!(back.rotation.angle_to(&pose.rotation) < 1e-12);
    }
}
