//! The reduction: its axes and what it keeps, and its stored form in a model file.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::error::PcaError;
use crate::dataset::DatasetLayout;
use crate::gmm::Gmm;

/// Principal axes of the spatial columns, and how many of them the reduced space keeps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "StoredPca", into = "StoredPca")]
pub struct SpatialPca {
    /// Dimensions of the full space.
    pub(super) dimension: usize,
    /// The reduced columns of the full space, ascending.
    pub(super) columns: Vec<usize>,
    /// The other columns, ascending: they lead the reduced sample.
    pub(super) passed: Vec<usize>,
    /// The share of variance that was asked for.
    pub(super) explained_variance: f64,
    /// The data's mean over the reduced columns.
    pub(super) centre: DVector<f64>,
    /// Column j is the j-th principal axis (unit, over the reduced columns), by decreasing
    /// variance.
    pub(super) axes: DMatrix<f64>,
    /// The data's variance along each axis (m²).
    pub(super) variances: DVector<f64>,
    /// Axes kept.
    pub(super) kept: usize,
    /// Variance added along each discarded axis, as EM adds `reg_covar` along every fitted one.
    pub(super) residual_floor: f64,
}

/// A mixture fitted in a reduced space, and the reduction.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    /// The reduction.
    pub pca: SpatialPca,
    /// The mixture over [`SpatialPca::reduced_dimension`] dimensions.
    pub gmm: Gmm,
}

/// Relative tolerance on the orthonormality of stored axes: far above rounding, far below a
/// wrong basis.
const ORTHONORMAL_TOL: f64 = 1e-9;

impl SpatialPca {
    #[allow(clippy::too_many_arguments)] // Private: each part is checked by its caller.
    pub(super) fn assemble(
        dimension: usize,
        columns: Vec<usize>,
        explained_variance: f64,
        centre: DVector<f64>,
        axes: DMatrix<f64>,
        variances: DVector<f64>,
        kept: usize,
        residual_floor: f64,
    ) -> Self {
        let passed = (0..dimension).filter(|c| !columns.contains(c)).collect();
        Self {
            dimension,
            columns,
            passed,
            explained_variance,
            centre,
            axes,
            variances,
            kept,
            residual_floor,
        }
    }

    /// The columns a reduction of `layout` takes: every arm's frames', ascending.
    pub fn columns_of(layout: &DatasetLayout) -> Vec<usize> {
        let mut columns = layout.spatial_columns();
        columns.sort_unstable();
        columns
    }

    /// Dimensions of the full space.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// Dimensions of the reduced space: the columns passed through plus the kept axes.
    pub fn reduced_dimension(&self) -> usize {
        self.passed.len() + self.kept
    }

    /// The reduced columns of the full space.
    pub fn columns(&self) -> &[usize] {
        &self.columns
    }

    /// Axes kept.
    pub fn kept(&self) -> usize {
        self.kept
    }

    /// The share of variance that was asked for.
    pub fn explained_variance(&self) -> f64 {
        self.explained_variance
    }

    /// The share of the spatial variance the kept axes explain (1 when there is none).
    pub fn explained(&self) -> f64 {
        let total = self.variances.sum();
        if total > 0.0 {
            self.variances.rows(0, self.kept).sum() / total
        } else {
            1.0
        }
    }

    /// The data's variance along every axis, kept ones first (m²).
    pub fn variances(&self) -> &DVector<f64> {
        &self.variances
    }

    /// Where full-space column `column` sits in the reduced sample; `None` for a reduced column.
    pub fn reduced_index(&self, column: usize) -> Option<usize> {
        self.passed.iter().position(|&c| c == column)
    }

    /// Where reduced column `column` sits among [`Self::columns`]; `None` for one passed through.
    pub(crate) fn spatial_index(&self, column: usize) -> Option<usize> {
        self.columns.iter().position(|&c| c == column)
    }

    /// The kept axes' rows for the given spatial indices (`len x kept`), and the centre's.
    pub(crate) fn kept_axes(&self, spatial: &[usize]) -> (DMatrix<f64>, DVector<f64>) {
        let axes = self.axes.columns(0, self.kept).select_rows(spatial.iter());
        (axes, self.centre.select_rows(spatial.iter()))
    }
}

pub(super) fn check_columns(columns: &[usize], dimension: usize) -> Result<(), PcaError> {
    let ascending = columns.windows(2).all(|w| w[0] < w[1]);
    if columns.is_empty() || !ascending || columns.iter().any(|&c| c >= dimension) {
        return Err(PcaError::Columns {
            columns: columns.to_vec(),
            dimension,
        });
    }
    Ok(())
}

