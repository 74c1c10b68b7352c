//! The recorder: robot states (joints, endpoints, grippers; not inputs, so kinesthetic
//! demonstrations count) to MCAP with ROS 1 encoding (Foxglove and the ROS tools open it) and,
//! beside it, the demonstration CSV the learning reads (`time,right_x,…,p_f_z`, then extras).
//! A session records the rest of what happened beside them, each on its own channel
//! ([`SessionEntry`]): the camera images as received, the operator's input, the commands sent,
//! the detections and the sub-task events. Every message's log time is the recorder's one clock
//! (when it was handed over), so the channels line up.
//!
//! Writing happens on the recorder's own thread, fed by a bounded queue; every
//! [`RecorderConfig::chunk`] the MCAP chunk and the CSV are flushed, so a killed recorder loses
//! at most the last chunk (MCAP readers read a file without its summary up to the last chunk).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError};
use std::thread::JoinHandle;
use std::time::{Duration, SystemTime};

use std::collections::BTreeMap;
use std::time::Instant;

use nalgebra::Point3;
use roslibrust::RosMessageType;
use serde_json::json;

use crate::ros::msg::{baxter_core_msgs, sensor_msgs};
use crate::ros::{camera, convert, names};
use crate::{
    CameraFrame, DetectedObject, JointCommand, OperatorFrame, Pose, RobotCommand, RobotState, Side,
    SubtaskEvent,
};

/// Settings of a [`Recorder`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecorderConfig {
    /// The object's initial position `p_o` (base frame, metres), written on every CSV row.
    pub object_in_base: Point3<f64>,
    /// The box position `p_f` (base frame, metres).
    pub box_in_base: Point3<f64>,
    /// How often the files are flushed: at most this much is lost if the recorder is killed.
    /// Default 1 s.
    pub chunk: Duration,
}

impl RecorderConfig {
    /// A recording of the task with the object at `object_in_base` and the box at `box_in_base`.
    pub fn new(object_in_base: Point3<f64>, box_in_base: Point3<f64>) -> Self {
        Self {
            object_in_base,
            box_in_base,
            chunk: Duration::from_secs(1),
        }
    }
}

/// Why recording failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// A file could not be created or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The MCAP writer failed.
    #[error("{}: MCAP: {message}", path.display())]
    Mcap {
        /// The file.
        path: PathBuf,
        /// The writer's message.
        message: String,
    },
    /// The recorder thread is gone (it failed earlier or panicked).
    #[error("the recorder thread stopped")]
    Stopped,
}

/// What was recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// The MCAP file.
    pub mcap: PathBuf,
    /// The CSV beside it.
    pub csv: PathBuf,
    /// Robot states written.
    pub samples: usize,
}

/// What a session records beside the robot states, each on its own channel.
#[derive(Clone, Debug, PartialEq)]
pub enum SessionEntry {
    /// A camera image as received, on `/embody/cameras/<camera>/compressed`
    /// (`sensor_msgs/CompressedImage`; raw images are not recorded).
    Camera {
        /// The camera's name.
        camera: String,
        /// The image.
        frame: CameraFrame,
    },
    /// The operator's input, on `/embody/operator` (JSON).
    Operator(OperatorFrame),
    /// A command as sent to the robot, after the safety filter, on `/embody/commands` (JSON).
    Command(RobotCommand),
    /// The objects detected, on `/embody/detections` (JSON).
    Detections(Vec<DetectedObject>),
    /// A sub-task event, on `/embody/subtasks` (JSON).
    Subtask(SubtaskEvent),
}

/// One queued message, with when the recorder was handed it.
enum Item {
    State(RobotState),
    Entry(SessionEntry),
}

/// Queue length between the caller and the writing thread (10 s at 100 Hz).
const QUEUE: usize = 1000;

/// Records robot states to `FILE.mcap` and `FILE.csv` on its own thread.
pub struct Recorder {
    sender: Option<SyncSender<(Instant, Item)>>,
    thread: Option<JoinHandle<Result<Recording, RecordError>>>,
}

impl Recorder {
    /// Creates `mcap_path` and the CSV beside it (same name, `.csv`) and starts the thread.
    pub fn create(mcap_path: &Path, config: RecorderConfig) -> Result<Self, RecordError> {
        let mut writer = Writer::create(mcap_path, config)?;
        let (sender, receiver) = std::sync::mpsc::sync_channel(QUEUE);
        let thread = std::thread::Builder::new()
            .name("embody-recorder".to_owned())
            .spawn(move || writer.run(receiver))
            .map_err(|source| RecordError::Io {
                path: mcap_path.to_owned(),
                source,
            })?;
        Ok(Self {
            sender: Some(sender),
            thread: Some(thread),
        })
    }

