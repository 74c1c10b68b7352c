//! k-means clustering: greedy k-means++ seeding from a seeded RNG, then Lloyd iterations.
//!
//! Used to initialise EM (as scikit-learn's `GaussianMixture(init_params="kmeans")` does), and
//! usable alone. Data is one row per sample, one column per dimension.
//!
//! Speed: every loop runs over the samples of one dimension (a contiguous column), in chunks
//! that stay in L1, so the compiler vectorises it in the SIMD target pulp dispatches to; the
//! distances are exact `|x - c|²`, not the expansion through `x · c`.

use nalgebra::DMatrix;
use pulp::{Simd, WithSimd};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::columns::{centred, column_means, column_sums};
use crate::kmeans_bounds::Bounds;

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

/// Samples per chunk of the sample loops: a chunk's distances stay in L1.
const CHUNK: usize = 512;

/// SIMD vectors of samples per tile of [`squared_distances`]: four independent sums cover the
/// latency of the fused multiply-add.
const TILE_VECTORS: usize = 4;

/// `out[n] = |x_n - point|²` for the rows `start..start + out.len()` of `x` (N x M), a tile of
/// [`TILE_VECTORS`] SIMD vectors of samples at a time with the sums in registers across the
/// dimensions.
#[inline(always)]
fn squared_distances<S: Simd>(
    simd: S,
    x: &DMatrix<f64>,
    start: usize,
    point: &[f64],
    out: &mut [f64],
) {
    let n = x.nrows();
    let xs = x.as_slice();
    let tile = TILE_VECTORS * S::F64_LANES;
    let full = out.len() / tile * tile;
    let (tiles, _) = S::as_mut_simd_f64s(&mut out[..full]);
    for (t, vectors) in tiles.chunks_exact_mut(TILE_VECTORS).enumerate() {
        let first = start + t * tile;
        let mut acc = [simd.splat_f64s(0.0); TILE_VECTORS];
        let mut from_dim = &xs[first..];
        for &p in point {
            let (column, _) = S::as_simd_f64s(&from_dim[..tile]);
            from_dim = next_column(from_dim, n);
            let p = simd.splat_f64s(p);
            for (a, &v) in acc.iter_mut().zip(column) {
                let d = simd.sub_f64s(v, p);
                *a = simd.mul_add_e_f64s(d, d, *a);
            }
        }
        vectors.copy_from_slice(&acc);
    }
    for (offset, d) in out.iter_mut().enumerate().skip(full) {
        *d = point
            .iter()
            .enumerate()
            .map(|(i, &p)| (xs[i * n + start + offset] - p).powi(2))
            .sum();
    }
}

/// `from_dim` less one column of `n` samples: the same samples in the next dimension (empty past
/// the last). Stepping so, not by `i * n`, keeps multiplications out of the loop over dimensions
/// (with overflow checks on, each would be a checked `mul`).
#[inline(always)]
fn next_column(from_dim: &[f64], n: usize) -> &[f64] {
    from_dim.get(n..).unwrap_or_default()
}

/// Greedy k-means++ (Arthur & Vassilvitskii, with scikit-learn's `2 + ln k` local trials): each
/// new centre is the best of a few candidates drawn with probability proportional to the squared
/// distance to the nearest centre so far. `x` is N x M; the result is M x K. The candidates do
/// not depend on each other, so they are drawn first and scored in one pass over the data.
fn seed_plus_plus(x: &DMatrix<f64>, k: usize, rng: &mut ChaCha8Rng) -> DMatrix<f64> {
    let (n, m) = x.shape();
    let trials = 2 + (k as f64).ln().floor() as usize;
    let mut centers = DMatrix::zeros(m, k);
    let first = rng.random_range(0..n);
    centers.set_column(0, &x.row(first).transpose());
    let mut closest = vec![0.0; n];
    let mut potential = pulp::Arch::new().dispatch(NearestSoFar {
        x,
        candidates: &[first],
        closest: None,
        out: &mut closest,
    })[0];
    let mut candidates = Vec::with_capacity(trials);
    let mut candidate_dist = vec![0.0; trials * n];
    for c in 1..k {
        draw_proportional(&closest, potential, trials, rng, &mut candidates);
        let potentials = pulp::Arch::new().dispatch(NearestSoFar {
            x,
            candidates: &candidates,
            closest: Some(&closest),
            out: &mut candidate_dist,
        });
        // The first of the lowest.
        let best = (1..trials).fold(0, |best, t| {
            if potentials[t] < potentials[best] {
                t
            } else {
                best
            }
        });
        centers.set_column(c, &x.row(candidates[best]).transpose());
        closest.copy_from_slice(&candidate_dist[best * n..(best + 1) * n]);
        // `Σ closest`, summed as it was for the winner.
        potential = potentials[best];
    }
    centers
}

