//! One EM pass over the data: the E-step's responsibilities and log-likelihood and the M-step's
//! sufficient statistics, block by block, and the M-step from those statistics.
//!
//! On the features `z = [1, x, vech(x xᵀ)]` of each block of samples the E-step's quadratic forms
//! for all components are one product `Z Θ` and the M-step's statistics `Σ r z` one product
//! `Zᵀ R` (kernels in `kernels.rs`, which form `z` in registers from the block's samples). The caller centres the data first
//! (EM is shift-equivariant and `reg_covar` shift-invariant), which keeps these uncentred moments
//! well conditioned.

use std::time::{Duration, Instant};

use nalgebra::{DMatrix, DVector};
use pulp::{Simd, WithSimd};

use super::kernels::{self, Block, MAX_LANES, TILE_VECTORS};
use crate::gmm::{Gmm, GmmError, precision_cholesky_of};

/// Samples per block: the block's samples (`BLOCK x (M + 1)`, 24 kB at M = 11) and its
/// responsibilities (12 kB at K = 6) stay in L1 and L2 between the E-step's product and the
/// M-step's. Measured on Skylake-SP with AVX-512: 128 left the M-step's runs too short to cover
/// their setup (0.36 against 0.29 ms per iteration), 512 spilled further (0.46 ms).
const BLOCK: usize = 256;

/// How M-step weights are normalised: scikit-learn divides by `N` at the k-means start and by
/// `Σ n_k` afterwards.
#[derive(Clone, Copy)]
pub(crate) enum Normalise {
    BySamples(usize),
    BySum,
}

/// Buffers reused by every pass.
pub(crate) struct Workspace {
    m: usize,
    k: usize,
    /// Features per sample, `1 + M + M(M+1)/2`.
    p: usize,
    /// Samples per block buffer: [`BLOCK`] or fewer, a whole number of the widest tiles.
    rows: usize,
    /// The block's augmented samples `[1, x]`, `M + 1` columns of `rows` (`kernels::Block`).
    x: Vec<f64>,
    /// Block log-densities, then responsibilities: `k` columns of `rows`.
    q: Vec<f64>,
    /// The coefficients of `ln(w_k N(x | μ_k, Σ_k))` on `z`, `p x k` row-major, packed by
    /// component run (`kernels::pack_theta`).
    theta: Vec<f64>,
    packed_theta: Vec<f64>,
    /// Per-lane partial sums of `Σ r z`, `p x k` vectors of [`MAX_LANES`] slots.
    lanes: Vec<f64>,
    /// Sufficient statistics `Σ_n r_nk z_n`, `P x K`.
    stats: DMatrix<f64>,
    /// The block's components with any nonzero responsibility.
    active: Vec<usize>,
    row_max: Vec<f64>,
    row_sum: Vec<f64>,
    /// Samples times components that went through the M-step's product, padding included,
    /// since the workspace was made (for FLOP counts).
    pub(crate) accumulated: usize,
    /// Samples times runs of those components (each run forms the features anew).
    pub(crate) accumulated_runs: usize,
    /// f64 lanes of the SIMD target the last pass ran in.
    pub(crate) simd_lanes: usize,
}

/// Where a pass's responsibilities come from.
#[derive(Clone, Copy)]
enum Responsibilities<'a> {
    /// The current model's posteriors (in `theta`); `accumulate` also gathers the statistics.
    Posterior { accumulate: bool },
    /// One-hot labels (the k-means start).
    Labels(&'a [usize]),
}

impl Workspace {
    pub(crate) fn new(n: usize, m: usize, k: usize) -> Self {
        let p = 1 + m + m * (m + 1) / 2;
        let tile = TILE_VECTORS * MAX_LANES;
        let rows = BLOCK.min(n.div_ceil(tile) * tile);
        Self {
            m,
            k,
            p,
            rows,
            x: vec![0.0; rows * (m + 1)],
            q: vec![0.0; rows * k],
            theta: vec![0.0; p * k],
            packed_theta: Vec::with_capacity(p * k),
            lanes: vec![0.0; p * k * MAX_LANES],
            stats: DMatrix::zeros(p, k),
            active: Vec::with_capacity(k),
            row_max: vec![0.0; rows],
            row_sum: vec![0.0; rows],
            accumulated: 0,
            accumulated_runs: 0,
            simd_lanes: 1,
        }
    }

    /// Total log-likelihood of `model` on `x`; with `accumulate`, also the M-step statistics.
    pub(crate) fn pass(&mut self, x: &DMatrix<f64>, model: &Gmm, accumulate: bool) -> f64 {
        self.set_theta(model);
        pulp::Arch::new().dispatch(Pass {
            ws: self,
            x,
            source: Responsibilities::Posterior { accumulate },
            times: None,
        })
    }

