//! What the task tests share: a task file of `assets/tasks` and its synthetic demonstrations
//! learned as the tests learn them.

#![allow(clippy::unwrap_used)] // Test helpers: a failed set-up step should fail the test.

use std::path::Path;

use embody_lbd::{AlignmentMethod, KChoice, Model, SyntheticTask, Task, TrainingSettings, train};

/// `assets/tasks/<name>.toml`.
pub fn task_file(name: &str) -> Task {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/tasks")
        .join(format!("{name}.toml"));
    Task::read(&path).unwrap()
}

/// `synthetic`'s demonstrations at 25 Hz, and the model trained on them: DTW in a 10% band, K
/// fixed at 16 (AIC over 1..=16 picked 16 for the stack at 50 Hz, 420 s in a debug build), no
/// leave-one-out, to keep the tests short.
pub fn trained(synthetic: SyntheticTask) -> (SyntheticTask, Model) {
    let synthetic = SyntheticTask {
        sample_rate_hz: 25.0,
        ..synthetic
    };
    let demos = synthetic.generate().unwrap();
    let model = train(&demos, &settings(&synthetic.task)).unwrap().model;
    (synthetic, model)
}

/// The training settings of [`trained`] for `task`.
pub fn settings(task: &Task) -> TrainingSettings {
    TrainingSettings {
        task: task.clone(),
        alignment: AlignmentMethod::Dtw { band: Some(0.1) },
        k: KChoice::Fixed(16),
        leave_one_out: false,
        ..Default::default()
    }
}
