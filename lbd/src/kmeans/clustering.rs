//! The fit: seeding, then assignment and update in turn until the labels or centres settle.

use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::assign::Assign;
use super::bounds::Bounds;
use super::seeding::seed_plus_plus;
use super::update::UpdateCenters;
use crate::columns::{centred, column_means, column_sums};

/// Why k-means could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KMeansError {
    /// Zero clusters were asked for.
    #[error("k-means needs at least one cluster")]
    NoClusters,
    /// Fewer samples than clusters.
    #[error("k-means with {clusters} clusters needs at least {clusters} samples, got {samples}")]
    TooFewSamples {
        /// Number of samples (rows) given.
        samples: usize,
        /// Number of clusters asked for.
        clusters: usize,
    },
    /// The data has zero columns.
    #[error("k-means needs data with at least one dimension")]
    NoDimensions,
    /// A value is NaN or infinite.
    #[error("non-finite value {value} at sample {row}, dimension {col}")]
    NonFinite {
        /// Sample (row) index.
        row: usize,
        /// Dimension (column) index.
        col: usize,
        /// The offending value.
        value: f64,
    },
}

/// Settings of [`KMeans::fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct KMeansSettings {
    /// Most Lloyd iterations. Default 300 (scikit-learn's).
    pub max_iter: usize,
    /// Convergence threshold on the total squared shift of the centres between two iterations,
    /// relative to the mean per-dimension variance of the data (scikit-learn's meaning).
    /// Default 1e-4. Iterations also stop when no label changes.
    pub tol: f64,
    /// Seed of the ChaCha8 RNG used for k-means++ seeding. Default 0.
    pub seed: u64,
}

impl Default for KMeansSettings {
    fn default() -> Self {
        Self {
            max_iter: 300,
            tol: 1e-4,
            seed: 0,
        }
    }
}

/// A fitted k-means clustering.
#[derive(Debug, Clone, PartialEq)]
pub struct KMeans {
    centers: DMatrix<f64>,
    labels: Vec<usize>,
    inertia: f64,
    iterations: usize,
    converged: bool,
}

impl KMeans {
    /// Clusters the rows of `data` (N samples x M dimensions) into `k` clusters.
    pub fn fit(
        data: &DMatrix<f64>,
        k: usize,
        settings: &KMeansSettings,
    ) -> Result<Self, KMeansError> {
        check_data(data, k)?;
        // Centred: distances are shift-invariant, and the sums of the centre update lose less.
        let offset = column_means(data);
        let x = centred(data, &offset);
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        let mut centers = seed_plus_plus(&x, k, &mut rng);
        let tol = settings.tol * mean_variance(&x);

        let n = x.nrows();
        let mut labels = vec![0_usize; n];
        let mut distances = vec![0.0_f64; n];
        let mut bounds = Bounds::new(&x, k);
        let assign = |centers: &DMatrix<f64>,
                      labels: &mut [usize],
                      distances: &mut [f64],
                      bounds: &mut Bounds,
                      prune: bool| {
            pulp::Arch::new().dispatch(Assign {
                x: &x,
                centers,
                labels,
                distances,
                bounds,
                prune,
            })
        };
        assign(&centers, &mut labels, &mut distances, &mut bounds, false);
        let mut next = centers.clone();
        let mut iterations = 0;
        let mut converged = false;
        // Whether some samples' distances are to earlier centres (their bounds let them be).
        let mut stale = false;
        while iterations < settings.max_iter {
            iterations += 1;
            if stale && has_empty_cluster(&labels, k) {
                // The empty cluster takes the sample farthest from its centre: every distance
                // must be to the present centres. The labels come out as they are.
                assign(&centers, &mut labels, &mut distances, &mut bounds, false);
                stale = false;
            }
            pulp::Arch::new().dispatch(UpdateCenters {
                x: &x,
                labels: &labels,
                distances: &distances,
                centers: &mut next,
            });
            let shift: f64 = (&next - &centers).norm_squared();
            bounds.centres_moved(&centers, &next);
            std::mem::swap(&mut centers, &mut next);
            let assigned = assign(&centers, &mut labels, &mut distances, &mut bounds, true);
            stale |= assigned.skipped;
            if !assigned.changed || shift <= tol {
                converged = true;
                break;
            }
        }
        if stale {
            // The inertia sums every sample's distance to its final centre.
            assign(&centers, &mut labels, &mut distances, &mut bounds, false);
        }
        let inertia = distances.iter().sum();
        for mut c in centers.column_iter_mut() {
            c += &offset;
        }
        Ok(Self {
            centers: centers.transpose(),
            labels,
            inertia,
            iterations,
            converged,
        })
    }

