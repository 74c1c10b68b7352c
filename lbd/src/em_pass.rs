//! One EM pass over the data: the E-step's responsibilities and log-likelihood and the M-step's
//! sufficient statistics, block by block, and the M-step from those statistics.
//!
//! Each block of samples is lifted to the features `z = [1, x, vech(x xᵀ)]`, so the E-step's
//! quadratic forms for all components are one product `Z Θ` and the M-step's statistics
//! `Σ r z` one product `Zᵀ R`. The caller centres the data first (EM is shift-equivariant and
//! `reg_covar` shift-invariant), which keeps these uncentred moments well conditioned.

use faer::linalg::matmul::matmul;
use faer::{Accum, Par};
use nalgebra::{DMatrix, DVector};

use crate::gmm::{Gmm, GmmError, exp_or_zero, precision_cholesky_of};

/// Samples per block: the block's features (`BLOCK x P` with `P = 78` at M = 11) stay in L2.
const BLOCK: usize = 256;

/// How M-step weights are normalised: scikit-learn divides by `N` at the k-means start and by
/// `Σ n_k` afterwards.
#[derive(Clone, Copy)]
pub(crate) enum Normalise {
    BySamples(usize),
    BySum,
}

/// The first `b` rows of a block buffer, as a faer view. The two products of a pass go through
/// faer: on these thin shapes (`256 x 78` by `78 x K`) its kernels ran about twice as fast as
/// nalgebra's matrixmultiply path.
fn block(m: &DMatrix<f64>, b: usize) -> faer::MatRef<'_, f64> {
    faer::MatRef::from_column_major_slice_with_stride(m.as_slice(), b, m.ncols(), m.nrows())
}

/// Buffers reused by every pass.
pub(crate) struct Workspace {
    m: usize,
    k: usize,
    /// Block features, `BLOCK x P`, column-major: `[1, x_0..x_M, x_i x_j (i <= j)]`.
    z: DMatrix<f64>,
    /// Block log-probabilities, then responsibilities, `BLOCK x K`.
    q: DMatrix<f64>,
    /// Per component, the coefficients of `-2 ln(w_k N(x | μ_k, Σ_k))` on `z`, `P x K`.
    theta: DMatrix<f64>,
    /// Sufficient statistics `Σ_n r_nk z_n`, `P x K`.
    stats: DMatrix<f64>,
    /// The block's components with any nonzero responsibility, their responsibilities packed
    /// (`BLOCK x K`) and their statistics (`P x K`).
    active: Vec<usize>,
    packed_q: DMatrix<f64>,
    packed_stats: DMatrix<f64>,
    row_max: Vec<f64>,
    row_sum: Vec<f64>,
}

impl Workspace {
    pub(crate) fn new(n: usize, m: usize, k: usize) -> Self {
        let p = 1 + m + m * (m + 1) / 2;
        let b = BLOCK.min(n);
        Self {
            m,
            k,
            z: DMatrix::zeros(b, p),
            q: DMatrix::zeros(b, k),
            theta: DMatrix::zeros(p, k),
            stats: DMatrix::zeros(p, k),
            active: Vec::with_capacity(k),
            packed_q: DMatrix::zeros(b, k),
            packed_stats: DMatrix::zeros(p, k),
            row_max: vec![0.0; b],
            row_sum: vec![0.0; b],
        }
    }

    /// Total log-likelihood of `model` on `x`; with `accumulate`, also the M-step statistics.
    pub(crate) fn pass(&mut self, x: &DMatrix<f64>, model: &Gmm, accumulate: bool) -> f64 {
        self.set_theta(model);
        self.stats.fill(0.0);
        let mut total = 0.0;
        let mut start = 0;
        while start < x.nrows() {
            let b = self.z.nrows().min(x.nrows() - start);
            self.load_block(x, start, b);
            total += self.responsibilities(b);
            if accumulate {
                self.accumulate(b);
            }
            start += b;
        }
        total
    }

    /// The initial mixture from hard labels (scikit-learn's k-means start).
    pub(crate) fn initial_from_labels(
        &mut self,
        x: &DMatrix<f64>,
        labels: &[usize],
        reg_covar: f64,
    ) -> Result<Gmm, GmmError> {
        self.stats.fill(0.0);
        let mut start = 0;
        while start < x.nrows() {
            let b = self.z.nrows().min(x.nrows() - start);
            self.load_block(x, start, b);
            self.q.fill(0.0);
            for (r, &label) in labels[start..start + b].iter().enumerate() {
                self.q[(r, label)] = 1.0;
            }
            self.accumulate(b);
            start += b;
        }
        self.m_step(reg_covar, 0, Normalise::BySamples(x.nrows()))
    }

