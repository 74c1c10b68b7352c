//! `embody demo --task assets/tasks/handover.toml` in short: the scripted operator, both hands
//! on the controllers, hands the cube of `assets/scenes/handover.toml` from the right hand to the
//! left at a handover point and the left puts it in the box, with the cube and the handover point
//! at new places each time; the session records both arms, trains one model over them, and at
//! least 9 of 10 reproductions with new places, both arms commanded in one loop, end with the
//! cube in the box, as the simulator saw it. The session runs on its lockstep clock.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

#[path = "util/short_task.rs"]
mod short_task;

use embody_robot::SimWorld;

#[test]
fn handover_is_demonstrated_learned_and_reproduced_with_both_arms_on_the_sim() {
    let run = short_task::run("handover", 1, SimWorld::Physics);
    // The cube and the handover point were at new places each time.
    short_task::assert_moved_each_time(&run, "p_o");
    short_task::assert_moved_each_time(&run, "p_h");
    // The simulator sees one grasp and one release of the cube: it stays held from the right
    // hand's grasp, through the left's, to the left's release over the box.
    for t in run.trials.iter().filter(|t| t.failure.is_none()) {
        assert_eq!((t.grasps, t.releases), (1, 1), "{t:?}");
    }
    assert!(run.successes() >= 9, "{:?}", run.trials);
}
