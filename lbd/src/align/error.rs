//! Why demonstrations could not be aligned.

use crate::demonstration::DemonstrationError;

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
    /// An aligned demonstration broke a rule (cannot happen for valid input; reported, not hidden).
    #[error("aligned demonstration `{name}`: {source}")]
    Invalid {
        /// The demonstration.
        name: String,
        /// The rule.
        source: DemonstrationError,
    },
}
