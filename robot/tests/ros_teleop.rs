//! The scripted grab-and-place teleoperation of `teleop_grab_and_place.rs`, now through ROS:
//! operator frames -> teleop -> the command loop (IK, safety) -> [`RosLink`] -> roscore ->
//! `embody sim`'s node, in real time. The cube must end up in the box.

#![cfg(feature = "ros")]
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

mod util;

use std::sync::Arc;
use std::time::Duration;

use embody_robot::ros::{RosConfig, RosLink, RosLinkConfig, SimNode, SimNodeConfig};
use embody_robot::{Baxter, Connection, RobotLink, SimBaxter, SimConfig, SimLink};
use util::teleop_script::{Clock, ScriptedTeleop};

#[test]
fn teleop_through_ros_puts_the_cube_in_the_box() {
    let Some(core) = util::Roscore::start() else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let sim = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
    let _node = SimNode::spawn(
        sim.clone(),
        None,
        SimNodeConfig {
            ros: RosConfig::with_master(&core.uri(), "/embody_sim"),
            ..SimNodeConfig::default()
        },
    )
    .unwrap();
    let link = RosLink::connect(RosLinkConfig {
        ros: RosConfig::with_master(&core.uri(), "/embody"),
        ..RosLinkConfig::default()
    })
    .unwrap();
    // The adapter calibrates the grippers by itself when it first sees them uncalibrated.
    let ready = util::wait_for(Duration::from_secs(15), || {
        let state = link.latest_state()?;
        (link.connection() == Connection::Connected && state.right.gripper.calibrated).then_some(())
    });
    assert!(ready.is_some(), "adapter not ready");

    let mut operator = ScriptedTeleop::new(
        &baxter,
        Arc::new(link),
        Clock::real_time(),
        Duration::from_millis(50),
    );
    operator.grab_and_place(&sim);
}
