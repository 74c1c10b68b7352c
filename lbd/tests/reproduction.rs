//! Reproduction on synthetic demonstrations, for object and box positions no demonstration had.

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

use embody_lbd::{
    AlignmentMethod, Grip, GripperControl, KChoice, ReproductionPolicy, ReproductionSettings,
    SyntheticSettings, TimeScaling, TrainingSettings, reproduce_ideal, train,
};
use nalgebra::Vector3;
use rand::SeedableRng;

fn model() -> (SyntheticSettings, embody_lbd::Model) {
    let synthetic = SyntheticSettings::default();
    let demos = synthetic.demonstrations().unwrap();
    let settings = TrainingSettings {
        alignment: AlignmentMethod::Dtw { band: Some(0.1) },
        k: KChoice::Fixed(10),
        leave_one_out: false,
        ..Default::default()
    };
    (synthetic, train(&demos, &settings).unwrap().model)
}

/// The grasp is within 1 cm of the new object with the gripper closed, the reproduction ends
/// within 1 cm of the new box with it open, and the gripper closes once and opens once.
#[test]
fn reproduction_grasps_the_new_object_and_releases_over_the_new_box() {
    let (synthetic, model) = model();

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
    for _ in 0..3 {
        let setup = synthetic.random_setup(&mut rng);
        let origins = [setup.object, setup.goal];
        let mut policy =
            ReproductionPolicy::new(&model, &origins, ReproductionSettings::default()).unwrap();
        let steps = reproduce_ideal(&mut policy, setup.start, 1000).unwrap();
        let last = steps.last().unwrap();
        assert!(last.finished, "the reproduction ends");

        let grips: Vec<Grip> = steps.iter().map(|s| s.grip).collect();
        let changes: Vec<usize> = (1..grips.len())
            .filter(|&i| grips[i] != grips[i - 1])
            .collect();
        assert_eq!(changes.len(), 2, "closes once, opens once: {grips:?}");
        let (close, open) = (changes[0], changes[1]);
        assert_eq!((grips[close], grips[open]), (Grip::Closed, Grip::Open));

        // The close is commanded from the hand's position at the step before.
        let at_close = (steps[close - 1].target.position - setup.object).norm();
        assert!(at_close < 0.01, "closes {at_close} m from the object");
        let closest_closed = steps[close..open]
            .iter()
            .map(|s| (s.target.position - setup.object).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            closest_closed < 0.01,
            "grasp {closest_closed} m from the object"
        );
        let at_release = (steps[open - 1].target.position - setup.goal).norm();
        assert!(at_release < 0.01, "opens {at_release} m from the box");
        let at_end = (last.target.position - setup.goal).norm();
        assert!(at_end < 0.01, "ends {at_end} m from the box");
        assert_eq!(last.grip, Grip::Open);
    }
}

/// A policy started where an interrupted one stopped targets what that one targeted there, and
/// goes on to the end.
#[test]
fn a_reproduction_resumes_where_it_was_interrupted() {
    let (synthetic, model) = model();
    let setup = synthetic.random_setup(&mut rand_chacha::ChaCha8Rng::seed_from_u64(7));
    let origins = [setup.object, setup.goal];
    let settings = ReproductionSettings::default();
    let mut whole = ReproductionPolicy::new(&model, &origins, settings).unwrap();
    let steps = reproduce_ideal(&mut whole, setup.start, 1000).unwrap();
    let middle = steps[steps.len() / 2];
    assert!(middle.time_input > 0.0);
    let mut resumed = ReproductionPolicy::new(&model, &origins, settings).unwrap();
    resumed.start_at(middle.time_input).unwrap();
    assert_eq!(resumed.time_input(), middle.time_input);
    let rest = reproduce_ideal(&mut resumed, middle.target.position, 1000).unwrap();
    assert_eq!(rest[0].target, middle.target);
    assert!(rest.last().unwrap().finished);
    assert!(
        rest.len() < steps.len(),
        "{} of {} steps",
        rest.len(),
        steps.len()
    );
    assert!(resumed.start_at(f64::NAN).is_err());
}

/// Adaptive time scaling: the time input runs at the demonstrated pace with the hand on its last
/// target, at half pace 1.5 tolerances behind it, not at all 2 tolerances or more behind; where
/// the robot sent the arm elsewhere (its workspace's edge), the lag is the hand's behind that.
#[test]
fn adaptive_time_stops_for_a_hand_twice_the_tolerance_behind_the_target_it_was_sent() {
    let (synthetic, model) = model();
    let setup = synthetic.random_setup(&mut rand_chacha::ChaCha8Rng::seed_from_u64(7));
    let settings = ReproductionSettings::default();
    let TimeScaling::Adaptive { tolerance_m } = settings.time_scaling else {
        panic!("adaptive by default");
    };
    let mut policy =
        ReproductionPolicy::new(&model, &[setup.object, setup.goal], settings).unwrap();
    let mut target = policy
        .step(setup.start, Grip::Open)
        .unwrap()
        .target
        .position;
    let mut advance = |policy: &mut ReproductionPolicy, lag_m: f64| {
        let before = policy.time_input();
        let step = policy
            .step(target + Vector3::new(0.0, lag_m, 0.0), Grip::Open)
            .unwrap();
        target = step.target.position;
        step.time_input - before
    };
    let pace = advance(&mut policy, 0.0);
    assert!(pace > 0.0);
    let half = advance(&mut policy, 1.5 * tolerance_m);
    assert!((half - pace / 2.0).abs() < 1e-9, "{half} against {pace}");
    assert!(advance(&mut policy, 2.0 * tolerance_m).abs() < 1e-9);
    assert_eq!(advance(&mut policy, 0.1), 0.0);

    // Sent 10 cm off the regression's target, the hand that reached it keeps the pace.
    let mut policy =
        ReproductionPolicy::new(&model, &[setup.object, setup.goal], settings).unwrap();
    let target = policy
        .step(setup.start, Grip::Open)
        .unwrap()
        .target
        .position;
    let sent = target - Vector3::new(0.0, 0.0, 0.1);
    policy.sent_target(0, sent);
    let before = policy.time_input();
    let step = policy.step(sent, Grip::Open).unwrap();
    assert!((step.time_input - before - pace).abs() < 1e-9);
}

/// Each gripper control on the ideal follower: regressed on time, the gripper follows the
/// demonstrated schedule and closes once and opens once; every control's target is a finite
/// value the hysteresis turned into the command.
#[test]
fn the_gripper_from_time_follows_the_demonstrated_schedule() {
    let (synthetic, model) = model();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let setup = synthetic.random_setup(&mut rng);
    let origins = [setup.object, setup.goal];
    for control in [
        GripperControl::Time,
        GripperControl::Relations,
        GripperControl::RelationsAndState,
    ] {
        let settings = ReproductionSettings {
            gripper: control,
            ..ReproductionSettings::default()
        };
        let mut policy = ReproductionPolicy::new(&model, &origins, settings).unwrap();
        let steps = reproduce_ideal(&mut policy, setup.start, 1000).unwrap();
        let mut grip = Grip::Open;
        for s in &steps {
            assert!(s.grip_target.is_finite(), "{control:?}: {s:?}");
            assert_eq!(s.grip, settings.hysteresis.next(grip, s.grip_target));
            grip = s.grip;
        }
        if control == GripperControl::Time {
            let changes = steps.windows(2).filter(|w| w[0].grip != w[1].grip).count();
            assert_eq!(changes, 2, "closes once and opens once on time");
        }
    }
}
