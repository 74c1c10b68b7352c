//! Gaussian Mixture Regression: the distribution of some coordinates of a mixture given the
//! others (typically the hand and frame positions given time).

mod error;
mod prediction;
mod regression;

pub use error::GmrError;
pub use prediction::{BatchPrediction, Prediction};
pub use regression::{Gmr, GmrCovariance};
