//! Multivariate dynamic time warping, with an optional Sakoe-Chiba band.
//!
//! The local cost is the squared Euclidean distance between samples and the reported cost is the
//! square root of the accumulated cost along the best path, as `dtaidistance` defines it, so the
//! two can be compared number for number.

/// A multivariate series: samples stored one after another, `dim` values each.
#[derive(Clone, Copy, Debug)]
pub struct Series<'a> {
    data: &'a [f64],
    dim: usize,
}

impl<'a> Series<'a> {
    /// A series of `data.len() / dim` samples.
    ///
    /// # Panics
    /// If `dim` is 0 or does not divide `data.len()`: a programmer error.
    pub fn new(data: &'a [f64], dim: usize) -> Self {
        assert!(
            dim > 0 && data.len().is_multiple_of(dim),
            "{} values are not samples of {dim}",
            data.len()
        );
        Self { data, dim }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.data.len() / self.dim
    }

    /// True when the series has no samples.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    fn sample(&self, i: usize) -> &'a [f64] {
        &self.data[i * self.dim..(i + 1) * self.dim]
    }
}

/// The Sakoe-Chiba band as a fraction of the longer series' length: cells further than that from
/// the (scaled) diagonal are never visited. `None` searches the whole matrix.
pub type Band = Option<f64>;

/// The range of columns `j` row `i` may visit.
#[derive(Clone, Copy)]
struct Window {
    rows: usize,
    cols: usize,
    half_width: Option<usize>,
}

impl Window {
    fn new(rows: usize, cols: usize, band: Band) -> Self {
        let half_width = band.map(|fraction| {
            let longest = rows.max(cols) as f64;
            // The diagonal's slope between consecutive rows; the band must cover it to stay connected.
            let slope = (cols as f64 / rows as f64).ceil();
            (fraction.max(0.0) * longest).ceil().max(slope) as usize
        });
        Self {
            rows,
            cols,
            half_width,
        }
    }

    fn columns(&self, i: usize) -> (usize, usize) {
        match self.half_width {
            None => (0, self.cols),
            Some(w) => {
                let centre = if self.rows > 1 {
                    i * (self.cols - 1) / (self.rows - 1)
                } else {
                    0
                };
                (centre.saturating_sub(w), (centre + w + 1).min(self.cols))
            }
        }
    }
}

/// Which neighbour a cell's best path came from.
#[derive(Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
enum Step {
    Diagonal,
    Up,
    Left,
    Outside,
}

/// Fills one row of the accumulated-cost matrix from the previous row, recording each cell's step
/// when `steps` is given. `D` is the dimension when it is known at compile time (0 otherwise), so
/// the common small dimensions get an unrolled distance.
#[allow(clippy::too_many_arguments)]
fn fill_row<const D: usize>(
    a_i: &[f64],
    b: Series<'_>,
    (lo, hi): (usize, usize),
    previous: &[f64],
    current: &mut [f64],
    mut steps: Option<&mut [Step]>,
    first_row: bool,
) {
    let dim = if D == 0 { b.dim } else { D };
    let distance = |j: usize| -> f64 {
        let b_j = &b.data[j * dim..(j + 1) * dim];
        let mut sum = 0.0;
        for k in 0..dim {
            let d = a_i[k] - b_j[k];
            sum += d * d;
        }
        sum
    };
    // Cells outside this row's window stay unreachable for the next row.
    current[..lo].fill(f64::INFINITY);
    current[hi..].fill(f64::INFINITY);
    let mut left = f64::INFINITY;
    for j in lo..hi {
        let up = previous[j];
        let diagonal = if j > 0 {
            previous[j - 1]
        } else {
            f64::INFINITY
        };
        let best = if first_row && j == 0 {
            0.0
        } else {
            diagonal.min(up).min(left)
        };
        left = distance(j) + best;
        current[j] = left;
        if let Some(steps) = steps.as_deref_mut() {
            steps[j] = if first_row && j == 0 {
                Step::Outside
            } else if best == diagonal {
                Step::Diagonal
            } else if best == up {
                Step::Up
            } else {
                Step::Left
            };
        }
    }
}

/// Fills row `i`, dispatching to an unrolled kernel for dimensions up to 4.
fn fill_row_any(
    a: Series<'_>,
    i: usize,
    b: Series<'_>,
    window: (usize, usize),
    previous: &[f64],
    current: &mut [f64],
    steps: Option<&mut [Step]>,
) {
    let a_i = a.sample(i);
    let first = i == 0;
    match a.dim {
        1 => fill_row::<1>(a_i, b, window, previous, current, steps, first),
        2 => fill_row::<2>(a_i, b, window, previous, current, steps, first),
        3 => fill_row::<3>(a_i, b, window, previous, current, steps, first),
        4 => fill_row::<4>(a_i, b, window, previous, current, steps, first),
        _ => fill_row::<0>(a_i, b, window, previous, current, steps, first),
    }
}

