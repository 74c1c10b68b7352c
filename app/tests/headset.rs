//! `embody --xr`'s bridge on a real OpenXR runtime (Monado, simulated headset and controllers,
//! null compositor): the headset's controllers teleoperate the session's simulated Baxter and
//! the session's camera reaches the headset; closing the headset leaves the session running.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::sync::Arc;
use std::time::{Duration, Instant};

use embody::headset_bridge::HeadsetBridge;
use embody::workstation::{Activity, RobotChoice, Session, SimChoice};
use embody_robot::{Connection, LatencyStage};

#[test]
fn the_headset_teleoperates_the_session_and_shows_its_camera() {
    let Some(_monado) = embody_xr::testing::monado("headset_bridge") else {
        return;
    };
    let session = Arc::new(Session::start(&RobotChoice::Sim(SimChoice::default())).unwrap());
    session.wait_for_state(Duration::from_secs(5)).unwrap();
    let bridge = HeadsetBridge::start(Arc::clone(&session)).unwrap();
    session.teleoperate().unwrap();

    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let status = bridge.status();
        let fed = matches!(
            session.status().activity,
            Activity::Teleoperating(t) if t.input_age_secs < 0.5 && t.command_rate_hz > 0.0
        );
        // A camera frame shown: while the controllers' arms preview, each frame waits for the
        // preview drawn over it.
        let shown = session
            .status()
            .latency
            .stage(LatencyStage::CameraToHeadsetShown)
            .is_some();
        if fed && status.headset.frames > 20 && status.camera.is_some() && shown {
            assert_eq!(status.camera_error, None);
            assert!(status.headset.controllers_located, "{status:?}");
            break;
        }
        assert!(
            Instant::now() < deadline,
            "the headset drives the session: {status:?}, {:?}",
            session.status().activity
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_eq!(bridge.status().camera.as_deref(), Some("xtion"));
    // Each camera frame's way to the eye is measured: uploaded, then shown at a later display
    // time.
    let latency = session.status().latency;
    let (Some(upload), Some(shown)) = (
        latency.stage(LatencyStage::CameraToHeadsetUpload),
        latency.stage(LatencyStage::CameraToHeadsetShown),
    ) else {
        panic!("no camera latency from the headset: {latency:?}");
    };
    assert!(
        upload.median_secs > 0.0 && shown.median_secs > upload.median_secs,
        "{latency:?}"
    );

    // The simulated head turns and Baxter's head pans after it: the operator's yaw the panel
    // plots is the headset's, not the desk's.
    let (mut yaw, mut pan) = (
        [f64::INFINITY, f64::NEG_INFINITY],
        [f64::INFINITY, f64::NEG_INFINITY],
    );
    let widen = |range: &mut [f64; 2], v: f64| *range = [range[0].min(v), range[1].max(v)];
    let watched = Instant::now();
    while watched.elapsed() < Duration::from_secs(4) {
        let status = session.status();
        if let (Activity::Teleoperating(t), Some(state)) = (&status.activity, &status.state) {
            widen(&mut yaw, t.operator_yaw);
            widen(&mut pan, state.head.pan);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        pan[1] - pan[0] > 0.02 && yaw[1] - yaw[0] > 0.5 * (pan[1] - pan[0]),
        "the head panned over {pan:?} while the operator's yaw spanned {yaw:?}"
    );

    drop(bridge);
    session.stop();
    assert_eq!(session.status().link.connection, Connection::Connected);
    assert!(session.wait_for_state(Duration::from_secs(1)).is_ok());
}
