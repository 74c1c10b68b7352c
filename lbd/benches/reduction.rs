//! The reduced space against none, on the GMM bench's data (see `common`): the fit's time, one
//! regression step's time, and the reproduction error (in-sample and leave-one-out), at the
//! default 0.999 of the variance and at 0.99; and the same fit times and errors on the stack task
//! (`assets/tasks/stack.toml`, seeded synthetic demonstrations as `lbd/tests/stack.rs`), with
//! how many of 10 reproductions for new frame positions succeed against an ideal follower.
//!
//! `cargo bench -p embody-lbd --bench reduction` (`EMBODY_BENCH_DEMO=DIR` for recorded files).
//! Lines starting `embody-bench:` carry the errors and the ratios, reduced over full.

// A benchmark's setup may panic on a broken file: there is no one to report an error to.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use embody_lbd::{
    AlignmentMethod, EmFit, EmSettings, EventsOutcome, GmrCovariance, KChoice, PcaSettings,
    ReproductionPolicy, ReproductionSettings, SpatialPca, SyntheticTask, Task, TaskRegression,
    Training, TrainingSettings, fit_gmm, reduced_reproduction_error, reproduce_ideal,
    reproduction_error, train,
};
use nalgebra::DMatrix;
use rand::SeedableRng;

/// Components of every fit on the bench data, as the GMM bench's.
const K: usize = 6;

/// Components of the stack's fits, as its test.
const STACK_K: usize = 16;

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
            Some(r) => reduced_reproduction_error(&model.task, r, demo).unwrap(),
            None => reproduction_error(&model.task, &model.gmm, demo).unwrap(),
        })
        .sum();
    total / demos.len() as f64
}

/// PCA of the frame columns, then EM with `k` components in its space.
fn reduced_fit(
    data: &DMatrix<f64>,
    columns: &[usize],
    settings: &PcaSettings,
    em: &EmSettings,
    k: usize,
) -> EmFit {
    let pca = SpatialPca::fit(data, columns, settings, em.reg_covar).unwrap();
    fit_gmm(&pca.reduce(data).unwrap(), k, em).unwrap()
}

/// The kept axes of `training`'s reduction, for the log; empty without one.
fn kept_axes(training: &Training) -> String {
    training
        .model
        .reduction
        .as_ref()
        .map_or(String::new(), |r| {
            let variances: Vec<String> = r
                .pca
                .variances()
                .iter()
                .map(|v| format!("{v:.2e}"))
                .collect();
            format!(
                " keeps {} of {} axes ({:.5} of the variance; variances [m²] {});",
                r.pca.kept(),
                SpatialPca::columns_of(&training.model.layout).len(),
                r.pca.explained(),
                variances.join(" ")
            )
        })
}

/// The stack task with and without the reduction: EM's fit time on its dataset, the
/// reproduction errors, and ideal-follower reproductions for 10 new frame layouts.
fn stack_numbers() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/stack.toml");
    let synthetic = SyntheticTask {
        sample_rate_hz: 25.0,
        ..SyntheticTask::stack(Task::read(&path).unwrap())
    };
    let demos = synthetic.generate().unwrap();
    let em = EmSettings::default();
    let mut full: Option<(f64, f64, f64)> = None;
    for reduction in [None, Some(PcaSettings::default())] {
        let settings = TrainingSettings {
            task: synthetic.task.clone(),
            alignment: AlignmentMethod::Dtw { band: Some(0.1) },
            k: KChoice::Fixed(STACK_K),
            reduction,
            ..TrainingSettings::default()
        };
        let training = train(&demos, &settings).unwrap();
        let data = &training.dataset.samples;
        let columns = SpatialPca::columns_of(&training.dataset.layout);
        let fit = || match &reduction {
            None => fit_gmm(data, STACK_K, &em).unwrap(),
            Some(pca) => reduced_fit(data, &columns, pca, &em, STACK_K),
        };
        let iterations = fit().iterations;
        let fit_s = fastest(5, || {
            black_box(fit());
        });
        let inside = in_sample_error(&training);
        let left_out = training.model.selection.table[0].loo.unwrap();
        let model = &training.model;
        let events = model.gripper_policy().events().to_vec();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
        let successes = (0..10)
            .filter(|_| {
                let (starts, frames) = synthetic.random_setup(&mut rng);
                let start = starts[0];
                let mut policy =
                    ReproductionPolicy::new(model, &frames, ReproductionSettings::default())
                        .unwrap();
                let steps = reproduce_ideal(&mut policy, start, 2000).unwrap();
                EventsOutcome::of(&steps, start, &events, &frames).success
            })
            .count();
        let (f_in, f_loo, f_fit) = *full.get_or_insert((inside, left_out, fit_s));
        println!(
            "embody-bench: stack {}:{} {} x {}, K = {STACK_K}: reproduction error in-sample {inside:.5} m (x{:.3}), leave-one-out {left_out:.5} m (x{:.3}); fit (fastest of 5) {:.1} ms (x{:.3}, {iterations} EM iterations); {successes}/10 ideal-follower reproductions succeed",
            reduction.map_or("full".to_owned(), |p| format!(
                "PCA {}",
                p.explained_variance
            )),
            kept_axes(&training),
            data.nrows(),
            data.ncols(),
            inside / f_in,
            left_out / f_loo,
            fit_s * 1e3,
            fit_s / f_fit,
        );
    }
}

