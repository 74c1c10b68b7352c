//! The update step: each centre the mean of its samples.

use nalgebra::DMatrix;
use pulp::{Simd, WithSimd};

/// Centres as the means of their samples. A cluster left empty takes the sample farthest from
/// its own centre (scikit-learn's rule), taken from a cluster that keeps at least one sample.
pub(super) struct UpdateCenters<'a> {
    pub(super) x: &'a DMatrix<f64>,
    pub(super) labels: &'a [usize],
    pub(super) distances: &'a [f64],
    /// M x K.
    pub(super) centers: &'a mut DMatrix<f64>,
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
