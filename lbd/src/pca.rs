//! A reduced space before the mixture: principal component analysis of the dataset's spatial
//! columns (the hand seen from each frame), keeping the leading axes that explain a given share of
//! their variance. Time and the gripper pass through unchanged.
//!
//! The reduced sample is the columns that are not reduced, in their order, then the scores on the
//! kept axes: `[t, x_g, z_1, …, z_r]` for grab-and-place. The spatial columns are all in metres,
//! so the variance is taken as it is, not standardised: a standardised axis would give a
//! millimetre jitter the weight of a half-metre transfer.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::dataset::DatasetLayout;
use crate::gmm::{Gmm, GmmError};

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

/// Why a reduction could not be fitted, applied or read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PcaError {
    /// The share to keep is not in (0, 1].
    #[error("explained variance {0} is not in (0, 1]")]
    ExplainedVariance(f64),
    /// The reduced columns are empty, repeated, unordered or past the last dimension.
    #[error("reduced columns {columns:?} are not distinct ascending indices below {dimension}")]
    Columns {
        /// The columns.
        columns: Vec<usize>,
        /// Dimensions of the full space.
        dimension: usize,
    },
    /// Fewer than two samples.
    #[error("PCA needs at least two samples, got {0}")]
    TooFewSamples(usize),
    /// Data of another dimension than the reduction's.
    #[error("data has {found} columns, the reduction {expected}")]
    Dimension {
        /// Columns given.
        found: usize,
        /// Columns expected.
        expected: usize,
    },
    /// A value is NaN or infinite.
    #[error("{0} is not finite")]
    NonFinite(&'static str),
    /// The covariance's eigen-decomposition did not converge.
    #[error("the spatial covariance's eigen-decomposition did not converge")]
    NoConvergence,
    /// A stored part has the wrong length.
    #[error("{what} has {found} entries, expected {expected}")]
    Shape {
        /// Which part.
        what: &'static str,
        /// Length found.
        found: usize,
        /// Length expected.
        expected: usize,
    },
    /// Stored axes that are not orthonormal, variances not sorted and non-negative, or a kept
    /// count out of range.
    #[error("{0}")]
    Inconsistent(&'static str),
}

/// Principal axes of the spatial columns, and how many of them the reduced space keeps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "StoredPca", into = "StoredPca")]
pub struct SpatialPca {
    /// Dimensions of the full space.
    dimension: usize,
    /// The reduced columns of the full space, ascending.
    columns: Vec<usize>,
    /// The other columns, ascending: they lead the reduced sample.
    passed: Vec<usize>,
    /// The share of variance that was asked for.
    explained_variance: f64,
    /// The data's mean over the reduced columns.
    centre: DVector<f64>,
    /// Column j is the j-th principal axis (unit, over the reduced columns), by decreasing
    /// variance.
    axes: DMatrix<f64>,
    /// The data's variance along each axis (m²).
    variances: DVector<f64>,
    /// Axes kept.
    kept: usize,
    /// Variance added along each discarded axis, as EM adds `reg_covar` along every fitted one.
    residual_floor: f64,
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

    #[allow(clippy::too_many_arguments)] // Private: each part is checked by its caller.
    fn assemble(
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

fn check_columns(columns: &[usize], dimension: usize) -> Result<(), PcaError> {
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
    use nalgebra::dvector;
    use rand::{Rng as _, SeedableRng as _};

    /// 200 samples of `[t, x(9), g]` whose 9 spatial columns are three exactly uncorrelated,
    /// zero-mean latent series of variances 100, 10 and 1, turned by a random rotation: rank 3,
    /// the variances known.
    fn rank_three() -> (DMatrix<f64>, DMatrix<f64>) {
        let n = 200;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let rotation = DMatrix::<f64>::from_fn(9, 9, |_, _| rng.random::<f64>() - 0.5)
            .qr()
            .q();
        let phase = |i: usize, f: f64| std::f64::consts::TAU * f * i as f64 / n as f64;
        // Cosines of distinct whole frequencies over whole periods: orthogonal, zero mean; the
        // variance of √2 a cos is a².
        let sqrt2 = std::f64::consts::SQRT_2;
        let latent = DMatrix::from_fn(n, 9, |i, j| match j {
            0 => sqrt2 * 10.0 * phase(i, 1.0).cos(),
            1 => sqrt2 * 10f64.sqrt() * phase(i, 2.0).cos(),
            2 => sqrt2 * phase(i, 3.0).cos(),
            _ => 0.0,
        });
        let spatial = latent * rotation.transpose();
        let mut samples = DMatrix::zeros(n, 11);
        for i in 0..n {
            samples[(i, 0)] = i as f64;
            samples[(i, 10)] = f64::from(u8::from(i > n / 2));
            for j in 0..9 {
                // An offset, so the centre matters.
                samples[(i, 1 + j)] = spatial[(i, j)] + 0.1 * j as f64;
            }
        }
        (samples, rotation)
    }

    const SPATIAL: [usize; 9] = [1, 2, 3, 4, 5, 6, 7, 8, 9];

    fn fit(samples: &DMatrix<f64>, share: f64) -> SpatialPca {
        let settings = PcaSettings {
            explained_variance: share,
        };
        SpatialPca::fit(samples, &SPATIAL, &settings, 1e-6).unwrap()
    }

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
