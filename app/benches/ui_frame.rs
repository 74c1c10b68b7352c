//! The workstation's CPU time per frame on the UI thread (`cargo bench -p embody --bench
//! ui_frame`): the real app in an egui_kittest harness on eframe's wgpu renderer (Mesa), with 10
//! demonstrations of about 1.5k samples loaded and plotted, a trained model, a reproduction
//! running on the simulated Baxter and its cameras at 25 fps, over 1000 frames paced at 60 Hz.
//! Targets (issue 9): median under 4 ms, p99 under 8 ms. Also the process's resident memory
//! before and after.
//!
//! With `-- --recording-hour`, instead: the memory the app holds after recording an hour, on
//! the simulator's lockstep clock (an hour of robot time in minutes), against its start.

#![allow(clippy::unwrap_used, clippy::expect_used)] // A bench: a failed set-up step ends it.

#[path = "../tests/util/demos.rs"]
mod demos;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use embody::gui::Workstation;
use embody::workstation::{Activity, RobotChoice, Session, SimChoice, SimTime};
use embody_lbd::Task;
use embody_robot::SleeperRole;

const FRAMES: usize = 1000;
const FRAME_PERIOD: Duration = Duration::from_micros(16_667);
const TARGET_MEDIAN_MS: f64 = 4.0;
const TARGET_P99_MS: f64 = 8.0;

fn resident_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kib: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kib / 1024.0)
}

