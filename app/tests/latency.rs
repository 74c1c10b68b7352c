//! Latency at every stage of the command path, on the in-process simulator: a recorded
//! teleoperation holds a sample of each stage on `/embody/latency`, read back from the MCAP, and
//! the session's live figures agree with them.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::time::{Duration, Instant};

use embody::workstation::{RecordRequest, RobotChoice, Session, SimChoice};
use embody_robot::{Hand, LatencyStage, OperatorFrame, Pose, Replay};
use nalgebra::{Translation3, UnitQuaternion};

/// The operator at `t`: the grip held (streaming) and the right hand going up and down 5 cm.
fn operator(t: f64) -> OperatorFrame {
    let at = |x: f64, y: f64, z: f64| {
        Pose::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
    };
    OperatorFrame {
        t,
        head: at(0.0, 1.6, 0.0),
        left: None,
        right: Some(Hand {
            pose: at(0.2, 1.2 + 0.05 * (t * 3.0).sin(), -0.4),
            grip: 1.0,
            trigger: 0.0,
            touchpad: false,
            menu: false,
        }),
    }
}

#[test]
fn a_recorded_teleoperation_holds_every_command_stage_and_the_session_shows_them() {
    let session = Session::start(&RobotChoice::Sim(SimChoice {
        camera_fps: 0.0,
        ..SimChoice::default()
    }))
    .unwrap();
    session.wait_for_state(Duration::from_secs(5)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("teleop.mcap");
    let recording = session
        .start_recording(&RecordRequest::new(file.clone()))
        .unwrap();
    session
        .teleoperate(embody_robot::MappingMode::Relative)
        .unwrap();
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(3) {
        session.operator_frame(operator(session.clock().now_secs()));
        std::thread::sleep(Duration::from_millis(10));
    }
    let live = session.status().latency;
    session.stop();
    session.stop_recording().unwrap();
    recording.wait(Duration::from_secs(10)).unwrap();

    let command_stages = [
        LatencyStage::InputAge,
        LatencyStage::InputToIk,
        LatencyStage::IkToWire,
        LatencyStage::CommandToState,
    ];
    for stage in command_stages {
        let figures = live
            .stage(stage)
            .unwrap_or_else(|| panic!("{stage:?}: {live:?}"));
        assert!(figures.samples > 0 && figures.median_secs <= figures.p99_secs);
    }
    // No front end showed a camera frame.
    assert_eq!(live.stage(LatencyStage::CameraToPanelShown), None);

    let replay = Replay::open(&file, session.baxter()).unwrap();
    assert_eq!(replay.undecoded, 0);
    let recorded = |stage| -> Vec<f64> {
        replay
            .latency()
            .iter()
            .filter(|(_, s)| s.stage == stage)
            .map(|(_, s)| s.latency_secs)
            .collect()
    };
    // About 100 commands a second for most of 3 s, each with its input age, IK and send.
    for stage in [
        LatencyStage::InputAge,
        LatencyStage::InputToIk,
        LatencyStage::IkToWire,
    ] {
        let secs = recorded(stage);
        assert!(secs.len() > 100, "{stage:?}: {} samples", secs.len());
        assert!(
            secs.iter().all(|s| (0.0..0.5).contains(s)),
            "{stage:?}: {secs:?}"
        );
    }
    // The arm followed the moving hand: its responses are those of Baxter's servo (time
    // constant 0.22 s), between a state period and the 2 s given up after.
    let response = recorded(LatencyStage::CommandToState);
    assert!(response.len() > 50, "{} responses", response.len());
    assert!(
        response.iter().all(|s| (0.005..2.0).contains(s)),
        "{response:?}"
    );
    let median = {
        let mut sorted = response.clone();
        sorted.sort_by(f64::total_cmp);
        sorted[sorted.len() / 2]
    };
    assert!((0.02..0.5).contains(&median), "median {median} s");
}
