//! Shared by the render tests: one adapter per test binary, a fresh device per test, golden images.

#![allow(dead_code)] // Each test binary uses its own part of this module.

use std::path::PathBuf;
use std::sync::OnceLock;

use embody_render::HeadlessGpu;
use image::RgbaImage;

static ADAPTER: OnceLock<Result<HeadlessGpu, String>> = OnceLock::new();

/// One test's device and queue. On the GL backend it also holds a lock, so GL tests run one at
/// a time: with wgpu 30 on llvmpipe/EGL, several *devices* of one adapter used from several
/// threads at once sometimes lose their draws (9 blank images of 60 in a probe, 4 threads each
/// with its own device), while one device shared by 4 threads gave 0 of 60, as did Vulkan
/// either way. Embody's app has one device, so only these tests meet it. Fields drop in order,
/// the lock last.
pub struct TestGpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    _gl_lock: Option<parking_lot::MutexGuard<'static, ()>>,
}

static GL_LOCK: parking_lot::Mutex<()> = parking_lot::Mutex::new(());

/// A device and queue for one test, on the adapter `WGPU_BACKEND` picks (shared by the binary's
/// tests). Without an adapter: panics when `CI=true`, otherwise prints that the test skipped and
/// returns `None`.
pub fn device(test: &str) -> Option<TestGpu> {
    let gpu = ADAPTER.get_or_init(|| {
        let gpu = HeadlessGpu::from_env().map_err(|e| e.to_string())?;
        use std::io::Write as _;
        // Past the output capture: the CI log shows which adapter each binary ran on.
        let _ = writeln!(
            std::io::stderr().lock(),
            "render tests on {}",
            gpu.adapter_summary()
        );
        Ok(gpu)
    });
    match gpu {
        Ok(gpu) => {
            let gl_lock =
                (gpu.adapter.get_info().backend == wgpu::Backend::Gl).then(|| GL_LOCK.lock());
            let (device, queue) = gpu
                .request_device(test)
                .expect("device on the shared adapter");
            Some(TestGpu {
                device,
                queue,
                _gl_lock: gl_lock,
            })
        }
        Err(reason) if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!(
                "{test}: no GPU adapter under CI ({reason}); install mesa-vulkan-drivers / libegl-mesa0"
            )
        }
        Err(reason) => {
            skipped(&format!("{test}: no GPU adapter ({reason})"));
            None
        }
    }
}

/// Says a test skipped, past the test harness's output capture so it shows in a passing run.
pub fn skipped(why: &str) {
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr().lock(), "SKIPPED {why}");
}

/// The adapter's description, for messages.
pub fn adapter_summary() -> String {
    match ADAPTER.get() {
        Some(Ok(gpu)) => gpu.adapter_summary(),
        _ => "no adapter".to_owned(),
    }
}

/// How far an image may be from its golden image.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// A pixel differs when any channel differs by more than this.
    pub channel: u8,
    /// At most this many pixels may differ.
    pub max_differing_pixels: usize,
}

/// Compares with `tests/snapshots/{name}.png`; `UPDATE_SNAPSHOTS=1` writes it instead. On a
/// mismatch writes `{name}.new.png` and `{name}.diff.png` beside it (both gitignored).
pub fn assert_snapshot(name: &str, image: &RgbaImage, tolerance: Tolerance) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots");
    let path = dir.join(format!("{name}.png"));
    if std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1") {
        std::fs::create_dir_all(&dir).unwrap();
        image.save(&path).unwrap();
        eprintln!("updated {}", path.display());
        return;
    }
    let golden = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e}; run with UPDATE_SNAPSHOTS=1 to create it",
                path.display()
            )
        })
        .into_rgba8();
    assert_eq!(
        golden.dimensions(),
        image.dimensions(),
        "{name}: size differs from the golden"
    );
    let mut diff = RgbaImage::new(image.width(), image.height());
    let mut differing = 0;
    let mut worst = 0;
    for (x, y, px) in image.enumerate_pixels() {
        let gold = golden.get_pixel(x, y);
        let d =
            px.0.iter()
                .zip(gold.0)
                .map(|(a, b)| a.abs_diff(b))
                .max()
                .unwrap_or(0);
        worst = worst.max(d);
        if d > tolerance.channel {
            differing += 1;
            diff.put_pixel(x, y, image::Rgba([255, 0, 255, 255]));
        } else {
            diff.put_pixel(
                x,
                y,
                image::Rgba([gold[0] / 3, gold[1] / 3, gold[2] / 3, 255]),
            );
        }
    }
    if differing > tolerance.max_differing_pixels {
        image.save(dir.join(format!("{name}.new.png"))).unwrap();
        diff.save(dir.join(format!("{name}.diff.png"))).unwrap();
        panic!(
            "{name}: {differing} pixels differ by more than {} (allowed {}, worst {worst}) on {}; see {name}.diff.png",
            tolerance.channel,
            tolerance.max_differing_pixels,
            adapter_summary()
        );
    }
    eprintln!(
        "{name}: {differing} pixels over tolerance (allowed {}), worst channel difference {worst}",
        tolerance.max_differing_pixels
    );
}

/// sRGB byte to linear light.
pub fn srgb_to_linear(value: u8) -> f32 {
    let c = f32::from(value) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Where a profile crosses `level`, sub-pixel, in edge coordinates (pixel `i` spans `[i, i+1]`).
pub fn crossings(profile: &[f32], level: f32) -> Vec<f32> {
    profile
        .windows(2)
        .enumerate()
        .filter(|(_, w)| (w[0] - level) * (w[1] - level) < 0.0)
        .map(|(i, w)| i as f32 + 0.5 + (level - w[0]) / (w[1] - w[0]))
        .collect()
}
