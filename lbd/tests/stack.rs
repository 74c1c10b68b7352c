//! The stack task (two grasps, two releases, three frames) learned from synthetic demonstrations
//! and reproduced against an ideal follower for frame positions no demonstration had.

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

use std::path::Path;

use embody_lbd::{
    AlignmentMethod, EventsOutcome, KChoice, ReproductionPolicy, ReproductionSettings,
    SyntheticTask, Task, TrainingSettings, reproduce_ideal, train,
};
use rand::SeedableRng;

fn stack_task() -> Task {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/stack.toml");
    Task::read(&path).unwrap()
}

#[test]
fn stack_reproduces_its_four_gripper_events_for_new_positions() {
    let synthetic = SyntheticTask {
        sample_rate_hz: 25.0,
        ..SyntheticTask::stack(stack_task())
    };
    let demos = synthetic.generate().unwrap();
    let settings = TrainingSettings {
        task: synthetic.task.clone(),
        alignment: AlignmentMethod::Dtw { band: Some(0.1) },
        // AIC over 1..=16 picked 16 at 50 Hz (420 s in a debug build); fixed here to keep the
        // test short.
        k: KChoice::Fixed(16),
        leave_one_out: false,
        ..Default::default()
    };
    let model = train(&demos, &settings).unwrap().model;
    let events = model.gripper_policy().events().to_vec();
    assert_eq!(events.len(), 4);

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
    let mut successes = 0;
    for trial in 0..10 {
        let (starts, frames) = synthetic.random_setup(&mut rng);
        let start = starts[0];
        let mut policy =
            ReproductionPolicy::new(&model, &frames, ReproductionSettings::default()).unwrap();
        let steps = reproduce_ideal(&mut policy, start, 2000).unwrap();
        let outcome = EventsOutcome::of(&steps, start, &events, &frames);
        eprintln!("trial {trial}: {outcome:?}");
        successes += usize::from(outcome.success);
    }
    assert!(successes >= 9, "{successes} of 10 succeeded");
}
