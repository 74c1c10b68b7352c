//! The stack task scripted through the whole in-process chain, as `teleop_grab_and_place.rs`:
//! operator frames -> teleop mapping -> the command loop -> simulated Baxter with the three cubes
//! of `assets/scenes/stack.toml`. A must end on B and C on A.

#![allow(clippy::unwrap_used)] // A test: a failed set-up step should fail it.

mod util;

use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use embody_robot::{Baxter, RobotLink, SceneConfig, Side, SimBaxter, SimConfig, SimLink};
use util::teleop_script::{Clock, ScriptedTeleop};

#[test]
fn scripted_teleop_stacks_the_cubes() {
    let baxter = Baxter::embedded().unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/stack.toml");
    let config = SimConfig {
        scene: SceneConfig::from_toml_file(&scene).unwrap(),
        ..SimConfig::default()
    };
    let sim = SimLink::new(SimBaxter::new(baxter.clone(), config));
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
    operator.stack(&sim);
    assert_eq!(
        operator.unreachable_cycles, 0,
        "every target of the script is in reach"
    );
}
