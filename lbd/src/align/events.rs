//! Alignment by gripper events: a demonstration splits at every gripper event of every arm, in
//! the order they happen, and each segment between two events is resampled to the reference's.

use nalgebra::DMatrix;

use crate::demonstration::Demonstration;
use crate::gripper::Grip;

/// A gripper changing state in a demonstration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GripperChange {
    /// The arm (its index in the task's order).
    pub arm: usize,
    /// The first sample in the new state.
    pub sample: usize,
    /// The new state.
    pub grip: Grip,
}

/// Every gripper event of a demonstration, of every arm that starts open, in the order they
/// happen (by sample, then by arm). An arm that starts closed has none: its first change would be
/// a release with no grasp before it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GripperEvents {
    /// The changes, in order.
    pub changes: Vec<GripperChange>,
}

impl GripperEvents {
    /// Every change of every arm that starts open.
    pub fn find(demo: &Demonstration) -> Self {
        let mut changes = Vec::new();
        for arm in 0..demo.arm_count() {
            let state = |i| Grip::from_value(demo.arm_grip(arm, i));
            if demo.is_empty() || state(0) == Grip::Closed {
                continue;
            }
            let mut current = Grip::Open;
            for sample in 1..demo.len() {
                let grip = state(sample);
                if grip != current {
                    current = grip;
                    changes.push(GripperChange { arm, sample, grip });
                }
            }
        }
        changes.sort_by_key(|c| (c.sample, c.arm));
        Self { changes }
    }

    /// The samples where arm `arm`'s gripper changes, in order.
    pub fn samples_of(&self, arm: usize) -> impl Iterator<Item = usize> + '_ {
        self.changes
            .iter()
            .filter(move |c| c.arm == arm)
            .map(|c| c.sample)
    }

    /// Each change's arm and new state, in order: what two demonstrations aligned by their events
    /// must share.
    pub fn sequence(&self) -> Vec<(usize, Grip)> {
        self.changes.iter().map(|c| (c.arm, c.grip)).collect()
    }

    /// The lengths of the segments before, between and after the events of a demonstration of
    /// `len` samples: one more than the events (two at one sample bound an empty segment).
    pub fn segment_lengths(&self, len: usize) -> Vec<usize> {
        let bounds = self.bounds(len);
        bounds.windows(2).map(|w| w[1] - w[0]).collect()
    }

    fn bounds(&self, len: usize) -> Vec<usize> {
        std::iter::once(0)
            .chain(self.changes.iter().map(|c| c.sample))
            .chain([len])
            .collect()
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

/// The values of `demo` with its segments between `events` resampled to `lengths` (one per
/// segment, as [`GripperEvents::segment_lengths`] gives them).
pub(crate) fn resample_segments(
    demo: &Demonstration,
    events: &GripperEvents,
    lengths: &[usize],
) -> DMatrix<f64> {
    let bounds = events.bounds(demo.len());
    let mut positions = Vec::with_capacity(lengths.iter().sum());
    for (bound, &len) in bounds.windows(2).zip(lengths) {
        segment_positions(bound[0], bound[1], len, &mut positions);
    }
    resample_rows(demo.values(), &positions)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demonstration::fixtures::line_demo;

    /// `line_demo` of 10 samples (closed from sample 5 on) opened again from `open`.
    fn opened_at(open: usize) -> Demonstration {
        let demo = line_demo("a", 10);
        let mut values = demo.values().clone();
        for i in open..10 {
            values[(i, 3)] = 0.0;
        }
        demo.with_samples(demo.time().to_vec(), values).unwrap()
    }

    #[test]
    fn finds_grasp_and_release() {
        let events = GripperEvents::find(&opened_at(8));
        let change = |sample, grip| GripperChange {
            arm: 0,
            sample,
            grip,
        };
        assert_eq!(
            events.changes,
            [change(5, Grip::Closed), change(8, Grip::Open)]
        );
        assert_eq!(events.segment_lengths(10), [5, 3, 2]);
        assert_eq!(events.samples_of(0).collect::<Vec<_>>(), [5, 8]);
    }

    #[test]
    fn an_arm_that_starts_closed_has_no_events() {
        let demo = line_demo("a", 10);
        let mut values = demo.values().clone();
        values[(0, 3)] = 1.0;
        let demo = demo.with_samples(demo.time().to_vec(), values).unwrap();
        assert_eq!(GripperEvents::find(&demo).changes, []);
        assert_eq!(GripperEvents::find(&line_demo("a", 10)).changes.len(), 1);
    }

    #[test]
    fn segments_keep_their_end_samples() {
        let demo = opened_at(8);
        let events = GripperEvents::find(&demo);
        let out = resample_segments(&demo, &events, &[9, 5, 3]);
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
