//! A session recording read back for replay: the robot states as the recorder wrote them
//! (joints, endpoints, grippers on their ROS topics), every camera's images, the operator's input
//! the commands sent and the latency samples, each on the recording's clock (seconds from its first message). A recording cut off (no footer) reads up
//! to its last whole chunk.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use roslibrust::RosMessageType;

use crate::recorder::{LABEL_METADATA, LATENCY_TOPIC, latency_from_json};
use crate::recording_json;
use crate::ros::msg::{baxter_core_msgs, sensor_msgs};
use crate::ros::{camera, convert, names};
use crate::{
    Baxter, CameraFrame, EpisodeLabel, LatencySample, OperatorFrame, RobotCommand, RobotState, Side,
};

/// Why a recording cannot be replayed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReplayError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Not an MCAP file, or damaged before its first message.
    #[error("{}: not a readable MCAP recording: {reason}", path.display())]
    Mcap {
        /// The file.
        path: PathBuf,
        /// What the reader said.
        reason: String,
    },
    /// No robot state in it.
    #[error("{}: no robot states on {}", path.display(), names::JOINT_STATES)]
    NoStates {
        /// The file.
        path: PathBuf,
    },
}

/// A recording, ready to be looked at any instant.
#[derive(Clone, Debug)]
pub struct Replay {
    /// The file.
    pub path: PathBuf,
    /// Seconds from the first message, with the state then.
    states: Vec<(f64, RobotState)>,
    /// Per camera, its frames and when each was recorded.
    cameras: BTreeMap<String, Vec<(f64, CameraFrame)>>,
    /// The operator's input, when each was recorded.
    operator: Vec<(f64, OperatorFrame)>,
    /// The commands sent, when each was recorded.
    commands: Vec<(f64, RobotCommand)>,
    /// The latency samples of the operator's path, when each was recorded.
    latency: Vec<(f64, LatencySample)>,
    /// Messages that did not decode, left out (a peer's bad message recorded as received).
    pub undecoded: usize,
    /// What the recording is an episode of (its last `label` record), if it says.
    pub label: Option<EpisodeLabel>,
}

impl Replay {
    /// Reads `path`; `baxter` gives the posture states start from until their joints arrive.
    pub fn open(path: &Path, baxter: &Baxter) -> Result<Self, ReplayError> {
        let bytes = std::fs::read(path).map_err(|source| ReplayError::Io {
            path: path.to_owned(),
            source,
        })?;
        let stream = mcap::MessageStream::new(&bytes).map_err(|e| ReplayError::Mcap {
            path: path.to_owned(),
            reason: e.to_string(),
        })?;
        let mut replay = Self {
            path: path.to_owned(),
            states: Vec::new(),
            cameras: BTreeMap::new(),
            operator: Vec::new(),
            commands: Vec::new(),
            latency: Vec::new(),
            undecoded: 0,
            label: last_label(&bytes),
        };
        let mut first_ns = None;
        let topics = Topics::new();
        // A file cut short ends in an error after its last whole chunk: keep what came before.
        for message in stream.map_while(Result::ok) {
            let first = *first_ns.get_or_insert(message.log_time);
            let t = message.log_time.saturating_sub(first) as f64 * 1e-9;
            if replay
                .add(&topics, &message.channel.topic, &message.data, t, baxter)
                .is_none()
            {
                replay.undecoded += 1;
            }
        }
        if replay.states.is_empty() {
            return Err(ReplayError::NoStates {
                path: path.to_owned(),
            });
        }
        Ok(replay)
    }

