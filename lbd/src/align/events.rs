//! Alignment by gripper events: a demonstration splits where the gripper closes and where it opens
//! again, and each of the three segments is resampled to a common length.

use nalgebra::DMatrix;

use crate::demonstration::Demonstration;

/// A gripper value at or above this is closed.
const CLOSED: f64 = 0.5;

/// Sample indices where the gripper first closes and then opens again.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GripperEvents {
    /// First sample with the gripper closed.
    pub close: usize,
    /// First sample after `close` with the gripper open again.
    pub open: usize,
}

impl GripperEvents {
    /// Finds the grasp and the release, or `None` when the demonstration lacks either (or starts
    /// closed, so the grasp has no approach segment).
    pub fn find(demo: &Demonstration) -> Option<Self> {
        let closed = |i: usize| demo.grip(i) >= CLOSED;
        let close = (1..demo.len()).find(|&i| closed(i) && !closed(i - 1))?;
        if (0..close).any(closed) {
            return None;
        }
        let open = (close + 1..demo.len()).find(|&i| !closed(i))?;
        Some(Self { close, open })
    }

    /// The lengths of the approach, carry and retreat segments of a demonstration of `len` samples.
    pub fn segment_lengths(&self, len: usize) -> [usize; 3] {
        [self.close, self.open - self.close, len - self.open]
    }
}

/// Resamples every column of `values` at the fractional row `positions`, linearly.
pub(crate) fn resample_rows(values: &DMatrix<f64>, positions: &[f64]) -> DMatrix<f64> {
    let last = values.nrows().saturating_sub(1);
    DMatrix::from_fn(positions.len(), values.ncols(), |r, c| {
        let p = positions[r].clamp(0.0, last as f64);
        let i = (p.floor() as usize).min(last);
        let f = p - i as f64;
        let next = (i + 1).min(last);
        values[(i, c)] * (1.0 - f) + values[(next, c)] * f
    })
}

/// Fractional rows that resample `segment` (a range of rows) to `len` evenly spaced samples.
fn segment_positions(start: usize, end: usize, len: usize, out: &mut Vec<f64>) {
    let span = (end - start).saturating_sub(1) as f64;
    for k in 0..len {
        let s = if len > 1 {
            k as f64 / (len - 1) as f64
        } else {
            0.0
        };
        out.push(start as f64 + s * span);
    }
}

/// The values of `demo` with its three segments resampled to `lengths`.
pub(crate) fn resample_segments(
    demo: &Demonstration,
    events: GripperEvents,
    lengths: [usize; 3],
) -> DMatrix<f64> {
    let bounds = [0, events.close, events.open, demo.len()];
    let mut positions = Vec::with_capacity(lengths.iter().sum());
    for (s, &len) in lengths.iter().enumerate() {
        segment_positions(bounds[s], bounds[s + 1], len, &mut positions);
    }
    resample_rows(demo.values(), &positions)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demonstration::tests::line_demo;

    #[test]
    fn finds_grasp_and_release() {
        let demo = line_demo("a", 10);
        let mut values = demo.values().clone();
        values[(8, 3)] = 0.0;
        let demo = demo.with_samples(demo.time().to_vec(), values).unwrap();
        let events = GripperEvents::find(&demo).unwrap();
        assert_eq!(events, GripperEvents { close: 5, open: 8 });
        assert_eq!(events.segment_lengths(demo.len()), [5, 3, 2]);
    }

    #[test]
    fn a_demo_that_never_opens_has_no_events() {
        assert_eq!(GripperEvents::find(&line_demo("a", 10)), None);
    }

    #[test]
    fn segments_keep_their_end_samples() {
        let demo = line_demo("a", 10);
        let mut values = demo.values().clone();
        values[(8, 3)] = 0.0;
        values[(9, 3)] = 0.0;
        let demo = demo.with_samples(demo.time().to_vec(), values).unwrap();
        let events = GripperEvents::find(&demo).unwrap();
        let out = resample_segments(&demo, events, [9, 5, 3]);
        assert_eq!(out.nrows(), 17);
        // Each segment starts and ends on the original samples, so the gripper steps exactly once
        // each way and x keeps its range.
        assert_eq!(out[(0, 0)], 0.0);
        assert!((out[(8, 0)] - 0.004).abs() < 1e-15);
        assert!((out[(9, 0)] - 0.005).abs() < 1e-15);
        assert!((out[(16, 0)] - 0.009).abs() < 1e-15);
        let grip: Vec<f64> = out.column(3).iter().copied().collect();
        assert_eq!(grip.iter().filter(|&&g| g == 1.0).count(), 5);
    }
}
