//! The workstation session on the in-process simulator, through its typed API: a recording that
//! loads back as a demonstration, training with its progress and K table, a reproduction that
//! puts the cube in the box, Stop, which ends a reproduction with the arm holding, and Stop as
//! "Demonstrate for me" starts.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

mod util;

use util::demos::{write_demos, write_demos_turning};

use embody::workstation::{
    Activity, DemonstrateRequest, Ending, Evidence, RecordRequest, ReproduceRequest,
    ReproductionProgress, ReproductionResult, RobotChoice, Session, SessionError, SimChoice,
    TrainRequest,
};
use embody_lbd::{
    Demonstration, KChoice, ReadSettings, Task, Training, TrainingSettings, read_demonstration,
    read_demonstration_folder, read_demonstration_folder_for, read_demonstration_for,
};
use embody_robot::{Baxter, Replay, Side, SimWorld, gripper_pointing_down};

fn sim_session() -> Session {
    sim_session_in(SimWorld::default())
}

fn sim_session_in(world: SimWorld) -> Session {
    let session = Session::start(&RobotChoice::Sim(SimChoice {
        camera_fps: 0.0,
        world,
        ..SimChoice::default()
    }))
    .unwrap();
    session.wait_for_state(Duration::from_secs(5)).unwrap();
    session
}

fn train(session: &Session, task: &Task, demos: Vec<Demonstration>, out: &Path) -> Arc<Training> {
    let settings = TrainingSettings {
        task: task.clone(),
        k: KChoice::Fixed(8),
        leave_one_out: false,
        ..TrainingSettings::default()
    };
    session
        .train(TrainRequest {
            demos,
            settings,
            out: Some(out.to_owned()),
        })
        .unwrap()
        .wait(Duration::from_secs(120))
        .unwrap()
}

/// Where the sim's right endpoint is now.
fn right_hand(session: &Session) -> embody_robot::Pose {
    session
        .robot()
        .link()
        .latest_state()
        .unwrap()
        .right
        .endpoint_in_base
}

/// `training`'s model reproduced to its end (90 s at most), the frames from the robot; `check`
/// sees the progress the session's status shows meanwhile, every 20 ms.
fn reproduce(
    session: &Session,
    training: &Training,
    mut check: impl FnMut(&ReproductionProgress),
) -> ReproductionResult {
    let request = ReproduceRequest {
        timeout: Duration::from_secs(90),
        ..ReproduceRequest::new(Arc::new(training.model.clone()))
    };
    let reproduced = session.reproduce(request).unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        if let Activity::Reproducing(progress) = session.status().activity {
            check(&progress);
        }
        match reproduced.wait(Duration::from_millis(20)) {
            Ok(result) => return result,
            Err(SessionError::TimedOut { .. }) => {}
            Err(e) => panic!("{e}"),
        }
        assert!(Instant::now() < deadline, "{:?}", session.status());
    }
}

#[test]
fn a_recording_loads_back_as_a_demonstration_of_the_scene() {
    let session = sim_session();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("demo.mcap");
    let recording = session
        .start_recording(&RecordRequest::new(file.clone()))
        .unwrap();
    let recorded = |session: &Session| session.status().recording.map_or(0, |r| r.samples);
    let deadline = Instant::now() + Duration::from_secs(10);
    while recorded(&session) < 50 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
    session.stop_recording().unwrap();
    let recording = recording.wait(Duration::from_secs(10)).unwrap();
    assert!(recording.samples >= 50, "{recording:?}");
    assert_eq!(recording.mcap, file);
    let demo = read_demonstration(&recording.csv, &ReadSettings::default())
        .unwrap()
        .demonstration;
    // p_o and p_f default to what the sim knows: its cube and its box.
    let scene = session.robot().scene().unwrap();
    let cube = scene.object("cube").unwrap().centre();
    // Within 1 mm, not exactly: under physics the cube settles into its contacts (about 0.06 mm)
    // between the recording's start, which the CSV keeps, and this reading.
    assert!((demo.object_in_base() - cube).norm() < 1e-3);
    let bin = scene.container.bottom_center_in_base;
    assert!((demo.box_in_base() - bin).norm() < 1e-9);
    assert!(session.status().recording.is_none());
    // The same file is a demonstration of the task that records the hand's orientation: the
    // arm at rest, as the sim has it.
    let oriented =
        read_demonstration_for(&oriented_task(), &recording.csv, &ReadSettings::default())
            .unwrap()
            .demonstration;
    let at_rest = right_hand(&session);
    let recorded = oriented.arm_orientation(0, oriented.len() - 1).unwrap();
    assert!(
        recorded.angle_to(&at_rest.rotation) < 1e-6,
        "{recorded:?} {at_rest:?}"
    );
}

/// `assets/tasks/grab-and-place-oriented.toml`.
fn oriented_task() -> Task {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/grab-and-place-oriented.toml");
    Task::read(&path).unwrap()
}