    /// Cluster centres, one row per cluster (K x M).
    pub fn centers(&self) -> &DMatrix<f64> {
        &self.centers
    }

    /// The cluster of each sample, in `0..K`.
    pub fn labels(&self) -> &[usize] {
        &self.labels
    }

    /// Sum of squared distances of the samples to their centres.
    pub fn inertia(&self) -> f64 {
        self.inertia
    }

    /// Lloyd iterations run.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Whether the labels or centres settled before `max_iter`.
    pub fn converged(&self) -> bool {
        self.converged
    }
}

fn check_data(data: &DMatrix<f64>, k: usize) -> Result<(), KMeansError> {
    if k == 0 {
        return Err(KMeansError::NoClusters);
    }
    if data.ncols() == 0 {
        return Err(KMeansError::NoDimensions);
    }
    if data.nrows() < k {
        return Err(KMeansError::TooFewSamples {
            samples: data.nrows(),
            clusters: k,
        });
    }
    check_finite(data)
}

/// The first non-finite entry of `data`, as an error.
pub(crate) fn check_finite(data: &DMatrix<f64>) -> Result<(), KMeansError> {
    let values = data.as_slice();
    // Whole chunks without a branch per value first: the data is finite but for a broken file.
    if values
        .chunks(256)
        .all(|chunk| chunk.iter().fold(true, |ok, v| ok & v.is_finite()))
    {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(KMeansError::NonFinite {
            row: i % data.nrows(),
            col: i / data.nrows(),
            value: values[i],
        }),
    }
}

/// The mean per-dimension variance of the data whose centred form is `x` (the mean of each
/// column's `Σ (v - mean)² / N`, each centred value the `v - mean` that sum squares).
fn mean_variance(x: &DMatrix<f64>) -> f64 {
    let n = x.nrows() as f64;
    let total: f64 = column_sums(x, |v| v * v).iter().map(|s| s / n).sum();
    total / x.ncols() as f64
}

