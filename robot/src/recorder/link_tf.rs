//! The robot as a viewer draws it from a recording: Embody's URDF once on `/robot_description`
//! (`std_msgs/String`), each link's place on its parent as tf (`tf2_msgs/TFMessage`), the fixed
//! joints once on `/tf_static` and the moving ones with every state on `/tf`, as
//! `robot_state_publisher` publishes them. Foxglove's 3D panel poses the URDF by these
//! (`assets/foxglove/embody-recording.json`).

use crate::ros::convert;
use crate::ros::msg::{geometry_msgs, tf2_msgs};
use crate::{Baxter, JointKind, ModelError, RobotState};

/// The URDF's topic.
pub(super) const ROBOT_DESCRIPTION_TOPIC: &str = "/robot_description";
/// The moving joints' transforms.
pub(super) const TF_TOPIC: &str = "/tf";
/// The fixed joints'.
pub(super) const TF_STATIC_TOPIC: &str = "/tf_static";

/// Baxter's joints, fixed and moving, to tf.
pub(super) struct LinkTransforms {
    baxter: Baxter,
}

impl LinkTransforms {
    /// Embody's Baxter.
    pub(super) fn new() -> Result<Self, ModelError> {
        Ok(Self {
            baxter: Baxter::embedded()?,
        })
    }

    /// The fixed (`moving` false) or moving joints' child links on their parents at `state`,
    /// stamped with its stamp.
    pub(super) fn message(&self, state: &RobotState, moving: bool) -> tf2_msgs::TFMessage {
        let model = self.baxter.model();
        let base_from_link = self.baxter.link_poses(state);
        let stamp = convert::ros_time(state.stamp_secs);
        let links = model.links();
        let transforms = model
            .joints()
            .iter()
            .filter(|joint| (joint.kind != JointKind::Fixed) == moving)
            .filter_map(|joint| {
                let parent = base_from_link.get(joint.parent)?;
                let child = base_from_link.get(joint.child)?;
                let mut header = convert::header(&links.get(joint.parent)?.name);
                header.stamp = stamp.clone();
                Some(geometry_msgs::TransformStamped {
                    header,
                    child_frame_id: links.get(joint.child)?.name.clone(),
                    transform: convert::transform_to_msg(&(parent.inverse() * child)),
                })
            })
            .collect();
        tf2_msgs::TFMessage { transforms }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transforms_chain_from_the_base_to_the_hand_as_the_state_has_it() {
        let transforms = LinkTransforms::new().unwrap();
        let baxter = Baxter::embedded().unwrap();
        let mut state = RobotState::at_rest(&baxter, 12.5);
        let mut joints = state.right.joints.to_array();
        joints[1] = -0.4;
        state.right.joints = crate::JointPositions::from_array(joints);
        let moving = transforms.message(&state, true);
        let fixed = transforms.message(&state, false);
        assert!(moving.transforms.iter().all(|t| t.header.stamp.secs == 12));
        let all: Vec<_> = moving.transforms.iter().chain(&fixed.transforms).collect();
        assert_eq!(all.len(), baxter.model().joints().len());
        // Walking up from the right hand to the base, the transforms give the hand's pose.
        let mut frame = "right_hand".to_owned();
        let mut base_from_hand = crate::Pose::identity();
        while frame != "base" {
            let t = all
                .iter()
                .find(|t| t.child_frame_id == frame)
                .unwrap_or_else(|| panic!("no transform to {frame}"));
            let parent_from_child = convert::pose_from_msg(&geometry_msgs::Pose {
                position: geometry_msgs::Point {
                    x: t.transform.translation.x,
                    y: t.transform.translation.y,
                    z: t.transform.translation.z,
                },
                orientation: t.transform.rotation.clone(),
            })
            .unwrap();
            base_from_hand = parent_from_child * base_from_hand;
            frame = t.header.frame_id.clone();
        }
        let expected = baxter.link_poses_by_name(&state)["right_hand"];
        assert!((base_from_hand.translation.vector - expected.translation.vector).norm() < 1e-9);
    }
}
