//! GMM fit, K sweep and GMR query timings, compared against scikit-learn and the `gmr`
//! package by `scripts/bench_reference.py` on the same data.
//!
//! `EMBODY_BENCH_DEMO=DIR cargo bench -p embody-lbd --bench gmm` (see `common`)
//! Lines starting `embody-bench:` carry facts (iteration counts) the script reads, and the EM
//! iteration's cost stage by stage: time, FLOP count, GFLOP/s, and the share of this core's
//! fused multiply-add peak (measured here, at the SIMD width EM ran in).

// A benchmark's setup may panic on a broken file: there is no one to report an error to.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use embody_lbd::{
    EmSettings, Gmm, Gmr, GmrCovariance, KMeans, fit_gmm, fit_gmm_from, profile_em, sweep_k,
    sweep_k_on,
};
use nalgebra::DMatrix;
use pulp::{Simd, WithSimd};

/// Iterations of the fixed-length EM run that gives the per-iteration time.
const FIXED_ITERATIONS: usize = 20;

/// Fused multiply-adds in flight at once in the peak loop: enough independent chains to cover
/// the FMA latency on two ports (4 cycles x 2 on Intel since Skylake).
const CHAINS: usize = 10;

/// This core's FMA throughput at the width pulp dispatches to: `CHAINS` independent chains of
/// `a = a * b + c`, no memory traffic.
struct FmaPeak {
    rounds: usize,
}

impl WithSimd for FmaPeak {
    type Output = (f64, usize);

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> (f64, usize) {
        let b = simd.splat_f64s(black_box(0.999_999));
        let c = simd.splat_f64s(black_box(1e-7));
        let mut acc = [simd.splat_f64s(1.0); CHAINS];
        let start = Instant::now();
        for _ in 0..self.rounds {
            for a in &mut acc {
                *a = simd.mul_add_e_f64s(*a, b, c);
            }
        }
        let seconds = start.elapsed().as_secs_f64();
        black_box(acc);
        let flops = (2 * CHAINS * S::F64_LANES * self.rounds) as f64;
        (flops / seconds, S::F64_LANES)
    }
}

/// Best of many short runs (on a shared machine some land in a quiet time slice), in FLOP/s.
fn fma_peak() -> (f64, usize) {
    (0..100)
        .map(|_| pulp::Arch::new().dispatch(FmaPeak { rounds: 100_000 }))
        .fold(
            (0.0, 1),
            |best, run| if run.0 > best.0 { run } else { best },
        )
}

/// The EM iteration's cost by stage, as `embody-bench:` lines: each stage's fastest iteration
/// over a few runs (on a shared machine, one no other process interrupted).
fn report_stages(data: &DMatrix<f64>, start: &Gmm) {
    let (peak, lanes) = fma_peak();
    let runs: Vec<_> = (0..5)
        .map(|_| profile_em(data, start, FIXED_ITERATIONS, 1e-6).unwrap())
        .collect();
    let iterations = (FIXED_ITERATIONS * runs.len()) as f64;
    println!(
        "embody-bench: em stages (N = {}, M = {}, K = {}), {} f64 lanes, FMA peak measured here {:.1} GFLOP/s; fastest of {iterations} iterations",
        data.nrows(),
        data.ncols(),
        start.n_components(),
        runs[0].simd_lanes,
        peak * 1e-9,
    );
    assert_eq!(
        lanes, runs[0].simd_lanes,
        "EM and the peak ran in one target"
    );
    let stage = |name: &str,
                 time: fn(&embody_lbd::EmProfile, usize) -> Duration,
                 flops: fn(&embody_lbd::StageFlops) -> f64,
                 bound: &str| {
        let best = runs
            .iter()
            .flat_map(|run| (0..run.iterations).map(move |i| time(run, i)))
            .min()
            .unwrap();
        let seconds = best.as_secs_f64();
        let flops = runs.iter().map(|run| flops(&run.flops)).sum::<f64>() / iterations;
        println!(
            "embody-bench:   {name:<16} {:>7.3} ms/iteration {:>6.2} MFLOP {:>6.2} GFLOP/s {:>5.1}% of peak; {bound}",
            seconds * 1e3,
            flops * 1e-6,
            flops / seconds * 1e-9,
            100.0 * flops / seconds / peak,
        );
        (seconds, flops)
    };
    let parts = [
        stage(
            "block copy",
            |p, i| p.stages[i].block,
            |_| 0.0,
            "loads and stores: the block's samples into whole vectors",
        ),
        stage(
            "E-step Z Θ",
            |p, i| p.stages[i].forms,
            |f| f.forms,
            "FMA ports: one product x̃_i x̃_j per `group` FMAs, theta broadcast",
        ),
        stage(
            "log-sum-exp",
            |p, i| p.stages[i].responsibilities,
            |f| f.responsibilities,
            "polynomial exp, vectorised over samples",
        ),
        stage(
            "M-step Zᵀ R",
            |p, i| p.stages[i].accumulate,
            |f| f.accumulate,
            "FMA ports: a group of r loads per 4 products and 4 x group FMAs",
        ),
        stage(
            "M-step update",
            |p, i| p.m_step[i],
            |_| 0.0,
            "K Cholesky factors of M x M",
        ),
    ];
    // The fastest whole iteration, not the sum of each stage's fastest.
    let seconds = runs
        .iter()
        .flat_map(|run| {
            run.stages
                .iter()
                .zip(&run.m_step)
                .map(|(t, m)| t.block + t.forms + t.responsibilities + t.accumulate + *m)
        })
        .min()
        .unwrap()
        .as_secs_f64();
    let flops: f64 = parts.iter().map(|p| p.1).sum();
    println!(
        "embody-bench:   {:<16} {:>7.3} ms/iteration {:>6.2} MFLOP {:>6.2} GFLOP/s {:>5.1}% of peak",
        "one iteration",
        seconds * 1e3,
        flops * 1e-6,
        flops / seconds * 1e-9,
        100.0 * flops / seconds / peak,
    );
}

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
    // k-means alone, as the fit starts (with the default seed, not the one the fit draws).
    let kmeans = KMeans::fit(&data, 6, &settings.kmeans).unwrap();
    println!(
        "embody-bench: kmeans_k6 lloyd_iterations={} converged={}",
        kmeans.iterations(),
        kmeans.converged()
    );
    c.bench_function("kmeans_k6", |b| {
        b.iter(|| KMeans::fit(black_box(&data), 6, &settings.kmeans).unwrap())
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
    report_stages(&data, &start);
    c.bench_function("em_fixed_k6", |b| {
        b.iter(|| fit_gmm_from(black_box(&data), &start, &fixed).unwrap())
    });

    let sweep = sweep_k(&data, 1..=10, &settings).unwrap();
    let total: usize = sweep.fits.iter().map(|f| f.iterations).sum();
    println!("embody-bench: sweep/gmm_sweep_k1_10 iterations={total}");
    println!("embody-bench: sweep/gmm_sweep_k1_10_1_thread iterations={total}");
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("gmm_sweep_k1_10", |b| {
        b.iter(|| sweep_k(black_box(&data), 1..=10, &settings).unwrap())
    });
    group.bench_function("gmm_sweep_k1_10_1_thread", |b| {
        b.iter(|| sweep_k_on(black_box(&data), 1..=10, &settings, 1).unwrap())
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