/// Whether some cluster of `0..k` has no sample.
fn has_empty_cluster(labels: &[usize], k: usize) -> bool {
    let mut seen = vec![false; k];
    for &l in labels {
        seen[l] = true;
    }
    seen.contains(&false)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kmeans::blobs::blobs;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn finds_well_separated_clusters() {
        let truth_centers = [[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [10.0, 10.0]];
        let (data, truth) = blobs(&truth_centers, 50, 0.5, 1);
        let fit = KMeans::fit(&data, 4, &KMeansSettings::default()).unwrap();
        assert!(fit.converged());
        // Every true cluster maps to exactly one found cluster.
        let mut map = [usize::MAX; 4];
        for (&t, &l) in truth.iter().zip(fit.labels()) {
            if map[t] == usize::MAX {
                map[t] = l;
            }
            assert_eq!(map[t], l, "true cluster {t} split");
        }
        let mut found = map.to_vec();
        found.sort_unstable();
        assert_eq!(found, vec![0, 1, 2, 3]);
        for (t, c) in truth_centers.iter().enumerate() {
            let center = fit.centers().row(map[t]);
            assert!((center[0] - c[0]).abs() < 0.3 && (center[1] - c[1]).abs() < 0.3);
        }
        let inertia: f64 = (0..data.nrows())
            .map(|i| (data.row(i) - fit.centers().row(fit.labels()[i])).norm_squared())
            .sum();
        assert!((inertia - fit.inertia()).abs() < 1e-9 * inertia);
    }

    /// Lloyd's iterations with every distance computed, as before the bounds.
    fn without_bounds(data: &DMatrix<f64>, k: usize, settings: &KMeansSettings) -> KMeans {
        let offset = data.row_mean().transpose();
        let mut x = data.clone();
        for (mut col, o) in x.column_iter_mut().zip(offset.iter()) {
            col.add_scalar_mut(-o);
        }
        let mut centers = seed_plus_plus(&x, k, &mut ChaCha8Rng::seed_from_u64(settings.seed));
        let tol = settings.tol * mean_variance(&x);
        let (mut labels, mut distances) = (vec![0; x.nrows()], vec![0.0; x.nrows()]);
        let mut bounds = Bounds::new(&x, k);
        let mut assign = |centers: &DMatrix<f64>, labels: &mut [usize], distances: &mut [f64]| {
            pulp::Arch::new()
                .dispatch(Assign {
                    x: &x,
                    centers,
                    labels,
                    distances,
                    bounds: &mut bounds,
                    prune: false,
                })
                .changed
        };
        assign(&centers, &mut labels, &mut distances);
        let (mut iterations, mut converged) = (0, false);
        while iterations < settings.max_iter {
            iterations += 1;
            let mut next = centers.clone();
            pulp::Arch::new().dispatch(UpdateCenters {
                x: &x,
                labels: &labels,
                distances: &distances,
                centers: &mut next,
            });
            let shift = (&next - &centers).norm_squared();
            centers = next;
            if !assign(&centers, &mut labels, &mut distances) || shift <= tol {
                converged = true;
                break;
            }
        }
        for mut c in centers.column_iter_mut() {
            c += &offset;
        }
        KMeans {
            centers: centers.transpose(),
            labels,
            inertia: distances.iter().sum(),
            iterations,
            converged,
        }
    }

    /// Slow sweeps along curves, as a demonstration's samples lie: many Lloyd iterations.
    fn curves(n: usize, seed: u64) -> DMatrix<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, 0.02).unwrap();
        DMatrix::from_fn(n, 4, |r, c| {
            let t = (r % 250) as f64 / 250.0;
            let wave = match c {
                0 => t,
                1 => (3.0 * t).sin(),
                2 => (5.0 * t + (r / 250) as f64).cos(),
                _ => (t * 4.0).floor() / 4.0,
            };
            wave + noise.sample(&mut rng)
        })
    }

    #[test]
    fn bounds_leave_the_result_bit_for_bit() {
        let (blobs, _) = blobs(
            &[[0.0, 0.0], [1.5, 0.5], [0.5, 2.0], [2.0, 2.0]],
            70,
            0.8,
            4,
        );
        for (data, name) in [(curves(1000, 1), "curves"), (blobs, "blobs")] {
            let mut pruned_iterations = 0;
            for k in 1..=8 {
                for seed in 0..3 {
                    let settings = KMeansSettings {
                        seed,
                        ..Default::default()
                    };
                    let fit = KMeans::fit(&data, k, &settings).unwrap();
                    assert_eq!(fit, without_bounds(&data, k, &settings), "{name}, k = {k}");
                    pruned_iterations += fit.iterations();
                }
            }
            // The comparison saw many iterations, where the bounds had samples to skip.
            assert!(pruned_iterations > 100, "{name}: {pruned_iterations}");
        }
    }

    #[test]
    fn same_seed_same_result() {
        let (data, _) = blobs(&[[0.0, 0.0], [3.0, 1.0], [1.0, 4.0]], 40, 1.0, 2);
        let settings = KMeansSettings {
            seed: 7,
            ..Default::default()
        };
        let a = KMeans::fit(&data, 3, &settings).unwrap();
        let b = KMeans::fit(&data, 3, &settings).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn fewer_distinct_points_than_clusters() {
        // Three distinct points, four clusters: some cluster must stay empty or duplicate; the
        // fit still ends with every distinct point a centre.
        let data = DMatrix::from_row_slice(6, 1, &[0.0, 0.0, 0.0, 5.0, 5.0, 9.0]);
        let fit = KMeans::fit(&data, 4, &KMeansSettings::default()).unwrap();
        assert_eq!(fit.inertia(), 0.0);
        for v in [0.0, 5.0, 9.0] {
            assert!(
                fit.centers().iter().any(|c| *c == v),
                "{v} not a centre: {}",
                fit.centers()
            );
        }
    }

    #[test]
    fn bad_input_errors() {
        let data = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let s = KMeansSettings::default();
        assert_eq!(KMeans::fit(&data, 0, &s), Err(KMeansError::NoClusters));
        assert_eq!(
            KMeans::fit(&data, 3, &s),
            Err(KMeansError::TooFewSamples {
                samples: 2,
                clusters: 3
            })
        );
        let nan = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, f64::NAN, 2.0]);
        assert!(matches!(
            KMeans::fit(&nan, 1, &s),
            Err(KMeansError::NonFinite { row: 1, col: 0, .. })
        ));
        assert_eq!(
            KMeans::fit(&DMatrix::zeros(3, 0), 1, &s),
            Err(KMeansError::NoDimensions)
        );
    }
}
