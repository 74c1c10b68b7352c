//! Per-column means and centring of a sample matrix (N x M, column-major), as k-means and EM
//! start every fit. The sums run sample by sample from zero, the order nalgebra's `row_mean`
//! takes, so the results are the same bit for bit; but all columns advance together, so the M
//! chains of dependent additions overlap instead of waiting on each other.

use nalgebra::{DMatrix, DVector};

/// The mean of each column of `data`.
pub(crate) fn column_means(data: &DMatrix<f64>) -> DVector<f64> {
    let n = data.nrows();
    let mut sums = column_sums(data, |v| v);
    if n > 0 {
        for s in &mut sums {
            *s /= n as f64;
        }
    }
    DVector::from_vec(sums)
}

/// `Σ_n f(x_nj)` for each column `j`, each summed in sample order from zero.
pub(crate) fn column_sums(data: &DMatrix<f64>, f: impl Fn(f64) -> f64) -> Vec<f64> {
    let (n, m) = data.shape();
    let mut sums = vec![0.0; m];
    if n == 0 {
        return sums;
    }
    let columns: Vec<&[f64]> = data.as_slice().chunks_exact(n).collect();
    for i in 0..n {
        for (s, column) in sums.iter_mut().zip(&columns) {
            *s += f(column[i]);
        }
    }
    sums
}

/// `data` with `offset[j]` taken off column `j`.
pub(crate) fn centred(data: &DMatrix<f64>, offset: &DVector<f64>) -> DMatrix<f64> {
    let mut x = data.clone();
    let n = x.nrows();
    if n > 0 {
        for (column, &o) in x.as_mut_slice().chunks_exact_mut(n).zip(offset.iter()) {
            // As nalgebra's `add_scalar_mut(-o)`.
            for v in column {
                *v += -o;
            }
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
}