/// Samples per slice of [`NearestSoFar`]: a slice's samples stay in L1 while every candidate is
/// scored on them. A multiple of every tile width, so the samples split into tiles and a
/// remainder as in whole chunks.
const SCORE_SLICE: usize = 64;

/// For each candidate `t`, `out[t N + n] = min(closest[n], |x_n - x_candidate|²)` (no minimum
/// without `closest`); returns each candidate's `Σ_n out[t N + n]`, summed in sample order.
struct NearestSoFar<'a> {
    x: &'a DMatrix<f64>,
    candidates: &'a [usize],
    closest: Option<&'a [f64]>,
    out: &'a mut [f64],
}

impl WithSimd for NearestSoFar<'_> {
    type Output = Vec<f64>;

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Vec<f64> {
        let Self {
            x,
            candidates,
            closest,
            out,
        } = self;
        let n = x.nrows();
        let points: Vec<Vec<f64>> = candidates
            .iter()
            .map(|&c| x.row(c).iter().copied().collect())
            .collect();
        let mut potentials = vec![0.0; candidates.len()];
        for start in (0..n).step_by(SCORE_SLICE) {
            let end = (start + SCORE_SLICE).min(n);
            for (point, column) in points.iter().zip(out.chunks_exact_mut(n)) {
                let slice = &mut column[start..end];
                squared_distances(simd, x, start, point, slice);
                if let Some(closest) = closest {
                    for (d, &c) in slice.iter_mut().zip(&closest[start..end]) {
                        *d = d.min(c);
                    }
                }
            }
            // Each candidate's sum in sample order, the candidates' chains of additions side by
            // side.
            for i in start..end {
                for (potential, column) in potentials.iter_mut().zip(out.chunks_exact(n)) {
                    *potential += column[i];
                }
            }
        }
        potentials
    }
}

/// `count` indices into `out`, each drawn with probability `weights[i] / total` (uniform when
/// all weights are zero), one after the other from `rng`. The draws share one running sum of the
/// weights: each is the first index where it passes its target.
fn draw_proportional(
    weights: &[f64],
    total: f64,
    count: usize,
    rng: &mut ChaCha8Rng,
    out: &mut Vec<usize>,
) {
    out.clear();
    if total <= 0.0 {
        out.extend((0..count).map(|_| rng.random_range(0..weights.len())));
        return;
    }
    let targets: Vec<f64> = (0..count).map(|_| rng.random::<f64>() * total).collect();
    // Rounding may leave the running sum just below a target: the last sample with weight.
    let last = weights.iter().rposition(|w| *w > 0.0).unwrap_or(0);
    out.resize(count, last);
    let mut left = count;
    let mut drawn = vec![false; count];
    let mut acc = 0.0;
    for (i, w) in weights.iter().enumerate() {
        acc += w;
        for ((target, index), done) in targets.iter().zip(out.iter_mut()).zip(&mut drawn) {
            if !*done && acc > *target {
                (*index, *done) = (i, true);
                left -= 1;
            }
        }
        if left == 0 {
            break;
        }
    }
}

/// Labels each sample with its nearest centre (the first on ties), records that squared
/// distance and sets the sample's bounds; with `prune`, first moves the bounds by the centres'
/// last drifts and leaves alone each tile of samples whose bounds all say they stay.
struct Assign<'a> {
    x: &'a DMatrix<f64>,
    /// M x K.
    centers: &'a DMatrix<f64>,
    labels: &'a mut [usize],
    distances: &'a mut [f64],
    bounds: &'a mut Bounds,
    prune: bool,
}

/// What an [`Assign`] did.
#[derive(Clone, Copy, Default)]
struct Assigned {
    /// Some label changed.
    changed: bool,
    /// Some samples were left alone: their distances are to earlier centres.
    skipped: bool,
}

/// Whether the bounds say every sample of the tile `range` keeps its label: vector by vector
/// when they all have one label (most tiles: the samples are consecutive in time).
#[inline(always)]
fn tile_stays<S: Simd>(
    simd: S,
    bounds: &mut Bounds,
    range: std::ops::Range<usize>,
    labels: &[usize],
) -> bool {
    let label = labels[range.start];
    if labels[range.clone()]
        .iter()
        .fold(true, |same, &l| same & (l == label))
    {
        bounds.all_stay_with(simd, range, label)
    } else {
        bounds.all_stay(range, labels)
    }
}