/// The reduction as a model file stores it: plain arrays.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredPca {
    /// The share of variance that was asked for.
    explained_variance: f64,
    dimension: usize,
    columns: Vec<usize>,
    centre: Vec<f64>,
    /// Each axis over the reduced columns, by decreasing variance.
    axes: Vec<Vec<f64>>,
    variances: Vec<f64>,
    kept: usize,
    residual_floor: f64,
}

impl From<SpatialPca> for StoredPca {
    fn from(pca: SpatialPca) -> Self {
        Self {
            explained_variance: pca.explained_variance,
            dimension: pca.dimension,
            columns: pca.columns,
            centre: pca.centre.iter().copied().collect(),
            axes: pca
                .axes
                .column_iter()
                .map(|a| a.iter().copied().collect())
                .collect(),
            variances: pca.variances.iter().copied().collect(),
            kept: pca.kept,
            residual_floor: pca.residual_floor,
        }
    }
}

impl TryFrom<StoredPca> for SpatialPca {
    type Error = PcaError;

    fn try_from(stored: StoredPca) -> Result<Self, PcaError> {
        let share = stored.explained_variance;
        if !(share > 0.0 && share <= 1.0) {
            return Err(PcaError::ExplainedVariance(share));
        }
        check_columns(&stored.columns, stored.dimension)?;
        let s = stored.columns.len();
        let shape = |what, found, expected| {
            if found == expected {
                Ok(())
            } else {
                Err(PcaError::Shape {
                    what,
                    found,
                    expected,
                })
            }
        };
        shape("centre", stored.centre.len(), s)?;
        shape("variances", stored.variances.len(), s)?;
        shape("axes", stored.axes.len(), s)?;
        for axis in &stored.axes {
            shape("an axis", axis.len(), s)?;
        }
        let numbers = stored
            .centre
            .iter()
            .chain(&stored.variances)
            .chain(stored.axes.iter().flatten());
        if numbers
            .chain([&stored.residual_floor])
            .any(|v| !v.is_finite())
        {
            return Err(PcaError::NonFinite("a stored reduction value"));
        }
        if stored.residual_floor < 0.0 {
            return Err(PcaError::Inconsistent("the residual floor is negative"));
        }
        let sorted = stored.variances.windows(2).all(|w| w[0] >= w[1]);
        if !sorted || stored.variances.iter().any(|v| *v < 0.0) {
            return Err(PcaError::Inconsistent(
                "variances are not non-negative and decreasing",
            ));
        }
        if stored.kept == 0 || stored.kept > s {
            return Err(PcaError::Inconsistent("kept axes out of range"));
        }
        let flat: Vec<f64> = stored.axes.into_iter().flatten().collect();
        let axes = DMatrix::from_column_slice(s, s, &flat);
        let gram = axes.tr_mul(&axes) - DMatrix::identity(s, s);
        if gram.amax() > ORTHONORMAL_TOL {
            return Err(PcaError::Inconsistent("the axes are not orthonormal"));
        }
        Ok(Self::assemble(
            stored.dimension,
            stored.columns,
            share,
            DVector::from_vec(stored.centre),
            axes,
            DVector::from_vec(stored.variances),
            stored.kept,
            stored.residual_floor,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pca::fixtures::{fit, rank_three};

    #[test]
    fn its_stored_form_round_trips_and_is_checked() {
        let (samples, _) = rank_three();
        let pca = fit(&samples, 0.999);
        let json = serde_json::to_string(&pca).unwrap();
        let back: SpatialPca = serde_json::from_str(&json).unwrap();
        assert_eq!(back, pca);
        let mut value: serde_json::Value = serde_json::from_str(&json).unwrap();
        value["axes"][0][0] = serde_json::json!(2.0);
        let error = serde_json::from_value::<SpatialPca>(value).unwrap_err();
        assert_eq!(error.to_string(), "the axes are not orthonormal");
        let mut value: serde_json::Value = serde_json::from_str(&json).unwrap();
        value["kept"] = serde_json::json!(10);
        let error = serde_json::from_value::<SpatialPca>(value).unwrap_err();
        assert_eq!(error.to_string(), "kept axes out of range");
        let mut value: serde_json::Value = serde_json::from_str(&json).unwrap();
        value["centre"] = serde_json::json!([0.0]);
        let error = serde_json::from_value::<SpatialPca>(value).unwrap_err();
        assert_eq!(error.to_string(), "centre has 1 entries, expected 9");
    }
}
