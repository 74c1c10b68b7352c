//! Fitting the principal axes of the spatial columns.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::error::PcaError;
use super::spatial::{SpatialPca, check_columns};

/// The default share of the spatial variance the kept axes explain.
pub const DEFAULT_EXPLAINED_VARIANCE: f64 = 0.999;

/// How much of the spatial variance the reduction keeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PcaSettings {
    /// Share of the spatial variance the kept axes explain, in (0, 1]; 1 keeps every axis.
    /// Default [`DEFAULT_EXPLAINED_VARIANCE`].
    pub explained_variance: f64,
}

impl Default for PcaSettings {
    fn default() -> Self {
        Self {
            explained_variance: DEFAULT_EXPLAINED_VARIANCE,
        }
    }
}

impl SpatialPca {
    /// Fits the principal axes of `columns` of `samples` (N x M) and keeps the fewest leading
    /// axes whose variances add up to `settings.explained_variance` of the total (all of them
    /// at 1). `residual_floor` is the variance added along each discarded axis when the
    /// reduction is mapped back (EM's `reg_covar`: what any fitted axis gets at least).
    pub fn fit(
        samples: &DMatrix<f64>,
        columns: &[usize],
        settings: &PcaSettings,
        residual_floor: f64,
    ) -> Result<Self, PcaError> {
        let share = settings.explained_variance;
        if !(share > 0.0 && share <= 1.0) {
            return Err(PcaError::ExplainedVariance(share));
        }
        check_columns(columns, samples.ncols())?;
        if !(residual_floor >= 0.0 && residual_floor.is_finite()) {
            return Err(PcaError::NonFinite("the residual floor"));
        }
        let n = samples.nrows();
        if n < 2 {
            return Err(PcaError::TooFewSamples(n));
        }
        let mut spatial = samples.select_columns(columns);
        if spatial.iter().any(|v| !v.is_finite()) {
            return Err(PcaError::NonFinite("a spatial sample"));
        }
        let centre = spatial.row_mean().transpose();
        for (mut col, c) in spatial.column_iter_mut().zip(centre.iter()) {
            col.add_scalar_mut(-c);
        }
        // The maximum-likelihood covariance (divided by N), as EM estimates its own.
        let covariance = spatial.tr_mul(&spatial) / n as f64;
        let eigen =
            SymmetricEigen::try_new(covariance, f64::EPSILON, 0).ok_or(PcaError::NoConvergence)?;
        let s = columns.len();
        let mut order: Vec<usize> = (0..s).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
        // Rounding leaves a null direction a tiny negative variance.
        let variances =
            DVector::from_iterator(s, order.iter().map(|&j| eigen.eigenvalues[j].max(0.0)));
        let mut axes = DMatrix::zeros(s, s);
        for (to, &from) in order.iter().enumerate() {
            let mut axis = eigen.eigenvectors.column(from).into_owned();
            // A fixed sign, so the same data gives the same scores on every machine.
            if axis
                .iter()
                .fold(0.0_f64, |m, v| if v.abs() > m.abs() { *v } else { m })
                < 0.0
            {
                axis.neg_mut();
            }
            axes.set_column(to, &axis);
        }
        let kept = if share >= 1.0 {
            s
        } else {
            let target = share * variances.sum();
            let mut explained = 0.0;
            variances
                .iter()
                .position(|v| {
                    explained += v;
                    explained >= target
                })
                .map_or(s, |j| j + 1)
        };
        Ok(Self::assemble(
            samples.ncols(),
            columns.to_vec(),
            share,
            centre,
            axes,
            variances,
            kept,
            residual_floor,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pca::fixtures::{SPATIAL, fit, rank_three};

    #[test]
    fn the_kept_count_follows_the_threshold_on_data_of_known_rank() {
        let (samples, rotation) = rank_three();
        let total = 111.0;
        // 100/111 = 0.9009, 110/111 = 0.9910, all three = 1 (up to rounding).
        for (share, kept) in [
            (0.5, 1),
            (0.9, 1),
            (0.901, 2),
            (0.99, 2),
            (0.992, 3),
            (0.999, 3),
            (1.0 - 1e-9, 3),
            (1.0, 9),
        ] {
            let pca = fit(&samples, share);
            assert_eq!(pca.kept(), kept, "share {share}");
            assert_eq!(pca.reduced_dimension(), 2 + kept);
        }
        let pca = fit(&samples, 0.999);
        let v = pca.variances();
        for (got, want) in v.iter().zip([100.0, 10.0, 1.0]) {
            assert!((got - want).abs() < 1e-9 * total, "{got} vs {want}");
        }
        assert!(v.rows(3, 6).amax() < 1e-9 * total);
        assert!((pca.explained() - 1.0).abs() < 1e-12);
        // The first axis is the rotation's first column, up to sign.
        let first = pca.axes.column(0);
        assert!((first.dot(&rotation.column(0)).abs() - 1.0).abs() < 1e-9);
        assert!((pca.centre[4] - 0.4).abs() < 1e-12);
    }

    #[test]
    fn bad_settings_and_data_are_errors() {
        let (samples, _) = rank_three();
        for share in [0.0, -0.5, 1.5, f64::NAN] {
            let settings = PcaSettings {
                explained_variance: share,
            };
            assert!(matches!(
                SpatialPca::fit(&samples, &SPATIAL, &settings, 0.0),
                Err(PcaError::ExplainedVariance(_))
            ));
        }
        let settings = PcaSettings::default();
        for columns in [&[][..], &[2, 1], &[1, 1], &[1, 11]] {
            assert!(matches!(
                SpatialPca::fit(&samples, columns, &settings, 0.0),
                Err(PcaError::Columns { .. })
            ));
        }
        let mut broken = samples.clone();
        broken[(5, 3)] = f64::NAN;
        assert_eq!(
            SpatialPca::fit(&broken, &SPATIAL, &settings, 0.0),
            Err(PcaError::NonFinite("a spatial sample"))
        );
        assert_eq!(
            SpatialPca::fit(&samples.rows(0, 1).into_owned(), &SPATIAL, &settings, 0.0),
            Err(PcaError::TooFewSamples(1))
        );
        let pca = fit(&samples, 0.999);
        assert_eq!(
            pca.reduce(&DMatrix::zeros(3, 10)),
            Err(PcaError::Dimension {
                found: 10,
                expected: 11
            })
        );
    }
}
