//! The data every lbd benchmark runs on: the files `embody lbd demo --out DIR` writes, named by
//! `EMBODY_BENCH_DEMO=DIR` (what `scripts/bench_reference.py` does, so that the references read the
//! same files), or the same seeded synthetic set made here when it is unset.

#![allow(dead_code)] // Each bench uses its own part of this module.

use std::path::{Path, PathBuf};

use embody_lbd::{
    Demonstration, KChoice, Model, ReadSettings, SyntheticSettings, TrainingSettings,
    read_demonstration_folder, train,
};
use nalgebra::DMatrix;

/// What the benchmarks run on.
pub struct BenchData {
    /// The completed dataset, N x 11 (`[t, x_s, x_o, x_f, x_g]`).
    pub dataset: DMatrix<f64>,
    /// The raw demonstrations, in name order.
    pub demos: Vec<Demonstration>,
    /// The model trained on them.
    pub model: Model,
    /// Where it all came from, for the log.
    pub source: String,
}

/// Loads `EMBODY_BENCH_DEMO`, or makes the default synthetic set and trains a K = 6 model on it.
pub fn bench_data() -> BenchData {
    match std::env::var_os("EMBODY_BENCH_DEMO").map(PathBuf::from) {
        Some(dir) => from_folder(&dir),
        None => {
            let demos = SyntheticSettings::default()
                .demonstrations()
                .unwrap_or_else(|e| panic!("{e}"));
            let settings = TrainingSettings {
                k: KChoice::Fixed(6),
                leave_one_out: false,
                ..TrainingSettings::default()
            };
            let training = train(&demos, &settings).unwrap_or_else(|e| panic!("{e}"));
            BenchData {
                dataset: training.dataset.samples,
                demos,
                model: training.model,
                source: "SyntheticSettings::default(), K = 6".into(),
            }
        }
    }
}

fn from_folder(dir: &Path) -> BenchData {
    let fail =
        |e: &dyn std::fmt::Display| -> ! { panic!("EMBODY_BENCH_DEMO={}: {e}", dir.display()) };
    let demos = read_demonstration_folder(&dir.join("demos"), &ReadSettings::default())
        .unwrap_or_else(|e| fail(&e))
        .demonstrations;
    let model = Model::read(&dir.join("model.json")).unwrap_or_else(|e| fail(&e));
    let dataset = read_dataset(&dir.join("dataset.csv")).unwrap_or_else(|e| fail(&e));
    BenchData {
        dataset,
        demos,
        model,
        source: dir.display().to_string(),
    }
}

/// A header row, then rows of numbers.
fn read_dataset(file: &Path) -> Result<DMatrix<f64>, String> {
    let mut reader =
        csv::Reader::from_path(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let mut values = Vec::new();
    let mut cols = None;
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| e.to_string())?;
        if *cols.get_or_insert(record.len()) != record.len() {
            return Err(format!("row {row} has {} fields", record.len()));
        }
        for field in &record {
            values.push(
                field
                    .trim()
                    .parse::<f64>()
                    .map_err(|e| format!("row {row}: {e}"))?,
            );
        }
    }
    let cols = cols.unwrap_or(0);
    Ok(DMatrix::from_row_slice(
        values.len() / cols.max(1),
        cols,
        &values,
    ))
}
