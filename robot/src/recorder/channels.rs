//! The MCAP file's channels: the robot's states as Baxter publishes them (ROS 1 messages with
//! their definitions and md5sums, as in a bag), its URDF and links as tf, each camera's images, and the session's JSON
//! channels with their JSON Schemas (as Foxglove reads them).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;

use roslibrust::RosMessageType;

use super::latency::{LATENCY_SCHEMA, LATENCY_TOPIC};
use super::link_tf::{ROBOT_DESCRIPTION_TOPIC, TF_STATIC_TOPIC, TF_TOPIC};
use crate::Side;
use crate::recording_json::{COMMANDS_TOPIC, OPERATOR_TOPIC};
use crate::ros::msg::{baxter_core_msgs, sensor_msgs, std_msgs, tf2_msgs};
use crate::ros::names;

/// The MCAP writer the recorder writes through.
pub(super) type McapWriter = mcap::Writer<BufWriter<File>>;

/// The channel ids of one recording.
pub(super) struct Channels {
    pub(super) joint_states: u16,
    pub(super) endpoints: [u16; 2],
    pub(super) grippers: [u16; 2],
    /// The URDF, and its links' places (`link_tf`).
    pub(super) robot_description: u16,
    pub(super) tf: u16,
    pub(super) tf_static: u16,
    compressed_image_schema: u16,
    /// Per camera name, made when its first image arrives.
    cameras: BTreeMap<String, u16>,
    pub(super) operator: u16,
    pub(super) commands: u16,
    pub(super) detections: u16,
    pub(super) subtasks: u16,
    pub(super) latency: u16,
}

/// The JSON channels' schemas (JSON Schema, as Foxglove reads them).
const POSE_SCHEMA: &str = r#"{"type":"object","properties":{"position":{"type":"array","items":{"type":"number"}},"orientation_xyzw":{"type":"array","items":{"type":"number"}}}}"#;

fn json_schema(properties: &str) -> String {
    format!(r#"{{"type":"object","properties":{{{properties}}}}}"#)
}

impl Channels {
    /// Adds every channel but the cameras' (those come with their first image) to `mcap`.
    pub(super) fn add(mcap: &mut McapWriter) -> Result<Self, mcap::McapError> {
        let mut channel = |topic: &str, descriptor: &roslibrust::MessageDescriptor| {
            let schema = mcap.add_schema(
                descriptor.ros_type_name,
                "ros1msg",
                descriptor.definition.as_bytes(),
            )?;
            let metadata = [("md5sum".to_owned(), descriptor.md5sum.to_owned())].into();
            mcap.add_channel(schema, topic, "ros1", &metadata)
        };
        Ok(Self {
            joint_states: channel(names::JOINT_STATES, &sensor_msgs::JointState::DESCRIPTION)?,
            endpoints: [
                channel(
                    &names::endpoint_state(Side::Left),
                    &baxter_core_msgs::EndpointState::DESCRIPTION,
                )?,
                channel(
                    &names::endpoint_state(Side::Right),
                    &baxter_core_msgs::EndpointState::DESCRIPTION,
                )?,
            ],
            grippers: [
                channel(
                    &names::gripper_state(Side::Left),
                    &baxter_core_msgs::EndEffectorState::DESCRIPTION,
                )?,
                channel(
                    &names::gripper_state(Side::Right),
                    &baxter_core_msgs::EndEffectorState::DESCRIPTION,
                )?,
            ],
            robot_description: channel(ROBOT_DESCRIPTION_TOPIC, &std_msgs::String::DESCRIPTION)?,
            tf: channel(TF_TOPIC, &tf2_msgs::TFMessage::DESCRIPTION)?,
            tf_static: channel(TF_STATIC_TOPIC, &tf2_msgs::TFMessage::DESCRIPTION)?,
            compressed_image_schema: {
                let d = &sensor_msgs::CompressedImage::DESCRIPTION;
                mcap.add_schema(d.ros_type_name, "ros1msg", d.definition.as_bytes())?
            },
            cameras: BTreeMap::new(),
            operator: json_channel(
                mcap,
                OPERATOR_TOPIC,
                "embody/OperatorFrame",
                &json_schema(&format!(
                    r#""t":{{"type":"number"}},"head":{POSE_SCHEMA},"left":{{"type":["object","null"]}},"right":{{"type":["object","null"]}}"#
                )),
            )?,
            commands: json_channel(
                mcap,
                COMMANDS_TOPIC,
                "embody/RobotCommand",
                &json_schema(
                    r#""left":{"type":"object"},"right":{"type":"object"},"head":{"type":["object","null"]}"#,
                ),
            )?,
            detections: json_channel(
                mcap,
                "/embody/detections",
                "embody/Detections",
                &json_schema(r#""objects":{"type":"array","items":{"type":"object"}}"#),
            )?,
            subtasks: json_channel(
                mcap,
                "/embody/subtasks",
                "embody/SubtaskEvent",
                &json_schema(
                    r#""event":{"type":"string"},"position":{"type":["array","null"],"items":{"type":"number"}}"#,
                ),
            )?,
            latency: json_channel(mcap, LATENCY_TOPIC, "embody/LatencySample", LATENCY_SCHEMA)?,
        })
    }

    /// The channel of `camera`'s images, `/embody/cameras/<camera>/compressed`, added to `mcap`
    /// the first time.
    pub(super) fn camera(
        &mut self,
        mcap: &mut McapWriter,
        camera: &str,
    ) -> Result<u16, mcap::McapError> {
        if let Some(&channel) = self.cameras.get(camera) {
            return Ok(channel);
        }
        let topic = format!("/embody/cameras/{camera}/compressed");
        let d = &sensor_msgs::CompressedImage::DESCRIPTION;
        let metadata = [("md5sum".to_owned(), d.md5sum.to_owned())].into();
        let channel = mcap.add_channel(self.compressed_image_schema, &topic, "ros1", &metadata)?;
        self.cameras.insert(camera.to_owned(), channel);
        Ok(channel)
    }
}

fn json_channel(
    mcap: &mut McapWriter,
    topic: &str,
    schema_name: &str,
    schema: &str,
) -> Result<u16, mcap::McapError> {
    let schema = mcap.add_schema(schema_name, "jsonschema", schema.as_bytes())?;
    mcap.add_channel(schema, topic, "json", &BTreeMap::new())
}
