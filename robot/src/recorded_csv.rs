//! The demonstration CSV made again from a recording's MCAP alone: its states (joints, endpoints,
//! grippers, each with the robot's stamp) resampled as the recorder resampled them, with the
//! task frames and settings of its `csv` metadata record. What the recorder wrote beside it, to
//! the last digits of the stamps' nanoseconds.

use std::path::Path;
use std::time::Duration;

use nalgebra::Point3;

use crate::recorder::{CSV_METADATA, Resampler, csv_header, csv_row, csv_values};
use crate::replay::decode;
use crate::ros::msg::{baxter_core_msgs, sensor_msgs};
use crate::ros::{convert, names};
use crate::{Baxter, RecordedFrame, RecorderConfig, ReplayError, RobotState, Side};

/// The CSV being made: its settings, its rows so far.
struct Rows {
    config: RecorderConfig,
    resampler: Resampler,
    first_stamp: Option<f64>,
    csv: String,
}

impl Rows {
    fn new(config: RecorderConfig) -> Self {
        let mut csv = csv_header(&config);
        csv.push('\n');
        Self {
            resampler: Resampler::new(&config),
            config,
            first_stamp: None,
            csv,
        }
    }

    /// The rows up to `state`, whole.
    fn push(&mut self, state: &RobotState) {
        let t0 = *self.first_stamp.get_or_insert(state.stamp_secs);
        let time = (state.stamp_secs - t0).max(0.0);
        let values = csv_values(state, &self.config);
        for (t, values) in self.resampler.push(time, values).0 {
            self.csv.push_str(&csv_row(t, &values));
            self.csv.push('\n');
        }
    }
}

/// The CSV of the recording `mcap_path`, as the recorder wrote it beside the MCAP; `baxter`
/// gives the posture a state starts from until its joints arrive.
pub fn csv_from_mcap(mcap_path: &Path, baxter: &Baxter) -> Result<String, ReplayError> {
    let bytes = std::fs::read(mcap_path).map_err(|source| ReplayError::Io {
        path: mcap_path.to_owned(),
        source,
    })?;
    let unreadable = |reason: String| ReplayError::Mcap {
        path: mcap_path.to_owned(),
        reason,
    };
    let records = mcap::read::ChunkFlattener::new(&bytes).map_err(|e| unreadable(e.to_string()))?;
    let endpoints = Side::BOTH.map(names::endpoint_state);
    let grippers = Side::BOTH.map(names::gripper_state);
    let side_of = |topic: &str, of: &[String; 2]| {
        Side::BOTH
            .into_iter()
            .zip(of)
            .find_map(|(side, t)| (t == topic).then_some(side))
    };
    let mut topics = std::collections::BTreeMap::new();
    let mut rows: Option<Rows> = None;
    // The state being filled: its joints came first, its endpoints and grippers follow.
    let mut pending: Option<RobotState> = None;
    let mut last = RobotState::at_rest(baxter, 0.0);
    // A file cut short ends in an error after its last whole chunk: keep what came before.
    for record in records.map_while(Result::ok) {
        use mcap::records::Record;
        match record {
            Record::Metadata(metadata) if metadata.name == CSV_METADATA => {
                let config = config_from_metadata(&metadata.metadata)
                    .ok_or_else(|| unreadable("a malformed `csv` metadata record".to_owned()))?;
                rows = Some(Rows::new(config));
            }
            Record::Channel(channel) => {
                topics.insert(channel.id, channel.topic.clone());
            }
            Record::Message { header, data } => {
                let (Some(rows), Some(topic)) = (&mut rows, topics.get(&header.channel_id)) else {
                    continue;
                };
                if topic == names::JOINT_STATES {
                    let Some(msg) = decode::<sensor_msgs::JointState>(&data) else {
                        continue;
                    };
                    if let Some(done) = pending.take() {
                        rows.push(&done);
                        last = done;
                    }
                    let mut state = last;
                    if convert::apply_joint_state(&msg, &mut state).is_ok() {
                        state.stamp_secs = convert::secs(&msg.header.stamp);
                        pending = Some(state);
                    }
                } else if let Some(side) = side_of(topic, &endpoints) {
                    let pose = decode::<baxter_core_msgs::EndpointState>(&data)
                        .and_then(|msg| convert::pose_from_msg(&msg.pose));
                    if let (Some(state), Some(pose)) = (&mut pending, pose) {
                        state.arm_mut(side).endpoint_in_base = pose;
                    }
                } else if let Some(side) = side_of(topic, &grippers) {
                    let msg = decode::<baxter_core_msgs::EndEffectorState>(&data);
                    if let (Some(state), Some(msg)) = (&mut pending, msg) {
                        state.arm_mut(side).gripper = convert::gripper_state_from_msg(&msg);
                    }
                }
            }
            _ => {}
        }
    }
    let Some(mut rows) = rows else {
        return Err(unreadable(format!(
            "no `{CSV_METADATA}` metadata record (recorded before Embody kept the CSV's settings)"
        )));
    };
    if let Some(state) = pending {
        rows.push(&state);
    }
    if rows.first_stamp.is_none() {
        return Err(ReplayError::NoStates {
            path: mcap_path.to_owned(),
        });
    }
    Ok(rows.csv)
}

