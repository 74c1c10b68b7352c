//! Gaussian Mixture Regression in a reduced space, mapped back: the regression runs on the
//! mixture of the reduced space (time to the kept scores), and its prediction returns to the
//! requested spatial columns, the mean through the kept axes and the covariance as
//! `B Σ Bᵀ` plus the variance the discarded axes leave ([`SpatialPca::residual_covariance`]).
//!
//! With time as the only input this is the regression of the lifted mixture
//! ([`SpatialPca::lift`]) exactly: the residual is independent of time, so conditioning passes it
//! through. Here the per-query work is over the kept axes only.

use nalgebra::{DMatrix, DVector};

use crate::gmr::{Gmr, GmrCovariance, GmrError, Prediction};
use crate::pca::Reduction;

/// A regression of spatial `outputs` on non-reduced `inputs` (full-space indices) through a
/// mixture fitted in a reduced space.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedGmr {
    gmr: Gmr,
    /// The kept axes' rows for the outputs, `d_o x r`.
    axes: DMatrix<f64>,
    /// Its transpose, kept so a query allocates none.
    axes_transposed: DMatrix<f64>,
    /// The data's mean at the outputs.
    centre: DVector<f64>,
    /// The discarded axes' variance at the outputs, `d_o x d_o`.
    residual: DMatrix<f64>,
}

/// Reusable buffers for one query of a [`ReducedGmr`]; make one with [`ReducedGmr::prediction`].
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedPrediction {
    reduced: Prediction,
    mean: DVector<f64>,
    covariance: DMatrix<f64>,
    /// `B Σ`, `d_o x r`.
    spread: DMatrix<f64>,
}

impl ReducedPrediction {
    /// `E[y | x]` of the last query, in the order of the output indices.
    pub fn mean(&self) -> &DVector<f64> {
        &self.mean
    }

    /// Covariance of the last query, residual included.
    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.covariance
    }

    /// The prediction in the reduced space (the kept scores).
    pub fn reduced(&self) -> &Prediction {
        &self.reduced
    }
}

