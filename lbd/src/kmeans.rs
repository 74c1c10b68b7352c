//! k-means clustering: greedy k-means++ seeding from a seeded RNG, then Lloyd iterations.
//!
//! Used to initialise EM (as scikit-learn's `GaussianMixture(init_params="kmeans")` does), and
//! usable alone. Data is one row per sample, one column per dimension.

use faer::linalg::matmul::matmul;
use faer::{Accum, Par};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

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
        // Centred (distances are shift-invariant; the expansion in `Assigner` is better
        // conditioned near the origin), one contiguous column per sample.
        let offset = data.row_mean().transpose();
        let mut samples = data.transpose();
        for mut s in samples.column_iter_mut() {
            s -= &offset;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        let mut centers = seed_plus_plus(&samples, k, &mut rng);
        let tol = settings.tol * mean_variance(data);

        let n = samples.ncols();
        let mut labels = vec![0_usize; n];
        let mut distances = vec![0.0_f64; n];
        let mut assigner = Assigner::new(&samples, k);
        assigner.assign(&samples, &centers, &mut labels, &mut distances);
        let mut next = centers.clone();
        let mut iterations = 0;
        let mut converged = false;
        while iterations < settings.max_iter {
            iterations += 1;
            update_centers(&samples, &labels, &distances, &mut next);
            let shift: f64 = (&next - &centers).norm_squared();
            std::mem::swap(&mut centers, &mut next);
            let changed = assigner.assign(&samples, &centers, &mut labels, &mut distances);
            if !changed || shift <= tol {
                converged = true;
                break;
            }
        }
        // Exact distances for the reported inertia.
        let inertia = samples
            .column_iter()
            .zip(&labels)
            .map(|(s, &l)| squared_distance(s.as_slice(), centers.column(l).as_slice()))
            .sum();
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
    match data.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(KMeansError::NonFinite {
            row: i % data.nrows(),
            col: i / data.nrows(),
            value: data[i],
        }),
    }
}

fn mean_variance(data: &DMatrix<f64>) -> f64 {
    let n = data.nrows() as f64;
    let total: f64 = data
        .column_iter()
        .map(|c| {
            let mean = c.mean();
            c.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n
        })
        .sum();
    total / data.ncols() as f64
}

fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

/// Greedy k-means++ (Arthur & Vassilvitskii, with scikit-learn's `2 + ln k` local trials): each
/// new centre is the best of a few candidates drawn with probability proportional to the squared
/// distance to the nearest centre so far. `samples` is M x N; the result is M x K.
fn seed_plus_plus(samples: &DMatrix<f64>, k: usize, rng: &mut ChaCha8Rng) -> DMatrix<f64> {
    let (m, n) = samples.shape();
    let trials = 2 + (k as f64).ln().floor() as usize;
    let mut centers = DMatrix::zeros(m, k);
    let first = rng.random_range(0..n);
    centers.set_column(0, &samples.column(first));
    let mut closest: Vec<f64> = samples
        .column_iter()
        .map(|s| squared_distance(s.as_slice(), samples.column(first).as_slice()))
        .collect();
    let mut candidate_dist = vec![0.0; n];
    let mut best_dist = vec![0.0; n];
    for c in 1..k {
        let potential: f64 = closest.iter().sum();
        let mut best: Option<(usize, f64)> = None;
        for _ in 0..trials {
            let candidate = draw_proportional(&closest, potential, rng);
            let cand = samples.column(candidate);
            for (d, (s, old)) in candidate_dist
                .iter_mut()
                .zip(samples.column_iter().zip(&closest))
            {
                *d = old.min(squared_distance(s.as_slice(), cand.as_slice()));
            }
            let pot: f64 = candidate_dist.iter().sum();
            if best.is_none_or(|(_, p)| pot < p) {
                best = Some((candidate, pot));
                best_dist.copy_from_slice(&candidate_dist);
            }
        }
        if let Some((index, _)) = best {
            centers.set_column(c, &samples.column(index));
            closest.copy_from_slice(&best_dist);
        }
    }
    centers
}

/// An index drawn with probability `weights[i] / total`; uniform when all weights are zero.
fn draw_proportional(weights: &[f64], total: f64, rng: &mut ChaCha8Rng) -> usize {
    if total <= 0.0 {
        return rng.random_range(0..weights.len());
    }
    let target = rng.random::<f64>() * total;
    let mut acc = 0.0;
    for (i, w) in weights.iter().enumerate() {
        acc += w;
        if acc > target {
            return i;
        }
    }
    // Rounding left `acc` just below `target`: the last sample with weight.
    weights.iter().rposition(|w| *w > 0.0).unwrap_or(0)
}