/// The recorder's settings its `csv` metadata record holds.
fn config_from_metadata(
    metadata: &std::collections::BTreeMap<String, String>,
) -> Option<RecorderConfig> {
    let number = |key: &str| metadata.get(key)?.parse::<f64>().ok();
    let frames = metadata
        .get("frames")?
        .split(',')
        .filter(|name| !name.is_empty())
        .map(|name| {
            let xyz: Vec<f64> = metadata
                .get(name)?
                .split(',')
                .map(|v| v.parse().ok())
                .collect::<Option<_>>()?;
            let [x, y, z] = xyz[..] else { return None };
            Some(RecordedFrame {
                name: name.to_owned(),
                position_in_base: Point3::new(x, y, z),
            })
        })
        .collect::<Option<Vec<_>>>()?;
    Some(RecorderConfig {
        rate_hz: number("rate_hz")?,
        max_gap: Duration::try_from_secs_f64(number("max_gap_secs")?).ok()?,
        ..RecorderConfig::with_frames(frames)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GripperState, Recorder};

    /// States 10 ms apart, the arm moving and the gripper closing halfway, with one pause
    /// longer than the gap the recorder interpolates over.
    #[test]
    fn the_csv_made_from_the_mcap_is_the_recorders() {
        let baxter = Baxter::embedded().unwrap();
        let dir = tempfile::tempdir().unwrap();
        let mcap = dir.path().join("demo.mcap");
        let config = RecorderConfig::new(Point3::new(0.6, -0.1, 0.05), Point3::new(0.7, -0.4, 0.0));
        let recorder = Recorder::create(&mcap, config).unwrap();
        let mut stamp = 1.7e9 + 0.123;
        for i in 0..120 {
            let mut state = RobotState::at_rest(&baxter, stamp);
            let mut q = state.right.joints.to_array();
            q[0] += i as f64 * 0.003;
            state.right.joints = crate::JointPositions::from_array(q);
            state.right.endpoint_in_base =
                baxter.endpoint_in_base(Side::Right, &state.right.joints);
            state.right.gripper = GripperState {
                gripping: i > 60,
                position: 100.0 - i as f64 * 0.7,
                ..state.right.gripper
            };
            recorder.record(&state).unwrap();
            stamp += if i == 80 { 0.2 } else { 0.0103 };
        }
        let recording = recorder.finish().unwrap();
        assert_eq!(recording.gaps.len(), 1);
        let written = std::fs::read_to_string(&recording.csv).unwrap();
        let made = csv_from_mcap(&mcap, &baxter).unwrap();
        let rows = |text: &str| -> Vec<Vec<f64>> {
            text.lines()
                .skip(1)
                .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
                .collect()
        };
        assert_eq!(written.lines().next(), made.lines().next(), "the header");
        let (written, made) = (rows(&written), rows(&made));
        assert_eq!(written.len(), made.len());
        for (a, b) in written.iter().zip(&made) {
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(b) {
                assert!((x - y).abs() < 1e-6, "{a:?}\n{b:?}");
            }
        }
    }
}
