//! The recorder: robot states (joints, endpoints, grippers; not inputs, so kinesthetic
//! demonstrations count) to MCAP with ROS 1 encoding (Foxglove and the ROS tools open it) and,
//! beside it, the demonstration CSV the learning reads (`time,right_x,…,p_f_z`, then extras: the
//! left arm, the head, the joints, and each endpoint's orientation in both forms a task reads).
//! A session records the rest of what happened beside them, each on its own channel
//! ([`SessionEntry`]): the camera images as received, the operator's input, the commands sent,
//! the detections and the sub-task events. Every message's log time is the recorder's one clock
//! (when it was handed over), so the channels line up.
//!
//! The MCAP holds every state the robot sent, with its stamp and a counted `header.seq`, and a
//! metadata record `csv` with the CSV's settings (its rate, longest gap and task frames), so that
//! the CSV can be made again from it alone ([`crate::csv_from_mcap`]); the CSV is resampled from
//! those stamps to [`RecorderConfig::rate_hz`] (linear between the two
//! states around each row; the grippers, which are open or closed, from the earlier one). A
//! pause longer than [`RecorderConfig::max_gap`] is a gap: no rows inside it, an MCAP
//! metadata record `gap` for it, and [`Recording::gaps`] says so.
//!
//! Writing happens on the recorder's own thread, fed by a bounded queue; every
//! [`RecorderConfig::chunk`] the MCAP chunk and the CSV are flushed, so a killed recorder loses
//! at most the last chunk (MCAP readers read a file without its summary up to the last chunk).
//! The CSV is written in whole lines only, once per chunk, so that a cut-off recording needs
//! nothing but [`crate::recover`] (which finishes the MCAP) to be whole again.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError};
use std::thread::JoinHandle;
use std::time::{Duration, SystemTime};

use std::collections::BTreeMap;
use std::time::Instant;

use nalgebra::{Point3, UnitQuaternion, Vector3};
use roslibrust::RosMessageType;
use serde_json::json;

use crate::recording_json::{COMMANDS_TOPIC, OPERATOR_TOPIC, command_to_json, operator_to_json};
use crate::ros::msg::{baxter_core_msgs, sensor_msgs};
use crate::ros::{camera, convert, names};
use crate::{
    CameraFrame, DetectedObject, OperatorFrame, RobotCommand, RobotState, Side, SubtaskEvent,
    gripper_pointing_down,
};

/// A task frame the CSV holds on every row: `<name>_x`, `<name>_y`, `<name>_z`.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedFrame {
    /// The frame's name, the prefix of its columns (`p_o`).
    pub name: String,
    /// Its position, base frame, metres.
    pub position_in_base: Point3<f64>,
}

/// Settings of a [`Recorder`].
#[derive(Clone, Debug, PartialEq)]
pub struct RecorderConfig {
    /// The task frames, in the task's column order, written on every CSV row after the right
    /// arm: for grab-and-place the object's initial position `p_o` and the box position `p_f`.
    pub frames: Vec<RecordedFrame>,
    /// How often the files are flushed: at most this much is lost if the recorder is killed.
    /// Default 1 s.
    pub chunk: Duration,
    /// CSV rows per second. Default 100.
    pub rate_hz: f64,
    /// The longest pause between two states that is interpolated over. Default 50 ms (five
    /// rows at 100 Hz).
    pub max_gap: Duration,
}

impl RecorderConfig {
    /// A recording of the grab-and-place task with the object at `object_in_base` and the box
    /// at `box_in_base`.
    pub fn new(object_in_base: Point3<f64>, box_in_base: Point3<f64>) -> Self {
        let frame = |name: &str, position_in_base| RecordedFrame {
            name: name.to_owned(),
            position_in_base,
        };
        Self::with_frames(vec![
            frame("p_o", object_in_base),
            frame("p_f", box_in_base),
        ])
    }

