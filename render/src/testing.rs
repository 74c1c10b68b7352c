//! Helpers for render tests, of this crate and of the crates that draw with it: one adapter per
//! test binary (the one `WGPU_BACKEND` picks), a fresh device per test, and golden images.
//!
//! Without an adapter a test fails when `CI=true` and otherwise says it skipped.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use image::RgbaImage;

use crate::HeadlessGpu;

static ADAPTER: OnceLock<Result<HeadlessGpu, String>> = OnceLock::new();

/// One test's device and queue. On the GL backend it also holds a lock, so GL tests run one at
/// a time: with wgpu 30 on llvmpipe/EGL, several *devices* of one adapter used from several
/// threads at once sometimes lose their draws (9 blank images of 60 in a probe, 4 threads each
/// with its own device), while one device shared by 4 threads gave 0 of 60, as did Vulkan
/// either way. Embody's app has one device, so only these tests meet it. Fields drop in order,
/// the lock last.
pub struct TestGpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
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
                .unwrap_or_else(|e| panic!("{test}: no device on the shared adapter: {e}"));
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

/// Compares with `{dir}/{name}.png`; `UPDATE_SNAPSHOTS=1` writes it instead. On a mismatch
/// writes `{name}.new.png` and `{name}.diff.png` beside it (both gitignored).
///
/// # Panics
/// When the image differs from its golden beyond `tolerance`, or the golden cannot be read.
pub fn assert_snapshot(dir: &Path, name: &str, image: &RgbaImage, tolerance: Tolerance) {
    let path = dir.join(format!("{name}.png"));
    if std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1") {
        std::fs::create_dir_all(dir)
            .and_then(|()| image.save(&path).map_err(std::io::Error::other))
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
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
        for (suffix, picture) in [("new", image), ("diff", &diff)] {
            let file = dir.join(format!("{name}.{suffix}.png"));
            if let Err(e) = picture.save(&file) {
                eprintln!("{}: {e}", file.display());
            }
        }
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

/// Baxter's upstream data (URDF, meshes), when the project's shared folder is beside the
/// workspace (`../shared/baxter`) or named by `$EMBODY_SHARED`. Without it a test fails when
/// `CI=true` (CI always has the shared folder) and otherwise says it skipped and returns `None`.
pub fn shared_baxter_dir(test: &str) -> Option<PathBuf> {
    let shared = std::env::var_os("EMBODY_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    let baxter = shared.join("baxter");
    if baxter.is_dir() {
        return Some(baxter);
    }
    let why = format!("{test}: {} not found (set EMBODY_SHARED)", baxter.display());
    assert!(
        !std::env::var("CI").is_ok_and(|v| v == "true"),
        "{why} under CI"
    );
    skipped(&why);
    None
}
