//! Train with the defaults (what the panel's Train runs: DTW alignment, K = 1..10, the
//! leave-one-out folds), whole and stage by stage.
//!
//! `cargo bench -p embody-lbd --bench train` (`EMBODY_BENCH_DEMO=DIR` as in `common`). Before
//! criterion's `train/train_default`, it prints as `embody-bench:` lines where the CPU time goes:
//! every stage run one after the other on one thread (the alignment on its own threads), each
//! timed by the process's CPU clock, so other work on a shared machine adds waits but not time.
//! The fits' k-means is timed alone beside each fit; the EM share is the fit less that.

// A benchmark's setup may panic on a broken file: there is no one to report an error to.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use std::hint::black_box;
use std::time::{Duration, Instant};

use cpu_time::ProcessTime;
use criterion::{Criterion, criterion_group, criterion_main};
use embody_lbd::{
    Criterion as KCriterion, Dataset, EmSettings, FoldStart, KMeans, KMeansSettings,
    TrainingSettings, align, fit_gmm, reproduction_error, train,
};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// CPU time of one stage's runs, and the iterations they did.
#[derive(Default)]
struct Stage {
    cpu: Duration,
    runs: usize,
    iterations: usize,
}

impl Stage {
    fn time<R>(&mut self, run: impl FnOnce() -> R) -> R {
        let start = ProcessTime::now();
        let result = run();
        self.cpu += start.elapsed();
        self.runs += 1;
        result
    }

    fn seconds(&self) -> f64 {
        self.cpu.as_secs_f64()
    }
}

/// One K-means and one EM fit as `fit_gmm` runs them (the k-means seed drawn as it draws it).
struct FitStages {
    kmeans: Stage,
    fit: Stage,
}

impl FitStages {
    fn new() -> Self {
        Self {
            kmeans: Stage::default(),
            fit: Stage::default(),
        }
    }

    fn run(&mut self, data: &DMatrix<f64>, k: usize, settings: &EmSettings) -> embody_lbd::Gmm {
        let kmeans_settings = KMeansSettings {
            seed: ChaCha8Rng::seed_from_u64(settings.seed).random(),
            ..settings.kmeans.clone()
        };
        let lloyd = self
            .kmeans
            .time(|| KMeans::fit(data, k, &kmeans_settings).unwrap().iterations());
        self.kmeans.iterations += lloyd;
        let fit = self.fit.time(|| fit_gmm(data, k, settings).unwrap());
        self.fit.iterations += fit.iterations;
        fit.model
    }

    /// `name`'s line: k-means, then EM (the fit less its k-means).
    fn report(&self, name: &str) {
        println!(
            "embody-bench:   {name:<10} {:>3} fits: k-means {:.3} s CPU ({} Lloyd iterations), EM {:.3} s CPU ({} EM iterations)",
            self.fit.runs,
            self.kmeans.seconds(),
            self.kmeans.iterations,
            self.fit.seconds() - self.kmeans.seconds(),
            self.fit.iterations,
        );
    }
}

/// The default Train's stages one after the other, as `embody-bench:` lines.
fn report_stages(demos: &[embody_lbd::Demonstration], settings: &TrainingSettings) {
    let (k_max, em) = (10, &settings.em);
    let mut alignment_stage = Stage::default();
    let alignment = alignment_stage
        .time(|| align(demos, settings.alignment, settings.reference))
        .unwrap();
    let aligned = &alignment.demonstrations;
    let dataset = Dataset::complete_for(&settings.task, aligned);
    let mut full = FitStages::new();
    for k in (1..=k_max).rev() {
        full.run(&dataset.samples, k, em);
    }
    let (mut folds, mut fold_data, mut reproduction) =
        (FitStages::new(), Stage::default(), Stage::default());
    let mut by_k = Vec::new();
    for k in (1..=k_max).rev() {
        let (before, iterations) = (folds.fit.cpu + reproduction.cpu, folds.fit.iterations);
        for (held_out, demo) in aligned.iter().enumerate() {
            let data = fold_data.time(|| dataset.without(held_out));
            let model = folds.run(&data, k, em);
            reproduction.time(|| reproduction_error(&settings.task, &model, demo).unwrap());
        }
        by_k.push(format!(
            "K={k} {:.0} ms ({} EM iterations)",
            (folds.fit.cpu + reproduction.cpu - before).as_secs_f64() * 1e3,
            folds.fit.iterations - iterations,
        ));
    }
    println!(
        "embody-bench: train stages, one after the other on one thread ({} demonstrations, N = {}, K = 1..{k_max}):",
        demos.len(),
        dataset.samples.nrows(),
    );
    println!(
        "embody-bench:   alignment  {:.3} s CPU (on every core)",
        alignment_stage.seconds()
    );
    full.report("full fits");
    folds.report("folds");
    println!(
        "embody-bench:   folds' data {:.3} s CPU, reproduction errors {:.3} s CPU",
        fold_data.seconds(),
        reproduction.seconds()
    );
    println!(
        "embody-bench:   folds by K (fit and reproduction, 8 folds each): {}",
        by_k.join(", ")
    );
    let total = alignment_stage.seconds()
        + full.fit.seconds()
        + folds.fit.seconds()
        + fold_data.seconds()
        + reproduction.seconds();
    println!("embody-bench:   total      {total:.3} s CPU without the lone k-means runs");
}

/// The K each criterion picks from a trained model's table.
fn k_by(selection: &embody_lbd::KSelection, criterion: KCriterion) -> usize {
    let i = selection
        .table
        .iter()
        .enumerate()
        .filter_map(|(i, row)| KCriterion::value(criterion, row).map(|v| (i, v)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
        .0;
    selection.table[i].k
}

fn benches(c: &mut Criterion) {
    let common::BenchData { demos, source, .. } = common::bench_data();
    println!(
        "embody-bench: data {source}, {} demonstrations",
        demos.len()
    );
    let defaults = TrainingSettings::default();
    report_stages(&demos, &defaults);
    for fold_start in [FoldStart::KMeans, FoldStart::FullFit] {
        let settings = TrainingSettings {
            fold_start,
            ..defaults.clone()
        };
        let (wall, cpu) = (Instant::now(), ProcessTime::now());
        let selection = train(&demos, &settings).unwrap().model.selection;
        let (wall, cpu) = (wall.elapsed().as_secs_f64(), cpu.elapsed().as_secs_f64());
        let loo: Vec<String> = selection
            .table
            .iter()
            .map(|r| format!("{:.4}", r.loo.unwrap_or(f64::NAN)))
            .collect();
        println!(
            "embody-bench: train fold_start={fold_start:?}: {wall:.2} s wall, {cpu:.2} s CPU; K by AIC {}, by BIC {}, by LOO {}; LOO [m] by K: {}",
            k_by(&selection, KCriterion::Aic),
            k_by(&selection, KCriterion::Bic),
            k_by(&selection, KCriterion::LeaveOneOut),
            loo.join(" ")
        );
    }
    let mut group = c.benchmark_group("train");
    group.sample_size(10);
    group.bench_function("train_default", |b| {
        b.iter(|| train(black_box(&demos), &defaults).unwrap())
    });
    group.finish();
}

criterion_group!(train_bench, benches);
criterion_main!(train_bench);
