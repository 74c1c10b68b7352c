//! The Sakoe-Chiba band: which columns each row of the accumulated-cost matrix visits.

use super::Band;

/// The range of columns `j` row `i` may visit.
#[derive(Clone, Copy)]
pub(super) struct Window {
    rows: usize,
    cols: usize,
    half_width: Option<usize>,
}

impl Window {
    pub(super) fn new(rows: usize, cols: usize, band: Band) -> Self {
        let half_width = band.map(|fraction| {
            let longest = rows.max(cols);
            // NaN and negative fractions are the narrowest band, infinite ones the whole matrix.
            let width = (fraction.max(0.0) * longest as f64)
                .ceil()
                .min(longest as f64) as usize;
            // The diagonal's slope between consecutive rows: a band must cover it to stay connected.
            width.max(cols.div_ceil(rows.max(1)))
        });
        Self {
            rows,
            cols,
            half_width,
        }
    }

    /// Row `i`'s columns, `lo..hi`.
    pub(super) fn columns(&self, i: usize) -> (usize, usize) {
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
