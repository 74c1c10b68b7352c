//! The SIMD kernels of one EM pass over a block of samples, generic over pulp's [`Simd`] so the
//! same code runs as AVX-512, AVX2+FMA, NEON or scalar, picked at run time.
//!
//! A block holds the augmented samples `x̃ = [1, x]` dimension by dimension, each a contiguous
//! run of the block's samples in whole SIMD vectors (`M + 1` columns, L1-resident). The features
//! `z = vech(x̃ x̃ᵀ) = [1, x, vech(x xᵀ)]` are never stored: each product `x̃_i x̃_j` is formed in
//! registers where it is used, one multiply for `group` fused multiply-adds. Per-component columns
//! (log-densities, then responsibilities) are stored component by component the same way.
//!
//! - [`quadratic_forms`]: `Q = Z Θ`, register-blocked over a tile of samples and up to
//!   [`MAX_GROUP`] components.
//! - [`responsibilities`]: log-sum-exp over components, loops the compiler vectorises in the
//!   dispatched target (with a polynomial `exp`, no calls).
//! - [`accumulate`]: `Σ r z` into per-lane partial sums, register-blocked over a run of features
//!   `x̃_i x̃_j..x̃_i x̃_(j+J)` and up to [`MAX_GROUP`] components; the lanes are summed once per pass.

use pulp::Simd;

/// SIMD vectors of samples per tile (the E-step's register block holds `TILE_VECTORS x group`).
pub(crate) const TILE_VECTORS: usize = 2;

/// Most components per register block: `2 x 6` accumulators plus the loaded operands fit the 16
/// vector registers of AVX2 and NEON's 32.
pub(crate) const MAX_GROUP: usize = 6;

/// Widest f64 vector pulp dispatches to (AVX-512), for sizing buffers.
pub(crate) const MAX_LANES: usize = 8;

/// Splits `k` components into runs of at most [`MAX_GROUP`], as even as possible (7 as 4 + 3,
/// not 6 + 1, so no run wastes most of its registers).
pub(crate) fn groups(k: usize) -> impl Iterator<Item = (usize, usize)> {
    let count = k.div_ceil(MAX_GROUP).max(1);
    (0..count).map(move |g| {
        let start = g * k / count;
        (start, (g + 1) * k / count - start)
    })
}

/// Per component of `Θ` (`P x K` coefficients of `ln(w_k N(x | μ_k, Σ_k))` on `z`), packed run by
/// run of [`groups`]: for each run `(c0, g)`, `P` rows of `g` coefficients.
pub(crate) fn pack_theta(theta: &[f64], p: usize, k: usize, packed: &mut Vec<f64>) {
    packed.clear();
    for (c0, g) in groups(k) {
        for row in 0..p {
            packed.extend_from_slice(&theta[row * k + c0..row * k + c0 + g]);
        }
    }
}

/// A block of augmented samples: `dims` columns (`x̃_0 = 1`, then `x`), each `column` vectors
/// apart, of which the first `len` (a whole number of tiles) hold samples or zero padding.
/// Per-component columns (`Q`, `R`) have the same stride.
#[derive(Clone, Copy)]
pub(crate) struct Block<'a, V> {
    pub(crate) x: &'a [V],
    pub(crate) dims: usize,
    pub(crate) column: usize,
    pub(crate) len: usize,
}

impl<V: Copy> Block<'_, V> {
    /// Dimension `i`'s vectors.
    #[inline(always)]
    fn dim(&self, i: usize) -> &[V] {
        &self.x[i * self.column..i * self.column + self.len]
    }
}

