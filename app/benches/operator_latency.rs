//! The operator's path on the simulator with a headset (`cargo bench -p embody --bench
//! operator_latency`): Monado's remote driver with the null compositor (20 Hz, lavapipe), a
//! bare right hand streaming the sim's right arm through `embody --xr`'s bridge and moving on a
//! 10 cm circle for 10 s, the sim's Xtion at its default rate shown in the headset. It runs
//! twice on one session: with the left hand out of tracking, so no arm previews, then with it
//! tracked and still, so the left arm's preview is drawn over each camera frame the headset
//! shows. Every latency sample of each run is recorded and read back from its MCAP.
//!
//! Figures: each stage's median and p99; input → wire per command (the command loop reading the
//! operator's input to the command on the wire, input → IK plus IK → wire) against the issue's
//! target of 2 ms p99; camera capture → headset shown against one display period plus the
//! upload (capture → headset upload, median).

#![allow(clippy::unwrap_used, clippy::expect_used)] // A bench: a failed set-up step ends it.

#[path = "../tests/util/bare_hands.rs"]
mod bare_hands;

use std::path::Path;
use std::time::{Duration, Instant};

use bare_hands::{BareHands, FIST, OPEN};
use embody::workstation::{Activity, RecordRequest, RobotChoice, Session, SimChoice, TeleopStatus};
use embody_robot::{LatencySample, LatencyStage, Replay, Side};
use embody_xr::testing::RemoteDriver;
use embody_xr::testing::monado_remote;

const RUN: Duration = Duration::from_secs(10);
const TARGET_INPUT_TO_WIRE_P99_MS: f64 = 2.0;
/// The null compositor's predicted display period.
const DISPLAY_PERIOD_MS: f64 = 50.0;

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted
        .get(((sorted.len() as f64 - 1.0) * q).round() as usize)
        .copied()
        .unwrap_or(f64::NAN)
}

fn sorted_ms(secs: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut ms: Vec<f64> = secs.map(|s| s * 1e3).collect();
    ms.sort_by(f64::total_cmp);
    ms
}

/// The one-minute load average, which says how busy the shared cores were.
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|l| l.split_whitespace().next().map(str::to_owned))
        .unwrap_or_else(|| "unknown".to_owned())
}

/// Waits until `done` holds of the teleoperation's status.
fn wait_for(session: &Session, what: &str, done: impl Fn(&TeleopStatus) -> bool) {
    let deadline = Instant::now() + Duration::from_secs(30);
    while !matches!(&session.status().activity, Activity::Teleoperating(t) if done(t)) {
        assert!(Instant::now() < deadline, "{what}: not within 30 s");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Records `RUN` of the right hand on its circle around `centre` into `file`.
fn record_circle(session: &Session, remote: &mut RemoteDriver, centre: [f32; 3], file: &Path) {
    let recording = session
        .start_recording(&RecordRequest::new(file.to_owned()))
        .unwrap();
    println!("load average at the start: {}", load_average());
    let started = Instant::now();
    while started.elapsed() < RUN {
        let angle = started.elapsed().as_secs_f32() * 2.0;
        let at = [
            centre[0] + 0.1 * angle.cos() - 0.1,
            centre[1] + 0.1 * angle.sin(),
            centre[2],
        ];
        remote.set_hand(Side::Right, at, OPEN);
        remote.send().unwrap();
        std::thread::sleep(Duration::from_millis(5));
    }
    session.stop_recording().unwrap();
    recording.wait(Duration::from_secs(10)).unwrap();
    println!("load average at the end: {}", load_average());
}

fn main() {
    let Some(_monado) = monado_remote("operator_latency bench") else {
        return;
    };
    let centre = [0.2_f32, 1.3, -0.4];
    let BareHands {
        session,
        bridge,
        mut remote,
    } = BareHands::start(&RobotChoice::Sim(SimChoice::default()), centre);
    let dir = tempfile::tempdir().unwrap();
    // A fist held streams the right arm; the left hand leaves tracking, so nothing previews.
    remote.set_hand(Side::Right, centre, FIST);
    remote.lose_hand(Side::Left);
    remote.send().unwrap();
    wait_for(&session, "the fist streaming, no preview", |t| {
        t.arms[Side::Right as usize].streaming && t.previews.iter().all(Option::is_none)
    });
    println!("== no arm previewing");
    let without = dir.path().join("no_preview.mcap");
    record_circle(&session, &mut remote, centre, &without);
    // The left hand back in view, open and still: its arm previews over every camera frame.
    remote.set_hand(Side::Left, [-0.2, 1.3, -0.4], OPEN);
    remote.send().unwrap();
    wait_for(&session, "the left arm previewing", |t| {
        t.previews[Side::Left as usize].is_some()
    });
    println!("== the left arm previewing");
    let with = dir.path().join("left_preview.mcap");
    record_circle(&session, &mut remote, centre, &with);
    session.stop();
    drop(bridge);

    let mut shown_median = [0.0; 2];
    for (i, (name, file)) in [
        ("no arm previewing", &without),
        ("the left arm previewing", &with),
    ]
    .into_iter()
    .enumerate()
    {
        println!("\n== {name}");
        let replay = Replay::open(file, session.baxter()).unwrap();
        shown_median[i] = report(replay.latency());
    }
    println!(
        "\ncamera capture → headset shown, median with the preview / without: {:.2}",
        shown_median[1] / shown_median[0]
    );
}

/// Prints each stage's figures and the two targets; returns camera → headset shown's
/// median (ms).
fn report(samples: &[(f64, LatencySample)]) -> f64 {
    let stage_ms = |stage: LatencyStage| {
        sorted_ms(
            samples
                .iter()
                .filter(|(_, s)| s.stage == stage)
                .map(|(_, s)| s.latency_secs),
        )
    };
    println!("stage                          samples  median ms   p99 ms");
    for stage in LatencyStage::ALL {
        let ms = stage_ms(stage);
        println!(
            "{:<30} {:>7} {:>10.3} {:>8.3}",
            stage.label(),
            ms.len(),
            quantile(&ms, 0.5),
            quantile(&ms, 0.99)
        );
    }
    // The control thread writes each command's input → IK, then its IK → wire.
    let command_path: Vec<f64> = samples
        .iter()
        .filter(|(_, s)| matches!(s.stage, LatencyStage::InputToIk | LatencyStage::IkToWire))
        .map(|(_, s)| s.latency_secs)
        .collect();
    let input_to_wire = sorted_ms(command_path.chunks_exact(2).map(|pair| pair[0] + pair[1]));
    let p99 = quantile(&input_to_wire, 0.99);
    println!(
        "input → wire per command: {} commands, median {:.3} ms, p99 {:.3} ms = {:.2} × the \
         {TARGET_INPUT_TO_WIRE_P99_MS} ms target",
        input_to_wire.len(),
        quantile(&input_to_wire, 0.5),
        p99,
        p99 / TARGET_INPUT_TO_WIRE_P99_MS
    );
    let upload = quantile(&stage_ms(LatencyStage::CameraToHeadsetUpload), 0.5);
    let shown_all = stage_ms(LatencyStage::CameraToHeadsetShown);
    let shown = quantile(&shown_all, 0.5);
    let reference = DISPLAY_PERIOD_MS + upload;
    println!(
        "camera capture → headset shown: median {shown:.1} ms, p99 {:.1} ms; one display \
         period ({DISPLAY_PERIOD_MS} ms) plus the upload (median {upload:.1} ms) = \
         {reference:.1} ms; median ratio {:.2}",
        quantile(&shown_all, 0.99),
        shown / reference
    );
    shown
}
