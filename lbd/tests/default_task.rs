//! The default task file gives what the code gave before tasks existed: the same model file (but
//! for its fit times), from the same demonstrations, and the same reproduction. The fixtures were
//! written by the code of commit 25665fa, the last before task files (its EM rounds differently
//! from afaedd0 in the last digits), on a CPU with AVX-512; issue 28 added two fields and nothing
//! else: `selection.edge` and `provenance.validation`. Numbers agree to a relative 1e-9, not bit
//! for bit: EM sums in 8 SIMD lanes with AVX-512 and in 4 with AVX2 only, which rounds the last
//! digits of the likelihoods differently (2026-12-25, on an AMD EPYC without AVX-512).

#![allow(clippy::unwrap_used)] // Tests: a failed set-up step should fail them.

use std::path::Path;

use embody_lbd::{
    AlignmentMethod, Criterion, KChoice, Model, ReadSettings, ReproductionPolicy,
    ReproductionSettings, SyntheticSettings, Task, TrainingSettings, csv_table,
    read_demonstration_folder_for, reproduce_ideal, train, write_demonstration_folder,
};
use rand::SeedableRng;
use serde_json::Value;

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

/// Whether `a` and `b` are the same number to a relative 1e-9, or both within 1e-12 of 0 (a mean
/// that cancels to 0 with one rounding is 3e-16 with the other).
fn same_number(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) + 1e-12
}

/// Whether `a` and `b` are the same JSON but for their numbers' last digits and the fit times,
/// which are the machine's.
fn same_model(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            same_number(x.as_f64().unwrap(), y.as_f64().unwrap())
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same_model(x, y))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.keys().eq(y.keys())
                && x.iter()
                    .zip(y.values())
                    .all(|((key, x), y)| key == "fit_ms" || same_model(x, y))
        }
        _ => a == b,
    }
}

#[test]
fn the_default_task_gives_the_same_model_file_and_reproduction() {
    let (synthetic, model) = model_of_the_task_file();
    let (json, expected) = (model.to_json(), fixture("model.json"));
    assert_eq!(json.lines().count(), expected.lines().count());
    let parse = |text: &str| serde_json::from_str::<Value>(text).unwrap();
    assert!(
        same_model(&parse(&json), &parse(&expected)),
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
        let same = line.split(',').count() == want.split(',').count()
            && line.split(',').zip(want.split(',')).all(|(a, b)| {
                a == b || matches!((a.parse(), b.parse()), (Ok(x), Ok(y)) if same_number(x, y))
            });
        assert!(same, "line {}: {line} against {want}", i + 1);
    }
    assert_eq!(text.lines().count(), expected.lines().count());
}