/// `out[c][sample] = Σ_p z[sample][p] · Θ[p][c]` for every component `c`: `out` holds `k`
/// columns of `block.column` vectors.
#[inline(always)]
pub(crate) fn quadratic_forms<S: Simd>(
    simd: S,
    block: Block<S::f64s>,
    packed_theta: &[f64],
    k: usize,
    out: &mut [S::f64s],
) {
    let p = block.dims * (block.dims + 1) / 2;
    let column = block.column;
    let mut offset = 0;
    for (c0, g) in groups(k) {
        let theta = &packed_theta[offset..offset + p * g];
        offset += p * g;
        let out = &mut out[c0 * column..(c0 + g) * column];
        match g {
            1 => forms_run::<S, 1>(simd, block, theta, out),
            2 => forms_run::<S, 2>(simd, block, theta, out),
            3 => forms_run::<S, 3>(simd, block, theta, out),
            4 => forms_run::<S, 4>(simd, block, theta, out),
            5 => forms_run::<S, 5>(simd, block, theta, out),
            _ => forms_run::<S, MAX_GROUP>(simd, block, theta, out),
        }
    }
}

/// One run of `G` components: on AVX-512's 32 registers, two tiles at a time where `G <= 5`
/// (`4 x G` accumulators beside the operands), so each broadcast of `Θ` and each step of the
/// loop serve twice the samples; the rest a tile at a time. Every sample's sum is the same either
/// way.
#[inline(always)]
fn forms_run<S: Simd, const G: usize>(
    simd: S,
    block: Block<S::f64s>,
    theta: &[f64],
    out: &mut [S::f64s],
) {
    const WIDE: usize = 2 * TILE_VECTORS;
    let wide = if S::F64_LANES >= 8 && G <= 5 {
        block.len / WIDE * WIDE
    } else {
        0
    };
    forms_tiles::<S, G, WIDE>(simd, block, theta, out, 0..wide);
    forms_tiles::<S, G, TILE_VECTORS>(simd, block, theta, out, wide..block.len);
}

/// [`forms_run`] on the vectors `tiles` of the block, `T` at a time (`tiles` a whole number of
/// `T`).
#[inline(always)]
fn forms_tiles<S: Simd, const G: usize, const T: usize>(
    simd: S,
    block: Block<S::f64s>,
    theta: &[f64],
    out: &mut [S::f64s],
    tiles: std::ops::Range<usize>,
) {
    let (theta, _) = theta.as_chunks::<G>();
    let (column, dims) = (block.column, block.dims);
    for tile in tiles.step_by(T) {
        let mut acc = [[simd.splat_f64s(0.0); T]; G];
        let mut f = 0;
        for i in 0..dims {
            // Dimensions `i..dims` of this tile, one column apart: stepping from one to the next
            // by a slice's start, not by `j * column` (with overflow checks on, a checked `mul`
            // per feature) nor by `chunks` (a division per `i` to count them).
            let mut from_j = &block.x[i * column + tile..];
            let xi = tile_of::<_, T>(from_j);
            for row in &theta[f..f + dims - i] {
                let xj = tile_of::<_, T>(from_j);
                from_j = from_j.get(column..).unwrap_or_default();
                let mut z = xi;
                for v in 0..T {
                    z[v] = simd.mul_f64s(xi[v], xj[v]);
                }
                for (acc, &t) in acc.iter_mut().zip(row) {
                    let t = simd.splat_f64s(t);
                    for (a, &zs) in acc.iter_mut().zip(&z) {
                        *a = simd.mul_add_e_f64s(zs, t, *a);
                    }
                }
            }
            f += dims - i;
        }
        for (c, acc) in acc.iter().enumerate() {
            let at = c * column + tile;
            out[at..at + T].copy_from_slice(acc);
        }
    }
}

/// The first `T` vectors of `vectors` (a tile of one dimension).
#[inline(always)]
fn tile_of<V: Copy, const T: usize>(vectors: &[V]) -> [V; T] {
    let (tiles, _) = vectors.as_chunks::<T>();
    tiles[0]
}

/// Most features `x̃_i x̃_j` per register block of [`accumulate`]: `4 x 6` accumulators fit
/// AVX-512's 32 vector registers beside the operands; 16-register targets take half.
const MAX_FEATURES: usize = 4;

