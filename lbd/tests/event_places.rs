//! Grab-and-place judged as every task is, from where the demonstrations did each event (issue
//! 22): demonstrations that grasp 1 cm above the object's centre and release 4 cm above the box,
//! reproduced against an ideal follower for new object positions.

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

use embody_lbd::{
    AlignmentMethod, IdealReproduction, KChoice, ReproductionSettings, SyntheticSettings, Task,
    TrainingSettings, component_ellipses, regression_over_time, train,
};
use nalgebra::Vector3;
use rand::SeedableRng;

#[test]
fn a_grasp_above_the_object_and_a_release_above_the_box_are_judged_where_they_were_shown() {
    let offsets = [Vector3::new(0.0, 0.0, 0.01), Vector3::new(0.0, 0.0, 0.04)];
    let settings = SyntheticSettings {
        demonstrations: 8,
        sample_rate_hz: 25.0,
        ..SyntheticSettings::default()
    };
    let synthetic = embody_lbd::SyntheticTask {
        event_offsets_m: offsets.to_vec(),
        ..settings.task()
    };
    let demos = synthetic.generate().unwrap();
    let training = TrainingSettings {
        task: Task::grab_and_place(),
        alignment: AlignmentMethod::Dtw { band: Some(0.1) },
        k: KChoice::Fixed(6),
        leave_one_out: false,
        ..Default::default()
    };
    let model = train(&demos, &training).unwrap().model;

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(22);
    for trial in 0..5 {
        let setup = settings.random_setup(&mut rng);
        let origins = [setup.object, setup.goal];
        let run = IdealReproduction::run(
            &model,
            &origins,
            Some(setup.start),
            ReproductionSettings::default(),
        )
        .unwrap();
        let outcome = run.outcome(&model);
        assert!(outcome.success, "trial {trial}: {outcome:?}");
        // Where the hand was at each gripper change, seen from the event's frame: near the
        // demonstrated place, more than 1 cm from the frame's point the old judgement measured.
        let changes = run
            .steps
            .windows(2)
            .filter(|pair| pair[0].grip != pair[1].grip)
            .map(|pair| pair[0].target.position);
        for ((hand, origin), offset) in changes.zip(origins).zip(offsets) {
            assert!((hand - origin).norm() > 0.01, "trial {trial}");
            assert!((hand - origin - offset).norm() < 0.01, "trial {trial}");
        }
    }

    // The plots' reading of the same model: every aligned step, every component.
    let over_time = regression_over_time(&model, &model.gmm).unwrap();
    assert_eq!(over_time.secs.len(), model.aligned_length);
    assert_eq!(over_time.frames.len(), model.layout.frames.len());
    assert_eq!(over_time.axis(0, 2).count(), model.aligned_length);
    let hand_z = model.layout.frames[0].column + 2;
    assert_eq!(component_ellipses(&model, &model.gmm, hand_z).len(), 6);
}