fn step_until(
    harness: &mut Harness<'_, Workstation>,
    what: &str,
    done: impl Fn(&Harness<'_, Workstation>) -> bool,
) {
    let deadline = Instant::now() + Duration::from_secs(1800);
    while !done(harness) {
        assert!(Instant::now() < deadline, "{what}");
        harness.step();
        std::thread::sleep(FRAME_PERIOD);
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn main() {
    // The adapter the harness draws on (and a message where there is none).
    let Some(gpu) = embody_render::testing::device("ui_frame") else {
        return;
    };
    drop(gpu);
    if std::env::args().any(|a| a == "--recording-hour") {
        recording_hour();
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let demos_dir = dir.path().join("demos");
    std::fs::create_dir(&demos_dir).unwrap();
    demos::write_demos(&demos_dir, 10, 2.4);
    let rss_start = resident_mib();
    let session = Session::start(&RobotChoice::Sim(SimChoice::default())).unwrap();
    session.wait_for_state(Duration::from_secs(5)).unwrap();
    let model = dir.path().join("model.json");
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .wgpu()
        .build_eframe(move |cc| {
            Workstation::with_demos_dir(cc, session, Task::default(), demos_dir, model)
        });
    harness.step();
    harness.get_by_label("fixed").click();
    harness.get_by_label("leave-one-out column").click();
    harness.step();
    harness.get_by_label("Train on 10 demonstrations").click();
    step_until(&mut harness, "training", |h| {
        h.query_all_by_label_contains("trained on").next().is_some()
    });
    harness.get_by_label("Reproduction plots").click();
    harness.step();
    harness.get_by_label("Reproduce").click();
    step_until(&mut harness, "the reproduction starts", |h| {
        matches!(
            h.state().session().status().activity,
            Activity::Reproducing(_)
        )
    });

    let rss_loaded = resident_mib();
    let mut cpu_ms = Vec::with_capacity(FRAMES);
    let mut wall_ms = Vec::with_capacity(FRAMES);
    let mut reproducing = 0;
    let mut pressed = false;
    for _ in 0..FRAMES {
        let (cpu, wall) = (cpu_time::ThreadTime::now(), Instant::now());
        harness.step();
        cpu_ms.push(cpu.elapsed().as_secs_f64() * 1e3);
        wall_ms.push(wall.elapsed().as_secs_f64() * 1e3);
        match harness.state().session().status().activity {
            Activity::Reproducing(_) => {
                reproducing += 1;
                pressed = false;
            }
            // The next reproduction once the last has ended, pressed once as an operator
            // would (outside the timed step), so that one runs through the frames.
            Activity::Idle if !pressed => {
                harness.get_by_label("Reproduce").click();
                pressed = true;
            }
            _ => {}
        }
        std::thread::sleep(FRAME_PERIOD.saturating_sub(wall.elapsed()));
    }
    cpu_ms.sort_by(f64::total_cmp);
    wall_ms.sort_by(f64::total_cmp);
    let (median, p99) = (percentile(&cpu_ms, 0.5), percentile(&cpu_ms, 0.99));
    let adapter = embody_render::testing::adapter_summary();
    println!(
        "ui_frame: {FRAMES} frames paced at 60 Hz on {adapter}; a reproduction ran in {reproducing} of them"
    );
    println!(
        "  UI thread CPU per frame: median {median:.2} ms ({:.2}x the {TARGET_MEDIAN_MS} ms target), p99 {p99:.2} ms ({:.2}x the {TARGET_P99_MS} ms target), max {:.2} ms",
        median / TARGET_MEDIAN_MS,
        p99 / TARGET_P99_MS,
        cpu_ms[FRAMES - 1]
    );
    println!(
        "  wall per frame: median {:.2} ms, p99 {:.2} ms",
        percentile(&wall_ms, 0.5),
        percentile(&wall_ms, 0.99)
    );
    let mib = |m: Option<f64>| m.map_or("?".to_owned(), |m| format!("{m:.0} MiB"));
    println!(
        "  resident memory: {} before the session, {} with everything loaded, {} after the frames",
        mib(rss_start),
        mib(rss_loaded),
        mib(resident_mib())
    );
}

/// Records an hour of robot time from the panel and reports the memory held before, during and
/// after, and once the hour-long demonstration is listed.
fn recording_hour() {
    const HOUR_SECS: f64 = 3600.0;
    let dir = tempfile::tempdir().unwrap();
    let demos_dir = dir.path().join("demos");
    std::fs::create_dir(&demos_dir).unwrap();
    let rss_start = resident_mib();
    // No cameras: rendering 90,000 frames on a CPU rasteriser would take hours; the images go
    // to the file, not into the app's memory.
    let sim = SimChoice {
        time: SimTime::Lockstep,
        camera_fps: 0.0,
        ..SimChoice::default()
    };
    let session = Session::start(&RobotChoice::Sim(sim)).unwrap();
    // Nothing in an idle session drives a lockstep clock: this thread does, in 10 ms steps, as
    // a command loop would, so that the robot (at rest) is simulated and recorded at 100 Hz. The
    // recorder's thread is not on the clock: unthrottled (some 250x real time here) its queue
    // overflowed, so each step also waits 0.2 ms of wall time (at most 50x real time).
    let clock = session.clock().clone();
    let ticking = Arc::new(AtomicBool::new(true));
    let ticker = {
        let ticking = Arc::clone(&ticking);
        std::thread::spawn(move || {
            let mut sleeper = clock.sleeper(SleeperRole::Drives);
            let mut t = clock.now_secs();
            while ticking.load(Ordering::Relaxed) {
                t += 0.01;
                sleeper.sleep_until(t);
                std::thread::sleep(Duration::from_micros(200));
            }
        })
    };
    let model = dir.path().join("model.json");
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .wgpu()
        .build_eframe(move |cc| {
            Workstation::with_demos_dir(cc, session, Task::default(), demos_dir, model)
        });
    for _ in 0..10 {
        harness.step();
    }
    let rss_open = resident_mib();
    let wall = Instant::now();
    harness.get_by_label("Record").click();
    step_until(&mut harness, "an hour recorded", |h| {
        h.state()
            .session()
            .status()
            .recording
            .is_some_and(|r| r.secs >= HOUR_SECS)
    });
    let rss_recording = resident_mib();
    harness.get_by_label("Stop recording").click();
    step_until(&mut harness, "the files are finished", |h| {
        h.query_all_by_label_contains("recorded ").next().is_some()
    });
    let recorded = harness
        .query_all_by_label_contains("recorded ")
        .next()
        .and_then(|node| node.accesskit_node().value())
        .unwrap_or_default();
    for _ in 0..10 {
        harness.step();
    }
    ticking.store(false, Ordering::Relaxed);
    ticker.join().unwrap();
    let mib = |m: Option<f64>| m.map_or("?".to_owned(), |m| format!("{m:.0} MiB"));
    println!(
        "ui_frame --recording-hour: {recorded} in {:.0} s wall (lockstep clock, the robot at \
         rest, no cameras)",
        wall.elapsed().as_secs_f64()
    );
    println!(
        "  resident memory: {} before the session, {} with the panel open, {} at the hour's end, \
         {} with the recording finished and listed",
        mib(rss_start),
        mib(rss_open),
        mib(rss_recording),
        mib(resident_mib())
    );
}
