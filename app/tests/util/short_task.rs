//! `embody demo --task` in short, as the debug-build tests run it.

use std::path::Path;

use embody::mission::demo::{self, DemoRun, DemoSettings, FramePosition};
use embody::mission::report;
use embody_lbd::{KChoice, Task, TrainingSettings};
use embody_robot::{SceneConfig, SimWorld};

/// The task `assets/tasks/<name>.toml` on the scene `assets/scenes/<name>.toml` at `seed`, in
/// the simulator's `world`: 8
/// demonstrations and 10 reproductions. Debug builds fit slowly: CSVs at 25 Hz, one K (16, the
/// stack's and the handover's of `lbd/tests`), no leave-one-out column. Prints the run's table.
pub fn run(name: &str, seed: u64, world: SimWorld) -> DemoRun {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let task = Task::read(&assets.join(format!("tasks/{name}.toml"))).unwrap();
    let scene = SceneConfig::from_toml_file(&assets.join(format!("scenes/{name}.toml"))).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let defaults = DemoSettings::for_task(task.clone(), scene, dir.path().to_owned());
    let settings = DemoSettings {
        demos: 8,
        trials: 10,
        seed,
        world,
        record_rate_hz: 25.0,
        training: TrainingSettings {
            k: KChoice::Fixed(16),
            leave_one_out: false,
            ..defaults.training.clone()
        },
        ..defaults
    };
    let run = demo::run(settings, &|line| eprintln!("{line}")).unwrap();
    eprint!("{}", report::text(&run));
    assert_eq!(run.demos.len(), 8);
    assert_eq!(run.trials.len(), 10);
    assert_eq!(run.training.model.task, task);
    run
}

/// Asserts that the frame `name` was at a new place (across the table) in every demonstration
/// and reproduction of `run`.
pub fn assert_moved_each_time(run: &DemoRun, name: &str) {
    let at = |frames: &[FramePosition]| frames.iter().find(|f| f.name == name).unwrap().position;
    let places: Vec<[f64; 3]> = run
        .demos
        .iter()
        .map(|d| at(&d.frames))
        .chain(run.trials.iter().map(|t| at(&t.frames)))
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