/// `lanes[p · k + c] += Σ_samples z[sample][p] · r[c][sample]` for the components in `active`
/// (per-lane partial sums: the caller adds a vector's lanes once per pass). `r` is `k` columns of
/// `block.column` vectors.
#[inline(always)]
pub(crate) fn accumulate<S: Simd>(
    simd: S,
    block: Block<S::f64s>,
    r: &[S::f64s],
    active: &[usize],
    k: usize,
    lanes: &mut [S::f64s],
) {
    let most = if S::F64_LANES >= 8 { MAX_FEATURES } else { 2 };
    let mut f = 0;
    for i in 0..block.dims {
        let mut j = i;
        while j < block.dims {
            let run = most.min(block.dims - j);
            for (start, g) in groups(active.len()) {
                let features = Features { i, j, first: f };
                let components = &active[start..start + g];
                match run {
                    1 => {
                        accumulate_features::<S, 1>(simd, block, features, r, components, k, lanes)
                    }
                    2 => {
                        accumulate_features::<S, 2>(simd, block, features, r, components, k, lanes)
                    }
                    3 => {
                        accumulate_features::<S, 3>(simd, block, features, r, components, k, lanes)
                    }
                    _ => accumulate_features::<S, MAX_FEATURES>(
                        simd, block, features, r, components, k, lanes,
                    ),
                }
            }
            j += run;
            f += run;
        }
    }
}

/// A run of features `x̃_i x̃_j, x̃_i x̃_(j+1), ...`, the first of which is feature `first` of `z`.
#[derive(Clone, Copy)]
struct Features {
    i: usize,
    j: usize,
    first: usize,
}

#[inline(always)]
fn accumulate_features<S: Simd, const J: usize>(
    simd: S,
    block: Block<S::f64s>,
    features: Features,
    r: &[S::f64s],
    components: &[usize],
    k: usize,
    lanes: &mut [S::f64s],
) {
    match components.len() {
        0 => {}
        1 => accumulate_run::<S, J, 1>(simd, block, features, r, components, k, lanes),
        2 => accumulate_run::<S, J, 2>(simd, block, features, r, components, k, lanes),
        3 => accumulate_run::<S, J, 3>(simd, block, features, r, components, k, lanes),
        4 => accumulate_run::<S, J, 4>(simd, block, features, r, components, k, lanes),
        5 => accumulate_run::<S, J, 5>(simd, block, features, r, components, k, lanes),
        _ => accumulate_run::<S, J, MAX_GROUP>(simd, block, features, r, components, k, lanes),
    }
}

#[inline(always)]
fn accumulate_run<S: Simd, const J: usize, const G: usize>(
    simd: S,
    block: Block<S::f64s>,
    Features { i, j, first }: Features,
    r: &[S::f64s],
    components: &[usize],
    k: usize,
    lanes: &mut [S::f64s],
) {
    let column = block.column;
    let zero = simd.splat_f64s(0.0);
    let mut acc = [[zero; G]; J];
    let xi = block.dim(i);
    let xj: [&[S::f64s]; J] = core::array::from_fn(|d| block.dim(j + d));
    let rs: [&[S::f64s]; G] = core::array::from_fn(|g| {
        let c = components[g];
        &r[c * column..c * column + block.len]
    });
    for v in 0..block.len {
        let a = xi[v];
        let mut z = [zero; J];
        for d in 0..J {
            z[d] = simd.mul_f64s(a, xj[d][v]);
        }
        for g in 0..G {
            let rv = rs[g][v];
            for d in 0..J {
                acc[d][g] = simd.mul_add_e_f64s(z[d], rv, acc[d][g]);
            }
        }
    }
    for (d, acc) in acc.iter().enumerate() {
        let row = &mut lanes[(first + d) * k..];
        for (&c, &a) in components.iter().zip(acc) {
            row[c] = simd.add_f64s(row[c], a);
        }
    }
}

