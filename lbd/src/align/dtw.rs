//! Multivariate dynamic time warping, with an optional Sakoe-Chiba band.
//!
//! The local cost is the squared Euclidean distance between samples and the reported cost is the
//! square root of the accumulated cost along the best path, as `dtaidistance` defines it, so the
//! two can be compared number for number.
//!
//! The path search keeps one step per cell inside the band and never steps out of the matrix,
//! whatever the costs are: where every way into a cell costs infinity (or NaN), it takes the way
//! that is there (left, or up on the window's first column) rather than trusting a tie.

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
            let longest = rows.max(cols);
            // NaN and negative fractions are the narrowest band, infinite ones the whole matrix.
            let width = (fraction.max(0.0) * longest as f64)
                .ceil()
                .min(longest as f64) as usize;
            width.max(Self::narrowest(rows, cols))
        });
        Self {
            rows,
            cols,
            half_width,
        }
    }

    /// The diagonal's slope between consecutive rows: a band must cover it to stay connected.
    fn narrowest(rows: usize, cols: usize) -> usize {
        cols.div_ceil(rows.max(1))
    }

    fn with_half_width(rows: usize, cols: usize, half_width: usize) -> Self {
        Self {
            rows,
            cols,
            half_width: Some(half_width),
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

    fn width(&self, i: usize) -> usize {
        let (lo, hi) = self.columns(i);
        hi - lo
    }

    /// Cells inside the window, over all rows.
    fn cells(&self) -> usize {
        match self.half_width {
            None => self.rows.saturating_mul(self.cols),
            Some(_) => (0..self.rows)
                .map(|i| self.width(i))
                .fold(0, usize::saturating_add),
        }
    }
}

/// Cells [`dtw_path`] keeps a step for (one byte each) for series of `rows` and `cols` samples.
pub fn dtw_path_cells(rows: usize, cols: usize, band: Band) -> usize {
    Window::new(rows, cols, band).cells()
}

/// The widest band for `rows` x `cols` samples whose path search keeps at most `max_cells` steps,
/// or `None` when not even the narrowest band does.
pub(crate) fn widest_band_within(rows: usize, cols: usize, max_cells: usize) -> Option<f64> {
    let longest = rows.max(cols);
    let fits = |w: usize| Window::with_half_width(rows, cols, w).cells() <= max_cells;
    let (mut lo, mut hi) = (Window::narrowest(rows, cols), longest);
    if longest == 0 || !fits(lo) {
        return None;
    }
    // Cells grow with the width: the largest width that fits, by bisection.
    while lo < hi {
        let mid = lo + (hi - lo).div_ceil(2);
        if fits(mid) { lo = mid } else { hi = mid - 1 }
    }
    // Half a sample under the width, so that `Window::new`'s rounding up lands on it exactly.
    Some((lo as f64 - 0.5).max(0.0) / longest as f64)
}

/// Which neighbour a cell's best path came from.
#[derive(Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
enum Step {
    Diagonal,
    Up,
    Left,
    /// The first cell: the path begins here.
    Start,
}

/// One row of the accumulated-cost matrix: its columns and, when the path is wanted, where its
/// steps go (one per column of the window).
struct Row<'s> {
    window: (usize, usize),
    steps: Option<&'s mut [Step]>,
}

