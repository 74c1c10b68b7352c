//! Gaussian Mixture Regression: the distribution of some coordinates of a [`Gmm`] given the
//! others (typically the hand and frame positions given time).
//!
//! Everything that depends only on the model is computed once in [`Gmr::new`]: per component the
//! input block's Cholesky factor, the regression matrix `A_k = Σ_oi Σ_ii⁻¹` and the conditional
//! covariance `Σ_k|i = Σ_oo - A_k Σ_io`. A query then costs a few small products and allocates
//! nothing: results go into a reusable [`Prediction`].

use nalgebra::{DMatrix, DVector};

use super::error::GmrError;
use super::prediction::{BatchPrediction, Prediction};
use crate::em::exp_or_zero;
use crate::gmm::{Gmm, precision_cholesky_of};

/// How the output covariance is formed from the components' conditional covariances.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum GmrCovariance {
    /// The covariance of the conditional mixture, by the law of total covariance:
    /// `Σ h_k (Σ_k|i + μ_k μ_kᵀ) - μ μᵀ`. It includes the spread between the components' means.
    #[default]
    TotalCovariance,
    /// The thesis's formula `Σ h_k² Σ_k|i` (as in Calinon's early GMR papers). Not the
    /// conditional's covariance: it ignores the spread of the means and shrinks where components
    /// overlap (with two equal components at `h = ½` it halves the variance).
    ThesisSquaredWeights,
}

/// A regression of `outputs` on `inputs` through a fixed mixture.
#[derive(Debug, Clone, PartialEq)]
pub struct Gmr {
    inputs: Vec<usize>,
    outputs: Vec<usize>,
    covariance: GmrCovariance,
    /// Input means, `d_i x K`.
    input_means: DMatrix<f64>,
    /// Output means, `d_o x K`.
    output_means: DMatrix<f64>,
    /// Per component `U_k` with `Σ_ii⁻¹ = U Uᵀ`, `d_i x d_i`.
    input_precision_cholesky: Vec<DMatrix<f64>>,
    /// Per component `ln w_k + ln det U_k` (the `2π` term cancels in the responsibilities).
    log_norms: Vec<f64>,
    /// Per component `A_k = Σ_oi Σ_ii⁻¹`, `d_o x d_i`.
    regression: Vec<DMatrix<f64>>,
    /// Column k is `Σ_k|i` flattened (column-major), `d_o² x K`, so `Σ c_k Σ_k|i` is one
    /// matrix-vector product.
    conditional_covariances: DMatrix<f64>,
}

impl Gmr {
    /// Prepares the regression of the coordinates `outputs` on `inputs` (indices into the
    /// model's dimensions, disjoint).
    pub fn new(
        gmm: &Gmm,
        inputs: &[usize],
        outputs: &[usize],
        covariance: GmrCovariance,
    ) -> Result<Self, GmrError> {
        check_indices(gmm.dim(), inputs, outputs)?;
        let k = gmm.n_components();
        let (di, d_o) = (inputs.len(), outputs.len());
        let mut input_means = DMatrix::zeros(di, k);
        let mut output_means = DMatrix::zeros(d_o, k);
        let mut input_precision_cholesky = Vec::with_capacity(k);
        let mut log_norms = Vec::with_capacity(k);
        let mut regression = Vec::with_capacity(k);
        let mut conditional_covariances = DMatrix::zeros(d_o * d_o, k);
        for c in 0..k {
            let (mu, cov) = (&gmm.means()[c], &gmm.covariances()[c]);
            input_means.set_column(c, &mu.select_rows(inputs));
            output_means.set_column(c, &mu.select_rows(outputs));
            let s_ii = cov.select_rows(inputs).select_columns(inputs);
            let s_oi = cov.select_rows(outputs).select_columns(inputs);
            let s_oo = cov.select_rows(outputs).select_columns(outputs);
            let not_pd = GmrError::NotPositiveDefinite { component: c };
            let u = precision_cholesky_of(&s_ii).ok_or(not_pd.clone())?;
            // A = Σ_oi Σ_ii⁻¹ = Σ_oi U Uᵀ.
            let a = &s_oi * &u * u.transpose();
            let mut conditional = s_oo - &a * s_oi.transpose();
            conditional = (&conditional + conditional.transpose()) * 0.5;
            conditional_covariances
                .set_column(c, &DVector::from_column_slice(conditional.as_slice()));
            log_norms
                .push(gmm.weights()[c].ln() + u.diagonal().iter().map(|d| d.ln()).sum::<f64>());
            input_precision_cholesky.push(u);
            regression.push(a);
        }
        Ok(Self {
            inputs: inputs.to_vec(),
            outputs: outputs.to_vec(),
            covariance,
            input_means,
            output_means,
            input_precision_cholesky,
            log_norms,
            regression,
            conditional_covariances,
        })
    }

