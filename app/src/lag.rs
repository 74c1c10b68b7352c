//! How far a robot's motion lags its operator's input: the shift that brings the two series
//! closest. The panel shows it live; the experiments report it for a whole demonstration.

/// Input motion below this (metres or radians) tells nothing about the lag.
const MIN_MOTION: f64 = 0.02;
/// The shifts tried, seconds apart.
const LAG_STEP_SECS: f64 = 0.01;
/// Overlapping samples a shift needs to count.
const MIN_OVERLAP: u32 = 20;

/// The delay of `output` behind `input` (both `[t, value]`, time increasing), seconds: the
/// shift in `0..=max_secs` (10 ms steps) that brings the two closest (least mean square).
/// `None` while the input has barely moved, when any shift fits as well as another.
pub fn lag_secs(input: &[[f64; 2]], output: &[[f64; 2]], max_secs: f64) -> Option<f64> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lag_of_a_delayed_copy_is_found() {
        let times = (0..1000).map(|i| f64::from(i) * 0.01);
        let input: Vec<[f64; 2]> = times.clone().map(|t| [t, (t * 1.3).sin() * 0.3]).collect();
        let output: Vec<[f64; 2]> = times.map(|t| [t, ((t - 0.25) * 1.3).sin() * 0.3]).collect();
        let lag = lag_secs(&input, &output, 1.0).unwrap();
        assert!((lag - 0.25).abs() < 0.015, "{lag}");
        let still: Vec<[f64; 2]> = (0..100).map(|i| [f64::from(i) * 0.01, 0.1]).collect();
        assert_eq!(lag_secs(&still, &output, 1.0), None);
    }
}
