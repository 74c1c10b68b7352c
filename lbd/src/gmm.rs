//! A Gaussian Mixture Model with full covariances: the model, its density and likelihood.
//!
//! Fitting lives in `em/`; regression in `gmr.rs`.

use nalgebra::{DMatrix, DVector};

use crate::kmeans::KMeansError;

/// Why a mixture could not be built or fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GmmError {
    /// No components.
    #[error("a mixture needs at least one component")]
    NoComponents,
    /// Weights, means and covariances disagree in count or dimension.
    #[error("component {component}: {what} has {found} entries, expected {expected}")]
    Shape {
        /// Component index.
        component: usize,
        /// Which part (`"mean"`, `"covariance rows"`, ...).
        what: &'static str,
        /// Size found.
        found: usize,
        /// Size expected.
        expected: usize,
    },
    /// A weight is negative, zero or not finite, or the weights do not sum to one.
    #[error(
        "weights must be positive and sum to 1 (component {component} has {weight}, sum {sum})"
    )]
    Weights {
        /// First offending component (the last one when only the sum is off).
        component: usize,
        /// Its weight.
        weight: f64,
        /// Sum of all weights.
        sum: f64,
    },
    /// A parameter is NaN or infinite.
    #[error("component {component}: non-finite {what}")]
    NonFiniteParameter {
        /// Component index.
        component: usize,
        /// Which part.
        what: &'static str,
    },
    /// A covariance (or precision) is not symmetric positive definite.
    #[error(
        "component {component}: covariance not positive definite{}",
        match iteration { Some(i) => format!(" at EM iteration {i} (increase reg_covar or lower K)"), None => String::new() }
    )]
    NotPositiveDefinite {
        /// Component index.
        component: usize,
        /// The EM iteration whose M-step produced it, when fitting.
        iteration: Option<usize>,
    },
    /// Fewer samples than components.
    #[error("fitting {components} components needs at least {components} samples, got {samples}")]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// Components asked for.
        components: usize,
    },
    /// Data dimension differs from the model's.
    #[error("data has {found} dimensions, the model {expected}")]
    Dimension {
        /// Dimension of the data.
        found: usize,
        /// Dimension of the model.
        expected: usize,
    },
    /// A data value is NaN or infinite, or the data is otherwise unusable for k-means.
    #[error(transparent)]
    Data(#[from] KMeansError),
    /// A setting is out of its range.
    #[error("setting {name} = {value} is out of range ({expected})")]
    Setting {
        /// Field name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// The allowed range, in words.
        expected: &'static str,
    },
}

/// A Gaussian Mixture Model over `M` dimensions with `K` full-covariance components.
///
/// Built only through validated constructors, so every covariance is symmetric positive definite
/// and its Cholesky factor is kept for density evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Gmm {
    weights: DVector<f64>,
    means: Vec<DVector<f64>>,
    covariances: Vec<DMatrix<f64>>,
    /// Per component the upper-triangular `U` with `Σ⁻¹ = U Uᵀ` (scikit-learn's
    /// `precisions_cholesky_`), so `|(x - μ)ᵀ U|²` is the squared Mahalanobis distance.
    precision_cholesky: Vec<DMatrix<f64>>,
    /// Per component `ln w + ln det U - M/2 ln 2π`.
    log_norms: Vec<f64>,
}

/// Tolerance on `|Σ w - 1|`.
const WEIGHT_SUM_TOL: f64 = 1e-6;

impl Gmm {
    /// A mixture from weights (summing to 1), means and covariances, all of one dimension `M`.
    pub fn from_parts(
        weights: DVector<f64>,
        means: Vec<DVector<f64>>,
        covariances: Vec<DMatrix<f64>>,
    ) -> Result<Self, GmmError> {
        check_shapes(&weights, &means, &covariances)?;
        let mut precision_cholesky = Vec::with_capacity(covariances.len());
        for (k, cov) in covariances.iter().enumerate() {
            precision_cholesky.push(precision_cholesky_of(cov).ok_or(
                GmmError::NotPositiveDefinite {
                    component: k,
                    iteration: None,
                },
            )?);
        }
        Ok(Self::assemble(
            weights,
            means,
            covariances,
            precision_cholesky,
        ))
    }

