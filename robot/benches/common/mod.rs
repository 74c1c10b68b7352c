//! Shared by the benches that compare against the `k` crate.

use embody_robot::Pose;

/// `pose` in `k`'s own nalgebra version, which is not the workspace's.
pub fn k_pose(pose: &Pose) -> k::Isometry3<f64> {
    k::Isometry3::from_parts(
        k::Translation3::new(pose.translation.x, pose.translation.y, pose.translation.z),
        k::UnitQuaternion::from_quaternion(k::nalgebra::Quaternion::new(
            pose.rotation.w,
            pose.rotation.i,
            pose.rotation.j,
            pose.rotation.k,
        )),
    )
}
