//! The mixture: built only through validated constructors, its parts read back.

use nalgebra::{DMatrix, DVector};

use super::error::GmmError;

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
    use crate::gmm::fixtures::two_component;
    use crate::kmeans::KMeansError;
    use nalgebra::{dmatrix, dvector};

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