    /// The input indices.
    pub fn inputs(&self) -> &[usize] {
        &self.inputs
    }

    /// The output indices.
    pub fn outputs(&self) -> &[usize] {
        &self.outputs
    }

    /// The covariance formula in use.
    pub fn covariance_formula(&self) -> GmrCovariance {
        self.covariance
    }

    /// Buffers for [`Gmr::predict`]; allocate once, reuse for every query.
    pub fn prediction(&self) -> Prediction {
        let (di, d_o, k) = (self.inputs.len(), self.outputs.len(), self.log_norms.len());
        Prediction {
            mean: DVector::zeros(d_o),
            covariance: DMatrix::zeros(d_o, d_o),
            responsibilities: DVector::zeros(k),
            component_means: DMatrix::zeros(d_o, k),
            centred: DVector::zeros(di),
            projected: DVector::zeros(di),
            covariance_weights: DVector::zeros(k),
        }
    }

    /// Buffers for [`Gmr::predict_batch`] of `n` queries.
    pub fn batch_prediction(&self, n: usize) -> BatchPrediction {
        let d_o = self.outputs.len();
        BatchPrediction {
            means: DMatrix::zeros(n, d_o),
            covariances: vec![DMatrix::zeros(d_o, d_o); n],
            scratch: self.prediction(),
            input: vec![0.0; self.inputs.len()],
        }
    }

    /// Mean and covariance of the outputs given `input` (length `d_i`, in the order of the
    /// input indices), into `out`. Allocates nothing.
    pub fn predict(&self, input: &[f64], out: &mut Prediction) -> Result<(), GmrError> {
        self.predict_mean(input, out)?;
        let Prediction {
            mean,
            covariance,
            responsibilities,
            component_means,
            covariance_weights,
            ..
        } = out;
        match self.covariance {
            GmrCovariance::TotalCovariance => covariance_weights.copy_from(responsibilities),
            GmrCovariance::ThesisSquaredWeights => {
                covariance_weights.zip_apply(responsibilities, |w, h| *w = h * h);
            }
        }
        // Σ w_k Σ_k|i as one product over the flattened conditional covariances.
        let d_o = mean.len();
        let mut cov_flat =
            nalgebra::DVectorViewMut::from_slice(covariance.as_mut_slice(), d_o * d_o);
        cov_flat.gemv(1.0, &self.conditional_covariances, covariance_weights, 0.0);
        if self.covariance == GmrCovariance::TotalCovariance {
            // + Σ h_k (μ_k - μ)(μ_k - μ)ᵀ: the spread of the means, in the centred form that
            // equals Σ h_k μ_k μ_kᵀ - μ μᵀ without its cancellation.
            for (c, h) in responsibilities.iter().enumerate() {
                let mut d = component_means.column_mut(c);
                d -= &*mean;
                covariance.ger(*h, &d, &d, 1.0);
            }
        }
        Ok(())
    }

