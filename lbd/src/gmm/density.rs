//! The mixture's density and likelihood.

use nalgebra::{DMatrix, DVector};

use super::error::GmmError;
use super::mixture::Gmm;

impl Gmm {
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
            acc.add(self.log_norms()[k] - 0.5 * self.mahalanobis_squared(k, sample));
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
            for (mut col, mu) in centred.column_iter_mut().zip(self.means()[k].iter()) {
                col.add_scalar_mut(-mu);
            }
            projected.gemm(1.0, &centred, &self.precision_cholesky()[k], 0.0);
            let mut out = weighted.column_mut(k);
            out.fill(self.log_norms()[k]);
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
        let u = &self.precision_cholesky()[k];
        let mu = &self.means()[k];
        let mut total = 0.0;
        for j in 0..u.ncols() {
            let y: f64 = (0..u.nrows())
                .map(|i| (sample[i] - mu[i]) * u[(i, j)])
                .sum();
            total += y * y;
        }
        total
    }
}

/// Running `ln Σ exp(v)`, stable for any magnitudes.
#[derive(Debug, Clone, Copy)]
struct LogSumExp {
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
    fn add(&mut self, v: f64) {
        if v > self.max {
            self.sum = self.sum * (self.max - v).exp() + 1.0;
            self.max = v;
        } else {
            self.sum += (v - self.max).exp();
        }
    }

    fn value(self) -> f64 {
        self.max + self.sum.ln()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gmm::fixtures::two_component;
    use nalgebra::dmatrix;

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
}
