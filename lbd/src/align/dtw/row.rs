//! One row of the accumulated-cost matrix over one block of columns, and what each cell records.
//!
//! A row's arrays hold the block's columns from index 1 on; index 0 holds the column left of the
//! block (the block's left boundary), so a block anywhere in the matrix fills exactly the costs the
//! whole matrix would have there.

use super::Series;

/// Which neighbour a cell's best path came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub(super) enum Step {
    Diagonal = 0,
    Up = 1,
    Left = 2,
    /// The first cell: the path begins here.
    Start = 3,
}

/// What a row records of each cell besides its cost.
pub(super) trait Track {
    /// Whether the cells' steps are wanted at all (the cost alone needs none).
    const STEPS: bool;
    /// Cell `l` of the row's arrays took `step`.
    fn record(&mut self, l: usize, step: Step);
}

/// The cost alone.
pub(super) struct CostOnly;

impl Track for CostOnly {
    const STEPS: bool = false;
    fn record(&mut self, _: usize, _: Step) {}
}

/// Each cell's step: cell `l` at `steps[l - 1]`.
pub(super) struct Steps<'s>(pub &'s mut [Step]);

impl Track for Steps<'_> {
    const STEPS: bool = true;
    fn record(&mut self, l: usize, step: Step) {
        self.0[l - 1] = step;
    }
}

/// The cells one row fills.
#[derive(Clone, Copy)]
pub(super) struct RowSpan {
    /// The row (of `a`).
    pub i: usize,
    /// The block's first column (of `b`): index 1 of the row's arrays.
    pub first_col: usize,
    /// The block's last column, inclusive.
    pub last_col: usize,
    /// The band's columns of this row, `lo..hi`, over the whole matrix.
    pub window: (usize, usize),
}

/// Fills row `span.i` of the block from the row above (`previous`), `current[0]` holding the
/// block's left boundary, and records each cell in `track`. `D` is the dimension when it is known
/// at compile time (0 otherwise), so the common small dimensions get an unrolled distance.
fn fill_row<const D: usize, T: Track>(
    a_i: &[f64],
    b: Series<'_>,
    span: RowSpan,
    previous: &[f64],
    current: &mut [f64],
    track: &mut T,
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
    let (window_lo, window_hi) = span.window;
    let (lo, hi) = (
        window_lo.max(span.first_col),
        window_hi.min(span.last_col + 1),
    );
    let index = |j: usize| j + 1 - span.first_col;
    // Cells outside this row's window stay unreachable for the next row.
    if lo >= hi {
        current[1..].fill(f64::INFINITY);
        return;
    }
    current[1..index(lo)].fill(f64::INFINITY);
    current[index(hi)..].fill(f64::INFINITY);
    let mut left = current[index(lo) - 1];
    for j in lo..hi {
        let l = index(j);
        let up = previous[l];
        let diagonal = previous[l - 1];
        let start = span.i == 0 && j == 0;
        let best = if start {
            0.0
        } else {
            diagonal.min(up).min(left)
        };
        left = distance(j) + best;
        current[l] = left;
        if T::STEPS {
            let step = if start {
                Step::Start
            } else if !best.is_finite() {
                // No finite way in: a tie of infinities (or NaNs) says nothing, so take a step that
                // exists. Left is inside the window past its first column; on the first column the
                // cell above is inside the previous row's window, as the band covers the slope.
                if j > window_lo { Step::Left } else { Step::Up }
            } else if best == diagonal {
                Step::Diagonal
            } else if best == up {
                Step::Up
            } else {
                Step::Left
            };
            track.record(l, step);
        }
    }
}

/// Fills row `span.i` (see [`fill_row`]), dispatching to an unrolled kernel for dimensions up
/// to 4.
pub(super) fn fill_row_any<T: Track>(
    a: Series<'_>,
    b: Series<'_>,
    span: RowSpan,
    previous: &[f64],
    current: &mut [f64],
    track: &mut T,
) {
    let a_i = a.sample(span.i);
    match a.dim {
        1 => fill_row::<1, T>(a_i, b, span, previous, current, track),
        2 => fill_row::<2, T>(a_i, b, span, previous, current, track),
        3 => fill_row::<3, T>(a_i, b, span, previous, current, track),
        4 => fill_row::<4, T>(a_i, b, span, previous, current, track),
        _ => fill_row::<0, T>(a_i, b, span, previous, current, track),
    }
}