    /// Takes one message; `None` when it does not decode.
    fn add(
        &mut self,
        topics: &Topics,
        topic: &str,
        data: &[u8],
        t: f64,
        baxter: &Baxter,
    ) -> Option<()> {
        if topic == names::JOINT_STATES {
            let msg: sensor_msgs::JointState = decode(data)?;
            let mut state = self
                .states
                .last()
                .map_or_else(|| RobotState::at_rest(baxter, t), |(_, s)| *s);
            convert::apply_joint_state(&msg, &mut state).ok()?;
            state.stamp_secs = t;
            self.states.push((t, state));
        } else if let Some(side) = topics.side_of(topic, &topics.endpoints) {
            let msg: baxter_core_msgs::EndpointState = decode(data)?;
            let pose = convert::pose_from_msg(&msg.pose)?;
            if let Some((_, state)) = self.states.last_mut() {
                state.arm_mut(side).endpoint_in_base = pose;
            }
        } else if let Some(side) = topics.side_of(topic, &topics.grippers) {
            let msg: baxter_core_msgs::EndEffectorState = decode(data)?;
            if let Some((_, state)) = self.states.last_mut() {
                state.arm_mut(side).gripper = convert::gripper_state_from_msg(&msg);
            }
        } else if let Some(name) = topic
            .strip_prefix("/embody/cameras/")
            .and_then(|rest| rest.strip_suffix("/compressed"))
        {
            let msg: sensor_msgs::CompressedImage = decode(data)?;
            self.cameras
                .entry(name.to_owned())
                .or_default()
                .push((t, camera::frame_from_compressed(msg)));
        } else if topic == recording_json::OPERATOR_TOPIC {
            self.operator
                .push((t, recording_json::operator_from_json(data)?));
        } else if topic == recording_json::COMMANDS_TOPIC {
            self.commands
                .push((t, recording_json::command_from_json(data)?));
        } else if topic == LATENCY_TOPIC {
            self.latency.push((t, latency_from_json(data)?));
        }
        Some(())
    }

    /// The latency samples of the operator's path and when each was recorded.
    pub fn latency(&self) -> &[(f64, LatencySample)] {
        &self.latency
    }

    /// Seconds from the first message to the last state.
    pub fn duration_secs(&self) -> f64 {
        self.states.last().map_or(0.0, |(t, _)| *t)
    }

    /// The states and when each was recorded.
    pub fn states(&self) -> &[(f64, RobotState)] {
        &self.states
    }

    /// The state at `t` (the last one recorded at or before it; the first before it).
    pub fn state_at(&self, t: f64) -> &RobotState {
        let i = self.states.partition_point(|(s, _)| *s <= t);
        &self.states[i.saturating_sub(1)].1
    }

    /// The operator's input (headset or desktop operator) and when each was recorded.
    pub fn operator(&self) -> &[(f64, OperatorFrame)] {
        &self.operator
    }

    /// The commands sent to the robot and when each was recorded.
    pub fn commands(&self) -> &[(f64, RobotCommand)] {
        &self.commands
    }

    /// The cameras recorded.
    pub fn camera_names(&self) -> Vec<String> {
        self.cameras.keys().cloned().collect()
    }

    /// `camera`'s frames, with when each was recorded (none for a camera not recorded).
    pub fn camera_frames(&self, camera: &str) -> &[(f64, CameraFrame)] {
        self.cameras.get(camera).map_or(&[], Vec::as_slice)
    }

    /// `camera`'s frame at `t` (the last one recorded at or before it).
    pub fn frame_at(&self, camera: &str, t: f64) -> Option<&CameraFrame> {
        let frames = self.cameras.get(camera)?;
        let i = frames.partition_point(|(s, _)| *s <= t);
        frames.get(i.checked_sub(1)?).map(|(_, f)| f)
    }
}

/// The last `label` metadata record of an MCAP file (one cut short: up to where it is whole).
fn last_label(bytes: &[u8]) -> Option<EpisodeLabel> {
    let records = mcap::read::LinearReader::new(bytes).ok()?;
    records
        .map_while(Result::ok)
        .filter_map(|record| match record {
            mcap::records::Record::Metadata(m) if m.name == LABEL_METADATA => {
                Some(EpisodeLabel::from_metadata(&m.metadata))
            }
            _ => None,
        })
        .last()
}

/// The per-arm topics the recorder writes.
struct Topics {
    endpoints: [String; 2],
    grippers: [String; 2],
}

