//! The LeRobot dataset as independent readers see it: `scripts/read_lerobot_dataset.py`
//! (pyarrow for the tables, PyAV for the videos) in the workspace's `.venv`, which
//! scripts/setup-debian.sh makes, or `$EMBODY_PYTHON`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::time::{Duration, Instant};

use embody_robot::{
    ArmCommand, Baxter, CameraFrame, EpisodeLabel, GripperCommand, ImageEncoding, JointCommand,
    JointPositions, Recorder, RecorderConfig, RobotCommand, RobotState, SessionEntry,
};
use nalgebra::Point3;

/// The Python with pyarrow, pandas and PyAV; `None` (saying why) when it has not them, a
/// failure under `CI=true`.
pub fn python() -> Option<PathBuf> {
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python");
    let python = std::env::var_os("EMBODY_PYTHON").map_or(venv, PathBuf::from);
    let ok = Command::new(&python)
        .args(["-c", "import pyarrow, pandas, av"])
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "{} has no pyarrow, pandas and av under CI (scripts/setup-debian.sh installs them)",
            python.display()
        );
        eprintln!(
            "SKIPPED: {} has no pyarrow, pandas and av (scripts/setup-debian.sh)",
            python.display()
        );
        return None;
    }
    Some(python)
}

/// What the readers print of `dataset`: `info`, `stats`, `tasks` (text -> index), `data`
/// (per file its columns, types and rows), `episodes`, `videos` (per key and file: frames,
/// size, codec, times).
pub fn read_back(python: &Path, dataset: &Path) -> serde_json::Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts/read_lerobot_dataset.py");
    let out = Command::new(python)
        .arg(script)
        .arg(dataset)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("the reader prints JSON")
}

/// A `width`x`height` JPEG whose brightness says `t`, with a square that moves with it.
fn jpeg(t: f64, (width, height): (u32, u32)) -> Vec<u8> {
    let level = (t * 100.0) as u8;
    let image = image::RgbImage::from_fn(width, height, |x, y| {
        let square = (x as f64 - t * 40.0).abs() < 8.0 && y < 16;
        image::Rgb([
            level,
            if square { 255 } else { (x * 4) as u8 },
            (y * 5) as u8,
        ])
    });
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Jpeg)
        .unwrap();
    bytes.into_inner()
}

/// What to record.
pub struct Script {
    /// Seconds of it.
    pub secs: f64,
    /// The cameras, each with the second its images stop at.
    pub cameras: Vec<(&'static str, f64)>,
    /// Whether there are robot states (and commands) in it.
    pub states: bool,
    /// The cameras' image size.
    pub image_size: (u32, u32),
    /// The recording's label, if it has one.
    pub label: Option<EpisodeLabel>,
}

/// Records `script` in real time (the recorder's clock is the wall's): states at 100 Hz whose
/// right shoulder turns with time, images at 30 fps, a command every state.
pub fn record(dir: &Path, name: &str, script: &Script) -> PathBuf {
    let baxter = Baxter::embedded().unwrap();
    let path = dir.join(name);
    let config = RecorderConfig::new(Point3::new(0.7, -0.2, 0.0), Point3::new(0.6, 0.3, 0.0));
    let recorder = Recorder::create(&path, config).unwrap();
    if let Some(label) = &script.label {
        recorder
            .record_entry(SessionEntry::Label(label.clone()))
            .unwrap();
    }
    // A second of images made beforehand and shown in turn: encoding them as the recording
    // goes would hold its 100 Hz loop back.
    let images: Vec<Arc<Vec<u8>>> = (0..30)
        .map(|i| Arc::new(jpeg(f64::from(i) / 30.0, script.image_size)))
        .collect();
    let start = Instant::now();
    let mut next_image = 0.0;
    let mut image_count = 0;
    let mut k = 0;
    loop {
        let t = k as f64 * 0.01;
        if t > script.secs {
            break;
        }
        while start.elapsed().as_secs_f64() < t {
            std::thread::sleep(Duration::from_micros(500));
        }
        if script.states {
            let mut state = RobotState::at_rest(&baxter, t);
            let mut joints = state.right.joints.to_array();
            joints[0] = t;
            state.right.joints = JointPositions::from_array(joints);
            state.right.gripper.position = if t < 0.5 { 100.0 } else { 0.0 };
            recorder.record(&state).unwrap();
            let mut command = RobotCommand::HOLD;
            joints[0] = t + 0.05;
            command.right = ArmCommand {
                joints: JointCommand::Position(JointPositions::from_array(joints)),
                gripper: (k == 40).then_some(GripperCommand::CLOSE),
            };
            recorder
                .record_entry(SessionEntry::Command(command))
                .unwrap();
        }
        if t >= next_image {
            next_image += 1.0 / 30.0;
            image_count += 1;
            for (camera, stop) in &script.cameras {
                if t <= *stop {
                    let frame = CameraFrame {
                        stamp_secs: t,
                        frame_id: (*camera).to_owned(),
                        encoding: ImageEncoding::Compressed {
                            format: "jpeg".to_owned(),
                        },
                        data: Arc::clone(&images[image_count % images.len()]),
                        info: None,
                        head_pan_at_capture: None,
                    };
                    let camera = (*camera).to_owned();
                    recorder
                        .record_entry(SessionEntry::Camera { camera, frame })
                        .unwrap();
                }
            }
        }
        k += 1;
    }
    recorder.finish().unwrap();
    path
}

/// `secs` of the head and right hand cameras, 64x48, all along.
pub fn two_cameras(secs: f64) -> Script {
    Script {
        secs,
        cameras: vec![
            ("head_camera", f64::INFINITY),
            ("right_hand_camera", f64::INFINITY),
        ],
        states: true,
        image_size: (64, 48),
        label: None,
    }
}