    /// [`Self::pass`] with the statistics, adding each stage's wall time to `times`.
    pub(crate) fn timed_pass(
        &mut self,
        x: &DMatrix<f64>,
        model: &Gmm,
        times: &mut StageTimes,
    ) -> f64 {
        self.set_theta(model);
        pulp::Arch::new().dispatch(Pass {
            ws: self,
            x,
            source: Responsibilities::Posterior { accumulate: true },
            times: Some(times),
        })
    }

    /// The initial mixture from hard labels (scikit-learn's k-means start).
    pub(crate) fn initial_from_labels(
        &mut self,
        x: &DMatrix<f64>,
        labels: &[usize],
        reg_covar: f64,
    ) -> Result<Gmm, GmmError> {
        pulp::Arch::new().dispatch(Pass {
            ws: self,
            x,
            source: Responsibilities::Labels(labels),
            times: None,
        });
        self.m_step(reg_covar, 0, Normalise::BySamples(x.nrows()))
    }

    /// Writes samples `start..start + b` of `x`, with the leading 1, into the block's columns,
    /// zero past `b` to a whole tile; returns the samples written, padding included.
    fn load_block(&mut self, x: &DMatrix<f64>, start: usize, b: usize, lanes: usize) -> usize {
        let (n, rows) = (x.nrows(), self.rows);
        let padded = b.div_ceil(TILE_VECTORS * lanes) * TILE_VECTORS * lanes;
        let (ones, dims) = self.x.split_at_mut(rows);
        ones[..b].fill(1.0);
        ones[b..padded].fill(0.0);
        for (column, source) in dims
            .chunks_exact_mut(rows)
            .zip(x.as_slice().chunks_exact(n))
        {
            column[..b].copy_from_slice(&source[start..start + b]);
            column[b..padded].fill(0.0);
        }
        padded
    }

    /// `stats` from the per-lane sums of a pass.
    fn reduce_lanes(&mut self, lanes: usize) {
        let k = self.k;
        for (i, slots) in self.lanes.chunks_exact(lanes).take(self.p * k).enumerate() {
            self.stats[(i / k, i % k)] = slots.iter().sum();
        }
    }

    /// `theta` and its packed form for `model`: `ln(w N(x)) = log_norm - q(x)/2` with the
    /// quadratic form `q` expanded on `z`.
    fn set_theta(&mut self, model: &Gmm) {
        let (m, k) = (self.m, self.k);
        let log_norms = model.log_norms();
        for (c, (u, mu)) in model
            .precision_cholesky()
            .iter()
            .zip(model.means())
            .enumerate()
        {
            let precision = u * u.transpose();
            let pm = &precision * mu;
            let theta = &mut self.theta;
            theta[c] = log_norms[c] - 0.5 * mu.dot(&pm);
            for i in 0..m {
                theta[(1 + i) * k + c] = pm[i];
            }
            let mut f = 1 + m;
            for i in 0..m {
                for j in i..m {
                    theta[f * k + c] = if i == j { -0.5 } else { -1.0 } * precision[(i, j)];
                    f += 1;
                }
            }
        }
        kernels::pack_theta(&self.theta, self.p, k, &mut self.packed_theta);
    }

    /// The mixture from the accumulated statistics, as scikit-learn's
    /// `_estimate_gaussian_parameters`: `n_k = Σ r + 10 ε`, `μ = Σ r x / n_k`,
    /// `Σ = Σ r (x - μ)(x - μ)ᵀ / n_k + reg_covar I`.
    pub(crate) fn m_step(
        &self,
        reg_covar: f64,
        iteration: usize,
        normalise: Normalise,
    ) -> Result<Gmm, GmmError> {
        let (m, k) = (self.m, self.k);
        let mut counts = DVector::zeros(k);
        let mut means = Vec::with_capacity(k);
        let mut covariances = Vec::with_capacity(k);
        let mut precision_cholesky = Vec::with_capacity(k);
        for c in 0..k {
            let s = self.stats.column(c);
            let nk = s[0] + 10.0 * f64::EPSILON;
            counts[c] = nk;
            let mu = DVector::from_iterator(m, (0..m).map(|i| s[1 + i] / nk));
            let mut cov = DMatrix::zeros(m, m);
            let mut idx = 1 + m;
            for i in 0..m {
                for j in i..m {
                    let v = s[idx] / nk - mu[i] * mu[j];
                    cov[(i, j)] = v;
                    cov[(j, i)] = v;
                    idx += 1;
                }
            }
            snap_rounding_noise(&mut cov, &s, nk);
            for i in 0..m {
                cov[(i, i)] += reg_covar;
            }
            let not_pd = GmmError::NotPositiveDefinite {
                component: c,
                iteration: Some(iteration),
            };
            precision_cholesky.push(precision_cholesky_of(&cov).ok_or(not_pd)?);
            means.push(mu);
            covariances.push(cov);
        }
        let total = match normalise {
            Normalise::BySamples(n) => n as f64,
            Normalise::BySum => counts.sum(),
        };
        Ok(Gmm::assemble(
            counts / total,
            means,
            covariances,
            precision_cholesky,
        ))
    }
}

