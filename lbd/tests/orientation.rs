//! The hand's orientation learned with the rest and reproduced: synthetic grab-and-place
//! demonstrations whose wrist turns to one angle at the grasp and another at the release, in each
//! form a task file can record it, with and without the reduced space.

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

mod util;

use embody_lbd::{
    ArmVariable, EventsOutcome, Grip, Model, PcaSettings, ReproductionPolicy, ReproductionSettings,
    SyntheticSettings, SyntheticTask, Task, TrainingSettings, grasp_reference, reproduce_ideal,
    train,
};
use nalgebra::UnitQuaternion;
use rand::SeedableRng;

/// The wrist's turn from pointing down at the grasp and at the release, radians.
const YAWS: [f64; 2] = [0.6, -0.4];

/// The turn about the base's z axis that takes the gripper pointing down to `q`.
fn yaw_of(q: &UnitQuaternion<f64>) -> f64 {
    (q * grasp_reference().inverse()).scaled_axis().z
}

fn synthetic(form: ArmVariable) -> SyntheticTask {
    let mut spec = util::task_file("grab-and-place-oriented").spec().clone();
    spec.arms[0].variables[1] = form;
    SyntheticTask {
        task: Task::new(spec).unwrap(),
        event_yaws_rad: YAWS.to_vec(),
        ..SyntheticSettings::default().task()
    }
}

/// Reproduces 10 new set-ups: every one grasps and releases where it should, with the wrist
/// turned as demonstrated (within 2 degrees) at both events.
fn reproduces_the_turns(synthetic: &SyntheticTask, model: &Model) {
    let events = model.gripper_policy().events().to_vec();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for trial in 0..10 {
        let (starts, frames) = synthetic.random_setup(&mut rng);
        let mut policy =
            ReproductionPolicy::new(model, &frames, ReproductionSettings::default()).unwrap();
        let steps = reproduce_ideal(&mut policy, starts[0], 2000).unwrap();
        let outcome = EventsOutcome::of(&steps, starts[0], &events, &frames);
        assert!(outcome.success, "trial {trial}: {outcome:?}");
        let changes: Vec<f64> = steps
            .windows(2)
            .filter(|pair| pair[0].grip != pair[1].grip)
            .map(|pair| yaw_of(&pair[1].orientation.unwrap()))
            .collect();
        eprintln!("trial {trial}: yaw at the grasp and the release {changes:?} rad");
        assert_eq!(changes.len(), 2, "trial {trial}");
        for (yaw, expected) in changes.iter().zip(YAWS) {
            assert!(
                (yaw - expected).abs() < 2f64.to_radians(),
                "trial {trial}: {yaw} rad, demonstrated {expected}"
            );
        }
        assert_eq!(steps.last().unwrap().grip, Grip::Open);
    }
}

#[test]
fn a_quaternion_is_reproduced_at_both_events() {
    let (synthetic, model) = util::trained(synthetic(ArmVariable::Quaternion));
    let demos = synthetic.generate().unwrap();
    let first = demos[0].arm_orientation(0, 0).unwrap();
    assert!(first.angle_to(&grasp_reference()) < 1e-9);
    assert_eq!(model.layout.dimension(), 15);
    reproduces_the_turns(&synthetic, &model);
}

#[test]
fn a_rotation_vector_is_reproduced_at_both_events() {
    // Pointing down is a half turn: the rotation vectors start where the usual branch wraps.
    let (synthetic, model) = util::trained(synthetic(ArmVariable::RotationVector));
    reproduces_the_turns(&synthetic, &model);
}

#[test]
fn the_reduced_space_passes_the_orientation_through() {
    let synthetic = SyntheticTask {
        sample_rate_hz: 25.0,
        ..synthetic(ArmVariable::Quaternion)
    };
    let settings = TrainingSettings {
        reduction: Some(PcaSettings::default()),
        ..util::settings(&synthetic.task)
    };
    let model = train(&synthetic.generate().unwrap(), &settings)
        .unwrap()
        .model;
    assert!(model.reduction.is_some());
    reproduces_the_turns(&synthetic, &model);
}