impl Topics {
    fn new() -> Self {
        Self {
            endpoints: Side::BOTH.map(names::endpoint_state),
            grippers: Side::BOTH.map(names::gripper_state),
        }
    }

    fn side_of(&self, topic: &str, of: &[String; 2]) -> Option<Side> {
        Side::BOTH
            .into_iter()
            .find(|side| of[*side as usize] == topic)
    }
}

/// A ROS 1 message as the recorder stores it (the fields, without TCPROS's length prefix).
pub(crate) fn decode<T: RosMessageType>(data: &[u8]) -> Option<T> {
    let len = u32::try_from(data.len()).ok()?;
    roslibrust_serde_rosmsg::from_slice_known_length(data, len).ok()
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use nalgebra::Point3;

    use super::*;
    use crate::{CameraFrame, ImageEncoding, Recorder, RecorderConfig, SessionEntry};

    #[test]
    fn what_the_recorder_wrote_reads_back_in_time_order() {
        let baxter = Baxter::embedded().unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.mcap");
        let config = RecorderConfig::new(Point3::new(0.7, -0.2, 0.0), Point3::new(0.6, 0.3, 0.0));
        let recorder = Recorder::create(&path, config).unwrap();
        for i in 0..30 {
            let mut state = RobotState::at_rest(&baxter, f64::from(i) * 0.01);
            state.head.pan = f64::from(i) * 0.01;
            state.right.gripper.position = 50.0;
            recorder.record(&state).unwrap();
            if i == 10 {
                let frame = CameraFrame {
                    stamp_secs: 1.0,
                    frame_id: "head_camera".to_owned(),
                    encoding: ImageEncoding::Compressed {
                        format: "jpeg".to_owned(),
                    },
                    data: Arc::new(vec![0xff, 0xd8, 0xff]),
                    info: None,
                    head_pan_at_capture: None,
                };
                recorder
                    .record_entry(SessionEntry::Camera {
                        camera: "head_camera".to_owned(),
                        frame,
                    })
                    .unwrap();
            }
            if i == 20 {
                let operator = OperatorFrame {
                    t: 3.5,
                    head: crate::Pose::identity(),
                    left: None,
                    right: None,
                };
                recorder
                    .record_entry(SessionEntry::Operator(operator))
                    .unwrap();
                recorder
                    .record_entry(SessionEntry::Command(RobotCommand::HOLD))
                    .unwrap();
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        recorder.finish().unwrap();

        let replay = Replay::open(&path, &baxter).unwrap();
        assert_eq!(replay.states().len(), 30);
        assert_eq!(replay.undecoded, 0);
        let end = replay.duration_secs();
        assert!(end > 0.0);
        assert!((replay.state_at(end).head.pan - 0.29).abs() < 1e-9);
        assert!(
            (replay.state_at(-1.0).head.pan).abs() < 1e-9,
            "before the start: the first"
        );
        assert_eq!(replay.state_at(end).right.gripper.position, 50.0);
        assert_eq!(replay.camera_names(), ["head_camera"]);
        let before_it = replay.states()[9].0;
        assert!(
            replay.frame_at("head_camera", before_it).is_none(),
            "not before it came"
        );
        assert_eq!(
            replay.frame_at("head_camera", end).unwrap().data.as_slice(),
            [0xff, 0xd8, 0xff]
        );
        let (at, operator) = replay.operator()[0];
        assert_eq!((replay.operator().len(), operator.t), (1, 3.5));
        assert!(at > replay.states()[19].0 - 1e-9, "recorded after state 20");
        assert_eq!(replay.commands().len(), 1);
        assert_eq!(replay.commands()[0].1, RobotCommand::HOLD);
    }

    #[test]
    fn a_file_that_is_no_recording_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.mcap");
        std::fs::write(&path, b"not an mcap file").unwrap();
        let error = Replay::open(&path, &Baxter::embedded().unwrap()).unwrap_err();
        assert!(error.to_string().contains("bad.mcap"), "{error}");
    }
}
