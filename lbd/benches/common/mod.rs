//! The data every lbd benchmark runs on: the completed dataset from `EMBODY_BENCH_DATA`, or a
//! seeded stand-in of the same shape when it is unset.

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Columns of the completed dataset: `[t, x_s(3), x_o(3), x_f(3), x_g]`.
pub const DIM: usize = 11;

/// The benchmark data, N x 11, and where it came from.
pub fn dataset() -> (DMatrix<f64>, String) {
    match std::env::var_os("EMBODY_BENCH_DATA") {
        Some(path) => {
            let file = csv_in(Path::new(&path));
            match read_csv(&file) {
                Ok(data) => (data, file.display().to_string()),
                Err(e) => panic!("EMBODY_BENCH_DATA: cannot read {}: {e}", file.display()),
            }
        }
        None => (
            synthetic(8, 1450, 1),
            "synthetic (8 demos x 1450 samples, seed 1)".into(),
        ),
    }
}

/// `path` itself if it is a file, else the first `*.csv` in the folder (sorted by name).
fn csv_in(path: &Path) -> PathBuf {
    if !path.is_dir() {
        return path.to_path_buf();
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "csv"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
        .into_iter()
        .next()
        .unwrap_or_else(|| panic!("EMBODY_BENCH_DATA: no .csv file in {}", path.display()))
}

/// A header row, then rows of numbers.
fn read_csv(file: &Path) -> Result<DMatrix<f64>, String> {
    let mut reader = csv::Reader::from_path(file).map_err(|e| e.to_string())?;
    let mut values = Vec::new();
    let mut rows = 0;
    let mut cols = None;
    for record in reader.records() {
        let record = record.map_err(|e| e.to_string())?;
        if *cols.get_or_insert(record.len()) != record.len() {
            return Err(format!("row {rows} has {} fields", record.len()));
        }
        for field in &record {
            values.push(
                field
                    .trim()
                    .parse::<f64>()
                    .map_err(|e| format!("row {rows}: {e}"))?,
            );
        }
        rows += 1;
    }
    Ok(DMatrix::from_row_slice(rows, cols.unwrap_or(0), &values))
}

/// `demos` grab-and-place demonstrations of `samples` each at 100 Hz: the hand goes from a start
/// pose to an object (grasp), then to a box (release), then back up; object and box move between
/// demonstrations. Rows are `[t, hand, hand - object, hand - box, gripper]`.
pub fn synthetic(demos: usize, samples: usize, seed: u64) -> DMatrix<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, 1e-3).unwrap_or_else(|_| unreachable!());
    let mut data = DMatrix::zeros(demos * samples, DIM);
    let duration = samples as f64 / 100.0;
    for d in 0..demos {
        let mut jitter = |scale: f64| [0, 1, 2].map(|_| rng.random_range(-scale..scale));
        let start = add([0.6, 0.3, 0.3], jitter(0.02));
        let object = add([0.7, 0.0, -0.1], jitter(0.1));
        let boxed = add([0.6, -0.4, -0.05], jitter(0.1));
        let above = |p: [f64; 3]| add(p, [0.0, 0.0, 0.15]);
        // (phase end as a fraction of the demonstration, waypoint reached at its end)
        let path = [
            (0.0, start),
            (0.25, above(object)),
            (0.4, object),
            (0.55, above(object)),
            (0.75, above(boxed)),
            (0.85, boxed),
            (1.0, above(boxed)),
        ];
        for i in 0..samples {
            let s = i as f64 / (samples - 1) as f64;
            let seg = path
                .windows(2)
                .position(|w| s <= w[1].0)
                .unwrap_or(path.len() - 2);
            let ((s0, p0), (s1, p1)) = (path[seg], path[seg + 1]);
            let u = ((s - s0) / (s1 - s0)).clamp(0.0, 1.0);
            let blend = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u); // minimum jerk
            let row = d * samples + i;
            data[(row, 0)] = s * duration;
            for c in 0..3 {
                let hand = p0[c] + (p1[c] - p0[c]) * blend + noise.sample(&mut rng);
                data[(row, 1 + c)] = hand;
                data[(row, 4 + c)] = hand - object[c];
                data[(row, 7 + c)] = hand - boxed[c];
            }
            data[(row, 10)] = if (0.4..0.85).contains(&s) { 1.0 } else { 0.0 };
        }
    }
    data
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
