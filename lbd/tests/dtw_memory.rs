//! An hour-long demonstration aligns by DTW without the matrix of its samples by the reference's:
//! the alignment's peak memory is linear in the two lengths (the path search once kept a byte per
//! cell, and banded or refused pairs past 64 Mi of them).
//!
//! One test in its own binary: the counting allocator counts every thread of the process.

#![allow(clippy::unwrap_used)]
// Tests: a failed set-up step should fail them.
// `GlobalAlloc` is an unsafe trait; the counting allocator passes every call to the system's.
#![allow(unsafe_code)]

mod counting;

use std::sync::atomic::Ordering;

use counting::{LIVE, PEAK};
use embody_lbd::{AlignmentMethod, SyntheticSettings, align};
use nalgebra::DMatrix;

#[test]
fn an_hour_long_demonstration_aligns_in_memory_linear_in_its_length() {
    let demos = SyntheticSettings {
        demonstrations: 2,
        ..Default::default()
    }
    .demonstrations()
    .unwrap();
    // The second demonstration slowed down to an hour at the same rate: each sample held for as
    // many samples as that takes.
    let source = &demos[1];
    let period = source.time()[1] - source.time()[0];
    let hold = ((3600.0 / period) as usize).div_ceil(source.len());
    let samples = source.len() * hold;
    let values = DMatrix::from_fn(samples, source.values().ncols(), |r, c| {
        source.values()[(r / hold, c)]
    });
    let time = (0..samples).map(|i| i as f64 * period).collect();
    let slow = source.with_samples(time, values).unwrap();
    let (n, m) = (slow.len(), demos[0].len());
    let demos = vec![demos[0].clone(), slow];

    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let aligned = align(&demos, AlignmentMethod::Dtw { band: None }, Some(0)).unwrap();
    let peak = PEAK.load(Ordering::Relaxed) - base;

    assert_eq!(aligned.demonstrations[1].len(), m);
    assert!(aligned.costs[1].is_finite(), "{}", aligned.costs[1]);
    // Per sample of the pair: the standardised features and the path (48 bytes), the search's 15
    // kept columns of costs (120 bytes per sample of the demonstration), its rows, and the steps
    // of one piece at a time (at most 64 bytes per sample).
    let per_sample = peak as f64 / (n + m) as f64;
    eprintln!(
        "{n} x {m} samples ({:.1} h at {:.0} Hz): peak {peak} bytes above the start, \
         {per_sample:.0} per sample; the matrix would be {} cells",
        (n as f64 * period) / 3600.0,
        1.0 / period,
        n * m
    );
    assert!(per_sample < 400.0, "{per_sample} bytes per sample");
    // A quarter of the byte per cell the whole matrix of steps took.
    assert!(peak * 4 < n * m, "peak {peak} bytes for {} cells", n * m);
}
