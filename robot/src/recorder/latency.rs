//! The operator path's latency samples on `/embody/latency` (JSON, one message per sample), so
//! a recording says where time went beside the data it explains; written by the recorder, read
//! back by replay, plotted by Foxglove.

use serde::{Deserialize, Serialize};

/// Where a recording holds the latency samples.
pub(crate) const LATENCY_TOPIC: &str = "/embody/latency";

/// The JSON Schema of a sample, as Foxglove reads it.
pub(super) const LATENCY_SCHEMA: &str = r#"{"type":"object","properties":{"stage":{"type":"string"},"latency_secs":{"type":"number"}}}"#;

/// One stage of the operator's path; the command stages add up from the operator's input to
/// the arm's response, the camera stages each start at the frame's capture stamp.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum LatencyStage {
    /// The operator frame's age when the command loop read it (since it reached the session).
    InputAge,
    /// From reading the input to both arms' IK solved (the teleop mapping and the IK).
    InputToIk,
    /// From IK solved to the command on the wire (the safety filter and the send).
    IkToWire,
    /// From a command on the wire to the first robot state that has covered half the way
    /// from where the arm was to the commanded posture (the arm's response).
    CommandToState,
    /// The same for the head: a pan command to the first state half way there.
    HeadCommandToState,
    /// A camera frame's capture stamp to its upload for the desktop panel.
    CameraToPanelUpload,
    /// A camera frame's capture stamp to the end of the panel's first drawing of it.
    CameraToPanelShown,
    /// A camera frame's capture stamp to its upload into the headset's renderer.
    CameraToHeadsetUpload,
    /// A camera frame's capture stamp to the predicted display time of the first headset
    /// frame that showed it.
    CameraToHeadsetShown,
}

impl LatencyStage {
    /// Every stage, the command path first.
    pub const ALL: [Self; 9] = [
        Self::InputAge,
        Self::InputToIk,
        Self::IkToWire,
        Self::CommandToState,
        Self::HeadCommandToState,
        Self::CameraToPanelUpload,
        Self::CameraToPanelShown,
        Self::CameraToHeadsetUpload,
        Self::CameraToHeadsetShown,
    ];

    /// Its place in [`Self::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// A short name in plain words, for the panel and the head-up status.
    pub fn label(self) -> &'static str {
        match self {
            Self::InputAge => "input age",
            Self::InputToIk => "input to IK",
            Self::IkToWire => "IK to wire",
            Self::CommandToState => "command to arm",
            Self::HeadCommandToState => "command to head",
            Self::CameraToPanelUpload => "camera to panel upload",
            Self::CameraToPanelShown => "camera to panel shown",
            Self::CameraToHeadsetUpload => "camera to headset upload",
            Self::CameraToHeadsetShown => "camera to headset shown",
        }
    }
}

/// One measured latency.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LatencySample {
    /// What was measured.
    pub stage: LatencyStage,
    /// How long it took, seconds.
    pub latency_secs: f64,
}

/// `sample` as `/embody/latency` holds it.
pub(super) fn latency_to_json(sample: &LatencySample) -> serde_json::Value {
    serde_json::json!(sample)
}

/// A `/embody/latency` message; `None` if it is not one.
pub(crate) fn latency_from_json(data: &[u8]) -> Option<LatencySample> {
    serde_json::from_slice(data).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_reads_back_as_written_and_garbage_does_not() {
        let sample = LatencySample {
            stage: LatencyStage::CommandToState,
            latency_secs: 0.125,
        };
        let json = latency_to_json(&sample);
        assert_eq!(json["stage"], "command_to_state");
        let bytes = serde_json::to_vec(&json).unwrap();
        assert_eq!(latency_from_json(&bytes), Some(sample));
        assert_eq!(
            latency_from_json(br#"{"stage":"warp","latency_secs":1}"#),
            None
        );
    }

    #[test]
    fn every_stage_sits_at_its_index() {
        for (i, stage) in LatencyStage::ALL.into_iter().enumerate() {
            assert_eq!(stage.index(), i, "{stage:?}");
        }
    }
}
