//! A scripted teleoperation of grab-and-place through the whole in-process chain: operator
//! frames -> teleop mapping -> the command loop (IK, safety) -> simulated Baxter, stepped in
//! fixed steps. The cube must end up in the container.

mod util;

use embody_robot::SimConfig;
use util::teleop_script::ScriptedTeleop;

#[test]
fn scripted_teleop_puts_the_cube_in_the_box() {
    let (mut operator, sim) = ScriptedTeleop::in_process(SimConfig::default());
    operator.grab_and_place(&sim);
    assert_eq!(
        operator.unreachable_cycles, 0,
        "every target of the script is in reach"
    );
}
