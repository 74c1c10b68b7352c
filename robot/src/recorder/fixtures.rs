//! What the recorder's tests share: states to record, and the joint states read back.

use crate::ros::msg::sensor_msgs;
use crate::ros::names;
use crate::{Baxter, JointPositions, RobotState, Side};

pub(super) fn states(n: usize) -> Vec<RobotState> {
    let baxter = Baxter::embedded().unwrap();
    (0..n)
        .map(|i| {
            let mut state = RobotState::at_rest(&baxter, 10.0 + i as f64 * 0.01);
            let mut q = Baxter::neutral(Side::Right).to_array();
            q[0] = i as f64 * 0.001;
            state.right.joints = JointPositions::from_array(q);
            state.right.gripper.position = if i < n / 2 { 100.0 } else { 0.0 };
            state
        })
        .collect()
}

pub(super) fn read_joint_states(bytes: &[u8]) -> Vec<sensor_msgs::JointState> {
    let mut out = Vec::new();
    let Ok(stream) = mcap::MessageStream::new(bytes) else {
        return out;
    };
    // A file cut short ends in an error after its last whole chunk.
    for message in stream.map_while(Result::ok) {
        if message.channel.topic == names::JOINT_STATES {
            let len = u32::try_from(message.data.len()).unwrap();
            out.push(roslibrust_serde_rosmsg::from_slice_known_length(&message.data, len).unwrap());
        }
    }
    out
}
