//! The workstation session on the in-process simulator, through its typed API: a recording that
//! loads back as a demonstration, training with its progress and K table, a reproduction that
//! puts the cube in the box, and Stop, which ends a reproduction with the arm holding.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

mod util;

use util::demos::write_demos;

use embody::workstation::{
    Activity, Ending, Evidence, RecordRequest, ReproduceRequest, RobotChoice, Session,
    SessionEvent, SimChoice, TrainRequest,
};
use embody_lbd::{
    Demonstration, KChoice, ReadSettings, Training, TrainingSettings, read_demonstration,
    read_demonstration_folder,
};
use embody_robot::Side;

fn sim_session() -> Session {
    let session = Session::start(&RobotChoice::Sim(SimChoice {
        camera_fps: 0.0,
        ..SimChoice::default()
    }))
    .unwrap();
    session.wait_for_state(Duration::from_secs(5)).unwrap();
    session
}

/// The next event `pick` selects, within `limit`.
fn wait_for<T>(
    session: &Session,
    limit: Duration,
    mut pick: impl FnMut(SessionEvent) -> Option<T>,
) -> T {
    let deadline = Instant::now() + limit;
    while Instant::now() < deadline {
        if let Some(found) = session
            .next_event(Duration::from_millis(100))
            .and_then(&mut pick)
        {
            return found;
        }
    }
    panic!("no such event within {limit:?}: {:?}", session.status());
}

fn train(session: &Session, demos: Vec<Demonstration>, out: &Path) -> Arc<Training> {
    let settings = TrainingSettings {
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
        .unwrap();
    wait_for(session, Duration::from_secs(120), |event| match event {
        SessionEvent::Trained(result) => Some(result.unwrap()),
        _ => None,
    })
}

#[test]
fn a_recording_loads_back_as_a_demonstration_of_the_scene() {
    let session = sim_session();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("demo.mcap");
    session
        .start_recording(&RecordRequest::new(file.clone()))
        .unwrap();
    let recorded = |session: &Session| session.status().recording.map_or(0, |r| r.samples);
    let deadline = Instant::now() + Duration::from_secs(10);
    while recorded(&session) < 50 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
    session.stop_recording().unwrap();
    let recording = wait_for(&session, Duration::from_secs(10), |event| match event {
        SessionEvent::Recorded(result) => Some(result.unwrap()),
        _ => None,
    });
    assert!(recording.samples >= 50, "{recording:?}");
    assert_eq!(recording.mcap, file);
    let demo = read_demonstration(&recording.csv, &ReadSettings::default())
        .unwrap()
        .demonstration;
    // p_o and p_f default to what the sim knows: its cube and its box.
    let scene = session.robot().link().scene().unwrap();
    let cube = scene.object("cube").unwrap().centre();
    assert!((demo.object_in_base() - cube).norm() < 1e-9);
    let bin = scene.container.bottom_center_in_base;
    assert!((demo.box_in_base() - bin).norm() < 1e-9);
    assert!(session.status().recording.is_none());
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

    // The object and the box from the robot: the sim's detections and its container.
    let request = ReproduceRequest {
        timeout: Duration::from_secs(90),
        ..ReproduceRequest::new(Arc::new(training.model.clone()))
    };
    session.reproduce(request).unwrap();
    let result = wait_for(&session, Duration::from_secs(120), |event| match event {
        SessionEvent::Reproduced(result) => Some(result.unwrap()),
        _ => None,
    });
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
        read_demonstration_folder(&demos, &ReadSettings::default())
            .unwrap()
            .demonstrations,
        &dir.path().join("model.json"),
    );
    session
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
    let result = wait_for(&session, Duration::from_secs(5), |event| match event {
        SessionEvent::Reproduced(result) => Some(result.unwrap()),
        _ => None,
    });
    assert_eq!(result.ending, Ending::Stopped);
    // Held: the arm comes to rest where it is and stays there.
    let right_hand = || {
        session
            .robot()
            .link()
            .latest_state()
            .unwrap()
            .right
            .endpoint_in_base
    };
    std::thread::sleep(Duration::from_millis(1000));
    let before = right_hand();
    std::thread::sleep(Duration::from_millis(500));
    let after = right_hand();
    let drift = (after.translation.vector - before.translation.vector).norm();
    assert!(drift < 1e-3, "the arm moved {drift} m after the stop");
}
