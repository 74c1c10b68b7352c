//! What alignment did that was not asked for, and why it could not align.

use std::fmt;

use crate::demonstration::DemonstrationError;

/// Something [`align`](super::align) did that was not asked for.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum AlignmentWarning {
    /// A pair too large for a full DTW search ([`DTW_MAX_PATH_CELLS`](super::DTW_MAX_PATH_CELLS)) was aligned within a band.
    AutomaticBand {
        /// The demonstration.
        name: String,
        /// Its samples.
        samples: usize,
        /// The reference's samples.
        reference_samples: usize,
        /// The band it was aligned in, as a fraction of the longer of the two.
        band: f64,
    },
}

impl fmt::Display for AlignmentWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::AutomaticBand {
                name,
                samples,
                reference_samples,
                band,
            } => write!(
                f,
                "demonstration `{name}` ({samples} samples) against the reference \
                 ({reference_samples} samples) is too long for a full DTW search: aligned within \
                 a band of {band:.4}"
            ),
        }
    }
}

/// Why a set of demonstrations could not be aligned.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AlignmentError {
    /// No demonstrations were given.
    #[error("no demonstrations to align")]
    Empty,
    /// The chosen reference does not exist.
    #[error("reference {reference} out of range for {count} demonstrations")]
    NoSuchReference {
        /// The requested index.
        reference: usize,
        /// How many demonstrations there are.
        count: usize,
    },
    /// The demonstrations are not all of as many arms.
    #[error("demonstration `{name}` has {arms} arm(s), the first has {first}")]
    MixedArms {
        /// The demonstration.
        name: String,
        /// Its arms.
        arms: usize,
        /// The first demonstration's.
        first: usize,
    },
    /// Event alignment needs a gripper event in every demonstration.
    #[error("demonstration `{0}` has no gripper events (each arm starts open, then closes)")]
    NoGripperEvents(String),
    /// A demonstration's gripper events are not the reference's, in its order.
    #[error(
        "demonstration `{name}` has the gripper events {found}, the reference {expected}: \
         alignment by events pairs them in order"
    )]
    EventsDiffer {
        /// The demonstration.
        name: String,
        /// Its events.
        found: String,
        /// The reference's.
        expected: String,
    },
    /// DTW in the band asked for would keep more than [`DTW_MAX_PATH_CELLS`](super::DTW_MAX_PATH_CELLS) steps.
    #[error(
        "demonstration `{name}` ({samples} samples) against the reference ({reference_samples} \
         samples) in a band of {band} needs {cells} cells of DTW path, more than the {limit} \
         allowed: give a narrower band"
    )]
    BandTooWide {
        /// The demonstration.
        name: String,
        /// Its samples.
        samples: usize,
        /// The reference's samples.
        reference_samples: usize,
        /// The band asked for.
        band: f64,
        /// Cells it needs.
        cells: usize,
        /// Cells allowed.
        limit: usize,
    },
    /// DTW would keep more than [`DTW_MAX_PATH_CELLS`](super::DTW_MAX_PATH_CELLS) steps even in the narrowest band.
    #[error(
        "demonstration `{name}` ({samples} samples) is too long to align by DTW against a \
         reference of {reference_samples} samples: even the narrowest band needs more than {limit} \
         cells; align by gripper events, or record shorter demonstrations"
    )]
    TooLongForDtw {
        /// The demonstration.
        name: String,
        /// Its samples.
        samples: usize,
        /// The reference's samples.
        reference_samples: usize,
        /// Cells allowed.
        limit: usize,
    },
    /// An aligned demonstration broke a rule (cannot happen for valid input; reported, not hidden).
    #[error("aligned demonstration `{name}`: {source}")]
    Invalid {
        /// The demonstration.
        name: String,
        /// The rule.
        source: DemonstrationError,
    },
}