    /// A recording of a task with these frames.
    pub fn with_frames(frames: Vec<RecordedFrame>) -> Self {
        Self {
            frames,
            chunk: Duration::from_secs(1),
            rate_hz: 100.0,
            max_gap: Duration::from_millis(50),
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
    /// Robot states written to the MCAP.
    pub samples: usize,
    /// CSV rows written.
    pub rows: usize,
    /// Seconds from the first state's stamp to the last's.
    pub duration_secs: f64,
    /// The longest time between two consecutive states' stamps, seconds.
    pub longest_pause_secs: f64,
    /// Pauses longer than [`RecorderConfig::max_gap`] (no CSV rows inside them).
    pub gaps: Vec<Gap>,
    /// States the robot sent that never reached the recorder (queues that overflowed).
    pub dropped: u64,
}

/// A hole in a recording.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gap {
    /// Seconds from the recording's start to the last state before the hole.
    pub from_secs: f64,
    /// Seconds from the recording's start to the first state after it.
    pub to_secs: f64,
}

impl std::fmt::Display for Gap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "no robot state from {:.3} s to {:.3} s ({:.0} ms)",
            self.from_secs,
            self.to_secs,
            (self.to_secs - self.from_secs) * 1e3
        )
    }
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

/// What the caller hands the writing thread, queued with when it was handed over (nearly
/// always a state: not boxed).
#[allow(clippy::large_enum_variant)]
enum Item {
    State(RobotState),
    Entry(SessionEntry),
    /// States lost upstream so far (a running total).
    Dropped(u64),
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

