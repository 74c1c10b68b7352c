//! The stack task scripted through the whole in-process chain, as `teleop_grab_and_place.rs`:
//! operator frames -> teleop mapping -> the command loop -> simulated Baxter with the three cubes
//! of `assets/scenes/stack.toml`. A must end on B and C on A.

#![allow(clippy::unwrap_used)] // A test: a failed set-up step should fail it.

mod util;

use std::path::Path;

use embody_robot::{SceneConfig, SimConfig};
use util::teleop_script::ScriptedTeleop;

#[test]
fn scripted_teleop_stacks_the_cubes() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/stack.toml");
    let config = SimConfig {
        scene: SceneConfig::from_toml_file(&scene).unwrap(),
        ..SimConfig::default()
    };
    let (mut operator, sim) = ScriptedTeleop::in_process(config);
    operator.stack(&sim);
    assert_eq!(
        operator.unreachable_cycles, 0,
        "every target of the script is in reach"
    );
}
