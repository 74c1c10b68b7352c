//! Greedy k-means++ seeding.

use nalgebra::DMatrix;
use pulp::{Simd, WithSimd};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::distance::squared_distances;

/// Greedy k-means++ (Arthur & Vassilvitskii, with scikit-learn's `2 + ln k` local trials): each
/// new centre is the best of a few candidates drawn with probability proportional to the squared
/// distance to the nearest centre so far. `x` is N x M; the result is M x K. The candidates do
/// not depend on each other, so they are drawn first and scored in one pass over the data.
pub(super) fn seed_plus_plus(x: &DMatrix<f64>, k: usize, rng: &mut ChaCha8Rng) -> DMatrix<f64> {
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
