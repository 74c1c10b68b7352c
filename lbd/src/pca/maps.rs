//! The maps between the full space and the reduced one: samples down, mixtures back up.

use nalgebra::{DMatrix, DVector};

use super::error::PcaError;
use super::spatial::SpatialPca;
use crate::gmm::{Gmm, GmmError};

impl SpatialPca {
    /// The variance the discarded axes leave (`s x s` over [`Self::columns`]): each discarded
    /// axis's data variance plus the floor. The reduced mixture puts its mean along those axes
    /// at the data's mean, so its squared error there averages exactly the data's variance.
    pub fn residual_covariance(&self) -> DMatrix<f64> {
        let s = self.columns.len();
        let mut residual = DMatrix::zeros(s, s);
        for j in self.kept..s {
            let axis = self.axes.column(j);
            residual.ger(self.variances[j] + self.residual_floor, &axis, &axis, 1.0);
        }
        residual
    }

    /// The rows of `samples` (N x [`Self::dimension`]) in the reduced space.
    pub fn reduce(&self, samples: &DMatrix<f64>) -> Result<DMatrix<f64>, PcaError> {
        if samples.ncols() != self.dimension {
            return Err(PcaError::Dimension {
                found: samples.ncols(),
                expected: self.dimension,
            });
        }
        let mut spatial = samples.select_columns(&self.columns);
        for (mut col, c) in spatial.column_iter_mut().zip(self.centre.iter()) {
            col.add_scalar_mut(-c);
        }
        let scores = spatial * self.axes.columns(0, self.kept);
        let passed = samples.select_columns(&self.passed);
        let mut reduced = DMatrix::zeros(samples.nrows(), self.reduced_dimension());
        reduced.columns_mut(0, passed.ncols()).copy_from(&passed);
        reduced
            .columns_mut(passed.ncols(), self.kept)
            .copy_from(&scores);
        Ok(reduced)
    }

    /// A mixture of the reduced space mapped back to the full one: the means through the kept
    /// axes plus the centre, the covariances `L Σ Lᵀ` with `L` the map, plus
    /// [`Self::residual_covariance`] over the reduced columns (without it the covariances would
    /// be singular, and certain along axes the model knows nothing of).
    pub fn lift(&self, gmm: &Gmm) -> Result<Gmm, GmmError> {
        if gmm.dim() != self.reduced_dimension() {
            return Err(GmmError::Dimension {
                found: gmm.dim(),
                expected: self.reduced_dimension(),
            });
        }
        let (m, p) = (self.dimension, self.passed.len());
        let mut map = DMatrix::zeros(m, self.reduced_dimension());
        let mut offset = DVector::zeros(m);
        for (i, &c) in self.passed.iter().enumerate() {
            map[(c, i)] = 1.0;
        }
        for (a, &c) in self.columns.iter().enumerate() {
            offset[c] = self.centre[a];
            for j in 0..self.kept {
                map[(c, p + j)] = self.axes[(a, j)];
            }
        }
        let residual = self.residual_covariance();
        let means = gmm.means().iter().map(|mu| &offset + &map * mu).collect();
        let covariances = gmm
            .covariances()
            .iter()
            .map(|cov| {
                let mut full = &map * cov * map.transpose();
                for (a, &ca) in self.columns.iter().enumerate() {
                    for (b, &cb) in self.columns.iter().enumerate() {
                        full[(ca, cb)] += residual[(a, b)];
                    }
                }
                // Exactly symmetric, as `Gmm::from_parts` checks.
                (&full + full.transpose()) * 0.5
            })
            .collect();
        Gmm::from_parts(gmm.weights().clone(), means, covariances)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pca::fixtures::{SPATIAL, fit, rank_three};
    use nalgebra::dvector;

    #[test]
    fn reducing_and_lifting_a_full_basis_loses_nothing() {
        let (samples, _) = rank_three();
        let pca = fit(&samples, 1.0);
        let reduced = pca.reduce(&samples).unwrap();
        assert_eq!(reduced.ncols(), 11);
        // Time and the gripper lead, unchanged.
        assert_eq!(reduced.column(0), samples.column(0));
        assert_eq!(reduced.column(1), samples.column(10));
        assert_eq!(pca.reduced_index(0), Some(0));
        assert_eq!(pca.reduced_index(10), Some(1));
        assert_eq!(pca.reduced_index(3), None);
        // A Gaussian at the reduced data's moments lifts to the full data's moments.
        let n = samples.nrows() as f64;
        let moments = |x: &DMatrix<f64>| {
            let mean = x.row_mean().transpose();
            let mut c = x.clone();
            for (mut col, m) in c.column_iter_mut().zip(mean.iter()) {
                col.add_scalar_mut(-m);
            }
            let cov = c.tr_mul(&c) / n + DMatrix::identity(11, 11) * 1e-6;
            (mean, (&cov + cov.transpose()) * 0.5)
        };
        let (mean, cov) = moments(&reduced);
        let gmm = Gmm::from_parts(dvector![1.0], vec![mean], vec![cov]).unwrap();
        let lifted = pca.lift(&gmm).unwrap();
        let (mean, cov) = moments(&samples);
        assert!((&lifted.means()[0] - mean).amax() < 1e-9);
        assert!((&lifted.covariances()[0] - cov).amax() < 1e-9);
        assert!(pca.residual_covariance().amax() == 0.0);
    }

    #[test]
    fn the_discarded_variance_returns_when_lifted() {
        let (samples, _) = rank_three();
        let pca = fit(&samples, 0.99);
        assert_eq!(pca.kept(), 2);
        let residual = pca.residual_covariance();
        // The third axis's variance (1) and the floor on the six null ones.
        assert!((residual.trace() - (1.0 + 7.0 * 1e-6)).abs() < 1e-9);
        let reduced = pca.reduce(&samples).unwrap();
        assert_eq!(reduced.ncols(), 4);
        let gmm = Gmm::from_parts(
            dvector![1.0],
            vec![DVector::zeros(4)],
            vec![DMatrix::identity(4, 4)],
        )
        .unwrap();
        let lifted = pca.lift(&gmm).unwrap();
        let spatial = lifted.covariances()[0]
            .select_rows(&SPATIAL)
            .select_columns(&SPATIAL);
        assert!((spatial.trace() - (2.0 + residual.trace())).abs() < 1e-9);
        assert!(matches!(
            pca.lift(
                &Gmm::from_parts(
                    dvector![1.0],
                    vec![DVector::zeros(3)],
                    vec![DMatrix::identity(3, 3)]
                )
                .unwrap()
            ),
            Err(GmmError::Dimension {
                found: 3,
                expected: 4
            })
        ));
    }
}
