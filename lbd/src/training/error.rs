//! Why training failed.

use crate::align::AlignmentError;
use crate::gmm::GmmError;
use crate::pca::PcaError;
use crate::policy::ReproductionError;

/// Why training failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrainingError {
    /// The demonstrations could not be aligned.
    #[error(transparent)]
    Alignment(#[from] AlignmentError),
    /// EM failed.
    #[error("fitting the mixture: {0}")]
    Mixture(#[from] GmmError),
    /// Cross-validation could not reproduce a held-out demonstration.
    #[error("held-out reproduction: {0}")]
    Reproduction(#[from] ReproductionError),
    /// No demonstrations were given.
    #[error("no demonstrations to train on")]
    NoDemonstrations,
    /// K is out of range.
    #[error("K must be at least 1 (got {0})")]
    BadK(usize),
    /// A demonstration lacks some of the task's gripper events.
    #[error(
        "demonstration `{demonstration}` shows {found} of the task's {expected} gripper events \
         (starting open, the gripper closes, opens, … in turn)"
    )]
    MissingGripperEvents {
        /// The demonstration.
        demonstration: String,
        /// Events it shows.
        found: usize,
        /// Events the task has.
        expected: usize,
    },
    /// A demonstration was not read for the task trained.
    #[error(
        "demonstration `{demonstration}` is not one of the task `{task}` (read it for that task)"
    )]
    NotOfTask {
        /// The demonstration.
        demonstration: String,
        /// The task.
        task: String,
    },
    /// The gripper tolerance is not a positive length.
    #[error("gripper tolerance {0} m is not a positive length")]
    BadGripperTolerance(f64),
    /// The spatial columns could not be reduced.
    #[error("reducing the spatial columns: {0}")]
    Reduction(#[from] PcaError),
    /// Cross-validation needs at least two demonstrations.
    #[error("cross-validation needs at least two demonstrations, got {0}")]
    TooFewForValidation(usize),
    /// Cross-validation needs at least two folds.
    #[error("cross-validation needs at least two folds, got {0}")]
    BadFolds(usize),
}
