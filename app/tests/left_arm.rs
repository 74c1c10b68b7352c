//! `embody demo --task assets/tasks/grab-and-place-left.toml` in short: a task of the left arm
//! alone. The scripted operator demonstrates with its left hand on `assets/scenes/
//! grab-and-place-left.toml` (the cube and the box on the robot's left), the session records and
//! trains on the left arm's columns, and at least 9 of 10 reproductions with the cube put down
//! at new places end with it in the box, as the simulator saw it.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

#[path = "util/short_task.rs"]
mod short_task;

use embody_lbd::ArmName;
use embody_robot::SimWorld;

#[test]
fn the_left_arm_alone_is_demonstrated_learned_and_reproduced_on_the_sim() {
    let run = short_task::run("grab-and-place-left", 1, SimWorld::Physics);
    let model = &run.training.model;
    assert_eq!(model.task.arms().len(), 1);
    assert_eq!(model.task.arm().name, ArmName::Left);
    short_task::assert_moved_each_time(&run, "p_o");
    for t in run.trials.iter().filter(|t| t.failure.is_none()) {
        assert_eq!((t.grasps, t.releases), (1, 1), "{t:?}");
    }
    assert!(run.successes() >= 9, "{:?}", run.trials);
}