/// Turns the first `b` samples of the `k` columns of log-weighted densities in `q` (each
/// `column` long) into responsibilities, in place, and zeroes the rest of each column; returns
/// `Σ ln Σ_c exp q`, the block's log-likelihood. `scratch` is the per-sample maximum and sum,
/// `column` values each. `fused`: `exp` uses fused multiply-adds (only where they are
/// instructions).
#[inline(always)]
pub(crate) fn responsibilities(
    q: &mut [f64],
    column: usize,
    k: usize,
    b: usize,
    scratch: [&mut [f64]; 2],
    fused: bool,
) -> f64 {
    if fused {
        log_sum_exp(q, column, k, b, scratch, f64::mul_add)
    } else {
        log_sum_exp(q, column, k, b, scratch, |a, b, c| a * b + c)
    }
}

#[inline(always)]
fn log_sum_exp(
    q: &mut [f64],
    column: usize,
    k: usize,
    b: usize,
    [max, sum]: [&mut [f64]; 2],
    mul_add: impl Fn(f64, f64, f64) -> f64 + Copy,
) -> f64 {
    let (max, sum) = (&mut max[..b], &mut sum[..b]);
    max.copy_from_slice(&q[..b]);
    for c in 1..k {
        for (m, v) in max.iter_mut().zip(&q[c * column..c * column + b]) {
            *m = m.max(*v);
        }
    }
    sum.fill(0.0);
    for c in 0..k {
        for ((v, m), s) in q[c * column..c * column + b]
            .iter_mut()
            .zip(max.iter())
            .zip(sum.iter_mut())
        {
            *v = exp_or_zero_by(*v - m, mul_add);
            *s += *v;
        }
    }
    let log_likelihood = sum_and_ln_of_product(max, sum);
    for s in sum.iter_mut() {
        *s = 1.0 / *s;
    }
    for c in 0..k {
        let col = &mut q[c * column..(c + 1) * column];
        for (v, inv) in col[..b].iter_mut().zip(sum.iter()) {
            *v *= inv;
        }
        col[b..].fill(0.0);
    }
    log_likelihood
}

/// `Σ shifts + Σ ln v` for `values` of at least 1 (each `v` is a sum with a term `e⁰`): `ln v`
/// summed as the logarithm of running products, one `ln` per stretch that stays below `1e250`
/// instead of one per value. Both sums run in one loop: each is a chain of dependent operations,
/// and side by side they wait at once.
fn sum_and_ln_of_product(shifts: &[f64], values: &[f64]) -> f64 {
    // `-0.0`, as `Iterator::sum` starts, so the sum is the same to the bit.
    let mut shift_total = -0.0;
    let mut total = 0.0;
    let mut product = 1.0;
    for (&shift, &v) in shifts.iter().zip(values) {
        shift_total += shift;
        product *= v;
        if product > 1e250 {
            total += product.ln();
            product = 1.0;
        }
    }
    shift_total + (total + product.ln())
}

/// Below this argument [`exp_or_zero`] returns 0: `e⁻⁵⁰⁰ ≈ 7e-218` changes no sum of terms
/// one of which is 1.
const EXP_FLOOR: f64 = -500.0;

/// `eˣ` to about 1 ulp for `x` in `[-500, 0]` (0 below), branch-free so a loop of it vectorises:
/// `x = n ln 2 + r` (Cody and Waite's two-part `ln 2`, exact for these `n`), `eʳ` by its Taylor
/// series to degree 13 (truncation below 1e-17 for `|r| <= ln 2 / 2`), `2ⁿ` built in the exponent
/// bits.
#[inline(always)]
pub(crate) fn exp_or_zero(x: f64) -> f64 {
    exp_or_zero_by(x, |a, b, c| a * b + c)
}

