//! The recorder: robot states (joints, endpoints, grippers; not inputs, so kinesthetic
//! demonstrations count) to MCAP with ROS 1 encoding (Foxglove and the ROS tools open it) and,
//! beside it, the demonstration CSV the learning reads (`time,right_x,…,p_f_z`, then extras: the
//! left arm, the head, the joints, and each endpoint's orientation in both forms a task reads).
//! A session records the rest of what happened beside them, each on its own channel
//! ([`SessionEntry`]): the camera images as received, the operator's input, the commands sent,
//! the detections, the sub-task events and the latency of each stage of the operator's path
//! (`latency`). Every message's log time is the recorder's one clock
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
//!
//! Files: [`Recorder`] and its queue (`handle`), what it is handed (`entry`, the episode's
//! `label` among it) and its settings (`config`); on its thread the writer (`writer`) with the MCAP channels (`channels`) and
//! metadata records (`metadata`), the CSV's columns (`csv_schema`) and its resampling
//! (`resampler`); what it gives back (`recording`).

mod channels;
mod config;
mod csv_schema;
mod entry;
#[cfg(test)]
mod fixtures;
mod handle;
mod label;
mod latency;
mod link_tf;
mod metadata;
mod recording;
mod resampler;
mod writer;

pub use config::{RecordedFrame, RecorderConfig};
pub(crate) use csv_schema::{csv_header, csv_row, csv_values};
pub use entry::SessionEntry;
pub use handle::Recorder;
pub use label::EpisodeLabel;
pub(crate) use label::LABEL_METADATA;
pub(crate) use latency::{LATENCY_TOPIC, latency_from_json};
pub use latency::{LatencySample, LatencyStage};
pub(crate) use metadata::CSV_METADATA;
pub use recording::{Gap, RecordError, Recording};
pub(crate) use resampler::Resampler;
