//! `embody sim`'s ROS node warns about every command it refuses or clamps, naming the field and
//! the value, once and then at most every few seconds per cause; real `rostopic` peers send.

#![cfg(feature = "ros")]
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

mod util;

use std::io::Write;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use embody_robot::ros::{RosConfig, SimNode, SimNodeConfig};
use embody_robot::{Baxter, Connection, SimBaxter, SimConfig, SimLink};

/// Everything the test process logs.
#[derive(Clone, Default)]
struct Captured(Arc<Mutex<Vec<u8>>>);

impl Write for Captured {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.lock().unwrap().extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Captured {
    fn lines_with(&self, needle: &str) -> usize {
        let text = String::from_utf8_lossy(&self.0.lock().unwrap()).into_owned();
        text.lines().filter(|l| l.contains(needle)).count()
    }
}

#[test]
fn refused_and_clamped_commands_are_warned_about_once_per_cause() {
    let captured = Captured::default();
    let writer = captured.clone();
    tracing_subscriber::fmt()
        .with_writer(move || writer.clone())
        .with_ansi(false)
        .init();
    let Some(core) = util::Roscore::start() else {
        return;
    };
    let link = SimLink::new(SimBaxter::new(
        Baxter::embedded().unwrap(),
        SimConfig::default(),
    ));
    let node = SimNode::spawn(
        link,
        None,
        SimNodeConfig {
            ros: RosConfig::with_master(&core.uri(), "/embody_sim"),
            ..SimNodeConfig::default()
        },
    )
    .unwrap();
    let up = util::wait_for(Duration::from_secs(10), || {
        (node.connection() == Connection::Connected).then_some(())
    });
    assert!(up.is_some());
    let publish = |topic: &str, kind: &str, message: &str| core.publish(50, topic, kind, message);
    let _peers = [
        publish(
            "/robot/limb/left/joint_command",
            "baxter_core_msgs/JointCommand",
            "{mode: 1, command: [10.0, 0.0], names: [left_s0, elbow]}",
        ),
        publish(
            "/robot/head/command_head_pan",
            "baxter_core_msgs/HeadPanCommand",
            "{target: 100.0, speed_ratio: 0.5, enable_pan_request: 1}",
        ),
        publish(
            "/robot/end_effector/right_gripper/command",
            "baxter_core_msgs/EndEffectorCommand",
            "{id: 65538, command: calibrate}",
        ),
        publish(
            "/robot/end_effector/right_gripper/command",
            "baxter_core_msgs/EndEffectorCommand",
            "{id: 65538, command: go, args: '{\"position\": -1000}'}",
        ),
        // The three that were taken silently, and what the simulator does not have.
        publish(
            "/robot/limb/right/joint_command",
            "baxter_core_msgs/JointCommand",
            "{mode: 1, command: [0.1, 0.2], names: [right_s0, right_s0]}",
        ),
        publish(
            "/robot/limb/right/joint_command",
            "baxter_core_msgs/JointCommand",
            "{mode: 1, command: [], names: []}",
        ),
        publish(
            "/robot/head/command_head_pan",
            "baxter_core_msgs/HeadPanCommand",
            "{target: 0.2, speed_ratio: 0.5, enable_pan_request: 7}",
        ),
        publish(
            "/robot/end_effector/left_gripper/command",
            "baxter_core_msgs/EndEffectorCommand",
            "{id: 65538, command: prepare_to_grip}",
        ),
        publish(
            "/robot/limb/left/inverse_dynamics_command",
            "trajectory_msgs/JointTrajectoryPoint",
            "{positions: [0.1], effort: [1.0]}",
        ),
    ];
    let expected = [
        "joint command left_s0: 10 rad is past the joint's limit",
        "ignored the joint name \"elbow\"",
        "head pan command: target 100 rad is outside",
        "Right gripper go position: -1000 is outside 0..100",
        "refused a joint command: the joint right_s0 is named twice",
        "refused a joint command: an empty joint command",
        "refused: enable_pan_request 7 is not one of 0 (disable), 1 (enable), 2 (no change)",
        "prepare_to_grip: not supported by the simulated electric gripper",
        "/robot/limb/left/inverse_dynamics_command: not supported",
    ];
    let all = util::wait_for(Duration::from_secs(20), || {
        expected
            .iter()
            .all(|e| captured.lines_with(e) > 0)
            .then_some(())
    });
    let missing: Vec<_> = expected
        .iter()
        .filter(|e| captured.lines_with(e) == 0)
        .collect();
    assert!(all.is_some(), "no warning for {missing:?}");
    // 50 messages a second each, for a second more: still one line per cause.
    std::thread::sleep(Duration::from_secs(1));
    for e in expected {
        assert_eq!(captured.lines_with(e), 1, "{e}: rate-limited");
    }
}
