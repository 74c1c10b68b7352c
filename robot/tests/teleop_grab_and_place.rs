//! A scripted teleoperation of grab-and-place through the whole in-process chain: operator
//! frames -> teleop mapping -> the command loop (IK, safety) -> simulated Baxter, stepped in
//! fixed steps. The cube must end up in the container.

#![allow(clippy::unwrap_used)] // A test: a failed set-up step should fail it.

mod util;

use std::sync::Arc;
use std::time::Duration;

use embody_robot::{Baxter, RobotLink, Side, SimBaxter, SimConfig, SimLink};
use util::teleop_script::{Clock, ScriptedTeleop};

#[test]
fn scripted_teleop_puts_the_cube_in_the_box() {
    let baxter = Baxter::embedded().unwrap();
    let sim = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
    sim.calibrate_gripper(Side::Right).unwrap();
    let clock = Clock::FixedStep {
        sim: sim.clone(),
        t: 0.0,
    };
    let mut operator = ScriptedTeleop::new(
        &baxter,
        Arc::new(sim.clone()),
        clock,
        Duration::from_secs(1),
    );
    operator.grab_and_place(&sim);
    assert_eq!(
        operator.unreachable_cycles, 0,
        "every target of the script is in reach"
    );
}
