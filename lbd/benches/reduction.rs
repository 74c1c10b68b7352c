//! The reduced space against none, on the GMM bench's data (see `common`): the fit's time, one
//! regression step's time, and the reproduction error (in-sample and leave-one-out).
//!
//! `cargo bench -p embody-lbd --bench reduction` (`EMBODY_BENCH_DEMO=DIR` for recorded files).
//! Lines starting `embody-bench:` carry the errors and the ratios, reduced over full.

// A benchmark's setup may panic on a broken file: there is no one to report an error to.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use embody_lbd::{
    EmSettings, GmrCovariance, KChoice, PcaSettings, SpatialPca, TaskRegression, Training,
    TrainingSettings, fit_gmm, reduced_reproduction_error, reproduction_error, train,
};
use nalgebra::DMatrix;

/// Components of every fit here, as the GMM bench's.
const K: usize = 6;

/// Fastest of `runs` calls, in seconds: on a shared machine the fastest is the least disturbed.
fn fastest(runs: usize, mut f: impl FnMut()) -> f64 {
    (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Mean over the aligned demonstrations of the distance between each one's hand and the target
/// reproduced for its frames by a model trained on all of them.
fn in_sample_error(training: &Training) -> f64 {
    let model = &training.model;
    let demos = &training.alignment.demonstrations;
    let total: f64 = demos
        .iter()
        .map(|demo| match &model.reduction {
            Some(r) => reduced_reproduction_error(r, &model.layout, demo).unwrap(),
            None => reproduction_error(&model.gmm, &model.layout, demo).unwrap(),
        })
        .sum();
    total / demos.len() as f64
}

/// PCA of the frame columns, then EM in its space.
fn reduced_fit(data: &DMatrix<f64>, columns: &[usize], em: &EmSettings) {
    let pca = SpatialPca::fit(data, columns, &PcaSettings::default(), em.reg_covar).unwrap();
    black_box(fit_gmm(&pca.reduce(data).unwrap(), K, em).unwrap());
}

fn benches(c: &mut Criterion) {
    let common::BenchData {
        dataset: data,
        demos,
        model,
        source,
    } = common::bench_data();
    let columns = SpatialPca::columns_of(&model.layout);
    let em = EmSettings::default();
    let pca = SpatialPca::fit(&data, &columns, &PcaSettings::default(), em.reg_covar).unwrap();
    let variances: Vec<String> = pca.variances().iter().map(|v| format!("{v:.3e}")).collect();
    println!(
        "embody-bench: data {source}, {} x {}; PCA at {} keeps {} of {} axes ({:.5} of the variance); variances [m²] {}",
        data.nrows(),
        data.ncols(),
        pca.explained_variance(),
        pca.kept(),
        columns.len(),
        pca.explained(),
        variances.join(" ")
    );

    // Training at K = 6 with the leave-one-out column, with and without the reduction.
    let trained = |reduction| {
        let settings = TrainingSettings {
            k: KChoice::Fixed(K),
            reduction,
            ..TrainingSettings::default()
        };
        train(&demos, &settings).unwrap()
    };
    let (full, reduced) = (trained(None), trained(Some(PcaSettings::default())));
    let loo = |t: &Training| t.model.selection.table[0].loo.unwrap();
    let (in_full, in_reduced) = (in_sample_error(&full), in_sample_error(&reduced));
    let (loo_full, loo_reduced) = (loo(&full), loo(&reduced));
    println!(
        "embody-bench: reproduction error K = {K} [m]: in-sample full {in_full:.5}, reduced {in_reduced:.5} (ratio {:.3}); leave-one-out full {loo_full:.5}, reduced {loo_reduced:.5} (ratio {:.3})",
        in_reduced / in_full,
        loo_reduced / loo_full,
    );

    let fit_full = fastest(10, || {
        black_box(fit_gmm(&data, K, &em).unwrap());
    });
    let fit_reduced = fastest(10, || reduced_fit(&data, &columns, &em));
    println!(
        "embody-bench: fit K = {K}, fastest of 10: full {:.2} ms, reduced (PCA included) {:.2} ms, ratio {:.3}",
        fit_full * 1e3,
        fit_reduced * 1e3,
        fit_reduced / fit_full
    );
    let mut group = c.benchmark_group("fit_k6");
    group.bench_function("full", |b| {
        b.iter(|| fit_gmm(black_box(&data), K, &em).unwrap())
    });
    group.bench_function("reduced", |b| {
        b.iter(|| reduced_fit(black_box(&data), &columns, &em))
    });
    group.finish();

    // One regression of every frame from time and the controller, as each reproduction step.
    let demo = &demos[0];
    let origins = [demo.object_in_base(), demo.box_in_base()];
    let task = |t: &Training| {
        TaskRegression::of_model(&t.model, &origins, GmrCovariance::TotalCovariance).unwrap()
    };
    let last = (full.model.aligned_length - 1) as f64;
    let (mut task_full, mut task_reduced) = (task(&full), task(&reduced));
    let step = |task: &mut TaskRegression, t: &mut f64| {
        // Walk along the demonstration so every query differs.
        *t = if *t >= last { 0.0 } else { *t + 1.0 };
        black_box(task.target_at(*t).unwrap());
    };
    let mut t = 0.0;
    let queries = 10_000;
    let per_query = |seconds: f64| seconds / queries as f64 * 1e6;
    let step_full = per_query(fastest(5, || {
        (0..queries).for_each(|_| step(&mut task_full, &mut t))
    }));
    let step_reduced = per_query(fastest(5, || {
        (0..queries).for_each(|_| step(&mut task_reduced, &mut t))
    }));
    println!(
        "embody-bench: regression step, fastest of 5 x {queries}: full {step_full:.2} µs, reduced {step_reduced:.2} µs, ratio {:.3}",
        step_reduced / step_full
    );
    let mut group = c.benchmark_group("regression_step");
    group.bench_function("full", |b| b.iter(|| step(&mut task_full, &mut t)));
    group.bench_function("reduced", |b| b.iter(|| step(&mut task_reduced, &mut t)));
    group.finish();
}

criterion_group!(reduction, benches);
criterion_main!(reduction);
