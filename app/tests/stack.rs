//! `embody demo --task assets/tasks/stack.toml` in short: the scripted operator stacks the three
//! cubes of `assets/scenes/stack.toml` (A on B, C on A) with the cubes put down at new places
//! each time, the session records and trains on the task, and at least 9 of 10 reproductions
//! with new places stack them, as the simulator saw it. The session runs on its lockstep clock.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::path::Path;

use embody::mission::task_demo::{self, TaskDemoSettings};
use embody_lbd::{KChoice, Task, TrainingSettings};
use embody_robot::SceneConfig;

#[test]
fn stack_is_demonstrated_learned_and_reproduced_on_the_sim() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let task = Task::read(&assets.join("tasks/stack.toml")).unwrap();
    let scene = SceneConfig::from_toml_file(&assets.join("scenes/stack.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let defaults = TaskDemoSettings::new(task.clone(), scene, dir.path().to_owned());
    let settings = TaskDemoSettings {
        demos: 8,
        trials: 10,
        seed: 2,
        // Debug builds fit slowly: CSVs at 25 Hz, one K (the stack's of `lbd/tests/stack.rs`),
        // no leave-one-out column.
        record_rate_hz: 25.0,
        training: TrainingSettings {
            k: KChoice::Fixed(16),
            leave_one_out: false,
            ..defaults.training.clone()
        },
        ..defaults
    };
    let run = task_demo::run(settings, &|line| eprintln!("{line}")).unwrap();
    eprint!("{}", task_demo::text(&run));

    assert_eq!(run.demos.len(), 8);
    assert_eq!(run.training.model.task, task);
    // The objects were put down at new places each time.
    let a_at = |frames: &[task_demo::FramePosition]| frames[0].position;
    let places: Vec<[f64; 3]> = run
        .demos
        .iter()
        .map(|d| a_at(&d.frames))
        .chain(run.trials.iter().map(|t| a_at(&t.frames)))
        .collect();
    for (i, p) in places.iter().enumerate() {
        for q in &places[i + 1..] {
            assert!((p[0] - q[0]).hypot(p[1] - q[1]) > 1e-4, "{places:?}");
        }
    }
    assert_eq!(run.trials.len(), 10);
    for t in run.trials.iter().filter(|t| t.failure.is_none()) {
        assert_eq!((t.grasps, t.releases), (2, 2), "{t:?}");
    }
    assert!(run.successes() >= 9, "{:?}", run.trials);
    let json = task_demo::json(&run);
    assert_eq!(json["successes"], run.successes());
}
