//! Export of a 60 s recording (100 Hz states and commands, two 640x400 cameras at 30 fps, JPEG
//! as recorded) as a LeRobot dataset at 30 fps, wall time against the budget of 10 s
//! on 2 cores, as a ratio, each run into a new dataset. The recording is made first, in real
//! time (the recorder's clock is the wall's): a minute before the runs.
//!
//! Beside each run's wall time, the CPU it took (all threads): on a shared machine the wall time
//! grows with the others' load, the CPU time much less.
//!
//! `cargo bench -p embody-robot --bench lerobot_export [-- SECS]`

#![allow(clippy::unwrap_used, clippy::expect_used)] // A benchmark: set-up failures should stop it.

#[path = "../tests/util/mod.rs"]
mod util;

use std::time::{Duration, Instant};

use embody_robot::{ExportOptions, export_lerobot};
use util::lerobot::{Script, record};

/// The CPU this process has used, user and system, every thread's (the exports' threads are
/// joined by the time it is read): `/proc/self/stat`'s `utime` and `stime`, in the clock ticks
/// of Linux's ABI (`USER_HZ`, 100 a second).
fn cpu_secs() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap();
    // The fields after the command's closing parenthesis: state is the first, utime the 12th.
    let fields: Vec<&str> = stat
        .rsplit_once(')')
        .unwrap()
        .1
        .split_whitespace()
        .collect();
    let ticks: f64 = fields[11].parse::<f64>().unwrap() + fields[12].parse::<f64>().unwrap();
    ticks / 100.0
}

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
        let (start, cpu_start) = (Instant::now(), cpu_secs());
        let exported = export_lerobot(
            std::slice::from_ref(&recording),
            &out,
            &ExportOptions::default(),
        )
        .unwrap();
        let wall = start.elapsed();
        println!(
            "run {run}: {:.2} s wall, {:.2} s of CPU, {} frames, {} cameras",
            wall.as_secs_f64(),
            cpu_secs() - cpu_start,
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
