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
    // `embody demo --task assets/tasks/stack.toml --seed S --trials 10 --k-max 16` (CSVs at
    // 100 Hz, K by AIC) over seeds 1 to 5 stacks 10 of 10 at each seed in both worlds, aligned
    // by DTW on the hand seen from its next event as the task file says; seen from the base it
    // stacked 10, 4, 1, 7 and 10 under physics, 10, 10, 1, 10, 10 kinematic (the hand came down
    // on C off its centre).
    let run = short_task::run("stack", 2, SimWorld::Physics);
    // The objects were put down at new places each time.
    short_task::assert_moved_each_time(&run, "a");
    for t in run.trials.iter().filter(|t| t.failure.is_none()) {
        assert_eq!((t.grasps, t.releases), (2, 2), "{t:?}");
    }
    assert!(run.successes() >= 9, "{:?}", run.trials);
    let json = report::json(&run);
    assert_eq!(json["successes"], run.successes());
}