/// [`exp_or_zero`] with the given `a * b + c`, fused or not.
#[inline(always)]
fn exp_or_zero_by(x: f64, mul_add: impl Fn(f64, f64, f64) -> f64) -> f64 {
    // 1.5 · 2⁵²: adding it rounds to an integer, kept in the low mantissa bits.
    const ROUND: f64 = 6_755_399_441_055_744.0;
    // ln 2 split as in fdlibm: the high part's low 32 bits are zero, so `n · LN2_HI` is exact.
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    let clamped = x.max(EXP_FLOOR);
    let shifted = mul_add(clamped, std::f64::consts::LOG2_E, ROUND);
    let n = shifted - ROUND;
    let r = mul_add(-n, LN2_LO, mul_add(-n, LN2_HI, clamped));
    // Estrin's scheme: pairs of coefficients on r, r², r⁴, r⁸, a chain of 5 dependent
    // operations instead of Horner's 13, so the independent samples overlap less in waiting.
    let c = &INVERSE_FACTORIALS;
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let p01 = mul_add(c[1], r, c[0]);
    let p23 = mul_add(c[3], r, c[2]);
    let p45 = mul_add(c[5], r, c[4]);
    let p67 = mul_add(c[7], r, c[6]);
    let p89 = mul_add(c[9], r, c[8]);
    let p1011 = mul_add(c[11], r, c[10]);
    let p1213 = mul_add(c[13], r, c[12]);
    let p03 = mul_add(p23, r2, p01);
    let p47 = mul_add(p67, r2, p45);
    let p811 = mul_add(p1011, r2, p89);
    let p07 = mul_add(p47, r4, p03);
    let p813 = mul_add(p1213, r4, p811);
    let poly = mul_add(p813, r8, p07);
    let exponent = shifted
        .to_bits()
        .wrapping_sub(ROUND.to_bits())
        .wrapping_add(1023)
        << 52;
    let value = poly * f64::from_bits(exponent);
    if x < EXP_FLOOR { 0.0 } else { value }
}

/// `1 / d!` for `d` in `0..=13`, the Taylor coefficients of `eʳ`.
const INVERSE_FACTORIALS: [f64; 14] = {
    let mut out = [1.0; 14];
    let mut factorial = 1.0;
    let mut d = 1;
    while d < 14 {
        factorial *= d as f64;
        out[d] = 1.0 / factorial;
        d += 1;
    }
    out
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_matches_the_library_to_a_few_ulps() {
        let mut worst = 0.0_f64;
        for i in 0..=200_000 {
            let x = -500.0 * i as f64 / 200_000.0;
            let exact = x.exp();
            worst = worst.max(((exp_or_zero(x) - exact) / exact).abs());
        }
        assert!(worst < 4.0 * f64::EPSILON, "worst relative error {worst:e}");
        let fused = |x: f64| exp_or_zero_by(x, f64::mul_add);
        for i in 0..=20_000 {
            let x = -500.0 * i as f64 / 20_000.0;
            assert!((fused(x) - x.exp()).abs() <= 4.0 * f64::EPSILON * x.exp());
        }
        assert_eq!(exp_or_zero(0.0), 1.0);
        assert_eq!(exp_or_zero(-500.5), 0.0);
        assert_eq!(exp_or_zero(f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn groups_cover_every_component_evenly() {
        for k in 0..=20 {
            let runs: Vec<_> = groups(k).collect();
            assert_eq!(runs.iter().map(|r| r.1).sum::<usize>(), k);
            let mut next = 0;
            for &(start, len) in &runs {
                assert_eq!(start, next);
                assert!(len <= MAX_GROUP);
                next += len;
            }
            let (lo, hi) = runs
                .iter()
                .fold((usize::MAX, 0), |(lo, hi), r| (lo.min(r.1), hi.max(r.1)));
            assert!(k == 0 || hi - lo <= 1, "k = {k}: {runs:?}");
        }
    }

    #[test]
    fn shifts_and_ln_of_product_are_the_sums() {
        let values: Vec<f64> = (0..5000).map(|i| 1.0 + (i % 97) as f64 / 7.0).collect();
        let shifts: Vec<f64> = (0..5000).map(|i| (i % 13) as f64 - 6.5).collect();
        let logs: f64 = values.iter().map(|v| v.ln()).sum();
        let direct = shifts.iter().sum::<f64>() + logs;
        let fused = sum_and_ln_of_product(&shifts, &values);
        assert!((fused - direct).abs() < 1e-12 * logs);
        // With every value 1 the logarithms add nothing: the shifts' sum, to the bit.
        assert_eq!(
            sum_and_ln_of_product(&shifts, &[1.0; 5000]),
            shifts.iter().sum::<f64>()
        );
    }
}
