//! A fold is a view of the aligned dataset: building every fold allocates a few row ranges, never
//! the samples, and the whole training with a fold per demonstration keeps its peak memory a
//! small multiple of the dataset (a fold's copy would add one dataset per fold).
//!
//! One test in its own binary: the counting allocator counts every thread of the process.

#![allow(clippy::unwrap_used)]
// Tests: a failed set-up step should fail them.
// `GlobalAlloc` is an unsafe trait; the counting allocator passes every call to the system's.
#![allow(unsafe_code)]

mod counting;

use std::sync::atomic::Ordering;

use counting::{ALLOCATED, LIVE, PEAK};
use embody_lbd::{
    AlignmentMethod, Criterion, Dataset, FoldAssignment, KChoice, SyntheticSettings,
    TrainingSettings, align, train,
};

#[test]
fn a_fold_never_allocates_the_dataset_again() {
    let demos = SyntheticSettings {
        demonstrations: 12,
        sample_rate_hz: 10.0,
        ..Default::default()
    }
    .demonstrations()
    .unwrap();
    let alignment = AlignmentMethod::Dtw { band: Some(0.2) };
    let aligned = align(&demos, alignment, None).unwrap();
    let dataset = Dataset::complete(&aligned.demonstrations);
    let dataset_bytes = dataset.samples.len() * size_of::<f64>();

    for max_folds in [12, 5] {
        let assignment = FoldAssignment::new(demos.len(), max_folds, 0).unwrap();
        let before = ALLOCATED.load(Ordering::Relaxed);
        let mut rows = 0;
        for fold in 0..assignment.held_out().len() {
            rows += assignment
                .training_rows(fold, &dataset)
                .iter()
                .map(ExactSizeIterator::len)
                .sum::<usize>();
        }
        let allocated = ALLOCATED.load(Ordering::Relaxed) - before;
        // Every row is trained on by all folds but the one holding its demonstration out.
        assert_eq!(
            rows,
            dataset.samples.nrows() * (assignment.held_out().len() - 1)
        );
        assert!(
            allocated * 100 < dataset_bytes,
            "{max_folds} folds allocated {allocated} bytes for a dataset of {dataset_bytes}"
        );
    }

    // Training with a fold per demonstration: the dataset, the aligned demonstrations, and per
    // running fit EM's and k-means' centred copies and k-means' bounds (under three datasets per
    // core); twelve folds' copies would add eleven datasets on top (8.7 datasets were measured
    // on 2 cores, 2026-12-24).
    let settings = TrainingSettings {
        alignment,
        k: KChoice::Auto {
            criterion: Criterion::LeaveOneOut,
            k_max: 4,
        },
        k_cap: 4,
        folds: 12,
        ..Default::default()
    };
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let training = train(&demos, &settings).unwrap();
    let peak = PEAK.load(Ordering::Relaxed) - base;
    drop(training);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let bound = (3 * cores + 5) * dataset_bytes;
    eprintln!(
        "training's peak above its start: {peak} bytes, {:.1} datasets of {dataset_bytes} bytes \
         ({cores} cores, bound {bound})",
        peak as f64 / dataset_bytes as f64
    );
    assert!(peak < bound, "peak {peak} bytes, bound {bound}");
}