#[test]
fn training_then_reproduction_puts_the_cube_in_the_box() {
    let session = sim_session();
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos");
    std::fs::create_dir(&demos).unwrap();
    write_demos(&demos, 6, 1.0);
    let model = dir.path().join("model.json");
    let training = train(
        &session,
        &Task::grab_and_place(),
        read_demonstration_folder(&demos, &ReadSettings::default())
            .unwrap()
            .demonstrations,
        &model,
    );
    assert_eq!(training.model.selection.k, 8);
    assert_eq!(training.model.selection.table.len(), 1);
    assert!(model.is_file());
    assert_eq!(
        session.status().training,
        None,
        "progress cleared at the end"
    );

    // The object and the box from the robot: the sim's detections and its container. Recorded,
    // so the recording's label carries the outcome.
    let file = dir.path().join("reproduction.mcap");
    let recording = session
        .start_recording(&RecordRequest::new(file.clone()))
        .unwrap();
    let result = reproduce(&session, &training, |_| {});
    session.stop_recording().unwrap();
    recording.wait(Duration::from_secs(10)).unwrap();
    assert_eq!(result.ending, Ending::Finished, "{:?}", result.arms);
    let task = &result.task;
    assert_eq!(
        (
            task.grasped,
            task.placed,
            task.grasps,
            task.releases,
            task.dropped,
            task.moved,
            task.evidence
        ),
        (true, true, 1, 1, false, 1, Evidence::Scene),
        "hand ended at {:?}: {task:?}",
        result.arms
    );
    assert!(result.succeeded());
    assert_eq!(session.status().activity, Activity::Idle);
    let replay = Replay::open(&file, &Baxter::embedded().unwrap()).unwrap();
    let label = replay.label.expect("the recording is labelled");
    assert_eq!(
        (label.task.as_str(), label.success),
        (Task::grab_and_place().name(), Some(true))
    );
}

#[test]
fn a_task_with_the_orientation_turns_the_wrist_as_demonstrated() {
    let session = sim_session_in(SimWorld::Physics);
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos");
    std::fs::create_dir(&demos).unwrap();
    let turn = 0.5;
    write_demos_turning(&demos, 6, 1.0, Some(turn));
    let task = oriented_task();
    let demonstrations = read_demonstration_folder_for(&task, &demos, &ReadSettings::default())
        .unwrap()
        .demonstrations;
    let training = train(
        &session,
        &task,
        demonstrations,
        &dir.path().join("model.json"),
    );
    assert!(training.model.layout.arm_orientation(0).is_some());
    let mut seen = 0;
    let result = reproduce(&session, &training, |progress| {
        if let Some(right) = progress.arms[Side::Right as usize] {
            assert!(right.orientation.is_some(), "{right:?}");
            seen += 1;
        }
    });
    assert!(seen > 0, "the progress showed the commanded orientation");
    assert!(result.succeeded(), "{:?}", result.task);
    // The hand ends over the box turned as the demonstrations had it, where the default task
    // points it straight down.
    let hand = right_hand(&session);
    let yaw = (hand.rotation * gripper_pointing_down(0.0).inverse()).scaled_axis();
    eprintln!("the hand ended turned by {yaw:?} rad from pointing down");
    assert!(
        (yaw.z - turn).abs() < 2f64.to_radians() && yaw.xy().norm() < 2f64.to_radians(),
        "the hand is turned by {yaw:?} rad from pointing down"
    );
}

#[test]
fn stop_ends_a_reproduction_and_the_arm_holds() {
    let session = sim_session();
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos");
    std::fs::create_dir(&demos).unwrap();
    write_demos(&demos, 6, 1.0);
    let training = train(
        &session,
        &Task::grab_and_place(),
        read_demonstration_folder(&demos, &ReadSettings::default())
            .unwrap()
            .demonstrations,
        &dir.path().join("model.json"),
    );
    let reproduced = session
        .reproduce(ReproduceRequest::new(Arc::new(training.model.clone())))
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(30);
    let progress = loop {
        match session.status().activity {
            Activity::Reproducing(p) if p.step >= 10 => break p,
            other => assert!(Instant::now() < deadline, "{other:?}"),
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    // Grab-and-place moves the right arm alone.
    assert!(progress.arms[Side::Left as usize].is_none(), "{progress:?}");
    let right = progress.arms[Side::Right as usize].expect("the right arm reproduces");
    assert_eq!(
        right.orientation, None,
        "the default task points the gripper down"
    );
    let commanded = right
        .commanded
        .expect("a posture commanded while streaming");
    // The sim's arm lags its command; the commanded posture is where the target is.
    let off = (commanded - right.target).norm();
    assert!(off < 0.01, "the commanded hand is {off} m from the target");
    assert!(
        session
            .reproduce(ReproduceRequest::new(Arc::new(training.model.clone())))
            .is_err(),
        "one activity at a time"
    );
    session.stop();
    let result = reproduced.wait(Duration::from_secs(5)).unwrap();
    assert_eq!(result.ending, Ending::Stopped);
    // Held: the arm comes to rest where it is and stays there.
    std::thread::sleep(Duration::from_millis(1000));
    let before = right_hand(&session);
    std::thread::sleep(Duration::from_millis(500));
    let after = right_hand(&session);
    let drift = (after.translation.vector - before.translation.vector).norm();
    assert!(drift < 1e-3, "the arm moved {drift} m after the stop");
}

#[test]
fn stop_as_demonstrate_for_me_starts_ends_the_run_with_none_recorded() {
    let session = Arc::new(sim_session());
    let dir = tempfile::tempdir().unwrap();
    session
        .open_library(&dir.path().join("demos"), Task::grab_and_place())
        .unwrap();
    let run = session
        .demonstrate_for_me(DemonstrateRequest { count: 2, seed: 1 })
        .unwrap();
    // Before the operator's first teleoperation (to the ready spot) starts: it ends at once.
    session.stop();
    let demonstrated = run.wait(Duration::from_secs(30)).unwrap();
    assert!(demonstrated.stopped && demonstrated.recordings.is_empty());
    assert!(!session.is_busy());
}
