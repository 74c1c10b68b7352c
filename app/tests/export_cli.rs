//! `embody export lerobot` on a session recording of the simulator with its two cameras (the
//! head camera and the Xtion, rendered offscreen on Mesa), read back by independent readers
//! (pyarrow, PyAV).

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

#[path = "../../robot/tests/util/mod.rs"]
mod util;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use embody::workstation::{RecordRequest, RobotChoice, Session, SimChoice};

#[test]
fn a_sim_recording_with_two_cameras_exports_as_a_lerobot_dataset() {
    let Some(python) = util::lerobot::python() else {
        return;
    };
    let session = Session::start(&RobotChoice::Sim(SimChoice {
        camera_fps: 10.0,
        ..SimChoice::default()
    }))
    .unwrap();
    session.wait_for_state(Duration::from_secs(5)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("session.mcap");
    // The cameras render once the session runs: wait for both before recording.
    let cameras = session.robot().cameras().unwrap();
    let deadline = Instant::now() + Duration::from_secs(30);
    while cameras
        .camera_names()
        .iter()
        .any(|c| cameras.latest_frame(c).is_none())
    {
        assert!(
            Instant::now() < deadline,
            "no images from {:?}",
            cameras.camera_names()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let recording = session
        .start_recording(&RecordRequest::new(file.clone()))
        .unwrap();
    std::thread::sleep(Duration::from_secs(4));
    session.stop_recording().unwrap();
    recording.wait(Duration::from_secs(10)).unwrap();

    let out = dir.path().join("dataset");
    let export = Command::new(env!("CARGO_BIN_EXE_embody"))
        .args(["export", "lerobot"])
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(["--fps", "2", "--task", "put the cube in the box"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&export.stdout);
    assert!(
        export.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&export.stderr)
    );
    let dataset = util::lerobot::read_back(&python, &out);
    let frames = dataset["info"]["total_frames"].as_u64().unwrap();
    assert!(frames >= 7, "{said}");
    assert!(said.contains(&format!("{frames} frames")), "{said}");
    let rows = dataset["data"]["data/chunk-000/file-000.parquet"]["rows"]
        .as_array()
        .unwrap();
    assert_eq!(rows.len() as u64, frames);
    for (k, row) in rows.iter().enumerate() {
        let t = row["timestamp"].as_f64().unwrap();
        assert!((t - k as f64 / 2.0).abs() < 1e-4, "frame {k} at {t}");
    }
    for key in ["observation.images.head", "observation.images.xtion"] {
        let feature = &dataset["info"]["features"][key];
        let shape = feature["shape"].as_array().unwrap();
        let video = &dataset["videos"][key][format!("videos/{key}/chunk-000/file-000.mp4")];
        assert_eq!(video["frames"].as_u64(), Some(frames), "{key}: {video}");
        assert_eq!(video["height"], shape[0], "{key}");
        assert_eq!(video["width"], shape[1], "{key}");
        // The rendered scene, not a blank image.
        assert!(
            video["first_mean"].as_f64().unwrap() > 10.0,
            "{key}: {video}"
        );
    }
    let episode = &dataset["episodes"][0];
    assert_eq!(
        (
            episode["dataset_from_index"].as_u64(),
            episode["dataset_to_index"].as_u64()
        ),
        (Some(0), Some(frames))
    );
}
