//! The model file's JSON object, field by field: plain arrays and names.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::error::Unplaced;
use super::trained::{KSelection, Provenance};
use crate::dataset::DatasetLayout;
use crate::gmm::Gmm;
use crate::gripper::GripperEvent;
use crate::pca::SpatialPca;
use crate::task::{ArmName, Task};

/// The `format` field of every model file.
pub const MODEL_FORMAT: &str = "embody-lbd-model";
/// The version this build writes and reads.
pub const MODEL_VERSION: u32 = 1;

/// The mixture as it is stored: plain arrays.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StoredGmm {
    weights: Vec<f64>,
    means: Vec<Vec<f64>>,
    /// Row-major M x M matrices.
    covariances: Vec<Vec<Vec<f64>>>,
}

/// The default task's two events, as files stored them before tasks existed.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct GraspAndRelease {
    pub(super) grasp: GripperEvent,
    pub(super) release: GripperEvent,
}

/// The file's JSON object.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StoredModel {
    pub(super) format: String,
    pub(super) version: u32,
    /// Absent for the default task.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) task: Option<Task>,
    pub(super) dimensions: Vec<String>,
    pub(super) layout: DatasetLayout,
    pub(super) aligned_length: usize,
    pub(super) sample_period_s: f64,
    pub(super) selection: KSelection,
    /// The default task's events.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) gripper: Option<GraspAndRelease>,
    /// Any other task's events.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) gripper_events: Vec<GripperEvent>,
    /// A task of two arms: which arm's event came when.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) event_order: Vec<ArmName>,
    /// The mixture as fitted: over the reduced space when `reduction` is present.
    pub(super) gmm: StoredGmm,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) reduction: Option<SpatialPca>,
    pub(super) provenance: Provenance,
}

impl StoredGmm {
    /// The mixture as plain arrays.
    pub(super) fn of(gmm: &Gmm) -> Self {
        Self {
            weights: gmm.weights().iter().copied().collect(),
            means: gmm
                .means()
                .iter()
                .map(|m| m.iter().copied().collect())
                .collect(),
            covariances: gmm
                .covariances()
                .iter()
                .map(|c| c.row_iter().map(|r| r.iter().copied().collect()).collect())
                .collect(),
        }
    }

    /// The mixture of `dimension` dimensions the arrays hold, once they are one.
    pub(super) fn into_gmm(self, dimension: usize) -> Result<Gmm, Unplaced> {
        let Self {
            weights,
            means,
            covariances,
        } = self;
        let k = weights.len();
        if means.len() != k || covariances.len() != k {
            return Err(Unplaced::NotAModel(format!(
                "{k} weights, {} means, {} covariances",
                means.len(),
                covariances.len()
            )));
        }
        let mut mean_vectors = Vec::with_capacity(k);
        let mut covariance_matrices = Vec::with_capacity(k);
        for (c, (mean, cov)) in means.into_iter().zip(covariances).enumerate() {
            if mean.len() != dimension
                || cov.len() != dimension
                || cov.iter().any(|r| r.len() != dimension)
            {
                return Err(Unplaced::NotAModel(format!(
                    "component {c} is not of dimension {dimension}"
                )));
            }
            mean_vectors.push(DVector::from_vec(mean));
            let flat: Vec<f64> = cov.into_iter().flatten().collect();
            covariance_matrices.push(DMatrix::from_row_slice(dimension, dimension, &flat));
        }
        Gmm::from_parts(
            DVector::from_vec(weights),
            mean_vectors,
            covariance_matrices,
        )
        .map_err(Unplaced::Mixture)
    }
}
