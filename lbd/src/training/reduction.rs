//! The reduced space the full fit and each leave-one-out fold fit their mixtures in.

use nalgebra::DMatrix;

use crate::dataset::DatasetLayout;
use crate::em::EmSettings;
use crate::pca::{PcaError, PcaSettings, SpatialPca};

/// The PCA of the dataset's frame columns, its discarded axes floored at EM's `reg_covar`.
pub(super) fn fit_reduction(
    samples: &DMatrix<f64>,
    layout: &DatasetLayout,
    settings: &PcaSettings,
    em: &EmSettings,
) -> Result<SpatialPca, PcaError> {
    let columns = SpatialPca::columns_of(layout);
    SpatialPca::fit(samples, &columns, settings, em.reg_covar)
}