    /// Says how many states were lost before they reached the recorder so far (a running
    /// total, e.g. [`crate::StateReceiver::dropped`]).
    pub fn dropped(&self, total: u64) -> Result<(), RecordError> {
        let sender = self.sender.as_ref().ok_or(RecordError::Stopped)?;
        sender
            .send((Instant::now(), Item::Dropped(total)))
            .map_err(|_| RecordError::Stopped)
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
pub(crate) fn csv_header(config: &RecorderConfig) -> String {
    let mut columns = vec!["time".to_owned()];
    for c in ["right_x", "right_y", "right_z", "right_grip"] {
        columns.push(c.to_owned());
    }
    for frame in &config.frames {
        columns.extend(["x", "y", "z"].map(|axis| format!("{}_{axis}", frame.name)));
    }
    for c in ["left_x", "left_y", "left_z", "left_grip", "head_pan"] {
        columns.push(c.to_owned());
    }
    for side in [Side::Right, Side::Left] {
        columns.extend(side.joint_names().iter().map(|n| (*n).to_owned()));
    }
    for side in [Side::Right, Side::Left] {
        let arm = side.name();
        columns.extend(ORIENTATION_SUFFIXES.map(|s| format!("{arm}_{s}")));
    }
    columns.join(",")
}

/// The endpoint orientation's columns after the joints, per arm: the quaternion, then the same
/// rotation as a rotation vector (axis times angle, rad), both in the base frame.
const ORIENTATION_SUFFIXES: [&str; 7] = ["qx", "qy", "qz", "qw", "rx", "ry", "rz"];

/// `rotation` as [`ORIENTATION_SUFFIXES`] has it, on one branch for all rows: the quaternion's
/// sign, and the rotation vector's angle (0 to 2π), that keep it within a half turn of the
/// gripper pointing down. The usual branch (angles up to π) jumps to the opposite vector at
/// pointing down itself; this one is continuous there, so rows interpolate and average soundly.
fn orientation_values(rotation: &UnitQuaternion<f64>) -> [f64; 7] {
    let down = gripper_pointing_down(0.0).into_inner();
    let q = rotation.into_inner();
    let q = if q.dot(&down) < 0.0 { -q } else { q };
    let axis = q.imag();
    let sine = axis.norm();
    let vector = if sine > 0.0 {
        axis * (2.0 * sine.atan2(q.w) / sine)
    } else {
        Vector3::zeros()
    };
    [q.i, q.j, q.k, q.w, vector.x, vector.y, vector.z]
}

/// The gripper as the learning reads it: 0 open, 1 closed (closing or holding something).
fn grip(state: &RobotState, side: Side) -> f64 {
    f64::from(u8::from(state.arm(side).gripper.is_closed()))
}

/// Columns of [`csv_values`] that are open or closed, never interpolated: the right gripper and,
/// after the frames, the left.
fn discrete_columns(config: &RecorderConfig) -> [usize; 2] {
    [3, 4 + 3 * config.frames.len() + 3]
}

/// A CSV row's values after `time`.
pub(crate) fn csv_values(state: &RobotState, config: &RecorderConfig) -> Vec<f64> {
    let mut values = Vec::with_capacity(43);
    let right = state.right.endpoint_in_base.translation.vector;
    values.extend([right.x, right.y, right.z, grip(state, Side::Right)]);
    for frame in &config.frames {
        values.extend(frame.position_in_base.coords.iter());
    }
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
    for side in [Side::Right, Side::Left] {
        values.extend(orientation_values(
            &state.arm(side).endpoint_in_base.rotation,
        ));
    }
    values
}

pub(crate) fn csv_row(time: f64, values: &[f64]) -> String {
    let mut row = vec![format!("{time}")];
    row.extend(values.iter().map(|v| format!("{v}")));
    row.join(",")
}

/// Turns states at the robot's stamps into rows every `period` from the first stamp.
pub(crate) struct Resampler {
    period: f64,
    max_gap: f64,
    /// The previous state: its time from the start and its values.
    previous: Option<(f64, Vec<f64>)>,
    /// The next row's index.
    next_row: u64,
    /// Columns that are open or closed.
    discrete: [usize; 2],
}

impl Resampler {
    /// Rows at `config`'s rate.
    pub(crate) fn new(config: &RecorderConfig) -> Self {
        Self {
            period: 1.0 / config.rate_hz,
            max_gap: config.max_gap.as_secs_f64(),
            previous: None,
            next_row: 0,
            discrete: discrete_columns(config),
        }
    }

    /// The rows (time, values) that fall in `(previous, time]`, and the gap if there was one.
    pub(crate) fn push(
        &mut self,
        time: f64,
        values: Vec<f64>,
    ) -> (Vec<(f64, Vec<f64>)>, Option<Gap>) {
        let mut rows = Vec::new();
        let mut gap = None;
        let row_time = |k: u64| k as f64 * self.period;
        match &self.previous {
            None => {
                rows.push((0.0, values.clone()));
                self.next_row = 1;
            }
            Some((t0, _)) if time <= *t0 => return (rows, None),
            Some((t0, _)) if time - t0 > self.max_gap => {
                gap = Some(Gap {
                    from_secs: *t0,
                    to_secs: time,
                });
                // Rows resume at the first grid time at or after the new state, from it alone.
                let k = (time / self.period - 1e-9).ceil().max(0.0) as u64;
                self.next_row = k.max(self.next_row);
                while row_time(self.next_row) <= time + 1e-9 {
                    rows.push((row_time(self.next_row), values.clone()));
                    self.next_row += 1;
                }
            }
            Some((t0, before)) => {
                while row_time(self.next_row) <= time + 1e-9 {
                    let t = row_time(self.next_row);
                    let f = ((t - t0) / (time - t0)).clamp(0.0, 1.0);
                    let row = before
                        .iter()
                        .zip(&values)
                        .enumerate()
                        .map(|(i, (a, b))| {
                            if self.discrete.contains(&i) {
                                // A row on the new state's stamp (to rounding: a stamp read
                                // back from a ROS time) is that state's.
                                if f >= 1.0 - 1e-9 { *b } else { *a }
                            } else {
                                a + (b - a) * f
                            }
                        })
                        .collect();
                    rows.push((t, row));
                    self.next_row += 1;
                }
            }
        }
        self.previous = Some((time, values));
        (rows, gap)
    }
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
    csv: File,
    /// Rows since the last flush (written whole, never a part of a line).
    csv_pending: String,
    channels: Channels,
    config: RecorderConfig,
    sequence: u32,
    /// `header.seq` of the next joint state written.
    joint_states_seq: u32,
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
                OPERATOR_TOPIC,
                "embody/OperatorFrame",
                &json_schema(&format!(
                    r#""t":{{"type":"number"}},"head":{POSE_SCHEMA},"left":{{"type":["object","null"]}},"right":{{"type":["object","null"]}}"#
                )),
            )
            .map_err(mcap_error)?,
            commands: json_channel(
                &mut mcap,
                COMMANDS_TOPIC,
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
        mcap.write_metadata(&mcap::records::Metadata {
            name: CSV_METADATA.to_owned(),
            metadata: csv_metadata(&config),
        })
        .map_err(mcap_error)?;
        let mut csv = csv;
        csv.write_all(format!("{}\n", csv_header(&config)).as_bytes())
            .map_err(io(&csv_path))?;
        Ok(Self {
            mcap_path: mcap_path.to_owned(),
            csv_path,
            mcap,
            csv,
            channels,
            csv_pending: String::new(),
            config,
            sequence: 0,
            joint_states_seq: 0,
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
        let (mut samples, mut rows, mut dropped) = (0, 0, 0);
        let mut gaps = Vec::new();
        let (mut last_time, mut longest_pause) = (0.0_f64, 0.0_f64);
        let mut resampler = Resampler::new(&self.config);
        let mut last_flush = Instant::now();
        loop {
            let received = match items.recv_timeout(self.config.chunk) {
                Ok(received) => Some(received),
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => None,
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
            };
            let mut state = None;
            if let Some((handed_over, item)) = received {
                let at = start_wall + handed_over.saturating_duration_since(start);
                let log_time = u64::try_from(at.as_nanos()).unwrap_or(u64::MAX);
                match item {
                    Item::State(s) => state = Some((s, log_time)),
                    Item::Dropped(total) => dropped = total,
                    Item::Entry(entry) => self.write_entry(&entry, log_time)?,
                }
            }
            if let Some((state, log_time)) = state {
                let t0 = *first_stamp.get_or_insert(state.stamp_secs);
                let time = (state.stamp_secs - t0).max(0.0);
                self.write_state(&state, log_time)?;
                if samples > 0 {
                    longest_pause = longest_pause.max(time - last_time);
                }
                last_time = time;
                samples += 1;
                let (new_rows, gap) = resampler.push(time, csv_values(&state, &self.config));
                if let Some(gap) = gap {
                    tracing::warn!("recording: {gap}; the CSV has no rows there");
                    self.write_metadata("gap", gap_metadata(&gap))?;
                    gaps.push(gap);
                }
                for (t, values) in &new_rows {
                    self.csv_pending.push_str(&csv_row(*t, values));
                    self.csv_pending.push('\n');
                }
                rows += new_rows.len();
            }
            if last_flush.elapsed() >= self.config.chunk {
                self.flush()?;
                last_flush = std::time::Instant::now();
            }
        }
        let summary = [
            ("samples".to_owned(), samples.to_string()),
            ("rows".to_owned(), rows.to_string()),
            ("gaps".to_owned(), gaps.len().to_string()),
            ("dropped".to_owned(), dropped.to_string()),
        ];
        self.write_metadata("recording", summary.into())?;
        self.flush()?;
        self.mcap.finish().map_err(|e| self.mcap_error(e))?;
        Ok(Recording {
            mcap: self.mcap_path.clone(),
            csv: self.csv_path.clone(),
            samples,
            rows,
            duration_secs: last_time,
            longest_pause_secs: longest_pause,
            gaps,
            dropped,
        })
    }

    fn write_metadata(
        &mut self,
        name: &str,
        metadata: std::collections::BTreeMap<String, String>,
    ) -> Result<(), RecordError> {
        let record = mcap::records::Metadata {
            name: name.to_owned(),
            metadata,
        };
        self.mcap
            .write_metadata(&record)
            .map_err(|e| self.mcap_error(e))
    }

    fn flush(&mut self) -> Result<(), RecordError> {
        self.mcap.flush().map_err(|e| self.mcap_error(e))?;
        let rows = std::mem::take(&mut self.csv_pending);
        self.csv
            .write_all(rows.as_bytes())
            .map_err(|e| self.csv_error(e))
    }

    fn write_state(&mut self, state: &RobotState, log_time: u64) -> Result<(), RecordError> {
        // The robot's stamp, the CSV's time: the CSV can be made again from the MCAP.
        let stamp = convert::ros_time(state.stamp_secs);
        let mut joint_states = convert::joint_state_msg(state);
        joint_states.header.seq = self.joint_states_seq;
        joint_states.header.stamp = stamp.clone();
        self.joint_states_seq = self.joint_states_seq.wrapping_add(1);
        self.write(self.channels.joint_states, &joint_states, log_time)?;
        for side in Side::BOTH {
            let arm = state.arm(side);
            let mut header = convert::header("base");
            header.stamp = stamp.clone();
            let endpoint = baxter_core_msgs::EndpointState {
                header,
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
            SessionEntry::Operator(frame) => (self.channels.operator, operator_to_json(frame)),
            SessionEntry::Command(command) => (self.channels.commands, command_to_json(command)),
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

/// The name of the MCAP metadata record with the CSV's settings.
pub(crate) const CSV_METADATA: &str = "csv";

/// The CSV's settings as MCAP metadata: `rate_hz`, `max_gap_secs`, `frames` (the frames' names
/// in column order, comma-separated) and, per frame, its position `x,y,z` in metres; every
/// number written so that it reads back to the same `f64`.
fn csv_metadata(config: &RecorderConfig) -> BTreeMap<String, String> {
    let mut metadata = BTreeMap::from([
        ("rate_hz".to_owned(), format!("{}", config.rate_hz)),
        (
            "max_gap_secs".to_owned(),
            format!("{}", config.max_gap.as_secs_f64()),
        ),
        (
            "frames".to_owned(),
            config
                .frames
                .iter()
                .map(|f| f.name.as_str())
                .collect::<Vec<_>>()
                .join(","),
        ),
    ]);
    for frame in &config.frames {
        let p = frame.position_in_base;
        metadata.insert(frame.name.clone(), format!("{},{},{}", p.x, p.y, p.z));
    }
    metadata
}

fn gap_metadata(gap: &Gap) -> std::collections::BTreeMap<String, String> {
    [
        ("from_secs".to_owned(), format!("{:.6}", gap.from_secs)),
        ("to_secs".to_owned(), format!("{:.6}", gap.to_secs)),
    ]
    .into()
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
        assert_eq!((recording.samples, recording.rows), (50, 50));
        assert!(recording.gaps.is_empty());
        let bytes = std::fs::read(&path).unwrap();
        let joints = read_joint_states(&bytes);
        assert_eq!(joints.len(), 50);
        let seqs: Vec<u32> = joints.iter().map(|j| j.header.seq).collect();
        assert_eq!(seqs, (0..50).collect::<Vec<_>>(), "header.seq counts");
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
    fn orientations_stay_on_one_branch_through_pointing_down() {
        use nalgebra::Vector3;
        let config = RecorderConfig::new(Point3::origin(), Point3::origin());
        let header = csv_header(&config);
        let columns: Vec<&str> = header.split(',').collect();
        assert_eq!(
            columns[columns.len() - 14..columns.len() - 7],
            [
                "right_qx", "right_qy", "right_qz", "right_qw", "right_rx", "right_ry", "right_rz"
            ]
        );
        let baxter = Baxter::embedded().unwrap();
        let state = RobotState::at_rest(&baxter, 0.0);
        assert_eq!(csv_values(&state, &config).len(), columns.len() - 1);
        // Tilted a hundredth of a radian either way about y: the usual rotation vector would be
        // near +π x on one side and -π x on the other.
        let tilted = |a: f64| {
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a) * gripper_pointing_down(0.0)
        };
        let (a, b) = (
            orientation_values(&tilted(0.01)),
            orientation_values(&tilted(-0.01)),
        );
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 0.04, "{a:?} {b:?}");
        }
        for values in [a, b] {
            let q = nalgebra::Quaternion::new(values[3], values[0], values[1], values[2]);
            let vector = Vector3::new(values[4], values[5], values[6]);
            let from_vector = UnitQuaternion::from_scaled_axis(vector);
            assert!(UnitQuaternion::from_quaternion(q).angle_to(&from_vector) < 1e-12);
        }
    }

    #[test]
    fn a_tasks_frames_are_its_columns() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("stack.mcap");
        let frame = |name: &str, x| RecordedFrame {
            name: name.to_owned(),
            position_in_base: Point3::new(x, 0.0, 0.0),
        };
        let config =
            RecorderConfig::with_frames(vec![frame("a", 1.0), frame("b", 2.0), frame("c", 3.0)]);
        assert_eq!(discrete_columns(&config), [3, 16]);
        let recorder = Recorder::create(&path, config).unwrap();
        for state in states(20) {
            recorder.record(&state).unwrap();
        }
        let csv = std::fs::read_to_string(recorder.finish().unwrap().csv).unwrap();
        let header: Vec<_> = csv.lines().next().unwrap().split(',').collect();
        assert_eq!(
            header[5..18],
            [
                "a_x",
                "a_y",
                "a_z",
                "b_x",
                "b_y",
                "b_z",
                "c_x",
                "c_y",
                "c_z",
                "left_x",
                "left_y",
                "left_z",
                "left_grip"
            ]
        );
        let row: Vec<f64> = csv
            .lines()
            .nth(5)
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(row[5..14], [1.0, 0.0, 0.0, 2.0, 0.0, 0.0, 3.0, 0.0, 0.0]);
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
            head: crate::Pose::identity(),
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

    #[test]
    fn jittered_stamps_are_resampled_to_the_rate_and_a_pause_is_a_gap() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("jitter.mcap");
        let config = RecorderConfig::new(Point3::origin(), Point3::origin());
        let recorder = Recorder::create(&path, config).unwrap();
        let baxter = Baxter::embedded().unwrap();
        // Stamps 7 and 13 ms apart; s0 moves 1 rad per second; then nothing for 0.3 s.
        let mut stamps: Vec<f64> = (0..40)
            .map(|i| i as f64 * 0.01 + [0.0, 0.003][i % 2])
            .collect();
        stamps.extend((0..20).map(|i| 0.7 + i as f64 * 0.01));
        for &t in &stamps {
            let mut state = RobotState::at_rest(&baxter, 100.0 + t);
            let mut q = Baxter::neutral(Side::Right).to_array();
            q[0] = t;
            state.right.joints = JointPositions::from_array(q);
            recorder.record(&state).unwrap();
        }
        recorder.dropped(3).unwrap();
        let recording = recorder.finish().unwrap();
        assert_eq!(recording.samples, 60);
        assert_eq!(recording.dropped, 3);
        assert!((recording.duration_secs - 0.89).abs() < 1e-9);
        assert!((recording.longest_pause_secs - 0.307).abs() < 1e-9);
        assert_eq!(recording.gaps.len(), 1, "{:?}", recording.gaps);
        let gap = recording.gaps[0];
        assert!((gap.from_secs - 0.393).abs() < 1e-9 && (gap.to_secs - 0.7).abs() < 1e-9);
        let csv = std::fs::read_to_string(&recording.csv).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let s0 = header.iter().position(|c| *c == "right_s0").unwrap();
        let rows: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), recording.rows);
        let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        assert_eq!(times.len(), 40 + 20, "0.00..0.39, then 0.70..0.89");
        for (row, t) in rows.iter().zip(&times) {
            assert!(
                (t * 100.0 - (t * 100.0).round()).abs() < 1e-6,
                "on the grid: {t}"
            );
            assert!(
                (row[s0] - t).abs() < 1e-9,
                "interpolated at {t}: {}",
                row[s0]
            );
        }
        assert!((times[40] - 0.7).abs() < 1e-9, "rows resume after the gap");
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        assert_eq!(
            summary.metadata_indexes.len(),
            3,
            "the CSV's settings, the gap and the summary"
        );
    }
}
