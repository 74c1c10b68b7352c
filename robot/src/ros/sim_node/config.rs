//! The node's settings, and the gripper id it reports.

use std::time::Duration;

use crate::ros::objects::CameraMount;
use crate::ros::session::RosConfig;

/// The hardware id the simulated grippers report (commands must carry it, as on Baxter).
pub const SIM_GRIPPER_ID: u32 = 65538;

/// Settings of [`super::SimNode`].
#[derive(Clone, Debug, PartialEq)]
pub struct SimNodeConfig {
    /// Master and node name. Default: `ROS_MASTER_URI`, node `/embody_sim`.
    pub ros: RosConfig,
    /// The camera the simulated `find_object_2d` reports in. Default: the thesis's mount.
    pub camera: CameraMount,
    /// Period of `/robot/joint_states`, endpoint, head and gripper states. Default 10 ms
    /// (Baxter's 100 Hz).
    pub state_period: Duration,
    /// Period of `/robot/state`, `/objectsStamped` and `/tf`. Default 100 ms.
    pub slow_period: Duration,
    /// Without a joint command for this long an arm holds. Default 0.2 s (as Baxter).
    pub command_timeout: Duration,
    /// The cameras to publish, as (camera name in the [`crate::CameraSource`] given to
    /// [`super::SimNode::spawn`], image topic): JPEG on `<topic>/compressed` with the sibling
    /// `camera_info`. Default none.
    pub camera_topics: Vec<(String, String)>,
    /// Whether the node commands the sim only on ticks when a command came over ROS (set by
    /// [`super::SimNode::serve_beside`]); otherwise every tick, holding what is not commanded.
    /// Default false.
    pub commands_only_when_sent: bool,
}

impl Default for SimNodeConfig {
    fn default() -> Self {
        Self {
            ros: RosConfig::from_env("/embody_sim"),
            camera: CameraMount::thesis(),
            state_period: Duration::from_millis(10),
            slow_period: Duration::from_millis(100),
            command_timeout: Duration::from_millis(200),
            camera_topics: Vec::new(),
            commands_only_when_sent: false,
        }
    }
}
