//! DTW alignment of the first two demonstrations, and one reproduction step of the model, compared
//! against dtaidistance and numpy by `scripts/bench_reference.py` on the same files (see `common`).

#![allow(missing_docs)]

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use embody_lbd::{
    Demonstration, Grip, ReproductionPolicy, ReproductionSettings, Series, dtw_cost, dtw_path,
};
use nalgebra::Point3;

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
    let common::BenchData {
        demos,
        model,
        source,
        ..
    } = common::bench_data();
    let (a, b) = (&demos[0], &demos[1]);
    println!("embody-bench: data {source}");
    let (fa, fb) = (features(a), features(b));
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