    /// A mixture from weights, means and precision matrices (inverse covariances), the form
    /// scikit-learn's `precisions_init` takes.
    pub fn from_precisions(
        weights: DVector<f64>,
        means: Vec<DVector<f64>>,
        precisions: Vec<DMatrix<f64>>,
    ) -> Result<Self, GmmError> {
        check_shapes(&weights, &means, &precisions)?;
        let mut covariances = Vec::with_capacity(precisions.len());
        let mut precision_cholesky = Vec::with_capacity(precisions.len());
        for (k, precision) in precisions.into_iter().enumerate() {
            let not_pd = GmmError::NotPositiveDefinite {
                component: k,
                iteration: None,
            };
            if !is_symmetric(&precision) {
                return Err(not_pd);
            }
            let chol = precision.cholesky().ok_or(not_pd.clone())?;
            let cov = chol.inverse();
            // Exactly symmetric, so the parts pass `from_parts` again.
            covariances.push((&cov + cov.transpose()) * 0.5);
            // Lower `L` with `P = L Lᵀ` serves as `U` as well: only `U Uᵀ = P` matters.
            precision_cholesky.push(chol.unpack());
        }
        Ok(Self::assemble(
            weights,
            means,
            covariances,
            precision_cholesky,
        ))
    }

    /// Builds from parts already checked, with `precision_cholesky` matching `covariances`.
    pub(crate) fn assemble(
        weights: DVector<f64>,
        means: Vec<DVector<f64>>,
        covariances: Vec<DMatrix<f64>>,
        precision_cholesky: Vec<DMatrix<f64>>,
    ) -> Self {
        let m = means.first().map_or(0, |mu| mu.len());
        let half_log_2pi = 0.5 * m as f64 * (2.0 * std::f64::consts::PI).ln();
        let log_norms = weights
            .iter()
            .zip(&precision_cholesky)
            .map(|(w, u)| w.ln() + u.diagonal().iter().map(|d| d.ln()).sum::<f64>() - half_log_2pi)
            .collect();
        Self {
            weights,
            means,
            covariances,
            precision_cholesky,
            log_norms,
        }
    }

    /// Number of components `K`.
    pub fn n_components(&self) -> usize {
        self.weights.len()
    }

    /// Dimension `M` of a sample.
    pub fn dim(&self) -> usize {
        self.means.first().map_or(0, |mu| mu.len())
    }

    /// Mixing weights (length K, summing to 1).
    pub fn weights(&self) -> &DVector<f64> {
        &self.weights
    }

    /// Component means (K vectors of length M).
    pub fn means(&self) -> &[DVector<f64>] {
        &self.means
    }

    /// Component covariances (K symmetric positive definite M x M matrices).
    pub fn covariances(&self) -> &[DMatrix<f64>] {
        &self.covariances
    }

    /// Free parameters: `K-1` weights, `K·M` means, `K·M(M+1)/2` covariance entries.
    pub fn n_parameters(&self) -> usize {
        n_parameters(self.n_components(), self.dim())
    }

    /// `ln p(x)` of one sample of length M.
    pub fn log_density(&self, sample: &[f64]) -> Result<f64, GmmError> {
        if sample.len() != self.dim() {
            return Err(GmmError::Dimension {
                found: sample.len(),
                expected: self.dim(),
            });
        }
        let mut acc = LogSumExp::default();
        for k in 0..self.n_components() {
            acc.add(self.log_norms[k] - 0.5 * self.mahalanobis_squared(k, sample));
        }
        Ok(acc.value())
    }

    /// `ln p(x)` of each row of `data` (N x M).
    pub fn log_densities(&self, data: &DMatrix<f64>) -> Result<DVector<f64>, GmmError> {
        if data.ncols() != self.dim() {
            return Err(GmmError::Dimension {
                found: data.ncols(),
                expected: self.dim(),
            });
        }
        crate::kmeans::check_finite(data)?;
        let n = data.nrows();
        // Column-wise over the whole data: each component's distances come from one product.
        let mut weighted = DMatrix::zeros(n, self.n_components());
        let mut centred = DMatrix::zeros(n, self.dim());
        let mut projected = DMatrix::zeros(n, self.dim());
        for k in 0..self.n_components() {
            centred.copy_from(data);
            for (mut col, mu) in centred.column_iter_mut().zip(self.means[k].iter()) {
                col.add_scalar_mut(-mu);
            }
            projected.gemm(1.0, &centred, &self.precision_cholesky[k], 0.0);
            let mut out = weighted.column_mut(k);
            out.fill(self.log_norms[k]);
            for col in projected.column_iter() {
                out.zip_apply(&col, |o, y| *o -= 0.5 * y * y);
            }
        }
        Ok(DVector::from_iterator(
            n,
            weighted.row_iter().map(|row| {
                let mut acc = LogSumExp::default();
                row.iter().for_each(|v| acc.add(*v));
                acc.value()
            }),
        ))
    }

