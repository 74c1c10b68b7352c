//! DTW alignment and one reproduction step, on the files `embody lbd demo --out DIR` writes
//! (`EMBODY_BENCH_DEMO=DIR`: `demos/1.csv`, `demos/2.csv`, `model.json`), or on the same synthetic
//! set made here when it is unset. `scripts/bench_reference.py` runs the references on the same files.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use embody_lbd::{
    Demonstration, Grip, KChoice, Model, ReproductionPolicy, ReproductionSettings, Series,
    SyntheticSettings, TrainingSettings, dtw_cost, dtw_path, read_demonstration, train,
};
use nalgebra::Point3;

/// The two demonstrations DTW aligns, and the model the policy runs.
fn inputs() -> (Demonstration, Demonstration, Model) {
    if let Some(dir) = std::env::var_os("EMBODY_BENCH_DEMO").map(PathBuf::from) {
        let read = |name: &str| {
            read_demonstration(&dir.join("demos").join(name))
                .unwrap_or_else(|e| panic!("EMBODY_BENCH_DEMO: {e}"))
        };
        let model = Model::read(&dir.join("model.json"))
            .unwrap_or_else(|e| panic!("EMBODY_BENCH_DEMO: {e}"));
        return (read("1.csv"), read("2.csv"), model);
    }
    let demos = SyntheticSettings::default()
        .demonstrations()
        .unwrap_or_else(|e| panic!("{e}"));
    let settings = TrainingSettings {
        k: KChoice::Fixed(6),
        leave_one_out: false,
        ..TrainingSettings::default()
    };
    let model = train(&demos, &settings)
        .unwrap_or_else(|e| panic!("{e}"))
        .model;
    (demos[0].clone(), demos[1].clone(), model)
}

/// Hand position and gripper, one sample after another: what dtaidistance's `dtw_ndim` gets.
fn features(demo: &Demonstration) -> Vec<f64> {
    (0..demo.len())
        .flat_map(|i| {
            let p = demo.hand_in_base(i);
            [p.x, p.y, p.z, demo.grip(i)]
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let (a, b, model) = inputs();
    let (fa, fb) = (features(&a), features(&b));
    let (sa, sb) = (Series::new(&fa, 4), Series::new(&fb, 4));
    eprintln!(
        "DTW of {} x {} samples, 4 dimensions; model K = {}",
        a.len(),
        b.len(),
        model.gmm.n_components()
    );
    c.bench_function("dtw_cost", |bench| bench.iter(|| dtw_cost(sa, sb, None)));
    c.bench_function("dtw_path", |bench| bench.iter(|| dtw_path(sa, sb, None)));

    // One reproduction step: GMR of every frame from time, the controller, the gripper policy.
    let object = Point3::new(0.65, -0.2, -0.05);
    let goal = Point3::new(0.55, -0.6, 0.0);
    let new_policy = || {
        ReproductionPolicy::new(&model, &[object, goal], ReproductionSettings::default())
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let mut policy = new_policy();
    let mut hand = Point3::new(0.6, -0.3, 0.25);
    let mut grip = Grip::Open;
    c.bench_function("reproduction_step", |bench| {
        bench.iter(|| {
            let step = policy.step(hand, grip).unwrap_or_else(|e| panic!("{e}"));
            (hand, grip) = (step.target.position, step.grip);
            if step.finished {
                policy = new_policy();
            }
            step
        })
    });
}

criterion_group!(lbd_reproduction, benches);
criterion_main!(lbd_reproduction);
