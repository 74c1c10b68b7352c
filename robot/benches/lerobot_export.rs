//! Export of a 60 s recording (100 Hz states and commands, two 640x400 cameras at 30 fps, JPEG
//! as recorded) as a LeRobot dataset at 30 fps, wall time against the budget of 10 s
//! on 2 cores, as a ratio, each run into a new dataset. The recording is made first, in real
//! time (the recorder's clock is the wall's): a minute before the runs.
//!
//! `cargo bench -p embody-robot --bench lerobot_export [-- SECS]`

#![allow(clippy::unwrap_used, clippy::expect_used)] // A benchmark: set-up failures should stop it.

#[path = "../tests/util/mod.rs"]
mod util;

use std::time::{Duration, Instant};

use embody_robot::{ExportOptions, export_lerobot};
use util::lerobot::{Script, record};

/// The budget for 60 s of recording.
const BUDGET: Duration = Duration::from_secs(10);
const RUNS: usize = 3;

fn main() {
    let secs: f64 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(60.0);
    let dir = tempfile::tempdir().unwrap();
    let script = Script {
        secs,
        cameras: vec![
            ("head_camera", f64::INFINITY),
            ("right_hand_camera", f64::INFINITY),
        ],
        states: true,
        image_size: (640, 400),
        label: None,
    };
    eprintln!("recording {secs} s in real time…");
    let recording = record(dir.path(), "bench.mcap", &script);
    let size = std::fs::metadata(&recording).unwrap().len();
    let mut times = Vec::new();
    for run in 0..RUNS {
        let out = dir.path().join(format!("dataset-{run}"));
        let start = Instant::now();
        let exported = export_lerobot(
            std::slice::from_ref(&recording),
            &out,
            &ExportOptions::default(),
        )
        .unwrap();
        let wall = start.elapsed();
        println!(
            "run {run}: {:.2} s wall, {} frames, {} cameras",
            wall.as_secs_f64(),
            exported.total_frames,
            script.cameras.len()
        );
        times.push(wall);
    }
    times.sort();
    let median = times[RUNS / 2];
    let budget = BUDGET.mul_f64(secs / 60.0);
    println!(
        "export of {secs} s ({:.0} MB MCAP, 2 x 640x400 at 30 fps): median {:.2} s, min {:.2} s; \
         budget {:.1} s; median / budget = {:.2}",
        size as f64 / 1e6,
        median.as_secs_f64(),
        times[0].as_secs_f64(),
        budget.as_secs_f64(),
        median.as_secs_f64() / budget.as_secs_f64()
    );
}