    /// Queues one state; blocks (with a warning) only if the disk is 10 s behind.
    pub fn record(&self, state: &RobotState) -> Result<(), RecordError> {
        self.queue(Item::State(*state))
    }

    /// Queues one of the session's other messages, as [`Self::record`].
    pub fn record_entry(&self, entry: SessionEntry) -> Result<(), RecordError> {
        self.queue(Item::Entry(entry))
    }

    fn queue(&self, item: Item) -> Result<(), RecordError> {
        let sender = self.sender.as_ref().ok_or(RecordError::Stopped)?;
        match sender.try_send((Instant::now(), item)) {
            Ok(()) => Ok(()),
            Err(TrySendError::Full(item)) => {
                tracing::warn!("the recorder is behind; waiting for the disk");
                sender.send(item).map_err(|_| RecordError::Stopped)
            }
            Err(TrySendError::Disconnected(_)) => Err(RecordError::Stopped),
        }
    }

    /// Writes what is queued, closes both files and says what was recorded.
    pub fn finish(mut self) -> Result<Recording, RecordError> {
        self.sender = None;
        let thread = self.thread.take().ok_or(RecordError::Stopped)?;
        thread.join().map_err(|_| RecordError::Stopped)?
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        self.sender = None;
        if let Some(thread) = self.thread.take() {
            match thread.join() {
                Ok(Ok(_)) => {}
                Ok(Err(e)) => tracing::error!("recording: {e}"),
                Err(_) => tracing::error!("the recorder thread panicked"),
            }
        }
    }
}

/// The CSV columns after `time`: the thesis's ten, then what else Baxter reports.
fn csv_header() -> String {
    let mut columns = vec!["time".to_owned()];
    for c in ["right_x", "right_y", "right_z", "right_grip"] {
        columns.push(c.to_owned());
    }
    for c in ["p_o_x", "p_o_y", "p_o_z", "p_f_x", "p_f_y", "p_f_z"] {
        columns.push(c.to_owned());
    }
    for c in ["left_x", "left_y", "left_z", "left_grip", "head_pan"] {
        columns.push(c.to_owned());
    }
    for side in [Side::Right, Side::Left] {
        columns.extend(side.joint_names().iter().map(|n| (*n).to_owned()));
    }
    columns.join(",")
}

/// The gripper as the learning reads it: 0 open, 1 closed (closing or holding something).
fn grip(state: &RobotState, side: Side) -> f64 {
    let gripper = state.arm(side).gripper;
    f64::from(u8::from(gripper.gripping || gripper.position < 50.0))
}

fn csv_row(time: f64, state: &RobotState, config: &RecorderConfig) -> String {
    let mut values = vec![time];
    let right = state.right.endpoint_in_base.translation.vector;
    values.extend([right.x, right.y, right.z, grip(state, Side::Right)]);
    values.extend(config.object_in_base.coords.iter());
    values.extend(config.box_in_base.coords.iter());
    let left = state.left.endpoint_in_base.translation.vector;
    values.extend([
        left.x,
        left.y,
        left.z,
        grip(state, Side::Left),
        state.head.pan,
    ]);
    values.extend(state.right.joints.to_array());
    values.extend(state.left.joints.to_array());
    let row: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
    row.join(",")
}

struct Channels {
    joint_states: u16,
    endpoints: [u16; 2],
    grippers: [u16; 2],
    compressed_image_schema: u16,
    /// Per camera name, made when its first image arrives.
    cameras: BTreeMap<String, u16>,
    operator: u16,
    commands: u16,
    detections: u16,
    subtasks: u16,
}

/// The JSON channels' schemas (JSON Schema, as Foxglove reads them).
const POSE_SCHEMA: &str = r#"{"type":"object","properties":{"position":{"type":"array","items":{"type":"number"}},"orientation_xyzw":{"type":"array","items":{"type":"number"}}}}"#;

