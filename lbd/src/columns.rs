//! Per-column means and centring of a sample matrix (N x M, column-major), as k-means and EM
//! start every fit. The sums run sample by sample from zero, the order nalgebra's `row_mean`
//! takes, so the results are the same bit for bit; but all columns advance together, so the M
//! chains of dependent additions overlap instead of waiting on each other.

use std::ops::Range;

use nalgebra::{DMatrix, DVector};

/// Rows of a sample matrix, read where they lie: all of them, or the row ranges of a
/// cross-validation fold. EM and k-means take their centred copy from it; nothing else is copied.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rows<'a> {
    samples: &'a DMatrix<f64>,
    /// `None` for every row.
    ranges: Option<&'a [Range<usize>]>,
}

impl<'a> Rows<'a> {
    /// Every row of `samples`.
    pub(crate) fn all(samples: &'a DMatrix<f64>) -> Self {
        Self {
            samples,
            ranges: None,
        }
    }

    /// The rows of `samples` in `ranges`, in their order.
    ///
    /// # Panics
    /// When a range runs past the last row: a programmer error.
    pub(crate) fn in_ranges(samples: &'a DMatrix<f64>, ranges: &'a [Range<usize>]) -> Self {
        assert!(
            ranges.iter().all(|r| r.end <= samples.nrows()),
            "row ranges past the {} rows",
            samples.nrows()
        );
        Self {
            samples,
            ranges: Some(ranges),
        }
    }

    /// The whole matrix the rows are of.
    pub(crate) fn samples(&self) -> &'a DMatrix<f64> {
        self.samples
    }

    /// Number of rows.
    pub(crate) fn count(&self) -> usize {
        match self.ranges {
            None => self.samples.nrows(),
            Some(ranges) => ranges.iter().map(ExactSizeIterator::len).sum(),
        }
    }

    /// The row ranges, in order.
    fn ranges(&self) -> impl Iterator<Item = Range<usize>> + 'a {
        let all = self.samples.nrows();
        let ranges: &'a [Range<usize>] = self.ranges.unwrap_or(&[]);
        let whole = self.ranges.is_none().then_some(0..all);
        whole.into_iter().chain(ranges.iter().cloned())
    }
}

/// The mean of each column of `data`.
pub(crate) fn column_means(data: &DMatrix<f64>) -> DVector<f64> {
    column_means_of(Rows::all(data))
}

/// The mean of each column over `rows`.
pub(crate) fn column_means_of(rows: Rows<'_>) -> DVector<f64> {
    let n = rows.count();
    let mut sums = column_sums_of(rows, |v| v);
    if n > 0 {
        for s in &mut sums {
            *s /= n as f64;
        }
    }
    DVector::from_vec(sums)
}

/// `Σ_n f(x_nj)` for each column `j`, each summed in sample order from zero.
pub(crate) fn column_sums(data: &DMatrix<f64>, f: impl Fn(f64) -> f64) -> Vec<f64> {
    column_sums_of(Rows::all(data), f)
}

/// [`column_sums`] over `rows`, in their order.
fn column_sums_of(rows: Rows<'_>, f: impl Fn(f64) -> f64) -> Vec<f64> {
    let (n, m) = rows.samples.shape();
    let mut sums = vec![0.0; m];
    if n == 0 {
        return sums;
    }
    let columns: Vec<&[f64]> = rows.samples.as_slice().chunks_exact(n).collect();
    for range in rows.ranges() {
        for i in range {
            for (s, column) in sums.iter_mut().zip(&columns) {
                *s += f(column[i]);
            }
        }
    }
    sums
}

/// `data` with `offset[j]` taken off column `j`.
pub(crate) fn centred(data: &DMatrix<f64>, offset: &DVector<f64>) -> DMatrix<f64> {
    centred_of(Rows::all(data), offset)
}

/// `rows` gathered into a matrix of their own, `offset[j]` taken off column `j`.
pub(crate) fn centred_of(rows: Rows<'_>, offset: &DVector<f64>) -> DMatrix<f64> {
    let (n, m) = rows.samples.shape();
    let mut x = DMatrix::zeros(rows.count(), m);
    if n == 0 {
        return x;
    }
    let sources = rows.samples.as_slice().chunks_exact(n);
    let targets = x.as_mut_slice().chunks_exact_mut(rows.count().max(1));
    for ((target, source), &o) in targets.zip(sources).zip(offset.iter()) {
        let mut at = 0;
        for range in rows.ranges() {
            let (from, to) = (&source[range.clone()], &mut target[at..at + range.len()]);
            // As nalgebra's `add_scalar_mut(-o)`.
            for (t, v) in to.iter_mut().zip(from) {
                *t = v + -o;
            }
            at += range.len();
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_bits_as_nalgebra() {
        let data = DMatrix::from_fn(1001, 5, |r, c| {
            ((r * 31 + c * 7) % 97) as f64 * 0.013 + 1e3 * c as f64
        });
        let expected = data.row_mean().transpose();
        let means = column_means(&data);
        assert_eq!(means, expected);
        let mut shifted = data.clone();
        for (mut col, o) in shifted.column_iter_mut().zip(expected.iter()) {
            col.add_scalar_mut(-o);
        }
        assert_eq!(centred(&data, &means), shifted);
        let squares = column_sums(&shifted, |v| v * v);
        for (s, column) in squares.iter().zip(shifted.column_iter()) {
            assert_eq!(*s, column.iter().map(|v| v * v).sum::<f64>());
        }
        assert_eq!(column_means(&DMatrix::zeros(0, 3)), DVector::zeros(3));
    }

    #[test]
    fn row_ranges_give_what_the_selected_rows_would() {
        let data = DMatrix::from_fn(300, 4, |r, c| {
            ((r * 13 + c * 5) % 41) as f64 * 0.37 - c as f64
        });
        let ranges = [0..40, 95..180, 299..300];
        let selected = data.select_rows(
            ranges
                .iter()
                .flat_map(Clone::clone)
                .collect::<Vec<_>>()
                .iter(),
        );
        let rows = Rows::in_ranges(&data, &ranges);
        assert_eq!(rows.count(), 126);
        let means = column_means_of(rows);
        assert_eq!(means, column_means(&selected));
        assert_eq!(centred_of(rows, &means), centred(&selected, &means));
        assert_eq!(
            centred_of(Rows::in_ranges(&data, &[]), &means).shape(),
            (0, 4)
        );
    }
}