impl ReducedGmr {
    /// Prepares the regression of the full-space columns `outputs` (all reduced ones) on
    /// `inputs` (none reduced).
    pub fn new(
        reduction: &Reduction,
        inputs: &[usize],
        outputs: &[usize],
        covariance: GmrCovariance,
    ) -> Result<Self, GmrError> {
        let pca = &reduction.pca;
        let reduced_inputs = inputs
            .iter()
            .map(|&c| {
                if c >= pca.dimension() {
                    return Err(GmrError::IndexOutOfRange {
                        index: c,
                        dim: pca.dimension(),
                    });
                }
                pca.reduced_index(c)
                    .ok_or(GmrError::ReducedInput { index: c })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let spatial = outputs
            .iter()
            .map(|&c| {
                pca.spatial_index(c)
                    .ok_or(GmrError::UnreducedOutput { index: c })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let scores: Vec<usize> =
            (pca.reduced_dimension() - pca.kept()..pca.reduced_dimension()).collect();
        let gmr = Gmr::new(&reduction.gmm, &reduced_inputs, &scores, covariance)?;
        let (axes, centre) = pca.kept_axes(&spatial);
        let residual = pca
            .residual_covariance()
            .select_rows(spatial.iter())
            .select_columns(spatial.iter());
        Ok(Self {
            gmr,
            axes_transposed: axes.transpose(),
            axes,
            centre,
            residual,
        })
    }

    /// Buffers for [`Self::predict`]; allocate once, reuse for every query.
    pub fn prediction(&self) -> ReducedPrediction {
        let (d_o, r) = self.axes.shape();
        ReducedPrediction {
            reduced: self.gmr.prediction(),
            mean: DVector::zeros(d_o),
            covariance: DMatrix::zeros(d_o, d_o),
            spread: DMatrix::zeros(d_o, r),
        }
    }

    /// Mean and covariance of the outputs given `input` (in the order of the input indices),
    /// into `out`. Allocates nothing.
    pub fn predict(&self, input: &[f64], out: &mut ReducedPrediction) -> Result<(), GmrError> {
        let ReducedPrediction {
            reduced,
            mean,
            covariance,
            spread,
        } = out;
        if mean.len() != self.centre.len() {
            return Err(GmrError::Dimension {
                what: "prediction buffer (make it with ReducedGmr::prediction)",
                found: mean.len(),
                expected: self.centre.len(),
            });
        }
        self.gmr.predict(input, reduced)?;
        mean.copy_from(&self.centre);
        mean.gemv(1.0, &self.axes, reduced.mean(), 1.0);
        // Column by column: `gemm` on matrices this small costs more in its packing than in
        // the products (measured by the reduction bench).
        for (mut to, from) in spread
            .column_iter_mut()
            .zip(reduced.covariance().column_iter())
        {
            to.gemv(1.0, &self.axes, &from, 0.0);
        }
        covariance.copy_from(&self.residual);
        for (mut to, axis) in covariance
            .column_iter_mut()
            .zip(self.axes_transposed.column_iter())
        {
            to.gemv(1.0, spread, &axis, 1.0);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gmm::Gmm;
    use crate::pca::{PcaSettings, SpatialPca};
    use nalgebra::dvector;
    use rand::{Rng as _, SeedableRng as _};

    /// `[t, x(4), g]` samples with one spatial direction nearly flat, a reduction keeping three
    /// axes, and a two-component mixture over its reduced space.
    fn reduction() -> Reduction {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let samples = DMatrix::from_fn(300, 6, |i, j| match j {
            0 => i as f64,
            5 => f64::from(u8::from(i > 150)),
            4 => 1e-3 * (rng.random::<f64>() - 0.5),
            1 => (i as f64 * 0.02).sin(),
            2 => (i as f64 * 0.031).cos(),
            _ => rng.random::<f64>(),
        });
        let settings = PcaSettings {
            explained_variance: 0.999,
        };
        let pca = SpatialPca::fit(&samples, &[1, 2, 3, 4], &settings, 1e-6).unwrap();
        assert_eq!(pca.kept(), 3);
        let m = pca.reduced_dimension();
        let spd = |rng: &mut rand_chacha::ChaCha8Rng| {
            let a = DMatrix::<f64>::from_fn(m, m, |_, _| rng.random::<f64>() - 0.5);
            &a * a.transpose() + DMatrix::identity(m, m) * 0.1
        };
        let mut means = vec![DVector::zeros(m), DVector::from_element(m, 0.5)];
        means[0][0] = 50.0;
        means[1][0] = 200.0;
        let covariances = vec![spd(&mut rng) * 100.0, spd(&mut rng) * 100.0];
        let gmm = Gmm::from_parts(dvector![0.4, 0.6], means, covariances).unwrap();
        Reduction { pca, gmm }
    }

    #[test]
    fn it_is_the_regression_of_the_lifted_mixture() {
        let reduction = reduction();
        let lifted = reduction.pca.lift(&reduction.gmm).unwrap();
        let outputs = [3, 1, 4];
        for formula in [
            GmrCovariance::TotalCovariance,
            GmrCovariance::ThesisSquaredWeights,
        ] {
            let reduced = ReducedGmr::new(&reduction, &[0], &outputs, formula).unwrap();
            let full = Gmr::new(&lifted, &[0], &outputs, formula).unwrap();
            let (mut a, mut b) = (reduced.prediction(), full.prediction());
            for t in [0.0, 40.0, 120.0, 180.0, 299.0] {
                reduced.predict(&[t], &mut a).unwrap();
                full.predict(&[t], &mut b).unwrap();
                assert!((a.mean() - b.mean()).amax() < 1e-9, "t={t}");
                assert!((a.covariance() - b.covariance()).amax() < 1e-9, "t={t}");
                assert_eq!(a.reduced().responsibilities().len(), 2);
            }
        }
    }

    #[test]
    fn inputs_must_pass_through_and_outputs_be_reduced() {
        let reduction = reduction();
        let t = GmrCovariance::TotalCovariance;
        assert_eq!(
            ReducedGmr::new(&reduction, &[1], &[2], t),
            Err(GmrError::ReducedInput { index: 1 })
        );
        assert_eq!(
            ReducedGmr::new(&reduction, &[0], &[5], t),
            Err(GmrError::UnreducedOutput { index: 5 })
        );
        assert_eq!(
            ReducedGmr::new(&reduction, &[9], &[1], t),
            Err(GmrError::IndexOutOfRange { index: 9, dim: 6 })
        );
        let gmr = ReducedGmr::new(&reduction, &[0], &[1, 2], t).unwrap();
        let mut out = gmr.prediction();
        assert!(matches!(
            gmr.predict(&[f64::NAN], &mut out),
            Err(GmrError::NonFiniteInput { index: 0, .. })
        ));
        let other = ReducedGmr::new(&reduction, &[0], &[1], t).unwrap();
        let mut small = other.prediction();
        assert!(matches!(
            gmr.predict(&[0.0], &mut small),
            Err(GmrError::Dimension { .. })
        ));
    }
}