    /// Total log-likelihood `Σ_n ln p(x_n)` of the rows of `data`.
    pub fn log_likelihood(&self, data: &DMatrix<f64>) -> Result<f64, GmmError> {
        Ok(self.log_densities(data)?.sum())
    }

    /// `(x - μ_k)ᵀ Σ_k⁻¹ (x - μ_k)` without allocating.
    fn mahalanobis_squared(&self, k: usize, sample: &[f64]) -> f64 {
        let u = &self.precision_cholesky[k];
        let mu = &self.means[k];
        let mut total = 0.0;
        for j in 0..u.ncols() {
            let y: f64 = (0..u.nrows())
                .map(|i| (sample[i] - mu[i]) * u[(i, j)])
                .sum();
            total += y * y;
        }
        total
    }

    pub(crate) fn precision_cholesky(&self) -> &[DMatrix<f64>] {
        &self.precision_cholesky
    }

    /// Per component `ln w + ln det U - M/2 ln 2π`.
    pub(crate) fn log_norms(&self) -> &[f64] {
        &self.log_norms
    }
}

/// Free parameters of a `K`-component full-covariance mixture in `M` dimensions.
pub fn n_parameters(k: usize, m: usize) -> usize {
    k.saturating_sub(1) + k * m + k * m * (m + 1) / 2
}

/// Running `ln Σ exp(v)`, stable for any magnitudes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LogSumExp {
    max: f64,
    sum: f64,
}

impl Default for LogSumExp {
    fn default() -> Self {
        Self {
            max: f64::NEG_INFINITY,
            sum: 0.0,
        }
    }
}

impl LogSumExp {
    pub(crate) fn add(&mut self, v: f64) {
        if v > self.max {
            self.sum = self.sum * (self.max - v).exp() + 1.0;
            self.max = v;
        } else {
            self.sum += (v - self.max).exp();
        }
    }

    pub(crate) fn value(self) -> f64 {
        self.max + self.sum.ln()
    }
}

/// Upper-triangular `U = L⁻ᵀ` with `Σ = L Lᵀ`, so `Σ⁻¹ = U Uᵀ`; `None` unless `Σ` is symmetric
/// positive definite.
pub(crate) fn precision_cholesky_of(cov: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    if !is_symmetric(cov) {
        return None;
    }
    let l = cov.clone().cholesky()?.unpack();
    let m = cov.nrows();
    let l_inv = l.solve_lower_triangular(&DMatrix::identity(m, m))?;
    let u = l_inv.transpose();
    u.iter().all(|v| v.is_finite()).then_some(u)
}

fn is_symmetric(a: &DMatrix<f64>) -> bool {
    let scale = a.amax();
    (0..a.nrows()).all(|i| (0..i).all(|j| (a[(i, j)] - a[(j, i)]).abs() <= 1e-12 * scale))
}

