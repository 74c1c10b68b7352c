//! CPU time per XR frame against Monado, `xrWaitFrame` excluded: begin, locate views and head,
//! sync and read the controllers, map them onto Baxter, record and submit both eyes' camera
//! plane (a new 640x400 camera frame every third frame, as a 30 Hz camera under a 90 Hz
//! headset), release and end. Median and p99 over 1000 frames.
//!
//!     cargo bench -p embody-xr --bench xr_frame

use std::sync::Arc;
use std::time::{Duration, Instant};

use embody_render::{CameraIntrinsics, CameraPlaneSettings, DecodedFrame};
use embody_robot::{Baxter, RobotState, TeleopConfig, TeleopMapping};
use embody_xr::testing::monado;
use embody_xr::{CameraFeed, FrameInputs, HudStatus, SessionConfig, SessionState, Step, XrSession};
use image::{Rgba, RgbaImage};

const FRAMES: usize = 1000;

fn main() {
    let Some(_monado) = monado("xr_frame bench") else {
        return;
    };
    let mut session =
        XrSession::new(&SessionConfig::default()).unwrap_or_else(|e| panic!("session: {e}"));
    let baxter = Baxter::embedded().unwrap_or_else(|e| panic!("baxter: {e}"));
    let mut mapping = TeleopMapping::new(&baxter, TeleopConfig::for_baxter(&baxter));
    let state = RobotState::at_rest(&baxter, 0.0);
    let image = RgbaImage::from_fn(640, 400, |x, y| {
        Rgba([(x % 256) as u8, (y % 256) as u8, 128, 255])
    });
    let intrinsics = CameraIntrinsics::baxter_head_camera();
    let feed = |stamp_secs: f64| CameraFeed {
        frames: [
            Some(Arc::new(DecodedFrame {
                stamp_secs,
                capture_pan_rad: 0.0,
                image: image.clone(),
            })),
            None,
        ],
        intrinsics,
        plane: CameraPlaneSettings::default(),
    };
    let mut inputs = FrameInputs {
        camera: Some(feed(0.0)),
        hud: HudStatus {
            streaming: [true, true],
            lag: Some(Duration::from_millis(40)),
            ..HudStatus::default()
        },
        ..FrameInputs::default()
    };
    let mut cpu = Vec::with_capacity(FRAMES);
    let mut focused_frames = 0;
    let started = Instant::now();
    while cpu.len() < FRAMES {
        if cpu.len() % 3 == 0 {
            inputs.camera = Some(feed(cpu.len() as f64));
        }
        match session
            .step(&inputs)
            .unwrap_or_else(|e| panic!("step: {e}"))
        {
            Step::NotRunning => std::thread::sleep(Duration::from_millis(5)),
            Step::Frame(report) => {
                let mapped = Instant::now();
                if let Some(frame) = &report.operator {
                    std::hint::black_box(mapping.map(frame, &state));
                }
                let total = report.cpu_time + mapped.elapsed();
                if session.state() == SessionState::Focused {
                    focused_frames += 1;
                }
                cpu.push(total);
            }
            Step::Ended(end) => panic!("session ended: {end:?}"),
        }
    }
    let elapsed = started.elapsed();
    cpu.sort();
    let at = |q: f64| cpu[((cpu.len() - 1) as f64 * q).round() as usize];
    let info = session.runtime_info();
    println!(
        "runtime: {} {} ({})",
        info.name, info.version, info.system_name
    );
    println!("adapter: {}", session.adapter_summary());
    println!(
        "{FRAMES} frames in {:.1} s ({focused_frames} focused): CPU per frame, wait excluded: median {:.3} ms, p99 {:.3} ms, max {:.3} ms",
        elapsed.as_secs_f64(),
        at(0.5).as_secs_f64() * 1e3,
        at(0.99).as_secs_f64() * 1e3,
        at(1.0).as_secs_f64() * 1e3,
    );
}
