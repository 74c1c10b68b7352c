//! The operator's path on the simulator with a headset (`cargo bench -p embody --bench
//! operator_latency`): Monado's remote driver with the null compositor (20 Hz, lavapipe), a
//! bare right hand streaming the sim's right arm through `embody --xr`'s bridge and moving on a
//! 10 cm circle for 10 s, the sim's Xtion at its default rate shown in the headset. Every
//! latency sample of the session is recorded and read back from the MCAP.
//!
//! Figures: each stage's median and p99; input → wire per command (the command loop reading the
//! operator's input to the command on the wire, input → IK plus IK → wire) against the issue's
//! target of 2 ms p99; camera capture → headset shown against one display period plus the
//! upload (capture → headset upload, median).

#![allow(clippy::unwrap_used, clippy::expect_used)] // A bench: a failed set-up step ends it.

#[path = "../tests/util/bare_hands.rs"]
mod bare_hands;

use std::time::{Duration, Instant};

use bare_hands::{BareHands, FIST, OPEN};
use embody::workstation::{Activity, RecordRequest, RobotChoice, SimChoice};
use embody_robot::{LatencyStage, Replay, Side};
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
    let file = dir.path().join("operator_latency.mcap");
    let recording = session
        .start_recording(&RecordRequest::new(file.clone()))
        .unwrap();
    // A fist held streams the right arm.
    remote.set_hand(Side::Right, centre, FIST);
    remote.send().unwrap();
    let deadline = Instant::now() + Duration::from_secs(30);
    while !matches!(&session.status().activity,
        Activity::Teleoperating(t) if t.arms[Side::Right as usize].streaming)
    {
        assert!(
            Instant::now() < deadline,
            "the fist did not start streaming"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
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
    session.stop();
    session.stop_recording().unwrap();
    recording.wait(Duration::from_secs(10)).unwrap();
    drop(bridge);

    let replay = Replay::open(&file, session.baxter()).unwrap();
    let samples = replay.latency();
    println!("stage                          samples  median ms   p99 ms");
    for stage in LatencyStage::ALL {
        let ms = sorted_ms(
            samples
                .iter()
                .filter(|(_, s)| s.stage == stage)
                .map(|(_, s)| s.latency_secs),
        );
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
    let stage_ms = |stage: LatencyStage, q: f64| {
        quantile(
            &sorted_ms(
                samples
                    .iter()
                    .filter(|(_, s)| s.stage == stage)
                    .map(|(_, s)| s.latency_secs),
            ),
            q,
        )
    };
    let upload = stage_ms(LatencyStage::CameraToHeadsetUpload, 0.5);
    let shown = stage_ms(LatencyStage::CameraToHeadsetShown, 0.5);
    let reference = DISPLAY_PERIOD_MS + upload;
    println!(
        "camera capture → headset shown: median {shown:.1} ms, p99 {:.1} ms; one display \
         period ({DISPLAY_PERIOD_MS} ms) plus the upload (median {upload:.1} ms) = \
         {reference:.1} ms; median ratio {:.2}",
        stage_ms(LatencyStage::CameraToHeadsetShown, 0.99),
        shown / reference
    );
}
