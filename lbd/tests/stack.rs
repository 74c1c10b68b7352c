//! The stack task (two grasps, two releases, three frames) learned from synthetic demonstrations
//! and reproduced against an ideal follower for frame positions no demonstration had.

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

mod util;

use embody_lbd::{
    EventsOutcome, ReproductionPolicy, ReproductionSettings, SyntheticTask, reproduce_ideal,
};
use rand::SeedableRng;

#[test]
fn stack_reproduces_its_four_gripper_events_for_new_positions() {
    let (synthetic, model) = util::trained(SyntheticTask::stack(util::task_file("stack")));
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