/// Wall time of each stage of the passes it was given to, summed.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Copying each block of samples, with the leading 1, into whole SIMD vectors.
    pub block: Duration,
    /// The E-step's product `Z Θ`.
    pub forms: Duration,
    /// Log-sum-exp and normalisation into responsibilities.
    pub responsibilities: Duration,
    /// The M-step's product `Zᵀ R`.
    pub accumulate: Duration,
}

/// Adds the time since `*mark` to `total` and moves the mark, when timing.
#[inline(always)]
fn lap(
    timing: &mut Option<(&mut StageTimes, Instant)>,
    stage: fn(&mut StageTimes) -> &mut Duration,
) {
    if let Some((times, mark)) = timing {
        let now = Instant::now();
        *stage(times) += now - *mark;
        *mark = now;
    }
}

/// One pass over the data in the best SIMD target the CPU has.
struct Pass<'a> {
    ws: &'a mut Workspace,
    x: &'a DMatrix<f64>,
    source: Responsibilities<'a>,
    times: Option<&'a mut StageTimes>,
}

impl WithSimd for Pass<'_> {
    type Output = f64;

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> f64 {
        let Self {
            ws,
            x,
            source,
            times,
        } = self;
        let mut timing = times.map(|t| (t, Instant::now()));
        let lanes = S::F64_LANES;
        let (p, k, column) = (ws.p, ws.k, ws.rows);
        let accumulate = match source {
            Responsibilities::Posterior { accumulate } => accumulate,
            Responsibilities::Labels(_) => true,
        };
        ws.lanes.fill(0.0);
        ws.simd_lanes = lanes;
        let mut total = 0.0;
        let mut start = 0;
        while start < x.nrows() {
            let b = column.min(x.nrows() - start);
            let padded = ws.load_block(x, start, b, lanes);
            lap(&mut timing, |t| &mut t.block);
            let (samples, _) = S::as_simd_f64s(&ws.x);
            let block = Block {
                x: samples,
                dims: ws.m + 1,
                column: column / lanes,
                len: padded / lanes,
            };
            match source {
                Responsibilities::Posterior { .. } => {
                    let (q, _) = S::as_mut_simd_f64s(&mut ws.q);
                    kernels::quadratic_forms(simd, block, &ws.packed_theta, k, q);
                    lap(&mut timing, |t| &mut t.forms);
                    // pulp's SIMD targets (AVX2 with FMA, NEON) fuse multiply-adds; its scalar
                    // fallback may lack FMA, where `mul_add` is a library call.
                    let fused = lanes > 1;
                    total += kernels::responsibilities(
                        &mut ws.q,
                        column,
                        k,
                        b,
                        [&mut ws.row_max, &mut ws.row_sum],
                        fused,
                    );
                }
                Responsibilities::Labels(labels) => {
                    ws.q.fill(0.0);
                    for (r, &label) in labels[start..start + b].iter().enumerate() {
                        ws.q[label * column + r] = 1.0;
                    }
                }
            }
            lap(&mut timing, |t| &mut t.responsibilities);
            if accumulate {
                find_active(&ws.q, column, k, b, &mut ws.active);
                let (r, _) = S::as_simd_f64s(&ws.q);
                let (sums, _) = S::as_mut_simd_f64s(&mut ws.lanes[..p * k * lanes]);
                kernels::accumulate(simd, block, r, &ws.active, k, sums);
                ws.accumulated += ws.active.len() * padded;
                if !ws.active.is_empty() {
                    ws.accumulated_runs += kernels::groups(ws.active.len()).count() * padded;
                }
                lap(&mut timing, |t| &mut t.accumulate);
            }
            start += b;
        }
        if accumulate {
            ws.reduce_lanes(lanes);
        }
        total
    }
}

/// The components with a nonzero responsibility among the first `b` of `q`'s `k` columns (each
/// `column` long).
fn find_active(q: &[f64], column: usize, k: usize, b: usize, active: &mut Vec<usize>) {
    active.clear();
    active.extend((0..k).filter(|c| {
        let r = &q[c * column..c * column + b];
        // A column is most often nonzero at its first sample or zero throughout: the test of the
        // whole has no early exit, so it runs a vector at a time.
        r.first().is_some_and(|r| *r != 0.0) || r.iter().fold(false, |any, r| any | (*r != 0.0))
    }));
}

