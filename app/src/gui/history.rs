//! Live plot data: a bounded window of recent samples per series, so that no per-frame work
//! grows with how long the session has run.

use std::collections::VecDeque;

/// Points drawn per series at most; denser windows are decimated by striding.
const MAX_DRAWN: usize = 600;

/// The last `window_secs` of one value over time.
#[derive(Clone, Debug)]
pub(super) struct Series {
    window_secs: f64,
    points: VecDeque<[f64; 2]>,
}

impl Series {
    pub(super) fn new(window_secs: f64) -> Self {
        Self {
            window_secs,
            points: VecDeque::new(),
        }
    }

    /// Adds `value` at `t` seconds (non-finite values and times going back are left out).
    pub(super) fn push(&mut self, t: f64, value: f64) {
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
    pub(super) fn drawn(&self) -> Vec<[f64; 2]> {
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

/// The delay of `output` behind `input`, seconds: the shift in `0..=max_secs` (10 ms steps) that
/// brings the two closest (least mean square). `None` while the input has barely moved, when
/// any shift fits as well as another.
pub(super) fn lag_secs(input: &Series, output: &Series, max_secs: f64) -> Option<f64> {
    let input: Vec<[f64; 2]> = input.drawn();
    let output: Vec<[f64; 2]> = output.drawn();
    let (first, last) = (input.first()?[0], input.last()?[0]);
    let values = input.iter().map(|p| p[1]);
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if hi - lo < MIN_MOTION {
        return None;
    }
    let at = |t: f64| -> Option<f64> {
        if t < first || t > last {
            return None;
        }
        let i = input.partition_point(|p| p[0] < t).max(1);
        let ([t0, v0], [t1, v1]) = (input[i - 1], input[i.min(input.len() - 1)]);
        Some(if t1 > t0 {
            v0 + (v1 - v0) * (t - t0) / (t1 - t0)
        } else {
            v1
        })
    };
    let steps = (max_secs / LAG_STEP_SECS).round() as usize;
    (0..=steps)
        .filter_map(|s| {
            let shift = s as f64 * LAG_STEP_SECS;
            let (sum, n) = output
                .iter()
                .filter_map(|&[t, v]| Some((at(t - shift)? - v).powi(2)))
                .fold((0.0, 0), |(sum, n), e| (sum + e, n + 1));
            (n >= MIN_OVERLAP).then(|| (shift, sum / f64::from(n)))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(shift, _)| shift)
}

/// Input motion below this (metres or radians) tells nothing about the lag.
const MIN_MOTION: f64 = 0.02;
const LAG_STEP_SECS: f64 = 0.01;
/// Overlapping samples a shift needs to count.
const MIN_OVERLAP: u32 = 20;

#[cfg(test)]
mod lag_tests {
    use super::*;

    #[test]
    fn the_lag_of_a_delayed_copy_is_found() {
        let (mut input, mut output) = (Series::new(20.0), Series::new(20.0));
        for i in 0..1000 {
            let t = f64::from(i) * 0.01;
            input.push(t, (t * 1.3).sin() * 0.3);
            output.push(t, ((t - 0.25) * 1.3).sin() * 0.3);
        }
        let lag = lag_secs(&input, &output, 1.0).unwrap();
        assert!((lag - 0.25).abs() < 0.015, "{lag}");
        let mut still = Series::new(20.0);
        for i in 0..100 {
            still.push(f64::from(i) * 0.01, 0.1);
        }
        assert_eq!(lag_secs(&still, &output, 1.0), None);
    }
}
