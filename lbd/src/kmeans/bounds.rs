//! Hamerly's bounds for Lloyd's iterations (G. Hamerly, "Making k-means even faster", SDM 2010):
//! per sample an upper bound on the distance to its centre and a lower bound on the distance to
//! every other, moved by how far the centres moved. A sample whose upper bound stays below both
//! its lower bound and half the distance from its centre to the next keeps its label, and no
//! distance need be computed for it.
//!
//! The assignment must stay the one the full computation gives, rounding and ties included (EM
//! starts from these labels, and the models it fits are compared byte for byte). So a sample is
//! let through only with a margin far above any rounding: [`MARGIN`] relative and [`SLACK`]
//! times the data's radius absolute. With it the distances to the other centres exceed the
//! distance to its own by a relative `MARGIN / 2` at least, where the computed squared distances
//! err by `(M + 2) ε` relative and the bounds by about `(M + 2 + iterations) ε`: the computed
//! nearest centre is the same, and no tie is skipped.

use nalgebra::DMatrix;
use pulp::Simd;

/// Relative margin of the skip test.
const MARGIN: f64 = 1e-8;

/// Absolute margin of the skip test, in units of the data's radius (the largest distance of a
/// sample from the centroid): the lower bounds lose the rounding of their subtractions
/// absolutely, a few ε of the distances they started from.
const SLACK: f64 = 1e-9;

/// The bounds of every sample, and what the last move of the centres did.
pub(super) struct Bounds {
    /// Per sample, at least its distance to its centre.
    upper: Vec<f64>,
    /// Per sample, at most its distance to any other centre.
    lower: Vec<f64>,
    /// Per centre, half the distance to the nearest other centre.
    half_gap: Vec<f64>,
    /// Per centre, how far it moved last.
    drift: Vec<f64>,
    /// The centre that moved farthest, and the two farthest moves.
    fastest: usize,
    farthest: f64,
    second_farthest: f64,
    /// [`SLACK`] times the data's radius.
    slack: f64,
}

impl Bounds {
    /// Bounds for the `n` samples of `x` (N x M, centred) and `k` centres, all to be set.
    pub(super) fn new(x: &DMatrix<f64>, k: usize) -> Self {
        let n = x.nrows();
        let mut norms = vec![0.0_f64; n];
        for column in x.as_slice().chunks_exact(n.max(1)) {
            for (s, v) in norms.iter_mut().zip(column) {
                *s += v * v;
            }
        }
        let radius = norms.iter().fold(0.0_f64, |a, &b| a.max(b)).sqrt();
        Self {
            upper: vec![f64::INFINITY; n],
            lower: vec![0.0; n],
            half_gap: vec![0.0; k],
            drift: vec![0.0; k],
            fastest: 0,
            farthest: 0.0,
            second_farthest: 0.0,
            slack: SLACK * radius,
        }
    }

    /// Sample `i`'s bounds from its squared distances to the nearest centre and the next.
    #[inline(always)]
    pub(super) fn set(&mut self, i: usize, nearest_squared: f64, second_squared: f64) {
        self.upper[i] = nearest_squared.sqrt();
        self.lower[i] = second_squared.sqrt();
    }

    /// The centres moved from `old` to `new` (both M x K): each centre's drift, and the half
    /// gaps between the new centres.
    pub(super) fn centres_moved(&mut self, old: &DMatrix<f64>, new: &DMatrix<f64>) {
        let k = new.ncols();
        (self.fastest, self.farthest, self.second_farthest) = (0, 0.0, 0.0);
        for c in 0..k {
            let drift = (new.column(c) - old.column(c)).norm();
            self.drift[c] = drift;
            if drift > self.farthest {
                (self.fastest, self.second_farthest, self.farthest) = (c, self.farthest, drift);
            } else if drift > self.second_farthest {
                self.second_farthest = drift;
            }
        }
        self.half_gap.fill(f64::INFINITY);
        for a in 0..k {
            for b in a + 1..k {
                let half = 0.5 * (new.column(a) - new.column(b)).norm();
                self.half_gap[a] = self.half_gap[a].min(half);
                self.half_gap[b] = self.half_gap[b].min(half);
            }
        }
    }

    /// The drift of the nearest centre other than `label`, at most.
    #[inline(always)]
    fn others_drift(&self, label: usize) -> f64 {
        if label == self.fastest {
            self.second_farthest
        } else {
            self.farthest
        }
    }

    /// [`Self::all_stay`] for samples `range` that all have the label `label`, a whole number of
    /// `simd`'s vectors: the same arithmetic, vector by vector.
    #[inline(always)]
    pub(super) fn all_stay_with<S: Simd>(
        &mut self,
        simd: S,
        range: std::ops::Range<usize>,
        label: usize,
    ) -> bool {
        let drift = simd.splat_f64s(self.drift[label]);
        let others = simd.splat_f64s(self.others_drift(label));
        let gap = simd.splat_f64s(self.half_gap[label]);
        let (widen, narrow) = (simd.splat_f64s(1.0 + MARGIN), simd.splat_f64s(1.0 - MARGIN));
        let slack = simd.splat_f64s(self.slack);
        let (upper, _) = S::as_mut_simd_f64s(&mut self.upper[range.clone()]);
        let (lower, _) = S::as_mut_simd_f64s(&mut self.lower[range]);
        let one = simd.splat_f64s(1.0);
        let mut stays = one;
        for (u, l) in upper.iter_mut().zip(lower.iter_mut()) {
            *u = simd.add_f64s(*u, drift);
            *l = simd.sub_f64s(*l, others);
            let below_gap = simd.less_than_f64s(*l, gap);
            let bound = simd.select_f64s(below_gap, gap, *l);
            let reach = simd.add_f64s(simd.mul_f64s(*u, widen), slack);
            let clear = simd.less_than_f64s(reach, simd.mul_f64s(bound, narrow));
            stays = simd.select_f64s(clear, stays, simd.splat_f64s(0.0));
        }
        simd.reduce_min_f64s(stays) == 1.0
    }

    /// Moves the bounds of the samples `range` (labelled by `labels`) by the last drifts, and
    /// says whether every one of them is sure to keep its label.
    #[inline(always)]
    pub(super) fn all_stay(&mut self, range: std::ops::Range<usize>, labels: &[usize]) -> bool {
        let mut all = true;
        for i in range {
            let label = labels[i];
            let others = self.others_drift(label);
            let upper = self.upper[i] + self.drift[label];
            let lower = self.lower[i] - others;
            self.upper[i] = upper;
            self.lower[i] = lower;
            let bound = lower.max(self.half_gap[label]);
            all &= upper * (1.0 + MARGIN) + self.slack < bound * (1.0 - MARGIN);
        }
        all
    }
}