/// Fits, errors and step times of one way of training.
struct Arm {
    name: String,
    training: Training,
    fit_s: f64,
    /// EM iterations of that fit.
    iterations: usize,
    step_us: f64,
}

fn benches(c: &mut Criterion) {
    stack_numbers();
    let common::BenchData {
        dataset: data,
        demos,
        model,
        source,
    } = common::bench_data();
    let columns = SpatialPca::columns_of(&model.layout);
    let em = EmSettings::default();
    println!(
        "embody-bench: data {source}, {} x {}",
        data.nrows(),
        data.ncols()
    );
    let demo = &demos[0];
    let origins = [demo.object_in_base(), demo.box_in_base()];
    let last = (model.aligned_length - 1) as f64;
    // One regression of every frame from time and the controller, as each reproduction step;
    // walking along the demonstration so every query differs.
    let step = |task: &mut TaskRegression, t: &mut f64| {
        *t = if *t >= last { 0.0 } else { *t + 1.0 };
        black_box(task.target_at(*t).unwrap());
    };
    let queries = 10_000;

    // Training at K = 6 with the leave-one-out column: no reduction, the default one, and a
    // stronger one to show what dropping variance costs.
    let arm = |reduction: Option<PcaSettings>| {
        let settings = TrainingSettings {
            k: KChoice::Fixed(K),
            reduction,
            ..TrainingSettings::default()
        };
        let training = train(&demos, &settings).unwrap();
        let fit = || match &reduction {
            None => fit_gmm(&data, K, &em).unwrap(),
            Some(pca) => reduced_fit(&data, &columns, pca, &em, K),
        };
        let iterations = fit().iterations;
        let fit_s = fastest(10, || {
            black_box(fit());
        });
        let mut task =
            TaskRegression::of_model(&training.model, &origins, GmrCovariance::TotalCovariance)
                .unwrap();
        let mut t = 0.0;
        let step_s = fastest(5, || (0..queries).for_each(|_| step(&mut task, &mut t)));
        let name = reduction.map_or("full".to_owned(), |p| {
            format!("PCA {}", p.explained_variance)
        });
        Arm {
            name,
            training,
            fit_s,
            iterations,
            step_us: step_s / queries as f64 * 1e6,
        }
    };
    let arms = [
        arm(None),
        arm(Some(PcaSettings::default())),
        arm(Some(PcaSettings {
            explained_variance: 0.99,
        })),
    ];
    let full = &arms[0];
    let loo = |t: &Training| t.model.selection.table[0].loo.unwrap();
    for arm in &arms {
        let kept = kept_axes(&arm.training);
        let (inside, left_out) = (in_sample_error(&arm.training), loo(&arm.training));
        println!(
            "embody-bench: {}:{kept} K = {K}: reproduction error in-sample {inside:.5} m (x{:.3}), leave-one-out {left_out:.5} m (x{:.3}); fit (fastest of 10) {:.2} ms (x{:.3}, {} EM iterations); regression step (fastest of 5 x {queries}) {:.2} µs (x{:.3})",
            arm.name,
            inside / in_sample_error(&full.training),
            left_out / loo(&full.training),
            arm.fit_s * 1e3,
            arm.fit_s / full.fit_s,
            arm.iterations,
            arm.step_us,
            arm.step_us / full.step_us,
        );
    }

    let mut group = c.benchmark_group("fit_k6");
    group.bench_function("full", |b| {
        b.iter(|| fit_gmm(black_box(&data), K, &em).unwrap())
    });
    group.bench_function("reduced", |b| {
        b.iter(|| reduced_fit(black_box(&data), &columns, &PcaSettings::default(), &em, K))
    });
    group.finish();

    let mut group = c.benchmark_group("regression_step");
    for (name, arm) in [("full", &arms[0]), ("reduced", &arms[1])] {
        let mut task = TaskRegression::of_model(
            &arm.training.model,
            &origins,
            GmrCovariance::TotalCovariance,
        )
        .unwrap();
        let mut t = 0.0;
        group.bench_function(name, |b| b.iter(|| step(&mut task, &mut t)));
    }
    group.finish();
}

criterion_group!(reduction, benches);
criterion_main!(reduction);
