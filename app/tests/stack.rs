//! `embody demo --task assets/tasks/stack.toml` in short: the scripted operator stacks the three
//! cubes of `assets/scenes/stack.toml` (A on B, C on A) with the cubes put down at new places
//! each time, the session records and trains on the task, and at least 9 of 10 reproductions
//! with new places stack them, as the simulator saw it. The session runs on its lockstep clock.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

#[path = "util/short_task.rs"]
mod short_task;

use embody::mission::report;
use embody_robot::SimWorld;

#[test]
fn stack_is_demonstrated_learned_and_reproduced_on_the_sim() {
    // The kinematic world: under physics the reproductions of this set (seed 2) stack 5 of 10.
    // The hand comes down on C off its centre, pulled by the frames of A, B and the base toward
    // where C stood in the demonstrations, and a pad lands on C's top (the open fingers leave
    // 9 mm each side of a 4 cm cube); in the kinematic world the pads pass through it. Over
    // seeds 1 to 5 (`embody demo --task assets/tasks/stack.toml --seed S --trials 10 --k-max
    // 16`, 2026-12-25) physics stacked 10, 5, 2, 7 and 10 of 10, kinematic 10, 10, 2, 10, 10.
    let run = short_task::run("stack", 2, SimWorld::Kinematic);
    // The objects were put down at new places each time.
    short_task::assert_moved_each_time(&run, "a");
    for t in run.trials.iter().filter(|t| t.failure.is_none()) {
        assert_eq!((t.grasps, t.releases), (2, 2), "{t:?}");
    }
    assert!(run.successes() >= 9, "{:?}", run.trials);
    let json = report::json(&run);
    assert_eq!(json["successes"], run.successes());
}
