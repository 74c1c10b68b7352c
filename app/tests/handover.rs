//! `embody demo --task assets/tasks/handover.toml` in short: the scripted operator, both hands
//! on the controllers, hands the cube of `assets/scenes/handover.toml` from the right hand to the
//! left at a handover point and the left puts it in the box, with the cube and the handover point
//! at new places each time; the session records both arms, trains one model over them, and at
//! least 9 of 10 reproductions with new places, both arms commanded in one loop, end with the
//! cube in the box, as the simulator saw it. The session runs on its lockstep clock.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::path::Path;

use embody::mission::task_demo::{self, TaskDemoSettings};
use embody_lbd::{KChoice, Task, TrainingSettings};
use embody_robot::SceneConfig;

#[test]
fn handover_is_demonstrated_learned_and_reproduced_with_both_arms_on_the_sim() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let task = Task::read(&assets.join("tasks/handover.toml")).unwrap();
    let scene = SceneConfig::from_toml_file(&assets.join("scenes/handover.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let defaults = TaskDemoSettings::new(task.clone(), scene, dir.path().to_owned());
    let settings = TaskDemoSettings {
        demos: 8,
        trials: 10,
        // Debug builds fit slowly: CSVs at 25 Hz, one K (the handover's of
        // `lbd/tests/handover.rs`), no leave-one-out column.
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
    // The cube and the handover point were at new places each time.
    let at = |frames: &[task_demo::FramePosition], name: &str| {
        frames.iter().find(|f| f.name == name).unwrap().position
    };
    for name in ["p_o", "p_h"] {
        let places: Vec<[f64; 3]> = run
            .demos
            .iter()
            .map(|d| at(&d.frames, name))
            .chain(run.trials.iter().map(|t| at(&t.frames, name)))
            .collect();
        for (i, p) in places.iter().enumerate() {
            for q in &places[i + 1..] {
                assert!(
                    (p[0] - q[0]).hypot(p[1] - q[1]) > 1e-4,
                    "{name}: {places:?}"
                );
            }
        }
    }
    assert_eq!(run.trials.len(), 10);
    // The simulator sees one grasp and one release of the cube: it stays held from the right
    // hand's grasp, through the left's, to the left's release over the box.
    for t in run.trials.iter().filter(|t| t.failure.is_none()) {
        assert_eq!((t.grasps, t.releases), (1, 1), "{t:?}");
    }
    assert!(run.successes() >= 9, "{:?}", run.trials);
}
