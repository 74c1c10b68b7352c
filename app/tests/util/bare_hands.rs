//! A session teleoperated by bare hands: Monado's remote driver (a headset and two tracked
//! hands whose poses and finger curls the caller sends over TCP) through `embody --xr`'s
//! bridge, the null compositor on lavapipe. Shared by `tests/hands.rs` and the
//! `operator_latency` bench.

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)] // Test helpers: failing loudly is right.

use std::sync::Arc;
use std::time::Duration;

use embody::headset_bridge::HeadsetBridge;
use embody::workstation::{RobotChoice, Session};
use embody_robot::Side;
use embody_xr::InputChoice;
use embody_xr::testing::RemoteDriver;

/// Finger curls, little to thumb (see `xr/tests/hands.rs` for what Monado makes of them).
pub const OPEN: [f32; 5] = [0.0; 5];
pub const PINCH: [f32; 5] = [0.0, 0.0, 0.0, 1.0, 1.0];
pub const FIST: [f32; 5] = [1.0; 5];

/// The session, its headset bridge with the hands chosen, and the driver's other end.
pub struct BareHands {
    pub session: Arc<Session>,
    pub bridge: HeadsetBridge,
    pub remote: RemoteDriver,
}

impl BareHands {
    /// A session on `robot` teleoperating from the headset's bare hands, the right one open
    /// at `at` (stage frame, metres). Call under `monado_remote`'s guard.
    pub fn start(robot: &RobotChoice, at: [f32; 3]) -> Self {
        let session = Arc::new(Session::start(robot).unwrap());
        session.wait_for_state(Duration::from_secs(30)).unwrap();
        let bridge = HeadsetBridge::start(Arc::clone(&session)).unwrap();
        bridge.set_input(InputChoice::Hands);
        let mut remote = RemoteDriver::connect(Duration::from_secs(30)).unwrap();
        remote.set_hand(Side::Right, at, OPEN);
        remote.send().unwrap();
        session.teleoperate().unwrap();
        Self {
            session,
            bridge,
            remote,
        }
    }

    /// Puts the right hand at `at` with `curls`, now.
    pub fn right_hand(&mut self, at: [f32; 3], curls: [f32; 5]) {
        self.remote.set_hand(Side::Right, at, curls);
        self.remote.send().unwrap();
    }
}
