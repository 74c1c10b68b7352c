//! GMM fit, K sweep and GMR query timings, compared against scikit-learn and the `gmr` package
//! by `scripts/bench_reference.py` on the same data.
//!
//! `EMBODY_BENCH_DEMO=DIR cargo bench -p embody-lbd --bench gmm` (see `common`)
//! Lines starting `embody-bench:` carry facts (iteration counts) the script reads.

// A benchmark's setup may panic on a broken file: there is no one to report an error to.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use embody_lbd::{EmSettings, Gmr, GmrCovariance, fit_gmm, fit_gmm_from, sweep_k};

/// Iterations of the fixed-length EM run that gives the per-iteration time.
const FIXED_ITERATIONS: usize = 20;

fn benches(c: &mut Criterion) {
    let common::BenchData {
        dataset: data,
        source,
        ..
    } = common::bench_data();
    println!(
        "embody-bench: data {source}, {} x {}",
        data.nrows(),
        data.ncols()
    );
    let settings = EmSettings::default();

    let fit = fit_gmm(&data, 6, &settings).unwrap();
    println!(
        "embody-bench: gmm_fit_k6 iterations={} converged={} log_likelihood={:.6}",
        fit.iterations, fit.converged, fit.log_likelihood
    );
    c.bench_function("gmm_fit_k6", |b| {
        b.iter(|| fit_gmm(black_box(&data), 6, &settings).unwrap())
    });

    // EM alone, a fixed number of iterations from a fixed start: the per-iteration cost.
    let start = fit_gmm(
        &data,
        6,
        &EmSettings {
            max_iter: 0,
            ..settings.clone()
        },
    )
    .unwrap()
    .model;
    let fixed = EmSettings {
        tol: 0.0,
        max_iter: FIXED_ITERATIONS,
        ..settings.clone()
    };
    println!("embody-bench: em_fixed_k6 iterations={FIXED_ITERATIONS}");
    c.bench_function("em_fixed_k6", |b| {
        b.iter(|| fit_gmm_from(black_box(&data), &start, &fixed).unwrap())
    });

    let sweep = sweep_k(&data, 1..=10, &settings).unwrap();
    let total: usize = sweep.fits.iter().map(|f| f.iterations).sum();
    println!("embody-bench: sweep/gmm_sweep_k1_10 iterations={total}");
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("gmm_sweep_k1_10", |b| {
        b.iter(|| sweep_k(black_box(&data), 1..=10, &settings).unwrap())
    });
    group.finish();

    let inputs = [0];
    let outputs: Vec<usize> = (1..data.ncols()).collect();
    let gmr = Gmr::new(
        &fit.model,
        &inputs,
        &outputs,
        GmrCovariance::TotalCovariance,
    )
    .unwrap();
    let mut out = gmr.prediction();
    let t_max = data.column(0).max();
    let mut t = 0.0;
    c.bench_function("gmr_query_k6", |b| {
        b.iter(|| {
            // Walk along the demonstration so every query differs.
            t = if t > t_max { 0.0 } else { t + 0.01 };
            gmr.predict(black_box(&[t]), &mut out).unwrap();
            black_box(out.covariance()[(0, 0)])
        })
    });
}

criterion_group!(gmm, benches);
criterion_main!(gmm);
