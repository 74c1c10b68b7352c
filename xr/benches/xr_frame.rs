//! CPU time per XR frame against Monado, `xrWaitFrame` excluded: begin, locate views and head,
//! sync and read the controllers, map them onto Baxter, record and submit both eyes' camera
//! plane and status (a new 640x400 camera frame every third frame, as a 30 Hz camera under a
//! 90 Hz headset), release and end. Median and p99 over 1000 frames, of the work (locate,
//! input, mapping, draw) and of everything outside `xrWaitFrame` (adding the waits for
//! swapchain images and `xrEndFrame`), and each part's median.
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

/// CPU time this thread has used: unlike wall time, it does not grow while the thread waits
/// or is preempted (this machine's 2 cores are shared with other builds).
fn thread_cpu_time() -> Duration {
    let mut now = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `now` is a valid timespec to write; the clock id is a constant Linux knows.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) } == 0;
    if !ok {
        return Duration::ZERO;
    }
    Duration::new(now.tv_sec as u64, now.tv_nsec as u32)
}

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
            latency: [Some(Duration::from_millis(40)); 5],
            ..HudStatus::default()
        },
        ..FrameInputs::default()
    };
    let mut cpu = Vec::with_capacity(FRAMES);
    let mut total = Vec::with_capacity(FRAMES);
    let mut thread_cpu = Vec::with_capacity(FRAMES);
    // The work of frames that uploaded a new camera frame, and of those that did not.
    let mut by_upload: [Vec<Duration>; 2] = Default::default();
    let mut parts: [Vec<Duration>; 5] = Default::default();
    let mut horizons = Vec::with_capacity(FRAMES);
    let mut period = Duration::ZERO;
    let mut focused_frames = 0;
    let started = Instant::now();
    while cpu.len() < FRAMES {
        let uploads = cpu.len() % 3 == 0;
        if uploads {
            inputs.camera = Some(feed(cpu.len() as f64));
        }
        let cpu_before = thread_cpu_time();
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
                let mapping_time = mapped.elapsed();
                let t = &report.timings;
                horizons.extend(report.prediction_horizon);
                for (part, value) in parts.iter_mut().zip([
                    t.locate_and_input,
                    mapping_time,
                    t.draw,
                    t.image_wait,
                    t.end_frame,
                ]) {
                    part.push(value);
                }
                total.push(t.total() + mapping_time);
                thread_cpu.push(thread_cpu_time().saturating_sub(cpu_before));
                period = report.display_period;
                if session.state() == SessionState::Focused {
                    focused_frames += 1;
                }
                let work = t.locate_and_input + mapping_time + t.draw;
                by_upload[usize::from(uploads)].push(work);
                cpu.push(work);
            }
            Step::Ended(end) => panic!("session ended: {end:?}"),
        }
    }
    let elapsed = started.elapsed();
    cpu.sort();
    total.sort();
    thread_cpu.sort();
    horizons.sort();
    for part in parts.iter_mut().chain(&mut by_upload) {
        part.sort();
    }
    let quantile = |v: &[Duration], q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let info = session.runtime_info();
    println!(
        "runtime: {} {} ({})",
        info.name, info.version, info.system_name
    );
    println!("adapter: {}", session.adapter_summary());
    println!(
        "{FRAMES} frames in {:.1} s ({focused_frames} focused)",
        elapsed.as_secs_f64()
    );
    for (what, values) in [
        ("locate + input + mapping + draw", &cpu),
        ("  of frames without a new camera frame", &by_upload[0]),
        (
            "  of frames uploading a new 640x400 camera frame",
            &by_upload[1],
        ),
        ("all outside xrWaitFrame", &total),
        (
            "this thread's CPU time per frame, xrWaitFrame included",
            &thread_cpu,
        ),
    ] {
        println!(
            "{what}: median {:.3} ms, p99 {:.3} ms, max {:.3} ms",
            ms(quantile(values, 0.5)),
            ms(quantile(values, 0.99)),
            ms(quantile(values, 1.0)),
        );
    }
    let names = [
        "begin + locate + input",
        "mapping",
        "draw",
        "image wait",
        "xrEndFrame",
    ];
    let medians: Vec<String> = names
        .iter()
        .zip(&parts)
        .map(|(name, values)| format!("{name} {:.3} ms", ms(quantile(values, 0.5))))
        .collect();
    println!("medians: {}", medians.join(", "));
    // Motion to photon needs a display; what the null compositor does show is how far ahead
    // it predicts the poses the frame is drawn with, and its frame period.
    if horizons.is_empty() {
        println!("prediction horizon: unknown (no XR_KHR_convert_timespec_time)");
    } else {
        println!(
            "poses predicted {:.1} ms ahead (median; p99 {:.1} ms), display period {:.1} ms",
            ms(quantile(&horizons, 0.5)),
            ms(quantile(&horizons, 0.99)),
            ms(period),
        );
    }
}