    /// Like [`Gmr::predict`] but only the mean and responsibilities (the covariance in `out`
    /// is left as it was).
    pub fn predict_mean(&self, input: &[f64], out: &mut Prediction) -> Result<(), GmrError> {
        self.check_query(input, out)?;
        let Prediction {
            mean,
            responsibilities,
            component_means,
            centred,
            projected,
            ..
        } = out;
        let mut max = f64::NEG_INFINITY;
        for (c, u) in self.input_precision_cholesky.iter().enumerate() {
            centred.copy_from_slice(input);
            *centred -= self.input_means.column(c);
            projected.gemv_tr(1.0, u, centred, 0.0);
            let log_h = self.log_norms[c] - 0.5 * projected.norm_squared();
            responsibilities[c] = log_h;
            max = max.max(log_h);
            // μ_k(x) = μ_o + A_k (x - μ_i).
            let mut mu = component_means.column_mut(c);
            mu.copy_from(&self.output_means.column(c));
            mu.gemv(1.0, &self.regression[c], centred, 1.0);
        }
        // Log-sum-exp: the likeliest component has weight 1 before normalising.
        responsibilities.apply(|h| *h = exp_or_zero(*h - max));
        let total = responsibilities.sum();
        *responsibilities /= total;
        mean.gemv(1.0, component_means, responsibilities, 0.0);
        Ok(())
    }

    /// [`Gmr::predict`] for every row of `inputs` (`N x d_i`), into `out` (from
    /// [`Gmr::batch_prediction`] with the same `N`).
    pub fn predict_batch(
        &self,
        inputs: &DMatrix<f64>,
        out: &mut BatchPrediction,
    ) -> Result<(), GmrError> {
        let check = |what, found, expected| {
            if found == expected {
                Ok(())
            } else {
                Err(GmrError::Dimension {
                    what,
                    found,
                    expected,
                })
            }
        };
        check("input columns", inputs.ncols(), self.inputs.len())?;
        check("batch rows", out.means.nrows(), inputs.nrows())?;
        check("batch covariances", out.covariances.len(), inputs.nrows())?;
        let BatchPrediction {
            means,
            covariances,
            scratch,
            input,
        } = out;
        for (r, cov) in covariances.iter_mut().enumerate() {
            for (v, x) in input.iter_mut().zip(inputs.row(r).iter()) {
                *v = *x;
            }
            self.predict(input, scratch)?;
            means.row_mut(r).tr_copy_from(&scratch.mean);
            cov.copy_from(&scratch.covariance);
        }
        Ok(())
    }

    fn check_query(&self, input: &[f64], out: &Prediction) -> Result<(), GmrError> {
        if input.len() != self.inputs.len() {
            return Err(GmrError::Dimension {
                what: "input",
                found: input.len(),
                expected: self.inputs.len(),
            });
        }
        if out.responsibilities.len() != self.log_norms.len()
            || out.mean.len() != self.outputs.len()
        {
            return Err(GmrError::Dimension {
                what: "prediction buffer (make it with Gmr::prediction)",
                found: out.mean.len(),
                expected: self.outputs.len(),
            });
        }
        match input.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(GmrError::NonFiniteInput {
                index,
                value: input[index],
            }),
            None => Ok(()),
        }
    }
}

