//! Bare hands teleoperating the session's simulated Baxter through `embody --xr`'s bridge, on
//! Monado's remote driver (a headset and two tracked hands whose poses and finger curls the
//! test sends over TCP) with the null compositor: a fist held toggles streaming, the arm
//! follows the hand, closing the fingers closes the gripper.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

#[path = "util/cli.rs"]
mod cli;

use std::process::Command;
use std::sync::Arc;
use std::time::{Duration, Instant};

use embody::headset_bridge::HeadsetBridge;
use embody::workstation::{Activity, RobotChoice, Session, SessionStatus, SimChoice};
use embody_robot::{Side, base_from_stage};
use embody_xr::testing::{RemoteDriver, monado_remote};
use embody_xr::{ArmInput, InputChoice};
use nalgebra::Vector3;

/// Finger curls, little to thumb (see `xr/tests/hands.rs` for what Monado makes of them).
const OPEN: [f32; 5] = [0.0; 5];
const PINCH: [f32; 5] = [0.0, 0.0, 0.0, 1.0, 1.0];
const FIST: [f32; 5] = [1.0; 5];

/// Waits up to 30 s for `done` on the session's status.
fn wait_for(session: &Session, what: &str, done: impl Fn(&SessionStatus) -> bool) -> SessionStatus {
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let status = session.status();
        if done(&status) {
            return status;
        }
        assert!(Instant::now() < deadline, "{what}: {:?}", status.activity);
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn right_streaming(status: &SessionStatus) -> bool {
    matches!(&status.activity, Activity::Teleoperating(t) if t.arms[Side::Right as usize].streaming)
}

#[test]
fn a_bare_hand_streams_moves_the_arm_and_closes_the_gripper() {
    let Some(_monado) = monado_remote("bare_hand_teleop") else {
        return;
    };
    let session = Arc::new(Session::start(&RobotChoice::Sim(SimChoice::default())).unwrap());
    session.wait_for_state(Duration::from_secs(5)).unwrap();
    let bridge = HeadsetBridge::start(Arc::clone(&session)).unwrap();
    bridge.set_input(InputChoice::Hands);
    let mut remote = RemoteDriver::connect(Duration::from_secs(30)).unwrap();
    let at = [0.2, 1.3, -0.4];
    remote.set_hand(Side::Right, at, OPEN);
    remote.send().unwrap();
    session.teleoperate().unwrap();
    wait_for(&session, "the headset's hands drive", |_| {
        bridge.status().headset.driving == [Some(ArmInput::Hand); 2]
    });
    assert!(bridge.status().headset.hand_tracking);

    // A fist held half a second starts streaming the right arm, where it is.
    remote.set_hand(Side::Right, at, FIST);
    remote.send().unwrap();
    let engaged = wait_for(&session, "streaming", right_streaming);
    let endpoint_at_engage = engaged
        .state
        .unwrap()
        .right
        .endpoint_in_base
        .translation
        .vector;
    remote.set_hand(Side::Right, at, OPEN);
    remote.send().unwrap();

    // The hand 5 cm up moves the endpoint by the mapping's scale (1.3) up, within 1 cm once
    // the arm has settled.
    let up = 0.05;
    remote.set_hand(Side::Right, [at[0], at[1] + up, at[2]], OPEN);
    remote.send().unwrap();
    let expected = endpoint_at_engage + base_from_stage() * Vector3::new(0.0, up as f64, 0.0) * 1.3;
    let settled = wait_for(&session, "the arm follows the hand", |s| {
        let endpoint = s.state.unwrap().right.endpoint_in_base.translation.vector;
        let still = s.state.unwrap().right.velocities.as_vector().norm() < 1e-3;
        still && (endpoint - expected).norm() < 0.01
    });
    assert!(right_streaming(&settled), "still streaming");

    // Closing the thumb and index closes the right gripper; the left one stays open.
    remote.set_hand(Side::Right, [at[0], at[1] + up, at[2]], PINCH);
    remote.send().unwrap();
    let closed = wait_for(&session, "the right gripper closes", |s| {
        s.state.unwrap().right.gripper.is_closed()
    });
    assert!(!closed.state.unwrap().left.gripper.is_closed());

    drop(bridge);
    session.stop();
}

#[test]
fn doctor_says_the_remote_runtime_tracks_hands() {
    // Sets the runtime's environment, which the child inherits, and holds the driver's port.
    let Some(_monado) = monado_remote("doctor_hands") else {
        return;
    };
    let output = Command::new(env!("CARGO_BIN_EXE_embody"))
        .args(["doctor", "--json"])
        .output()
        .unwrap();
    let report = cli::json_of(&output);
    assert_eq!(report["openxr"]["hand_tracking"], true, "{report}");
    let text = Command::new(env!("CARGO_BIN_EXE_embody"))
        .arg("doctor")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("hand tracking: offered (XR_EXT_hand_tracking)"),
        "{text}"
    );
}
