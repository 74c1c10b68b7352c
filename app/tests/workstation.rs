//! The workstation session on the in-process simulator, through its typed API: a recording that
//! loads back as a demonstration, training with its progress and K table, a reproduction that
//! puts the cube in the box, and Stop, which ends a reproduction with the arm holding.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use embody::workstation::{
    Activity, Ending, RecordRequest, ReproduceRequest, RobotChoice, Session, SessionEvent,
    SimChoice, TaskOutcome, TrainRequest,
};
use embody_lbd::{
    Demonstration, KChoice, ReadSettings, Training, TrainingSettings, read_demonstration,
    read_demonstration_folder,
};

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

/// Six straight-line grab-and-place demonstrations with the right arm, as a teleoperator would
/// give them in the default scene: from in front of the robot down onto the object (`p_o`
/// around the sim's cube, at its centre), close, up, over the box, open 15 cm above its floor
/// (`p_f`, the box's bottom centre).
fn write_demos(dir: &Path) {
    let start = [0.60, -0.45, 0.10];
    for d in 0..6 {
        let wobble = |k: usize| ((d * 7 + k * 3) % 11) as f64 / 11.0 * 0.06 - 0.03;
        let p_o = [0.65 + wobble(0), -0.20 + wobble(1), -0.175];
        let p_f = [0.55 + wobble(2), -0.40 + wobble(3), -0.20];
        let above_o = [p_o[0], p_o[1], p_o[2] + 0.15];
        let above_f = [p_f[0], p_f[1], p_f[2] + 0.2];
        let mut text =
            "time,right_x,right_y,right_z,right_grip,p_o_x,p_o_y,p_o_z,p_f_x,p_f_y,p_f_z\n"
                .to_owned();
        let mut t = 0.0;
        let segments = [
            (start, above_o, 150, 0.0),
            (above_o, p_o, 100, 0.0),
            // The operator waits for the fingers to close before lifting.
            (p_o, p_o, 100, 1.0),
            (p_o, above_o, 80, 1.0),
            (above_o, above_f, 150, 1.0),
            (above_f, above_f, 60, 0.0),
        ];
        for (a, b, n, grip) in segments {
            for i in 0..n {
                let s = i as f64 / (n - 1) as f64;
                let s = s * s * (3.0 - 2.0 * s);
                let p: Vec<f64> = (0..3).map(|k| a[k] + (b[k] - a[k]) * s).collect();
                let row: Vec<String> = [t, p[0], p[1], p[2], grip]
                    .iter()
                    .chain(&p_o)
                    .chain(&p_f)
                    .map(|v| v.to_string())
                    .collect();
                text += &(row.join(",") + "\n");
                t += 0.01;
            }
        }
        std::fs::write(dir.join(format!("demo{d}.csv")), text).unwrap();
    }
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
    let cube = scene
        .object("cube")
        .unwrap()
        .pose_in_base
        .translation
        .vector;
    assert!((demo.object_in_base().coords - cube).norm() < 1e-9);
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
    write_demos(&demos);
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
    assert_eq!(result.ending, Ending::Finished, "{:?}", result.hand);
    assert_eq!(
        result.task,
        Some(TaskOutcome {
            grasped: true,
            in_box: true,
            grasps: 1,
            releases: 1,
            dropped: false,
        }),
        "hand ended at {:?}",
        result.hand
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
    write_demos(&demos);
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
    while !matches!(session.status().activity, Activity::Reproducing(p) if p.step >= 10) {
        assert!(Instant::now() < deadline, "{:?}", session.status());
        std::thread::sleep(Duration::from_millis(20));
    }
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
    std::thread::sleep(Duration::from_millis(1000));
    let before = session
        .robot()
        .link()
        .latest_state()
        .unwrap()
        .right
        .endpoint_in_base;
    std::thread::sleep(Duration::from_millis(500));
    let after = session
        .robot()
        .link()
        .latest_state()
        .unwrap()
        .right
        .endpoint_in_base;
    let drift = (after.translation.vector - before.translation.vector).norm();
    assert!(drift < 1e-3, "the arm moved {drift} m after the stop");
}
