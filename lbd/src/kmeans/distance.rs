//! The squared distances of a run of samples to one point, the kernel seeding and assignment share.

use nalgebra::DMatrix;
use pulp::Simd;

/// SIMD vectors of samples per tile of [`squared_distances`]: four independent sums cover the
/// latency of the fused multiply-add.
pub(super) const TILE_VECTORS: usize = 4;

/// `out[n] = |x_n - point|²` for the rows `start..start + out.len()` of `x` (N x M), a tile of
/// [`TILE_VECTORS`] SIMD vectors of samples at a time with the sums in registers across the
/// dimensions.
#[inline(always)]
pub(super) fn squared_distances<S: Simd>(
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
pub(super) fn next_column(from_dim: &[f64], n: usize) -> &[f64] {
    from_dim.get(n..).unwrap_or_default()
}
