//! The assignment step: each sample's nearest centre, as a SIMD kernel.

use nalgebra::DMatrix;
use pulp::{Simd, WithSimd};

use super::bounds::Bounds;
use super::distance::{TILE_VECTORS, next_column, squared_distances};

/// Samples per chunk of the sample loops: a chunk's distances stay in L1.
const CHUNK: usize = 512;

/// Labels each sample with its nearest centre (the first on ties), records that squared
/// distance and sets the sample's bounds; with `prune`, first moves the bounds by the centres'
/// last drifts and leaves alone each tile of samples whose bounds all say they stay.
pub(super) struct Assign<'a> {
    pub(super) x: &'a DMatrix<f64>,
    /// M x K.
    pub(super) centers: &'a DMatrix<f64>,
    pub(super) labels: &'a mut [usize],
    pub(super) distances: &'a mut [f64],
    pub(super) bounds: &'a mut Bounds,
    pub(super) prune: bool,
}

/// What an [`Assign`] did.
#[derive(Clone, Copy, Default)]
pub(super) struct Assigned {
    /// Some label changed.
    pub(super) changed: bool,
    /// Some samples were left alone: their distances are to earlier centres.
    pub(super) skipped: bool,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kmeans::blobs::blobs;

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
}
