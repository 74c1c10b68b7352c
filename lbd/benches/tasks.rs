//! Fit and step times per task file: training (alignment, completion, one EM fit at a fixed K,
//! no leave-one-out) and one reproduction step, on seeded synthetic demonstrations of each task.
//! `cargo bench -p embody-lbd --bench tasks`.

#![allow(missing_docs)]

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use embody_lbd::{
    AlignmentMethod, Demonstration, Grip, HandState, KChoice, Model, ReproductionPolicy,
    ReproductionSettings, SyntheticSettings, SyntheticTask, Task, TrainingSettings, train,
};
use nalgebra::Point3;
use rand::SeedableRng;

/// A task, its demonstrations, how it is trained, and frame positions to reproduce it for.
struct Case {
    name: &'static str,
    demos: Vec<Demonstration>,
    settings: TrainingSettings,
    /// Each arm's start.
    starts: Vec<Point3<f64>>,
    frames: Vec<Point3<f64>>,
}

fn settings(task: Task, k: usize) -> TrainingSettings {
    TrainingSettings {
        task,
        alignment: AlignmentMethod::Dtw { band: Some(0.1) },
        k: KChoice::Fixed(k),
        leave_one_out: false,
        ..TrainingSettings::default()
    }
}

fn cases() -> Vec<Case> {
    let tasks = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks");
    let read = |file: &str| Task::read(&tasks.join(file)).unwrap_or_else(|e| panic!("{e}"));
    // The thesis's data at the stack's rate, so the two differ only in their tasks.
    let grab = SyntheticSettings {
        sample_rate_hz: 25.0,
        ..SyntheticSettings::default()
    };
    let setup = grab.random_setup(&mut rand_chacha::ChaCha8Rng::seed_from_u64(7));
    let stack = SyntheticTask {
        sample_rate_hz: 25.0,
        ..SyntheticTask::stack(read("stack.toml"))
    };
    let (starts, frames) = stack.random_setup(&mut rand_chacha::ChaCha8Rng::seed_from_u64(7));
    let handover = SyntheticTask {
        sample_rate_hz: 25.0,
        ..SyntheticTask::handover(read("handover.toml"))
    };
    let (handover_starts, handover_frames) =
        handover.random_setup(&mut rand_chacha::ChaCha8Rng::seed_from_u64(7));
    // The same set with the wrist turned at the grasp and the release, its orientation recorded.
    let oriented = SyntheticTask {
        task: read("grab-and-place-oriented.toml"),
        event_yaws_rad: vec![0.6, -0.4],
        ..grab.task()
    };
    let panic = |e: &dyn std::fmt::Display| -> ! { panic!("{e}") };
    vec![
        Case {
            name: "grab-and-place",
            demos: grab.demonstrations().unwrap_or_else(|e| panic(&e)),
            // K = 6, as the other lbd benches; the stack's K = 16, as its test.
            settings: settings(read("grab-and-place.toml"), 6),
            starts: vec![setup.start],
            frames: vec![setup.object, setup.goal],
        },
        Case {
            name: "grab-and-place-oriented",
            demos: oriented.generate().unwrap_or_else(|e| panic(&e)),
            settings: settings(oriented.task.clone(), 6),
            starts: vec![setup.start],
            frames: vec![setup.object, setup.goal],
        },
        Case {
            name: "stack",
            demos: stack.generate().unwrap_or_else(|e| panic(&e)),
            settings: settings(stack.task.clone(), 16),
            starts,
            frames,
        },
        Case {
            name: "handover",
            demos: handover.generate().unwrap_or_else(|e| panic(&e)),
            // K = 16, as its test.
            settings: settings(handover.task.clone(), 16),
            starts: handover_starts,
            frames: handover_frames,
        },
    ]
}

fn policy(model: &Model, frames: &[Point3<f64>]) -> ReproductionPolicy {
    ReproductionPolicy::new(model, frames, ReproductionSettings::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

fn benches(c: &mut Criterion) {
    for case in cases() {
        let samples: usize = case.demos.iter().map(Demonstration::len).sum();
        eprintln!(
            "{}: {} demonstrations, {samples} samples, {} frames",
            case.name,
            case.demos.len(),
            case.frames.len()
        );
        let mut group = c.benchmark_group(format!("task_{}", case.name));
        group.sample_size(10);
        group.bench_function("fit", |b| {
            b.iter(|| train(&case.demos, &case.settings).unwrap_or_else(|e| panic!("{e}")))
        });
        group.finish();
        let model = train(&case.demos, &case.settings)
            .unwrap_or_else(|e| panic!("{e}"))
            .model;
        let mut step_policy = policy(&model, &case.frames);
        let resting = |starts: &[Point3<f64>]| -> Vec<HandState> {
            starts
                .iter()
                .map(|&hand_in_base| HandState {
                    hand_in_base,
                    grip: Grip::Open,
                })
                .collect()
        };
        let mut arms = resting(&case.starts);
        c.bench_function(&format!("task_{}/step", case.name), |b| {
            b.iter(|| {
                // One arm through the one-arm step (no allocation), two through `step_arms`.
                let finished = if let [arm] = arms.as_mut_slice() {
                    let step = step_policy
                        .step(arm.hand_in_base, arm.grip)
                        .unwrap_or_else(|e| panic!("{e}"));
                    (arm.hand_in_base, arm.grip) = (step.target.position, step.grip);
                    step.finished
                } else {
                    let step = step_policy
                        .step_arms(&arms)
                        .unwrap_or_else(|e| panic!("{e}"));
                    for (arm, command) in arms.iter_mut().zip(&step.arms) {
                        (arm.hand_in_base, arm.grip) = (command.target.position, command.grip);
                    }
                    step.finished
                };
                if finished {
                    step_policy = policy(&model, &case.frames);
                    arms = resting(&case.starts);
                }
                finished
            })
        });
    }
}

criterion_group!(lbd_tasks, benches);
criterion_main!(lbd_tasks);