fn json_schema(properties: &str) -> String {
    format!(r#"{{"type":"object","properties":{{{properties}}}}}"#)
}

struct Writer {
    mcap_path: PathBuf,
    csv_path: PathBuf,
    mcap: mcap::Writer<BufWriter<File>>,
    csv: BufWriter<File>,
    channels: Channels,
    config: RecorderConfig,
    sequence: u32,
}

impl Writer {
    fn create(mcap_path: &Path, config: RecorderConfig) -> Result<Self, RecordError> {
        let csv_path = mcap_path.with_extension("csv");
        let io = |path: &Path| {
            let path = path.to_owned();
            move |source| RecordError::Io { path, source }
        };
        let file = File::create(mcap_path).map_err(io(mcap_path))?;
        let csv = File::create(&csv_path).map_err(io(&csv_path))?;
        let mcap_error = |e: mcap::McapError| RecordError::Mcap {
            path: mcap_path.to_owned(),
            message: e.to_string(),
        };
        let mut mcap = mcap::WriteOptions::new()
            .profile("ros1")
            .compression(None)
            .chunk_size(None)
            .create(BufWriter::new(file))
            .map_err(mcap_error)?;
        let mut channel = |topic: &str, descriptor: &roslibrust::MessageDescriptor| {
            let schema = mcap.add_schema(
                descriptor.ros_type_name,
                "ros1msg",
                descriptor.definition.as_bytes(),
            )?;
            let metadata = [("md5sum".to_owned(), descriptor.md5sum.to_owned())].into();
            mcap.add_channel(schema, topic, "ros1", &metadata)
        };
        let channels = Channels {
            joint_states: channel(names::JOINT_STATES, &sensor_msgs::JointState::DESCRIPTION)
                .map_err(mcap_error)?,
            endpoints: [
                channel(
                    &names::endpoint_state(Side::Left),
                    &baxter_core_msgs::EndpointState::DESCRIPTION,
                )
                .map_err(mcap_error)?,
                channel(
                    &names::endpoint_state(Side::Right),
                    &baxter_core_msgs::EndpointState::DESCRIPTION,
                )
                .map_err(mcap_error)?,
            ],
            grippers: [
                channel(
                    &names::gripper_state(Side::Left),
                    &baxter_core_msgs::EndEffectorState::DESCRIPTION,
                )
                .map_err(mcap_error)?,
                channel(
                    &names::gripper_state(Side::Right),
                    &baxter_core_msgs::EndEffectorState::DESCRIPTION,
                )
                .map_err(mcap_error)?,
            ],
            compressed_image_schema: {
                let d = &sensor_msgs::CompressedImage::DESCRIPTION;
                mcap.add_schema(d.ros_type_name, "ros1msg", d.definition.as_bytes())
                    .map_err(mcap_error)?
            },
            cameras: BTreeMap::new(),
            operator: json_channel(
                &mut mcap,
                "/embody/operator",
                "embody/OperatorFrame",
                &json_schema(&format!(
                    r#""t":{{"type":"number"}},"head":{POSE_SCHEMA},"left":{{"type":["object","null"]}},"right":{{"type":["object","null"]}}"#
                )),
            )
            .map_err(mcap_error)?,
            commands: json_channel(
                &mut mcap,
                "/embody/commands",
                "embody/RobotCommand",
                &json_schema(
                    r#""left":{"type":"object"},"right":{"type":"object"},"head":{"type":["object","null"]}"#,
                ),
            )
            .map_err(mcap_error)?,
            detections: json_channel(
                &mut mcap,
                "/embody/detections",
                "embody/Detections",
                &json_schema(r#""objects":{"type":"array","items":{"type":"object"}}"#),
            )
            .map_err(mcap_error)?,
            subtasks: json_channel(
                &mut mcap,
                "/embody/subtasks",
                "embody/SubtaskEvent",
                &json_schema(
                    r#""event":{"type":"string"},"position":{"type":["array","null"],"items":{"type":"number"}}"#,
                ),
            )
            .map_err(mcap_error)?,
        };
        let mut csv = BufWriter::new(csv);
        writeln!(csv, "{}", csv_header()).map_err(io(&csv_path))?;
        Ok(Self {
            mcap_path: mcap_path.to_owned(),
            csv_path,
            mcap,
            csv,
            channels,
            config,
            sequence: 0,
        })
    }

    fn mcap_error(&self, e: impl std::fmt::Display) -> RecordError {
        RecordError::Mcap {
            path: self.mcap_path.clone(),
            message: e.to_string(),
        }
    }

    fn csv_error(&self, source: std::io::Error) -> RecordError {
        RecordError::Io {
            path: self.csv_path.clone(),
            source,
        }
    }

    fn run(&mut self, items: Receiver<(Instant, Item)>) -> Result<Recording, RecordError> {
        let start_wall = SystemTime::now()
            .duration_since(SystemTime::UNIX_EPOCH)
            .unwrap_or_default();
        let start = Instant::now();
        let mut first_stamp = None;
        let mut samples = 0;
        let mut last_flush = Instant::now();
        loop {
            let item = match items.recv_timeout(self.config.chunk) {
                Ok(item) => Some(item),
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => None,
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
            };
            if let Some((handed_over, item)) = item {
                let log_time = start_wall + handed_over.saturating_duration_since(start);
                let log_time = u64::try_from(log_time.as_nanos()).unwrap_or(u64::MAX);
                match item {
                    Item::State(state) => {
                        self.write_state(&state, log_time)?;
                        let t0 = *first_stamp.get_or_insert(state.stamp_secs);
                        let row = csv_row((state.stamp_secs - t0).max(0.0), &state, &self.config);
                        writeln!(self.csv, "{row}").map_err(|e| self.csv_error(e))?;
                        samples += 1;
                    }
                    Item::Entry(entry) => self.write_entry(&entry, log_time)?,
                }
            }
            if last_flush.elapsed() >= self.config.chunk {
                self.flush()?;
                last_flush = std::time::Instant::now();
            }
        }
        self.mcap.finish().map_err(|e| self.mcap_error(e))?;
        self.csv.flush().map_err(|e| self.csv_error(e))?;
        Ok(Recording {
            mcap: self.mcap_path.clone(),
            csv: self.csv_path.clone(),
            samples,
        })
    }

    fn flush(&mut self) -> Result<(), RecordError> {
        self.mcap.flush().map_err(|e| self.mcap_error(e))?;
        self.csv.flush().map_err(|e| self.csv_error(e))
    }

    fn write_state(&mut self, state: &RobotState, log_time: u64) -> Result<(), RecordError> {
        let joint_states = convert::joint_state_msg(state);
        self.write(self.channels.joint_states, &joint_states, log_time)?;
        for side in Side::BOTH {
            let arm = state.arm(side);
            let endpoint = baxter_core_msgs::EndpointState {
                header: convert::header("base"),
                pose: convert::pose_to_msg(&arm.endpoint_in_base),
                ..Default::default()
            };
            self.write(self.channels.endpoints[side as usize], &endpoint, log_time)?;
            let gripper = convert::gripper_state_msg(0, &arm.gripper);
            self.write(self.channels.grippers[side as usize], &gripper, log_time)?;
        }
        Ok(())
    }

    fn write_entry(&mut self, entry: &SessionEntry, log_time: u64) -> Result<(), RecordError> {
        let (channel, value) = match entry {
            SessionEntry::Camera { camera, frame } => {
                let Some(message) = camera::compressed_image_msg(frame) else {
                    return Ok(());
                };
                let channel = match self.channels.cameras.get(camera) {
                    Some(&channel) => channel,
                    None => {
                        let topic = format!("/embody/cameras/{camera}/compressed");
                        let d = &sensor_msgs::CompressedImage::DESCRIPTION;
                        let metadata = [("md5sum".to_owned(), d.md5sum.to_owned())].into();
                        let channel = self
                            .mcap
                            .add_channel(
                                self.channels.compressed_image_schema,
                                &topic,
                                "ros1",
                                &metadata,
                            )
                            .map_err(|e| self.mcap_error(e))?;
                        self.channels.cameras.insert(camera.clone(), channel);
                        channel
                    }
                };
                return self.write(channel, &message, log_time);
            }
            SessionEntry::Operator(frame) => (self.channels.operator, operator_json(frame)),
            SessionEntry::Command(command) => (self.channels.commands, command_json(command)),
            SessionEntry::Detections(objects) => (
                self.channels.detections,
                json!({"objects": objects.iter().map(|o| json!({
                    "id": o.id,
                    "position": o.position_in_base.coords.as_slice(),
                })).collect::<Vec<_>>()}),
            ),
            SessionEntry::Subtask(event) => (
                self.channels.subtasks,
                match event {
                    SubtaskEvent::Start(p) => {
                        json!({"event": "start", "position": p.coords.as_slice()})
                    }
                    SubtaskEvent::Done => json!({"event": "done", "position": null}),
                },
            ),
        };
        let data = serde_json::to_vec(&value).map_err(|e| self.mcap_error(e))?;
        self.write_bytes(channel, &data, log_time)
    }

    fn write<T: RosMessageType>(
        &mut self,
        channel_id: u16,
        message: &T,
        log_time: u64,
    ) -> Result<(), RecordError> {
        // ROS 1 encoding as in a bag: the fields, without TCPROS's length prefix.
        let data =
            roslibrust_serde_rosmsg::to_vec_skip_length(message).map_err(|e| self.mcap_error(e))?;
        self.write_bytes(channel_id, &data, log_time)
    }

    fn write_bytes(
        &mut self,
        channel_id: u16,
        data: &[u8],
        log_time: u64,
    ) -> Result<(), RecordError> {
        self.sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time,
            publish_time: log_time,
        };
        self.mcap
            .write_to_known_channel(&header, data)
            .map_err(|e| self.mcap_error(e))
    }
}

fn json_channel(
    mcap: &mut mcap::Writer<BufWriter<File>>,
    topic: &str,
    schema_name: &str,
    schema: &str,
) -> Result<u16, mcap::McapError> {
    let schema = mcap.add_schema(schema_name, "jsonschema", schema.as_bytes())?;
    mcap.add_channel(schema, topic, "json", &BTreeMap::new())
}

fn pose_json(pose: &Pose) -> serde_json::Value {
    let q = pose.rotation.coords;
    json!({
        "position": pose.translation.vector.as_slice(),
        "orientation_xyzw": [q.x, q.y, q.z, q.w],
    })
}

fn operator_json(frame: &OperatorFrame) -> serde_json::Value {
    let hand = |side| {
        frame.hand(side).map(|h| {
            json!({
                "pose": pose_json(&h.pose),
                "grip": h.grip,
                "trigger": h.trigger,
                "touchpad": h.touchpad,
                "menu": h.menu,
            })
        })
    };
    json!({
        "t": frame.t,
        "head": pose_json(&frame.head),
        "left": hand(Side::Left),
        "right": hand(Side::Right),
    })
}

fn command_json(command: &RobotCommand) -> serde_json::Value {
    let arm = |side| {
        let part = command.arm(side);
        json!({
            "joints": match part.joints {
                JointCommand::Hold => serde_json::Value::from("hold"),
                JointCommand::Position(q) => json!(q.to_array()),
            },
            "gripper": part.gripper.map(|g| g.position),
        })
    };
    json!({
        "left": arm(Side::Left),
        "right": arm(Side::Right),
        "head": command.head.map(|h| json!({"pan": h.pan, "speed_ratio": h.speed_ratio})),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Baxter, JointPositions};

    fn states(n: usize) -> Vec<RobotState> {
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

    fn read_joint_states(bytes: &[u8]) -> Vec<sensor_msgs::JointState> {
        let mut out = Vec::new();
        let Ok(stream) = mcap::MessageStream::new(bytes) else {
            return out;
        };
        // A file cut short ends in an error after its last whole chunk.
        for message in stream.map_while(Result::ok) {
            if message.channel.topic == names::JOINT_STATES {
                let len = u32::try_from(message.data.len()).unwrap();
                out.push(
                    roslibrust_serde_rosmsg::from_slice_known_length(&message.data, len).unwrap(),
                );
            }
        }
        out
    }

    #[test]
    fn records_mcap_with_ros1_messages_and_the_csv() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demo.mcap");
        let config = RecorderConfig::new(Point3::new(0.7, -0.2, 0.0), Point3::new(0.6, 0.3, 0.0));
        let recorder = Recorder::create(&path, config).unwrap();
        for state in states(50) {
            recorder.record(&state).unwrap();
        }
        let recording = recorder.finish().unwrap();
        assert_eq!(recording.samples, 50);
        let bytes = std::fs::read(&path).unwrap();
        let joints = read_joint_states(&bytes);
        assert_eq!(joints.len(), 50);
        let s0 = joints[20]
            .name
            .iter()
            .position(|n| n == "right_s0")
            .unwrap();
        assert!((joints[20].position[s0] - 0.02).abs() < 1e-12);
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        let schemas: Vec<_> = summary.schemas.values().map(|s| s.name.clone()).collect();
        assert!(schemas.contains(&"sensor_msgs/JointState".to_owned()));
        assert_eq!(summary.stats.unwrap().message_count, 250);

        let csv = std::fs::read_to_string(&recording.csv).unwrap();
        let mut lines = csv.lines();
        let header: Vec<_> = lines.next().unwrap().split(',').collect();
        assert_eq!(
            &header[..11],
            &[
                "time",
                "right_x",
                "right_y",
                "right_z",
                "right_grip",
                "p_o_x",
                "p_o_y",
                "p_o_z",
                "p_f_x",
                "p_f_y",
                "p_f_z"
            ]
        );
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 50);
        assert!(
            (rows[10][0] - 0.1).abs() < 1e-9,
            "time from the first sample"
        );
        assert_eq!((rows[10][4], rows[40][4]), (0.0, 1.0), "open, then closed");
        assert_eq!(rows[0][5..11], [0.7, -0.2, 0.0, 0.6, 0.3, 0.0]);
    }

    #[test]
    fn the_sessions_other_channels_are_recorded_beside_the_states() {
        use crate::{CameraFrame, DetectedObject, ImageEncoding, OperatorFrame};
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("session.mcap");
        let recorder = Recorder::create(
            &path,
            RecorderConfig::new(Point3::origin(), Point3::origin()),
        )
        .unwrap();
        let frame = CameraFrame {
            stamp_secs: 1.5,
            frame_id: "head_camera".into(),
            encoding: ImageEncoding::Compressed {
                format: "jpeg".into(),
            },
            data: std::sync::Arc::new(vec![0xFF, 0xD8, 0xFF]),
            info: None,
            head_pan_at_capture: Some(0.1),
        };
        let operator = OperatorFrame {
            t: 0.25,
            head: Pose::identity(),
            left: None,
            right: None,
        };
        for state in states(3) {
            recorder.record(&state).unwrap();
        }
        let entries = [
            SessionEntry::Camera {
                camera: "head_camera".into(),
                frame,
            },
            SessionEntry::Operator(operator),
            SessionEntry::Command(RobotCommand::HOLD),
            SessionEntry::Detections(vec![DetectedObject {
                id: 1,
                position_in_base: Point3::new(0.65, -0.2, -0.175),
            }]),
            SessionEntry::Subtask(SubtaskEvent::Done),
        ];
        for entry in entries {
            recorder.record_entry(entry).unwrap();
        }
        assert_eq!(recorder.finish().unwrap().samples, 3);
        let bytes = std::fs::read(&path).unwrap();
        let mut by_topic = BTreeMap::<String, Vec<Vec<u8>>>::new();
        for message in mcap::MessageStream::new(&bytes).unwrap() {
            let message = message.unwrap();
            by_topic
                .entry(message.channel.topic.clone())
                .or_default()
                .push(message.data.to_vec());
        }
        let image = &by_topic["/embody/cameras/head_camera/compressed"];
        let image: sensor_msgs::CompressedImage = roslibrust_serde_rosmsg::from_slice_known_length(
            &image[0],
            u32::try_from(image[0].len()).unwrap(),
        )
        .unwrap();
        assert_eq!((image.format.as_str(), image.data.len()), ("jpeg", 3));
        assert_eq!(
            (image.header.stamp.secs, image.header.stamp.nsecs),
            (1, 500_000_000)
        );
        let json = |topic: &str| -> serde_json::Value {
            serde_json::from_slice(&by_topic[topic][0]).unwrap()
        };
        assert_eq!(json("/embody/operator")["t"], 0.25);
        assert_eq!(json("/embody/commands")["right"]["joints"], "hold");
        assert_eq!(json("/embody/detections")["objects"][0]["id"], 1);
        assert_eq!(json("/embody/subtasks")["event"], "done");
        assert_eq!(by_topic[names::JOINT_STATES].len(), 3);
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        let encodings: Vec<_> = summary
            .schemas
            .values()
            .map(|s| (s.name.clone(), s.encoding.clone()))
            .collect();
        assert!(encodings.contains(&("embody/OperatorFrame".into(), "jsonschema".into())));
        assert!(encodings.contains(&("sensor_msgs/CompressedImage".into(), "ros1msg".into())));
    }

    #[test]
    fn a_killed_recorder_keeps_its_flushed_chunks() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("killed.mcap");
        let config = RecorderConfig {
            chunk: Duration::from_millis(50),
            ..RecorderConfig::new(Point3::origin(), Point3::origin())
        };
        let recorder = Recorder::create(&path, config).unwrap();
        for state in states(30) {
            recorder.record(&state).unwrap();
        }
        // Wait past a flush, then look at the file as a kill would leave it (no summary).
        std::thread::sleep(Duration::from_millis(300));
        let on_disk = std::fs::read(&path).unwrap();
        let joints = read_joint_states(&on_disk);
        assert_eq!(joints.len(), 30, "all flushed samples survive");
        let csv = std::fs::read_to_string(path.with_extension("csv")).unwrap();
        assert_eq!(csv.lines().count(), 31);
        drop(recorder);
    }
}
