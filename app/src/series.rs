//! Live plot data: a bounded window of recent samples per series, so that no per-frame work
//! grows with how long the session has run.

use std::collections::VecDeque;

/// Points drawn per series at most; denser windows are decimated by striding.
const MAX_DRAWN: usize = 600;

/// The last `window_secs` of one value over time.
#[derive(Clone, Debug)]
pub(crate) struct Series {
    window_secs: f64,
    points: VecDeque<[f64; 2]>,
}

impl Series {
    pub(crate) fn new(window_secs: f64) -> Self {
        Self {
            window_secs,
            points: VecDeque::new(),
        }
    }

    /// Adds `value` at `t` seconds (non-finite values and times going back are left out).
    pub(crate) fn push(&mut self, t: f64, value: f64) {
        if !(t.is_finite() && value.is_finite()) || self.points.back().is_some_and(|p| p[0] > t) {
            return;
        }
        self.points.push_back([t, value]);
        while self
            .points
            .front()
            .is_some_and(|p| p[0] < t - self.window_secs)
        {
            self.points.pop_front();
        }
    }

    /// At most [`MAX_DRAWN`] of the points, evenly strided, the newest always included.
    pub(crate) fn drawn(&self) -> Vec<[f64; 2]> {
        let stride = self.points.len().div_ceil(MAX_DRAWN).max(1);
        let mut drawn: Vec<[f64; 2]> = self.points.iter().step_by(stride).copied().collect();
        if let Some(last) = self.points.back()
            && drawn.last() != Some(last)
        {
            drawn.push(*last);
        }
        drawn
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_only_the_window_and_draws_a_bounded_number_of_points() {
        let mut series = Series::new(10.0);
        for i in 0..100_000 {
            series.push(f64::from(i) * 0.001, f64::from(i));
        }
        let drawn = series.drawn();
        assert!(drawn.len() <= MAX_DRAWN + 1, "{}", drawn.len());
        assert_eq!(drawn.last(), Some(&[99.999, 99_999.0]));
        assert!(drawn[0][0] >= 99.999 - 10.0 - 1e-9, "{:?}", drawn[0]);
        series.push(50.0, 1.0);
        series.push(f64::NAN, 1.0);
        assert_eq!(series.drawn().last(), Some(&[99.999, 99_999.0]));
    }
}
