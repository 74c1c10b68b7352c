//! The handover task (both arms, one model over both, a frame the two share) learned from
//! synthetic demonstrations and reproduced against an ideal follower of both arms for object,
//! handover and box positions no demonstration had.

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

mod util;

use embody_lbd::{
    ArmsOutcome, ReproductionError, ReproductionPolicy, ReproductionSettings, SyntheticTask,
    reproduce_ideal_arms,
};
use nalgebra::Point3;
use rand::SeedableRng;

#[test]
fn both_arms_hand_the_object_over_for_new_positions() {
    let (synthetic, model) = util::trained(SyntheticTask::handover(util::task_file("handover")));
    assert_eq!(model.layout.dimension(), 21);
    // Right grasps, left grasps, right releases, left releases.
    assert_eq!(model.event_order, [0, 1, 0, 1]);
    let events: Vec<_> = (0..2)
        .map(|a| model.arm_gripper_policy(a).events().to_vec())
        .collect();

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
    let mut successes = 0;
    for trial in 0..10 {
        let (starts, frames) = synthetic.random_setup(&mut rng);
        let mut policy =
            ReproductionPolicy::new(&model, &frames, ReproductionSettings::default()).unwrap();
        let steps = reproduce_ideal_arms(&mut policy, &starts, 3000).unwrap();
        let outcome = ArmsOutcome::of(&steps, &starts, &events, &model.event_order, &frames);
        eprintln!("trial {trial}: {outcome:?}");
        successes += usize::from(outcome.success);
    }
    eprintln!("{successes} of 10 succeeded");
    assert!(successes >= 9, "{successes} of 10 succeeded");

    // A one-arm step is refused for a task of two.
    let (_, frames) = synthetic.random_setup(&mut rng);
    let mut policy =
        ReproductionPolicy::new(&model, &frames, ReproductionSettings::default()).unwrap();
    assert_eq!(
        policy.step(Point3::new(0.6, -0.3, 0.2), embody_lbd::Grip::Open),
        Err(ReproductionError::Arms {
            found: 1,
            expected: 2
        })
    );
}
