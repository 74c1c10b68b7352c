//! The handover scripted through the whole in-process chain, as `teleop_stack.rs`, with both
//! hands: operator frames -> teleop mapping -> the command loop -> simulated Baxter with the cube
//! and box of `assets/scenes/handover.toml`. The left takes the cube from the right and puts it in
//! the box.

#![allow(clippy::unwrap_used)] // A test: a failed set-up step should fail it.

mod util;

use std::path::Path;

use embody_robot::{SceneConfig, SimConfig, SimWorld};
use nalgebra::Point3;
use util::teleop_script::ScriptedTeleop;

#[test]
fn scripted_teleop_hands_the_cube_over_and_into_the_box() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/handover.toml");
    let config = SimConfig {
        scene: SceneConfig::from_toml_file(&scene).unwrap(),
        world: SimWorld::Physics,
        ..SimConfig::default()
    };
    let (mut operator, sim) = ScriptedTeleop::in_process(config);
    operator.handover(&sim, Point3::new(0.7, 0.035, 0.05));
    // The right arm, pointing down, does not quite reach the handover point in front of the
    // robot (measured: its closest posture 16 mm from it, about 700 cycles); the cube's centre
    // stays within the grippers' 2 cm grasp tolerance, and every other target is in reach.
    assert!(
        operator.worst_unreachable_m < 0.02,
        "{} cycles out of reach, the worst by {} m",
        operator.unreachable_cycles,
        operator.worst_unreachable_m
    );
}
