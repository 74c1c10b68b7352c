//! What every demonstration is held to: its column names, its fewest samples, its value limit,
//! and the error that names the rule a demonstration broke.

use crate::orientation::UNIT_TOLERANCE;

/// Name of the time column (seconds), always the first column of a demonstration file.
pub const TIME_COLUMN: &str = "time";

/// Columns every demonstration of the default task ([`crate::Task::grab_and_place`]) has, after `time`,
/// in file order.
///
/// The hand position (metres, Baxter's base frame), the gripper (0 open, 1 closed), the object's
/// initial position `p_o` and the box position `p_f`; the last two are constant within a demo.
pub const REQUIRED_COLUMNS: [&str; 10] = [
    "right_x",
    "right_y",
    "right_z",
    "right_grip",
    "p_o_x",
    "p_o_y",
    "p_o_z",
    "p_f_x",
    "p_f_y",
    "p_f_z",
];

/// The fewest samples a demonstration has: one open, one closed, one open again, the least that
/// shows a grasp and a release (and a reference shorter than that leaves nothing to learn).
pub const MIN_SAMPLES: usize = 3;

/// Largest magnitude of a hand, gripper or frame value. A thousand kilometres is no arm's reach,
/// and within it the alignment's standardised features (at most 1e6 / 1e-12) and their squared
/// distances summed along any path stay finite, where a value of 1e200 would overflow them.
pub const VALUE_LIMIT: f64 = 1e6;

/// Largest magnitude of a time stamp, seconds: a Unix time stamp (1.7e9 s) is a time, and a
/// stamp of 1e300 is not one (its steps would overflow a model's sample period).
pub const TIME_LIMIT: f64 = 1e10;

/// The longest step between two samples, in typical steps (the recording's period, the
/// median step): a recorder leaves no rows inside a pause of the robot (a gap), so longer steps
/// are allowed, up to 10 s at 100 Hz; a time stamp far beyond the others is not a pause.
pub const MAX_GAP_STEPS: f64 = 1000.0;

/// The shortest step between two samples, as a fraction of the typical step: a recorder's rows
/// are on its rate's grid (a gap resumes on it), so a step much shorter than the period is a
/// stamp out of place.
pub const MIN_STEP_FRACTION: f64 = 0.5;

/// What is wrong with a demonstration's content, with the sample and column it was found at.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum DemonstrationError {
    /// A required column is absent.
    #[error("missing column `{0}`")]
    MissingColumn(String),
    /// A column name appears twice.
    #[error("column `{0}` appears twice")]
    DuplicateColumn(String),
    /// The demonstration has fewer than [`MIN_SAMPLES`] samples.
    #[error(
        "{samples} samples: a demonstration has at least {MIN_SAMPLES} (open, closed, open again)"
    )]
    TooShort {
        /// Samples it has.
        samples: usize,
    },
    /// A hand, gripper or frame value is beyond [`VALUE_LIMIT`].
    #[error(
        "sample {sample}, column `{column}`: {value:e} is beyond the limit of {VALUE_LIMIT:e} for a \
         position (m), orientation or gripper value"
    )]
    OutOfRange {
        /// Sample index (0-based).
        sample: usize,
        /// Column name.
        column: String,
        /// The offending value.
        value: f64,
    },
    /// A value is NaN or infinite.
    #[error("sample {sample}, column `{column}`: value {value} is not finite")]
    NotFinite {
        /// Sample index (0-based).
        sample: usize,
        /// Column name.
        column: String,
        /// The offending value.
        value: f64,
    },
    /// An orientation quaternion is not of unit length.
    #[error(
        "sample {sample}, column `{column}`: the quaternion's norm is {norm}, not 1 (within \
         {UNIT_TOLERANCE})"
    )]
    NotUnit {
        /// Sample index (0-based).
        sample: usize,
        /// The quaternion's first column.
        column: String,
        /// Its norm.
        norm: f64,
    },
    /// Time does not strictly increase.
    #[error("sample {sample}: time {time} s does not come after {previous} s")]
    NonMonotonicTime {
        /// Sample index (0-based).
        sample: usize,
        /// The previous time.
        previous: f64,
        /// This sample's time.
        time: f64,
    },
    /// A time stamp is beyond [`TIME_LIMIT`].
    #[error("sample {sample}: time {time:e} s is beyond the limit of {TIME_LIMIT:e} s")]
    TimeOutOfRange {
        /// Sample index (0-based).
        sample: usize,
        /// The offending time.
        time: f64,
    },
    /// The step from the previous sample is far from the recording's period.
    #[error(
        "sample {sample}: time {time} s is {step} s after the sample before, where samples are          {typical} s apart: a step is at least {MIN_STEP_FRACTION} of that, and a gap at most          {MAX_GAP_STEPS} of them"
    )]
    TimeStep {
        /// Sample index (0-based).
        sample: usize,
        /// This sample's time.
        time: f64,
        /// The step from the previous sample, seconds.
        step: f64,
        /// The median step, seconds.
        typical: f64,
    },
    /// A task frame position changes within the demonstration.
    #[error(
        "sample {sample}, column `{column}`: {value} differs from the first sample's {first} (a frame is constant within a demo)"
    )]
    FrameNotConstant {
        /// Sample index (0-based).
        sample: usize,
        /// Column name.
        column: String,
        /// The first sample's value.
        first: f64,
        /// This sample's value.
        value: f64,
    },
    /// The values' shape does not match the columns and times.
    #[error("{rows} x {cols} values for {samples} samples of {columns} columns")]
    Shape {
        /// Rows of the value matrix.
        rows: usize,
        /// Columns of the value matrix.
        cols: usize,
        /// Number of time stamps.
        samples: usize,
        /// Number of column names.
        columns: usize,
    },
}

impl DemonstrationError {
    /// The sample and column an error was found at, when it has one.
    pub(crate) fn place(&self) -> Option<(usize, &str)> {
        match self {
            Self::NotFinite { sample, column, .. }
            | Self::NotUnit { sample, column, .. }
            | Self::FrameNotConstant { sample, column, .. }
            | Self::OutOfRange { sample, column, .. } => Some((*sample, column)),
            Self::NonMonotonicTime { sample, .. }
            | Self::TimeOutOfRange { sample, .. }
            | Self::TimeStep { sample, .. } => Some((*sample, TIME_COLUMN)),
            _ => None,
        }
    }
}