fn check_shapes(
    weights: &DVector<f64>,
    means: &[DVector<f64>],
    spreads: &[DMatrix<f64>],
) -> Result<(), GmmError> {
    let k = weights.len();
    if k == 0 {
        return Err(GmmError::NoComponents);
    }
    let m = means.first().map_or(0, |mu| mu.len());
    let shape = |component, what, found, expected| {
        if found == expected {
            Ok(())
        } else {
            Err(GmmError::Shape {
                component,
                what,
                found,
                expected,
            })
        }
    };
    shape(0, "means list", means.len(), k)?;
    shape(0, "covariances list", spreads.len(), k)?;
    if m == 0 {
        return Err(GmmError::Shape {
            component: 0,
            what: "mean",
            found: 0,
            expected: 1,
        });
    }
    for (c, (mu, s)) in means.iter().zip(spreads).enumerate() {
        shape(c, "mean", mu.len(), m)?;
        shape(c, "covariance rows", s.nrows(), m)?;
        shape(c, "covariance columns", s.ncols(), m)?;
        if mu.iter().any(|v| !v.is_finite()) {
            return Err(GmmError::NonFiniteParameter {
                component: c,
                what: "mean",
            });
        }
        if s.iter().any(|v| !v.is_finite()) {
            return Err(GmmError::NonFiniteParameter {
                component: c,
                what: "covariance",
            });
        }
    }
    let sum = weights.sum();
    if let Some((c, w)) = weights
        .iter()
        .enumerate()
        .find(|(_, w)| !(**w > 0.0 && w.is_finite()))
    {
        return Err(GmmError::Weights {
            component: c,
            weight: *w,
            sum,
        });
    }
    if (sum - 1.0).abs() > WEIGHT_SUM_TOL {
        return Err(GmmError::Weights {
            component: k - 1,
            weight: weights[k - 1],
            sum,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{dmatrix, dvector};

    fn two_component() -> Gmm {
        Gmm::from_parts(
            dvector![0.3, 0.7],
            vec![dvector![0.0, 0.0], dvector![3.0, -1.0]],
            vec![dmatrix![1.0, 0.3; 0.3, 0.5], dmatrix![0.2, 0.0; 0.0, 2.0]],
        )
        .unwrap()
    }

    /// The textbook density, evaluated directly.
    fn direct_density(g: &Gmm, x: &DVector<f64>) -> f64 {
        (0..g.n_components())
            .map(|k| {
                let d = x - &g.means()[k];
                let cov = &g.covariances()[k];
                let q = (d.transpose() * cov.clone().try_inverse().unwrap() * &d)[0];
                g.weights()[k] * (-0.5 * q).exp()
                    / ((2.0 * std::f64::consts::PI).powi(2) * cov.determinant()).sqrt()
            })
            .sum()
    }

    #[test]
    fn density_matches_the_formula() {
        let g = two_component();
        let data = dmatrix![0.5, 0.1; 2.0, -2.0; -1.0, 4.0];
        let batch = g.log_densities(&data).unwrap();
        for i in 0..3 {
            let x = data.row(i).transpose();
            let expected = direct_density(&g, &x).ln();
            let one = g.log_density(x.as_slice()).unwrap();
            assert!((one - expected).abs() < 1e-12, "{one} vs {expected}");
            assert!(
                (batch[i] - expected).abs() < 1e-12,
                "{} vs {expected}",
                batch[i]
            );
        }
        assert!((g.log_likelihood(&data).unwrap() - batch.sum()).abs() < 1e-12);
    }

    #[test]
    fn precisions_and_covariances_agree() {
        let g = two_component();
        let precisions = g
            .covariances()
            .iter()
            .map(|c| c.clone().try_inverse().unwrap())
            .collect();
        let h = Gmm::from_precisions(g.weights().clone(), g.means().to_vec(), precisions).unwrap();
        let x = [1.0, 0.5];
        assert!((g.log_density(&x).unwrap() - h.log_density(&x).unwrap()).abs() < 1e-12);
        for (a, b) in g.covariances().iter().zip(h.covariances()) {
            assert!((a - b).amax() < 1e-12);
        }
        let again = Gmm::from_parts(
            h.weights().clone(),
            h.means().to_vec(),
            h.covariances().to_vec(),
        );
        assert!(again.is_ok());
    }

    #[test]
    fn parameter_count() {
        assert_eq!(two_component().n_parameters(), 1 + 4 + 6);
        assert_eq!(n_parameters(6, 11), 5 + 66 + 6 * 66);
        assert_eq!(n_parameters(1, 1), 2);
    }

    #[test]
    fn bad_parts_error() {
        let mu = vec![dvector![0.0, 0.0]];
        let eye = vec![DMatrix::identity(2, 2)];
        assert!(matches!(
            Gmm::from_parts(dvector![0.5], mu.clone(), eye.clone()),
            Err(GmmError::Weights { .. })
        ));
        assert!(matches!(
            Gmm::from_parts(
                dvector![1.0],
                mu.clone(),
                vec![dmatrix![1.0, 2.0; 2.0, 1.0]]
            ),
            Err(GmmError::NotPositiveDefinite {
                component: 0,
                iteration: None
            })
        ));
        assert!(matches!(
            Gmm::from_parts(
                dvector![1.0],
                mu.clone(),
                vec![dmatrix![1.0, 0.5; 0.0, 1.0]]
            ),
            Err(GmmError::NotPositiveDefinite { .. })
        ));
        assert!(matches!(
            Gmm::from_parts(dvector![1.0], vec![dvector![0.0, f64::NAN]], eye.clone()),
            Err(GmmError::NonFiniteParameter {
                component: 0,
                what: "mean"
            })
        ));
        assert!(matches!(
            Gmm::from_parts(dvector![1.0], vec![dvector![0.0]], eye.clone()),
            Err(GmmError::Shape { .. })
        ));
        assert_eq!(
            Gmm::from_parts(dvector![], vec![], vec![]),
            Err(GmmError::NoComponents)
        );
        let g = Gmm::from_parts(dvector![1.0], mu, eye).unwrap();
        assert!(matches!(
            g.log_density(&[1.0]),
            Err(GmmError::Dimension {
                found: 1,
                expected: 2
            })
        ));
        assert!(matches!(
            g.log_likelihood(&dmatrix![0.0, f64::INFINITY]),
            Err(GmmError::Data(KMeansError::NonFinite {
                row: 0,
                col: 1,
                ..
            }))
        ));
    }
}