/// Whether some cluster of `0..k` has no sample.
fn has_empty_cluster(labels: &[usize], k: usize) -> bool {
    let mut seen = vec![false; k];
    for &l in labels {
        seen[l] = true;
    }
    seen.contains(&false)
}

impl WithSimd for Assign<'_> {
    type Output = Assigned;

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Assigned {
        let Self {
            x,
            centers,
            labels,
            distances,
            bounds,
            prune,
        } = self;
        let n = x.nrows();
        let xs = x.as_slice();
        let tile = TILE_VECTORS * S::F64_LANES;
        let mut d = [0.0; CHUNK];
        let mut best = [0_u32; CHUNK];
        let mut second = [0.0; CHUNK];
        let mut tile_near = [0.0; TILE_VECTORS * 8];
        let mut tile_second = [0.0; TILE_VECTORS * 8];
        let mut tile_labels = [0.0; TILE_VECTORS * 8];
        let mut done = Assigned::default();
        for (start, best_d) in (0..).step_by(CHUNK).zip(distances.chunks_mut(CHUNK)) {
            let len = best_d.len();
            let full = len / tile * tile;
            // Whole tiles: every centre's distance in registers, the nearest and the next kept by
            // selects (which centre wins is data, not a pattern), the same sums as
            // `squared_distances`.
            for t in 0..full / tile {
                let first = start + t * tile;
                if prune && tile_stays(simd, bounds, first..first + tile, labels) {
                    done.skipped = true;
                    continue;
                }
                let mut near = [simd.splat_f64s(f64::INFINITY); TILE_VECTORS];
                let mut next = [simd.splat_f64s(f64::INFINITY); TILE_VECTORS];
                let mut label = [simd.splat_f64s(0.0); TILE_VECTORS];
                for (c, center) in centers.column_iter().enumerate() {
                    let mut acc = [simd.splat_f64s(0.0); TILE_VECTORS];
                    let mut from_dim = &xs[first..];
                    for &p in center.iter() {
                        let (column, _) = S::as_simd_f64s(&from_dim[..tile]);
                        from_dim = next_column(from_dim, n);
                        let p = simd.splat_f64s(p);
                        for (a, &v) in acc.iter_mut().zip(column) {
                            let d = simd.sub_f64s(v, p);
                            *a = simd.mul_add_e_f64s(d, d, *a);
                        }
                    }
                    let c = simd.splat_f64s(c as f64);
                    for v in 0..TILE_VECTORS {
                        let closer = simd.less_than_f64s(acc[v], near[v]);
                        let below_next = simd.less_than_f64s(acc[v], next[v]);
                        let runner_up = simd.select_f64s(below_next, acc[v], next[v]);
                        next[v] = simd.select_f64s(closer, near[v], runner_up);
                        near[v] = simd.select_f64s(closer, acc[v], near[v]);
                        label[v] = simd.select_f64s(closer, c, label[v]);
                    }
                }
                let (out, _) = S::as_mut_simd_f64s(&mut tile_near[..tile]);
                out.copy_from_slice(&near);
                let (out, _) = S::as_mut_simd_f64s(&mut tile_second[..tile]);
                out.copy_from_slice(&next);
                let (out, _) = S::as_mut_simd_f64s(&mut tile_labels[..tile]);
                out.copy_from_slice(&label);
                best_d[t * tile..(t + 1) * tile].copy_from_slice(&tile_near[..tile]);
                for j in 0..tile {
                    // A centre index, exact in an f64.
                    let l = tile_labels[j] as usize;
                    done.changed |= labels[first + j] != l;
                    labels[first + j] = l;
                    bounds.set(first + j, tile_near[j], tile_second[j]);
                }
            }
            // The rest of the chunk: centre by centre, as `squared_distances` does it.
            let rest_len = len - full;
            let rest_start = start + full;
            if rest_len == 0 {
                continue;
            }
            if prune && bounds.all_stay(rest_start..start + len, labels) {
                done.skipped = true;
                continue;
            }
            let rest = &mut best_d[full..];
            rest.fill(f64::INFINITY);
            second[..rest_len].fill(f64::INFINITY);
            for (c, center) in centers.column_iter().enumerate() {
                let d = &mut d[..rest_len];
                squared_distances(simd, x, rest_start, center.as_slice(), d);
                let c = c as u32;
                for (((b, l), s), &dc) in rest
                    .iter_mut()
                    .zip(&mut best[..rest_len])
                    .zip(&mut second[..rest_len])
                    .zip(d.iter())
                {
                    let closer = dc < *b;
                    *s = if closer { *b } else { s.min(dc) };
                    *l = if closer { c } else { *l };
                    *b = if closer { dc } else { *b };
                }
            }
            for j in 0..rest_len {
                let l = best[j] as usize;
                done.changed |= labels[rest_start + j] != l;
                labels[rest_start + j] = l;
                bounds.set(rest_start + j, rest[j], second[j]);
            }
        }
        done
    }
}

