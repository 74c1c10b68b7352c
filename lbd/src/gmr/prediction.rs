//! The buffers a query writes its result into, reused from query to query.

use nalgebra::{DMatrix, DVector};

/// Reusable buffers for one query's result and intermediates; make one with
/// [`Gmr::prediction`](super::Gmr::prediction).
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    pub(super) mean: DVector<f64>,
    pub(super) covariance: DMatrix<f64>,
    pub(super) responsibilities: DVector<f64>,
    /// Per component `μ_k(x)` (`d_o x K`).
    pub(super) component_means: DMatrix<f64>,
    /// `x - μ_i,k`, then its product with `U_k`.
    pub(super) centred: DVector<f64>,
    pub(super) projected: DVector<f64>,
    /// Weights for the covariance sum (`h` or `h²`).
    pub(super) covariance_weights: DVector<f64>,
}

impl Prediction {
    /// `E[y | x]` of the last query (length `d_o`, in the order of the output indices).
    pub fn mean(&self) -> &DVector<f64> {
        &self.mean
    }

    /// Covariance of the last query (`d_o x d_o`); not updated by [`Gmr::predict_mean`](super::Gmr::predict_mean).
    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.covariance
    }

    /// Responsibilities `h_k(x)` of the last query (length K, summing to 1).
    pub fn responsibilities(&self) -> &DVector<f64> {
        &self.responsibilities
    }
}

/// Results of [`Gmr::predict_batch`](super::Gmr::predict_batch); make one with [`Gmr::batch_prediction`](super::Gmr::batch_prediction).
#[derive(Debug, Clone, PartialEq)]
pub struct BatchPrediction {
    /// One row per query, `N x d_o`.
    pub means: DMatrix<f64>,
    /// One covariance per query.
    pub covariances: Vec<DMatrix<f64>>,
    pub(super) scratch: Prediction,
    pub(super) input: Vec<f64>,
}