/// Nearest-centre assignment by `|x - c|² = |x|² - 2 x·c + |c|²`, the `x·c` for all pairs
/// from one product (as scikit-learn does).
struct Assigner {
    norms: Vec<f64>,
    /// `Cᵀ X`, K x N.
    gram: DMatrix<f64>,
}

impl Assigner {
    fn new(samples: &DMatrix<f64>, k: usize) -> Self {
        Self {
            norms: samples.column_iter().map(|s| s.norm_squared()).collect(),
            gram: DMatrix::zeros(k, samples.ncols()),
        }
    }

    /// Labels each sample with its nearest centre; returns whether any label changed.
    fn assign(
        &mut self,
        samples: &DMatrix<f64>,
        centers: &DMatrix<f64>,
        labels: &mut [usize],
        distances: &mut [f64],
    ) -> bool {
        let (m, k) = centers.shape();
        let n = samples.ncols();
        matmul(
            faer::MatMut::from_column_major_slice_mut(self.gram.as_mut_slice(), k, n),
            Accum::Replace,
            faer::MatRef::from_column_major_slice(centers.as_slice(), m, k).transpose(),
            faer::MatRef::from_column_major_slice(samples.as_slice(), m, n),
            1.0,
            Par::Seq,
        );
        let center_norms: Vec<f64> = centers.column_iter().map(|c| c.norm_squared()).collect();
        let mut changed = false;
        for (((g, x_norm), label), dist) in self
            .gram
            .as_slice()
            .chunks_exact(k)
            .zip(&self.norms)
            .zip(labels.iter_mut())
            .zip(distances.iter_mut())
        {
            let (mut best, mut best_d) = (0, f64::INFINITY);
            for (c, (dot, c_norm)) in g.iter().zip(&center_norms).enumerate() {
                let d = c_norm - 2.0 * dot;
                // Selects, not branches: which centre wins is data, not a pattern.
                let closer = d < best_d;
                best = if closer { c } else { best };
                best_d = if closer { d } else { best_d };
            }
            changed |= *label != best;
            *label = best;
            *dist = (best_d + x_norm).max(0.0);
        }
        changed
    }
}

/// Centres as the means of their samples. A cluster left empty takes the sample farthest from
/// its own centre (scikit-learn's rule), taken from a cluster that keeps at least one sample.
fn update_centers(
    samples: &DMatrix<f64>,
    labels: &[usize],
    distances: &[f64],
    centers: &mut DMatrix<f64>,
) {
    let (m, k) = centers.shape();
    let mut counts = vec![0_usize; k];
    centers.fill(0.0);
    let sums = centers.as_mut_slice();
    for (s, &label) in samples.as_slice().chunks_exact(m).zip(labels) {
        for (acc, v) in sums[label * m..(label + 1) * m].iter_mut().zip(s) {
            *acc += v;
        }
        counts[label] += 1;
    }
    let mut taken: Vec<usize> = Vec::new();
    for c in 0..k {
        if counts[c] == 0 {
            let farthest = distances
                .iter()
                .enumerate()
                .filter(|(i, _)| !taken.contains(i) && counts[labels[*i]] > 1)
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(i, _)| i);
            if let Some(i) = farthest {
                taken.push(i);
                // Move the sample out of its old cluster into the empty one.
                let old = labels[i];
                let mut from = centers.column_mut(old);
                from -= samples.column(i);
                counts[old] -= 1;
                centers.set_column(c, &samples.column(i));
                counts[c] = 1;
            }
        }
    }
    for (mut center, &count) in centers.column_iter_mut().zip(&counts) {
        if count > 0 {
            center /= count as f64;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_distr::{Distribution, Normal};

    fn blobs(centers: &[[f64; 2]], per: usize, sd: f64, seed: u64) -> (DMatrix<f64>, Vec<usize>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, sd).unwrap();
        let n = centers.len() * per;
        let mut data = DMatrix::zeros(n, 2);
        let mut truth = Vec::with_capacity(n);
        for (c, center) in centers.iter().enumerate() {
            for i in 0..per {
                let row = c * per + i;
                data[(row, 0)] = center[0] + noise.sample(&mut rng);
                data[(row, 1)] = center[1] + noise.sample(&mut rng);
                truth.push(c);
            }
        }
        (data, truth)
    }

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