/// Centres as the means of their samples. A cluster left empty takes the sample farthest from
/// its own centre (scikit-learn's rule), taken from a cluster that keeps at least one sample.
struct UpdateCenters<'a> {
    x: &'a DMatrix<f64>,
    labels: &'a [usize],
    distances: &'a [f64],
    /// M x K.
    centers: &'a mut DMatrix<f64>,
}

/// Lanes of the partial sums of the centre update (8: one AVX-512 vector, two AVX2 ones).
const LANES: usize = 8;

/// `Σ values` in [`LANES`] partial sums, so the loop vectorises.
#[inline(always)]
fn sum_in_lanes(values: &[f64]) -> f64 {
    let (chunks, rest) = values.as_chunks::<LANES>();
    let mut acc = [0.0; LANES];
    for chunk in chunks {
        for (a, v) in acc.iter_mut().zip(chunk) {
            *a += v;
        }
    }
    acc.iter().sum::<f64>() + rest.iter().sum::<f64>()
}

impl WithSimd for UpdateCenters<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _: S) {
        let Self {
            x,
            labels,
            distances,
            centers,
        } = self;
        let k = centers.ncols();
        let n = labels.len();
        let xs = x.as_slice();
        let mut counts = vec![0_usize; k];
        centers.fill(0.0);
        // Run by run of equal labels (long ones: the samples are consecutive in time), each
        // dimension's run a contiguous slice.
        let mut start = 0;
        while let Some(&c) = labels.get(start) {
            let len = labels[start..].iter().take_while(|&&l| l == c).count();
            for (i, sum) in centers.column_mut(c).iter_mut().enumerate() {
                *sum += sum_in_lanes(&xs[i * n + start..i * n + start + len]);
            }
            counts[c] += len;
            start += len;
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
                    let sample = x.row(i).transpose();
                    let mut from = centers.column_mut(old);
                    from -= &sample;
                    counts[old] -= 1;
                    centers.set_column(c, &sample);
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
    fn assignment_is_the_same_at_every_lane_width() {
        // 3 x 50 samples: whole tiles at every width and a remainder at most.
        let (data, _) = blobs(&[[0.0, 0.0], [3.0, 1.0], [1.0, 4.0]], 50, 1.0, 3);
        let centers = DMatrix::from_column_slice(2, 3, &[0.1, 0.2, 2.9, 1.1, 0.8, 3.7]);
        let run = |simd: &dyn Fn(Assign) -> Assigned| {
            let mut labels = vec![usize::MAX; data.nrows()];
            let mut distances = vec![0.0; data.nrows()];
            let changed = simd(Assign {
                x: &data,
                centers: &centers,
                labels: &mut labels,
                distances: &mut distances,
                bounds: &mut Bounds::new(&data, 3),
                prune: false,
            })
            .changed;
            (changed, labels, distances)
        };
        let expected = run(&|a| a.with_simd(pulp::Scalar::new()));
        for (c, (&label, &d)) in expected.1.iter().zip(&expected.2).enumerate() {
            let sample = data.row(c).transpose();
            let exact = |k: usize| (&sample - centers.column(k)).norm_squared();
            assert!((0..3).all(|k| exact(label) <= exact(k)));
            assert!((d - exact(label)).abs() < 1e-12);
        }
        let widths: [&dyn Fn(Assign) -> Assigned; 3] = [
            &|a| a.with_simd(pulp::Scalar256b),
            &|a| a.with_simd(pulp::Scalar512b),
            &|a| pulp::Arch::new().dispatch(a),
        ];
        for width in widths {
            let got = run(width);
            assert_eq!(got.1, expected.1);
            for (a, b) in got.2.iter().zip(&expected.2) {
                assert!((a - b).abs() < 1e-12);
            }
        }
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
