//! Object detection over ROS as the thesis did it: `find_object_2d` publishes the ids it sees on
//! `/objectsStamped` and each object's pose in the camera frame on `/tf` (`object_<id>`); a fixed
//! transform from `/base` to the camera frame puts them in Baxter's base frame.

use nalgebra::Translation3;

use super::msg::{find_object_2d, geometry_msgs, tf2_msgs};
use super::names;
use crate::Pose;

/// Where the detecting camera sits on the robot.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraMount {
    /// The frame `find_object_2d` reports object poses in.
    pub frame_id: String,
    /// That frame's pose in Baxter's base frame.
    pub camera_in_base: Pose,
}

impl CameraMount {
    /// The thesis's Xtion mount: translation (0.250, 0.08, 0.075) m, rotation quaternion
    /// (x 0, y 0.605297, z 0, w 0.796), in the frame `camera_rgb_optical_frame`.
    /// The simulated Xtion renders from its own mount on the head (`HeadMountedCamera::xtion`),
    /// turned by this rotation; detections go through this transform, as the thesis's did.
    pub fn thesis() -> Self {
        Self {
            frame_id: crate::XTION_FRAME.to_owned(),
            camera_in_base: Pose::from_parts(
                Translation3::new(0.250, 0.08, 0.075),
                crate::thesis_xtion_rotation(),
            ),
        }
    }
}

impl Default for CameraMount {
    fn default() -> Self {
        Self::thesis()
    }
}

/// Floats per object in `ObjectsStamped.objects.data`: id, width, height, 3x3 homography.
const FLOATS_PER_OBJECT: usize = 12;

/// The ids in an `ObjectsStamped` (a trailing partial record is ignored, negative or NaN ids
/// skipped).
pub fn object_ids(msg: &find_object_2d::ObjectsStamped) -> Vec<u32> {
    msg.objects
        .data
        .chunks_exact(FLOATS_PER_OBJECT)
        .filter_map(|record| {
            let id = record[0];
            (id.is_finite() && id >= 0.0 && id < u32::MAX as f32).then_some(id as u32)
        })
        .collect()
}

/// The `ObjectsStamped` for objects `ids`, each `width`x`height` (`find_object_2d` gives the
/// template image's size in pixels; the sim gives the object's footprint in millimetres) and
/// an identity homography.
pub fn objects_msg(frame_id: &str, objects: &[(u32, f32, f32)]) -> find_object_2d::ObjectsStamped {
    let mut data = Vec::with_capacity(objects.len() * FLOATS_PER_OBJECT);
    for &(id, width, height) in objects {
        data.extend([id as f32, width, height]);
        data.extend([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
    }
    find_object_2d::ObjectsStamped {
        header: super::convert::header(frame_id),
        objects: super::msg::std_msgs::Float32MultiArray {
            data,
            ..Default::default()
        },
    }
}

/// The `object_<id>` transform in `tf`, if it is there, in the base frame via `mount`.
pub fn object_in_base(tf: &tf2_msgs::TFMessage, id: u32, mount: &CameraMount) -> Option<Pose> {
    let frame = names::object_frame(id);
    let transform = tf
        .transforms
        .iter()
        .find(|t| t.child_frame_id == frame && t.header.frame_id == mount.frame_id)?;
    let object_in_camera = transform_from_msg(&transform.transform)?;
    Some(mount.camera_in_base * object_in_camera)
}

/// The `TFMessage` placing `object_<id>` frames (given in the base frame) in the camera frame.
pub fn objects_tf_msg(objects: &[(u32, Pose)], mount: &CameraMount) -> tf2_msgs::TFMessage {
    let camera_from_base = mount.camera_in_base.inverse();
    tf2_msgs::TFMessage {
        transforms: objects
            .iter()
            .map(|(id, object_in_base)| geometry_msgs::TransformStamped {
                header: super::convert::header(&mount.frame_id),
                child_frame_id: names::object_frame(*id),
                transform: super::convert::transform_to_msg(&(camera_from_base * object_in_base)),
            })
            .collect(),
    }
}

fn transform_from_msg(t: &geometry_msgs::Transform) -> Option<Pose> {
    super::convert::pose_from_msg(&geometry_msgs::Pose {
        position: geometry_msgs::Point {
            x: t.translation.x,
            y: t.translation.y,
            z: t.translation.z,
        },
        orientation: t.rotation.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_round_trip_through_the_camera_frame() {
        let mount = CameraMount::thesis();
        let cube = Pose::translation(0.7, -0.1, -0.05);
        let tf = objects_tf_msg(&[(3, cube)], &mount);
        let back = object_in_base(&tf, 3, &mount).unwrap();
        assert!((back.translation.vector - cube.translation.vector).norm() < 1e-9);
        assert_eq!(object_in_base(&tf, 4, &mount), None);
        let msg = objects_msg(&mount.frame_id, &[(3, 50.0, 50.0), (7, 40.0, 40.0)]);
        assert_eq!(object_ids(&msg), vec![3, 7]);
    }
}