fn check_indices(dim: usize, inputs: &[usize], outputs: &[usize]) -> Result<(), GmrError> {
    if inputs.is_empty() {
        return Err(GmrError::NoIndices { which: "input" });
    }
    if outputs.is_empty() {
        return Err(GmrError::NoIndices { which: "output" });
    }
    let mut seen = vec![false; dim];
    for &index in inputs.iter().chain(outputs) {
        let Some(s) = seen.get_mut(index) else {
            return Err(GmrError::IndexOutOfRange { index, dim });
        };
        if *s {
            return Err(GmrError::RepeatedIndex { index });
        }
        *s = true;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{dmatrix, dvector};

    fn gaussian_density(x: &DVector<f64>, mu: &DVector<f64>, cov: &DMatrix<f64>) -> f64 {
        let d = x - mu;
        let q = (d.transpose() * cov.clone().try_inverse().unwrap() * &d)[0];
        (-0.5 * q).exp()
            / ((2.0 * std::f64::consts::PI).powi(x.len() as i32) * cov.determinant()).sqrt()
    }

    fn single() -> Gmm {
        Gmm::from_parts(
            dvector![1.0],
            vec![dvector![1.0, -2.0, 0.5, 3.0]],
            vec![dmatrix![
                2.0, 0.3, -0.4, 0.1;
                0.3, 1.0, 0.2, 0.0;
                -0.4, 0.2, 1.5, 0.3;
                0.1, 0.0, 0.3, 0.8
            ]],
        )
        .unwrap()
    }

    #[test]
    fn single_gaussian_is_the_closed_form_conditional() {
        let g = single();
        let (inputs, outputs) = ([3, 0], [2, 1]);
        let cov = &g.covariances()[0];
        let mu = &g.means()[0];
        let s_ii = cov.select_rows(&inputs).select_columns(&inputs);
        let s_oi = cov.select_rows(&outputs).select_columns(&inputs);
        let s_oo = cov.select_rows(&outputs).select_columns(&outputs);
        let x = dvector![2.5, 0.0];
        let gain = &s_oi * s_ii.try_inverse().unwrap();
        let expected_mean = mu.select_rows(&outputs) + &gain * (&x - mu.select_rows(&inputs));
        let expected_cov = &s_oo - &gain * s_oi.transpose();
        for formula in [
            GmrCovariance::TotalCovariance,
            GmrCovariance::ThesisSquaredWeights,
        ] {
            let gmr = Gmr::new(&g, &inputs, &outputs, formula).unwrap();
            let mut out = gmr.prediction();
            gmr.predict(x.as_slice(), &mut out).unwrap();
            assert!((out.mean() - &expected_mean).amax() < 1e-12);
            assert!((out.covariance() - &expected_cov).amax() < 1e-12);
            assert_eq!(out.responsibilities().as_slice(), &[1.0]);
        }
    }

    fn mixture() -> Gmm {
        Gmm::from_parts(
            dvector![0.5, 0.3, 0.2],
            vec![
                dvector![0.0, 1.0, 0.0],
                dvector![1.0, -1.0, 2.0],
                dvector![2.5, 0.0, 1.0],
            ],
            vec![
                dmatrix![0.5, 0.2, 0.0; 0.2, 0.4, 0.1; 0.0, 0.1, 0.3],
                dmatrix![0.3, -0.1, 0.05; -0.1, 0.6, 0.0; 0.05, 0.0, 0.2],
                dmatrix![0.8, 0.0, 0.3; 0.0, 0.1, 0.0; 0.3, 0.0, 0.5],
            ],
        )
        .unwrap()
    }

    /// Responsibilities, component means and conditional covariances straight from the
    /// definitions, for input index 0 and outputs 1, 2.
    fn by_definition(g: &Gmm, t: f64) -> (Vec<f64>, Vec<DVector<f64>>, Vec<DMatrix<f64>>) {
        let mut h = Vec::new();
        let mut means = Vec::new();
        let mut covs = Vec::new();
        for k in 0..g.n_components() {
            let (mu, cov) = (&g.means()[k], &g.covariances()[k]);
            let var = cov[(0, 0)];
            h.push(
                g.weights()[k] * gaussian_density(&dvector![t], &dvector![mu[0]], &dmatrix![var]),
            );
            let s_oi = dvector![cov[(1, 0)], cov[(2, 0)]];
            means.push(dvector![mu[1], mu[2]] + &s_oi * ((t - mu[0]) / var));
            let s_oo = cov.fixed_view::<2, 2>(1, 1).clone_owned();
            let s_oo = DMatrix::from_column_slice(2, 2, s_oo.as_slice());
            covs.push(s_oo - &s_oi * s_oi.transpose() / var);
        }
        let total: f64 = h.iter().sum();
        h.iter_mut().for_each(|v| *v /= total);
        (h, means, covs)
    }

    #[test]
    fn mixture_matches_the_definitions() {
        let g = mixture();
        let total = Gmr::new(&g, &[0], &[1, 2], GmrCovariance::TotalCovariance).unwrap();
        let thesis = Gmr::new(&g, &[0], &[1, 2], GmrCovariance::ThesisSquaredWeights).unwrap();
        let mut a = total.prediction();
        let mut b = thesis.prediction();
        for t in [-1.0, 0.3, 1.2, 2.0, 4.0, 8.0] {
            let (h, means, covs) = by_definition(&g, t);
            let mean: DVector<f64> = means.iter().zip(&h).map(|(m, w)| m * *w).sum();
            // The law of total covariance, in the brief's uncentred form.
            let law: DMatrix<f64> = means
                .iter()
                .zip(&covs)
                .zip(&h)
                .map(|((m, c), w)| (c + m * m.transpose()) * *w)
                .sum::<DMatrix<f64>>()
                - &mean * mean.transpose();
            let squared: DMatrix<f64> = covs.iter().zip(&h).map(|(c, w)| c * (w * w)).sum();
            total.predict(&[t], &mut a).unwrap();
            thesis.predict(&[t], &mut b).unwrap();
            for (got, want) in a.responsibilities().iter().zip(&h) {
                assert!((got - want).abs() < 1e-12, "t={t}");
            }
            assert!((a.mean() - &mean).amax() < 1e-12, "t={t}");
            assert!((b.mean() - &mean).amax() < 1e-12, "t={t}");
            assert!((a.covariance() - &law).amax() < 1e-12, "t={t}");
            assert!((b.covariance() - &squared).amax() < 1e-12, "t={t}");
        }
    }

    #[test]
    fn far_inputs_stay_finite() {
        // Every density underflows at t = 1e3; log-sum-exp still picks the widest component.
        let g = mixture();
        let gmr = Gmr::new(&g, &[0], &[1, 2], GmrCovariance::TotalCovariance).unwrap();
        let mut out = gmr.prediction();
        gmr.predict(&[1e3], &mut out).unwrap();
        assert!((out.responsibilities().sum() - 1.0).abs() < 1e-12);
        assert!(out.responsibilities()[2] > 0.999);
        assert!(
            out.mean()
                .iter()
                .chain(out.covariance().iter())
                .all(|v| v.is_finite())
        );
    }

    #[test]
    fn batch_equals_single_queries() {
        let g = mixture();
        let gmr = Gmr::new(&g, &[2, 0], &[1], GmrCovariance::TotalCovariance).unwrap();
        let inputs = dmatrix![0.0, 0.0; 1.0, 2.0; -0.5, 3.0];
        let mut batch = gmr.batch_prediction(3);
        gmr.predict_batch(&inputs, &mut batch).unwrap();
        let mut one = gmr.prediction();
        for r in 0..3 {
            gmr.predict(&[inputs[(r, 0)], inputs[(r, 1)]], &mut one)
                .unwrap();
            assert_eq!(batch.means.row(r)[0], one.mean()[0]);
            assert_eq!(batch.covariances[r], *one.covariance());
        }
    }

    #[test]
    fn bad_input_errors() {
        let g = mixture();
        let t = GmrCovariance::TotalCovariance;
        assert_eq!(
            Gmr::new(&g, &[], &[1], t),
            Err(GmrError::NoIndices { which: "input" })
        );
        assert_eq!(
            Gmr::new(&g, &[0], &[], t),
            Err(GmrError::NoIndices { which: "output" })
        );
        assert_eq!(
            Gmr::new(&g, &[0], &[3], t),
            Err(GmrError::IndexOutOfRange { index: 3, dim: 3 })
        );
        assert_eq!(
            Gmr::new(&g, &[0], &[1, 0], t),
            Err(GmrError::RepeatedIndex { index: 0 })
        );
        let gmr = Gmr::new(&g, &[0], &[1, 2], t).unwrap();
        let mut out = gmr.prediction();
        assert!(matches!(
            gmr.predict(&[0.0, 1.0], &mut out),
            Err(GmrError::Dimension { what: "input", .. })
        ));
        assert!(matches!(
            gmr.predict(&[f64::NAN], &mut out),
            Err(GmrError::NonFiniteInput { index: 0, .. })
        ));
        let other = Gmr::new(&g, &[0], &[1], t).unwrap();
        let mut small = other.prediction();
        assert!(matches!(
            gmr.predict(&[0.0], &mut small),
            Err(GmrError::Dimension { .. })
        ));
        let mut batch = gmr.batch_prediction(2);
        assert!(matches!(
            gmr.predict_batch(&DMatrix::zeros(3, 1), &mut batch),
            Err(GmrError::Dimension {
                what: "batch rows",
                ..
            })
        ));
    }
}