    fn load_block(&mut self, x: &DMatrix<f64>, start: usize, b: usize) {
        let (n, m, rows) = (x.nrows(), self.m, self.z.nrows());
        let xs = x.as_slice();
        let col = |i: usize| &xs[i * n + start..i * n + start + b];
        let z = self.z.as_mut_slice();
        z[..b].fill(1.0);
        for i in 0..m {
            z[(1 + i) * rows..(1 + i) * rows + b].copy_from_slice(col(i));
        }
        let mut c = 1 + m;
        for i in 0..m {
            for j in i..m {
                let out = &mut z[c * rows..c * rows + b];
                for ((o, a), bj) in out.iter_mut().zip(col(i)).zip(col(j)) {
                    *o = a * bj;
                }
                c += 1;
            }
        }
    }

    /// Responsibilities of the first `b` block rows into `q` by log-sum-exp; returns the sum of
    /// their log-densities.
    fn responsibilities(&mut self, b: usize) -> f64 {
        let rows = self.q.nrows();
        let k = self.k;
        let (p, _) = self.theta.shape();
        matmul(
            faer::MatMut::from_column_major_slice_with_stride_mut(
                self.q.as_mut_slice(),
                b,
                k,
                rows,
            ),
            Accum::Replace,
            block(&self.z, b),
            faer::MatRef::from_column_major_slice(self.theta.as_slice(), p, k),
            -0.5,
            Par::Seq,
        );
        let q = self.q.as_mut_slice();
        let (max, sum) = (&mut self.row_max[..b], &mut self.row_sum[..b]);
        max.copy_from_slice(&q[..b]);
        for c in 1..k {
            for (mx, v) in max.iter_mut().zip(&q[c * rows..c * rows + b]) {
                *mx = mx.max(*v);
            }
        }
        sum.fill(0.0);
        for c in 0..k {
            for ((v, mx), s) in q[c * rows..c * rows + b]
                .iter_mut()
                .zip(max.iter())
                .zip(sum.iter_mut())
            {
                *v = exp_or_zero(*v - mx);
                *s += *v;
            }
        }
        let mut total = 0.0;
        for (s, mx) in sum.iter_mut().zip(max.iter()) {
            total += mx + s.ln();
            *s = 1.0 / *s;
        }
        for c in 0..k {
            for (v, inv) in q[c * rows..c * rows + b].iter_mut().zip(sum.iter()) {
                *v *= inv;
            }
        }
        total
    }

    /// `stats += Zᵀ R` over the first `b` block rows.
    ///
    /// Components far from every sample of the block have responsibilities of exactly zero
    /// there (often more than half of them, with components local in time and blocks of
    /// consecutive samples); their columns are left out of the product, which changes no sum.
    fn accumulate(&mut self, b: usize) {
        let (p, k) = self.stats.shape();
        let rows = self.q.nrows();
        let q = self.q.as_slice();
        self.active.clear();
        self.active
            .extend((0..k).filter(|c| q[c * rows..c * rows + b].iter().any(|r| *r != 0.0)));
        let na = self.active.len();
        if na == k {
            matmul(
                faer::MatMut::from_column_major_slice_mut(self.stats.as_mut_slice(), p, k),
                Accum::Add,
                block(&self.z, b).transpose(),
                block(&self.q, b),
                1.0,
                Par::Seq,
            );
            return;
        }
        for (j, &c) in self.active.iter().enumerate() {
            self.packed_q.as_mut_slice()[j * rows..j * rows + b]
                .copy_from_slice(&q[c * rows..c * rows + b]);
        }
        let packed = &mut self.packed_stats.as_mut_slice()[..p * na];
        matmul(
            faer::MatMut::from_column_major_slice_mut(packed, p, na),
            Accum::Replace,
            block(&self.z, b).transpose(),
            faer::MatRef::from_column_major_slice_with_stride(
                self.packed_q.as_slice(),
                b,
                na,
                rows,
            ),
            1.0,
            Par::Seq,
        );
        for (j, &c) in self.active.iter().enumerate() {
            let mut column = self.stats.column_mut(c);
            column += self.packed_stats.column(j);
        }
    }

    fn set_theta(&mut self, model: &Gmm) {
        let m = self.m;
        // `ln(w N) = log_norm - q/2`, so `-2 ln(w N) = q - 2 log_norm`.
        let log_norms = model.log_norms();
        for (k, (u, mu)) in model
            .precision_cholesky()
            .iter()
            .zip(model.means())
            .enumerate()
        {
            let precision = u * u.transpose();
            let pm = &precision * mu;
            let mut theta = self.theta.column_mut(k);
            theta[0] = mu.dot(&pm) - 2.0 * log_norms[k];
            for i in 0..m {
                theta[1 + i] = -2.0 * pm[i];
            }
            let mut c = 1 + m;
            for i in 0..m {
                for j in i..m {
                    theta[c] = if i == j { 1.0 } else { 2.0 } * precision[(i, j)];
                    c += 1;
                }
            }
        }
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
        let mut ws = Workspace::new(n, 2, 3);
        let total = ws.pass(&x, &model, true);
        let expected = expected_stats(&x, &model);
        let scale = expected.amax();
        assert!(
            (&ws.stats - &expected).amax() < 1e-9 * scale,
            "{}\nvs\n{expected}",
            ws.stats
        );
        let exact = model.log_likelihood(&x).unwrap();
        assert!((total - exact).abs() < 1e-9 * exact.abs());
    }
}