/// Relative resolution of a variance computed as `E[x²] - E[x]²` from sums over many samples.
const MOMENT_RESOLUTION: f64 = 1e3 * f64::EPSILON;

/// A variance below the resolution of `E[x²] - E[x]²` is rounding noise of an exactly constant
/// coordinate (a gripper state within one component, say): set it, and its covariances, to zero,
/// so that without `reg_covar` it fails the Cholesky test as scikit-learn's centred sum does.
fn snap_rounding_noise(cov: &mut DMatrix<f64>, stats: &nalgebra::DVectorView<f64>, nk: f64) {
    let m = cov.nrows();
    let mut idx = 1 + m;
    for i in 0..m {
        let second_moment = stats[idx] / nk;
        if cov[(i, i)] <= MOMENT_RESOLUTION * second_moment {
            cov.row_mut(i).fill(0.0);
            cov.column_mut(i).fill(0.0);
        }
        idx += m - i;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{dmatrix, dvector};

    /// Responsibilities straight from the densities, and `Σ r z` summed sample by sample.
    fn expected_stats(x: &DMatrix<f64>, model: &Gmm) -> DMatrix<f64> {
        let (m, k) = (x.ncols(), model.n_components());
        let p = 1 + m + m * (m + 1) / 2;
        let mut stats = DMatrix::zeros(p, k);
        for row in x.row_iter() {
            let sample: Vec<f64> = row.iter().copied().collect();
            let total = model.log_density(&sample).unwrap();
            let mut z = vec![1.0];
            z.extend(&sample);
            for i in 0..m {
                for j in i..m {
                    z.push(sample[i] * sample[j]);
                }
            }
            for c in 0..k {
                let one = Gmm::from_parts(
                    dvector![1.0],
                    vec![model.means()[c].clone()],
                    vec![model.covariances()[c].clone()],
                )
                .unwrap();
                let r = (model.weights()[c].ln() + one.log_density(&sample).unwrap() - total).exp();
                for (s, zf) in stats.column_mut(c).iter_mut().zip(&z) {
                    *s += r * zf;
                }
            }
        }
        stats
    }

    #[test]
    fn pass_statistics_match_the_definition() {
        // Three components, two of them 1e4 apart: blocks of the sorted far samples give the
        // others responsibilities of exactly zero, so the packed product runs too.
        let model = Gmm::from_parts(
            dvector![0.3, 0.3, 0.4],
            vec![dvector![0.0, 0.0], dvector![1.0, 0.5], dvector![1e4, 0.0]],
            vec![
                dmatrix![1.0, 0.2; 0.2, 0.5],
                dmatrix![0.5, 0.0; 0.0, 0.8],
                dmatrix![2.0, 0.1; 0.1, 1.0],
            ],
        )
        .unwrap();
        let n = 2 * BLOCK + 37;
        let x = DMatrix::from_fn(n, 2, |r, c| {
            let wiggle = ((r * 7 + c * 3) % 11) as f64 / 5.0 - 1.0;
            if r < n / 2 {
                wiggle
            } else if c == 0 {
                1e4 + wiggle
            } else {
                wiggle
            }
        });
        let expected = expected_stats(&x, &model);
        let exact = model.log_likelihood(&x).unwrap();
        let check = |(total, stats): (f64, DMatrix<f64>), target: &str| {
            let scale = expected.amax();
            assert!(
                (&stats - &expected).amax() < 1e-9 * scale,
                "{target}: {stats}\nvs\n{expected}"
            );
            assert!((total - exact).abs() < 1e-9 * exact.abs(), "{target}");
        };
        let mut ws = Workspace::new(n, 2, 3);
        let total = ws.pass(&x, &model, true);
        check((total, ws.stats.clone()), "dispatched");
        // Every lane width pulp can dispatch to, emulated, whatever this CPU has.
        check(pass_in(pulp::Scalar::new(), &x, &model), "scalar");
        check(pass_in(pulp::Scalar128b, &x, &model), "2 lanes");
        check(pass_in(pulp::Scalar256b, &x, &model), "4 lanes");
        check(pass_in(pulp::Scalar512b, &x, &model), "8 lanes");
    }

    /// A pass with its statistics in the given SIMD target.
    fn pass_in<S: Simd>(simd: S, x: &DMatrix<f64>, model: &Gmm) -> (f64, DMatrix<f64>) {
        let mut ws = Workspace::new(x.nrows(), x.ncols(), model.n_components());
        ws.set_theta(model);
        let total = Pass {
            ws: &mut ws,
            x,
            source: Responsibilities::Posterior { accumulate: true },
            times: None,
        }
        .with_simd(simd);
        (total, ws.stats)
    }
}
