//! The default task file gives what the code gave before tasks existed: the same model file,
//! byte for byte (but for its fit times), from the same demonstrations, and the same reproduction.
//! The fixtures were written by the code of commit 25665fa, the last before task files (its EM
//! rounds differently from afaedd0 in the last digits); issue 28 added two fields and nothing
//! else: `selection.edge` and `provenance.validation`.

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

use std::path::Path;

use embody_lbd::{
    AlignmentMethod, Criterion, KChoice, Model, ReadSettings, ReproductionPolicy,
    ReproductionSettings, SyntheticSettings, Task, TrainingSettings, csv_table,
    read_demonstration_folder_for, reproduce_ideal, train, write_demonstration_folder,
};
use rand::SeedableRng;

fn fixture(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/default_task");
    std::fs::read_to_string(path.join(name)).unwrap()
}

/// Demonstrations written as CSV and read back for the task file, trained as the fixture was.
fn model_of_the_task_file() -> (SyntheticSettings, Model) {
    let synthetic = SyntheticSettings {
        demonstrations: 4,
        sample_rate_hz: 20.0,
        ..Default::default()
    };
    let dir = tempfile::tempdir().unwrap();
    write_demonstration_folder(dir.path(), &synthetic.demonstrations().unwrap()).unwrap();
    let task_file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/grab-and-place.toml");
    let task = Task::read(&task_file).unwrap();
    let demos = read_demonstration_folder_for(&task, dir.path(), &ReadSettings::default())
        .unwrap()
        .demonstrations;
    let settings = TrainingSettings {
        task,
        alignment: AlignmentMethod::Dtw { band: Some(0.2) },
        k: KChoice::Auto {
            criterion: Criterion::Aic,
            k_max: 3,
        },
        // The range the fixture was trained over, not extended past its edge.
        k_cap: 3,
        ..Default::default()
    };
    (synthetic, train(&demos, &settings).unwrap().model)
}

#[test]
fn the_default_task_gives_the_same_model_file_and_reproduction() {
    let (synthetic, model) = model_of_the_task_file();
    // Byte for byte but for the fit times the K table records, which are the machine's.
    let timeless = |json: &str| {
        let lines = json
            .lines()
            .filter(|l| !l.trim_start().starts_with("\"fit_ms\""));
        lines.collect::<Vec<_>>().join("\n")
    };
    let (json, expected) = (model.to_json(), fixture("model.json"));
    assert_eq!(json.lines().count(), expected.lines().count());
    assert!(
        timeless(&json) == timeless(&expected),
        "the model file changed"
    );

    let setup = synthetic.random_setup(&mut rand_chacha::ChaCha8Rng::seed_from_u64(7));
    let origins = [setup.object, setup.goal];
    let mut policy =
        ReproductionPolicy::new(&model, &origins, ReproductionSettings::default()).unwrap();
    let steps = reproduce_ideal(&mut policy, setup.start, 1000).unwrap();
    let rows = steps.iter().map(|s| {
        let p = s.target.position;
        vec![
            s.time_input,
            p.x,
            p.y,
            p.z,
            s.grip_target,
            s.grip.as_value(),
        ]
    });
    let header = ["time_input", "x", "y", "z", "grip_target", "grip"];
    let text = csv_table(header, rows);
    let expected = fixture("reproduction.csv");
    for (i, (line, want)) in text.lines().zip(expected.lines()).enumerate() {
        assert_eq!(line, want, "line {}", i + 1);
    }
    assert_eq!(text.lines().count(), expected.lines().count());
}