/// The DTW cost of `a` against `b`, in two rows of memory.
///
/// # Panics
/// If the series differ in dimension: a programmer error.
pub fn dtw_cost(a: Series<'_>, b: Series<'_>, band: Band) -> f64 {
    assert_eq!(a.dim, b.dim, "series of different dimension");
    if a.is_empty() || b.is_empty() {
        return f64::INFINITY;
    }
    let window = Window::new(a.len(), b.len(), band);
    let mut previous = vec![f64::INFINITY; b.len()];
    let mut current = vec![f64::INFINITY; b.len()];
    for i in 0..a.len() {
        fill_row_any(a, i, b, window.columns(i), &previous, &mut current, None);
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len() - 1].sqrt()
}

/// The DTW cost and the best warping path, as `(index in a, index in b)` pairs from `(0, 0)` to
/// the last samples of both, each index non-decreasing.
///
/// Memory is one byte per cell for the path and two rows of costs.
///
/// # Panics
/// If the series differ in dimension: a programmer error.
pub fn dtw_path(a: Series<'_>, b: Series<'_>, band: Band) -> (f64, Vec<(usize, usize)>) {
    assert_eq!(a.dim, b.dim, "series of different dimension");
    if a.is_empty() || b.is_empty() {
        return (f64::INFINITY, Vec::new());
    }
    let (n, m) = (a.len(), b.len());
    let window = Window::new(n, m, band);
    let mut steps = vec![Step::Outside; n * m];
    let mut previous = vec![f64::INFINITY; m];
    let mut current = vec![f64::INFINITY; m];
    for i in 0..n {
        let row = &mut steps[i * m..(i + 1) * m];
        fill_row_any(
            a,
            i,
            b,
            window.columns(i),
            &previous,
            &mut current,
            Some(row),
        );
        std::mem::swap(&mut previous, &mut current);
    }
    let cost = previous[m - 1].sqrt();
    let mut path = Vec::with_capacity(n + m);
    let (mut i, mut j) = (n - 1, m - 1);
    loop {
        path.push((i, j));
        match steps[i * m + j] {
            Step::Diagonal => (i, j) = (i - 1, j - 1),
            Step::Up => i -= 1,
            Step::Left => j -= 1,
            Step::Outside => break,
        }
    }
    path.reverse();
    (cost, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2-D curve with no two samples alike.
    fn curve(n: usize) -> Vec<f64> {
        (0..n)
            .flat_map(|i| {
                let s = i as f64 / n as f64;
                [s, (3.0 * s).sin()]
            })
            .collect()
    }

    /// `a` stretched in time: sample `i` of `a` repeated `1 + (i % 3)` times.
    fn stretched(a: &[f64], dim: usize) -> (Vec<f64>, Vec<usize>) {
        let mut out = Vec::new();
        let mut warp = Vec::new();
        for i in 0..a.len() / dim {
            for _ in 0..=(i % 3) {
                out.extend_from_slice(&a[i * dim..(i + 1) * dim]);
                warp.push(i);
            }
        }
        (out, warp)
    }

    #[test]
    fn a_time_warped_copy_costs_nothing_and_the_warp_is_recovered() {
        let a = curve(120);
        let (b, warp) = stretched(&a, 2);
        let (cost, path) = dtw_path(Series::new(&a, 2), Series::new(&b, 2), None);
        assert_eq!(cost, 0.0);
        let expected: Vec<(usize, usize)> = warp.iter().enumerate().map(|(j, &i)| (i, j)).collect();
        assert_eq!(path, expected);
        assert_eq!(
            dtw_cost(Series::new(&a, 2), Series::new(&b, 2), Some(0.1)),
            0.0
        );
    }

    #[test]
    fn cost_is_the_root_of_the_accumulated_squared_distance() {
        // Two constant series one apart in each of two dimensions: every cell costs 2, and the
        // best path of 3 x 5 samples has 5 cells.
        let a = [0.0; 6];
        let b = [1.0; 10];
        let cost = dtw_cost(Series::new(&a, 2), Series::new(&b, 2), None);
        assert!((cost - 10.0_f64.sqrt()).abs() < 1e-12);
        let (path_cost, path) = dtw_path(Series::new(&a, 2), Series::new(&b, 2), None);
        assert_eq!(path_cost, cost);
        assert_eq!(path.len(), 5);
    }

    #[test]
    fn a_band_never_costs_less_than_the_full_search() {
        let a = curve(80);
        let b: Vec<f64> = curve(100).iter().map(|v| v * 1.1).collect();
        let full = dtw_cost(Series::new(&a, 2), Series::new(&b, 2), None);
        let banded = dtw_cost(Series::new(&a, 2), Series::new(&b, 2), Some(0.05));
        assert!(
            banded.is_finite() && banded >= full - 1e-12,
            "{banded} < {full}"
        );
        let (path_cost, path) = dtw_path(Series::new(&a, 2), Series::new(&b, 2), Some(0.05));
        assert!((path_cost - banded).abs() < 1e-12);
        assert_eq!((path[0], *path.last().unwrap()), ((0, 0), (79, 99)));
    }
}
