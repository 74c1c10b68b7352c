//! Why a reproduction step could not be made.

use nalgebra::Point3;

use crate::controller::ControllerError;
use crate::gmr::GmrError;

/// Why a reproduction could not start or step.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum ReproductionError {
    /// The model's mixture does not support the regressions.
    #[error("regression: {0}")]
    Regression(#[from] GmrError),
    /// The controller could not fuse the frames.
    #[error("controller: {0}")]
    Controller(#[from] ControllerError),
    /// The number of frame origins does not match the task's frames (or, for a
    /// [`TaskRegression`](super::TaskRegression), the layout's frames after the hand path).
    #[error("{found} frame origins given, the task has {expected} frames")]
    Origins {
        /// Origins given.
        found: usize,
        /// Origins expected.
        expected: usize,
    },
    /// The number of arms' states given does not match the task's arms.
    #[error("{found} arms' states given, the task has {expected} arms")]
    Arms {
        /// States given.
        found: usize,
        /// Arms of the task.
        expected: usize,
    },
    /// A position or setting is NaN or infinite, or a rate is not positive.
    #[error("{what} is not a finite, valid value")]
    NotFinite {
        /// Which value.
        what: &'static str,
    },
}

pub(super) fn check_point(p: &Point3<f64>, what: &'static str) -> Result<(), ReproductionError> {
    if p.coords.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ReproductionError::NotFinite { what })
    }
}