/// Fills one row of the accumulated-cost matrix from the previous row, recording each cell's step
/// when the row has steps. `D` is the dimension when it is known at compile time (0 otherwise), so
/// the common small dimensions get an unrolled distance.
fn fill_row<const D: usize>(
    a_i: &[f64],
    b: Series<'_>,
    row: Row<'_>,
    previous: &[f64],
    current: &mut [f64],
    first_row: bool,
) {
    let Row {
        window: (lo, hi),
        mut steps,
    } = row;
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
        let start = first_row && j == 0;
        let best = if start {
            0.0
        } else {
            diagonal.min(up).min(left)
        };
        left = distance(j) + best;
        current[j] = left;
        if let Some(steps) = steps.as_deref_mut() {
            steps[j - lo] = if start {
                Step::Start
            } else if !best.is_finite() {
                // No finite way in: a tie of infinities (or NaNs) says nothing, so take a step that
                // exists. Left is inside the window past its first column; on the first column the
                // cell above is inside the previous row's window, as the band covers the slope.
                if j > lo { Step::Left } else { Step::Up }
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
    row: Row<'_>,
    previous: &[f64],
    current: &mut [f64],
) {
    let a_i = a.sample(i);
    let first = i == 0;
    match a.dim {
        1 => fill_row::<1>(a_i, b, row, previous, current, first),
        2 => fill_row::<2>(a_i, b, row, previous, current, first),
        3 => fill_row::<3>(a_i, b, row, previous, current, first),
        4 => fill_row::<4>(a_i, b, row, previous, current, first),
        _ => fill_row::<0>(a_i, b, row, previous, current, first),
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
        let row = Row {
            window: window.columns(i),
            steps: None,
        };
        fill_row_any(a, i, b, row, &previous, &mut current);
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len() - 1].sqrt()
}

/// The DTW cost and the best warping path, as `(index in a, index in b)` pairs from `(0, 0)` to
/// the last samples of both, each index non-decreasing.
///
/// Memory is one byte per cell inside the band ([`dtw_path_cells`]) and two rows of costs.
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
    let mut steps = vec![Step::Start; window.cells()];
    let mut previous = vec![f64::INFINITY; m];
    let mut current = vec![f64::INFINITY; m];
    let mut row_start = 0;
    for i in 0..n {
        let columns = window.columns(i);
        let width = columns.1 - columns.0;
        let row = Row {
            window: columns,
            steps: Some(&mut steps[row_start..row_start + width]),
        };
        fill_row_any(a, i, b, row, &previous, &mut current);
        std::mem::swap(&mut previous, &mut current);
        row_start += width;
    }
    let cost = previous[m - 1].sqrt();
    let mut path = Vec::with_capacity(n + m);
    let (mut i, mut j) = (n - 1, m - 1);
    row_start -= window.width(i);
    // Every recorded step leads to a cell inside the window, so this walk stays in the matrix.
    loop {
        path.push((i, j));
        let (lo, _) = window.columns(i);
        match steps[row_start + j - lo] {
            Step::Diagonal => (i, j) = (i - 1, j - 1),
            Step::Up => i -= 1,
            Step::Left => {
                j -= 1;
                continue;
            }
            Step::Start => break,
        }
        row_start -= window.width(i);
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

    /// Checks that `path` is a warping path of `n` x `m` samples inside `band`.
    fn assert_warping_path(path: &[(usize, usize)], n: usize, m: usize, band: Band) {
        assert_eq!(path.first(), Some(&(0, 0)));
        assert_eq!(path.last(), Some(&(n - 1, m - 1)));
        for pair in path.windows(2) {
            let ((i0, j0), (i1, j1)) = (pair[0], pair[1]);
            assert!(
                matches!((i1 - i0, j1 - j0), (1, 1) | (1, 0) | (0, 1)),
                "{pair:?}"
            );
        }
        let window = Window::new(n, m, band);
        for &(i, j) in path {
            let (lo, hi) = window.columns(i);
            assert!((lo..hi).contains(&j), "({i}, {j}) outside {lo}..{hi}");
        }
    }

    #[test]
    fn overflowed_costs_still_give_a_path_inside_the_matrix() {
        // The fuzzer's minimized case (issue 15): a demo of 4 samples whose third holds 1e300,
        // against a reference of 1 sample. From the third row on every cell costs infinity, and the
        // tie once sent the first column diagonally to column `usize::MAX`.
        let a = [0.0, 0.0, 1e300, 0.0];
        let b = [0.0];
        let (cost, path) = dtw_path(Series::new(&a, 1), Series::new(&b, 1), None);
        assert_eq!(cost, f64::INFINITY);
        assert_eq!(path, [(0, 0), (1, 0), (2, 0), (3, 0)]);
        // The same overflow on both sides of a wider matrix, with and without a band.
        let a = [1e200, -1e200, 1e200, 0.0, 1e200];
        let b = [-1e200, 1e200, 0.0];
        for band in [None, Some(0.0), Some(0.3)] {
            let (_, path) = dtw_path(Series::new(&a, 1), Series::new(&b, 1), band);
            assert_warping_path(&path, 5, 3, band);
        }
    }

    #[test]
    fn nan_costs_still_give_a_path_inside_the_matrix() {
        let a = [f64::NAN, 0.0, f64::NAN, 1.0, f64::NAN, f64::NAN];
        let b = [0.0, f64::NAN, 2.0, f64::NAN];
        for band in [None, Some(0.0), Some(f64::NAN), Some(f64::INFINITY)] {
            let (_, path) = dtw_path(Series::new(&a, 1), Series::new(&b, 1), band);
            assert_warping_path(&path, 6, 4, band);
            let (_, path) = dtw_path(Series::new(&b, 1), Series::new(&a, 1), band);
            assert_warping_path(&path, 4, 6, band);
        }
    }

    #[test]
    fn a_band_bounds_the_path_memory() {
        assert_eq!(dtw_path_cells(1000, 800, None), 800_000);
        let banded = dtw_path_cells(1000, 800, Some(0.01));
        // 10 samples either side of the diagonal, fewer where the band meets the matrix's edge.
        assert!(banded <= 1000 * 21 && banded > 1000 * 15, "{banded}");
        let max_cells = 50_000;
        let band = widest_band_within(1000, 800, max_cells).unwrap();
        assert!(dtw_path_cells(1000, 800, Some(band)) <= max_cells);
        let wider = band + 1.0 / 1000.0;
        assert!(dtw_path_cells(1000, 800, Some(wider)) > max_cells);
        // 10 rows against 10,000 columns stay connected only with a band of 1,000 columns either
        // side: about 20,000 cells.
        assert_eq!(widest_band_within(10, 10_000, 1000), None);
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
