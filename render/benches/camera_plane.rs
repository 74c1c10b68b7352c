//! Camera plane per-frame cost: JPEG decode alone, and decode + upload + draw, for 640x400 and
//! 1280x800 frames; then `scripts/bench_jpeg_reference.py` times Pillow (libjpeg-turbo) on the
//! same files in the same run and prints the decode ratio.
//!
//! `cargo bench -p embody-render --bench camera_plane -- --warm-up-time 1 --measurement-time 3`
//! (`WGPU_BACKEND` picks the adapter; `PYTHON` the interpreter with Pillow, default `python3`).

// A benchmark: a failed set-up is a failed run.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use criterion::{BenchmarkId, Criterion};
use embody_render::{
    CameraIntrinsics, CameraPlaneRenderer, CameraPlaneSettings, DecodedFrame, EncodedFrame, Eye,
    EyeView, FramePayload, HeadlessGpu, OffscreenTarget, encode_jpeg,
};
use image::{Rgba, RgbaImage};

const SIZES: [(u32, u32); 2] = [(640, 400), (1280, 800)];

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"))
}

/// A camera-like picture: smooth shading, edges and sensor noise (a flat image would flatter
/// any decoder), JPEG at quality 90 as a camera driver sends it.
fn camera_like_jpeg(width: u32, height: u32) -> Vec<u8> {
    let mut state = 0x2545_f491_u32;
    let image = RgbaImage::from_fn(width, height, |x, y| {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        let noise = (state % 24) as i32 - 12;
        let (fx, fy) = (x as f32 / width as f32, y as f32 / height as f32);
        let boxy = ((x / 97 + y / 61) % 3) as f32 * 40.0;
        let shade = |base: f32| (base + noise as f32).clamp(0.0, 255.0) as u8;
        Rgba([
            shade(60.0 + 150.0 * fx + boxy),
            shade(40.0 + 120.0 * fy + (fx * 20.0).sin() * 30.0),
            shade(90.0 + boxy * 0.5 + 60.0 * (fx * fy * 9.0).cos()),
            255,
        ])
    });
    encode_jpeg(&image, 90).unwrap()
}

fn frame(bytes: &[u8]) -> EncodedFrame {
    EncodedFrame {
        stamp_secs: 0.0,
        capture_pan_rad: 0.0,
        payload: FramePayload::Compressed(bytes.to_vec()),
    }
}

fn bench_decode(c: &mut Criterion, files: &[(u32, u32, Vec<u8>)]) {
    let mut group = c.benchmark_group("decode");
    for (w, h, bytes) in files {
        let id = format!("{w}x{h}");
        // The same output as Pillow's `Image.open(...).load()`: RGB.
        group.bench_with_input(BenchmarkId::new("rgb", &id), bytes, |b, bytes| {
            b.iter(|| {
                image::load_from_memory_with_format(bytes, image::ImageFormat::Jpeg)
                    .unwrap()
                    .into_rgb8()
            });
        });
        // What the decoder thread does: RGBA, ready for `write_texture`.
        let encoded = frame(bytes);
        group.bench_with_input(BenchmarkId::new("rgba", &id), &encoded, |b, encoded| {
            b.iter(|| encoded.decode().unwrap());
        });
    }
    group.finish();
}

struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: CameraPlaneRenderer,
    target: OffscreenTarget,
}

impl Gpu {
    /// Upload, draw one eye into a 1280x800 target, and wait for the GPU to finish.
    fn upload_and_draw(&mut self, frame: &DecodedFrame, intrinsics: &CameraIntrinsics) {
        let Self {
            device,
            queue,
            renderer,
            target,
        } = self;
        renderer.upload(device, queue, Eye::Left, frame);
        let view = EyeView {
            eye: Eye::Left,
            fov: intrinsics.pinhole.fov(),
            head_yaw_rad: 0.0,
        };
        assert!(
            renderer
                .prepare(queue, &view, intrinsics, &CameraPlaneSettings::default())
                .unwrap()
        );
        target.draw(
            device,
            queue,
            "bench frame",
            wgpu::Color::BLACK,
            false,
            |pass| {
                renderer.paint(pass, Eye::Left);
            },
        );
        device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .unwrap();
    }
}

fn bench_gpu(c: &mut Criterion, files: &[(u32, u32, Vec<u8>)]) {
    let gpu = match HeadlessGpu::from_env() {
        Ok(gpu) => gpu,
        Err(e) => {
            eprintln!("SKIPPED upload/draw benchmarks: {e}");
            return;
        }
    };
    println!("adapter: {}", gpu.adapter_summary());
    let (device, queue) = gpu.request_device("camera plane bench").unwrap();
    let renderer = CameraPlaneRenderer::new(&device, OffscreenTarget::COLOR_FORMAT, None);
    let target = OffscreenTarget::new(&device, "bench eye", 1280, 800);
    let mut gpu = Gpu {
        device,
        queue,
        renderer,
        target,
    };
    let mut group = c.benchmark_group("camera_plane");
    for (w, h, bytes) in files {
        let id = format!("{w}x{h}");
        let intrinsics = CameraIntrinsics::new(
            *w as f32 * 0.6,
            *w as f32 * 0.6,
            *w as f32 / 2.0 - 0.5,
            *h as f32 / 2.0 - 0.5,
            *w,
            *h,
        )
        .unwrap();
        let encoded = frame(bytes);
        let decoded = encoded.decode().unwrap();
        group.bench_function(BenchmarkId::new("upload_draw", &id), |b| {
            b.iter(|| gpu.upload_and_draw(&decoded, &intrinsics));
        });
        group.bench_function(BenchmarkId::new("decode_upload_draw", &id), |b| {
            b.iter(|| gpu.upload_and_draw(&encoded.decode().unwrap(), &intrinsics));
        });
    }
    group.finish();
}

/// Pillow on the same files, in the same run; the script reads our medians from criterion's output.
fn run_reference(files: &[PathBuf], criterion_dir: &Path) {
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".to_owned());
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts/bench_jpeg_reference.py");
    let status = std::process::Command::new(&python)
        .arg(&script)
        .arg("--criterion-dir")
        .arg(criterion_dir)
        .args(files)
        .status();
    match status {
        Ok(s) if s.success() => {}
        Ok(s) => eprintln!(
            "reference benchmark {} failed ({s}); is Pillow installed for {python}?",
            script.display()
        ),
        Err(e) => eprintln!("reference benchmark not run: {python}: {e}"),
    }
}

fn main() {
    let dir = target_dir().join("bench-jpeg");
    std::fs::create_dir_all(&dir).unwrap();
    let files: Vec<(u32, u32, Vec<u8>)> = SIZES
        .iter()
        .map(|&(w, h)| (w, h, camera_like_jpeg(w, h)))
        .collect();
    let paths: Vec<PathBuf> = files
        .iter()
        .map(|(w, h, bytes)| {
            let path = dir.join(format!("{w}x{h}.jpg"));
            std::fs::write(&path, bytes).unwrap();
            path
        })
        .collect();
    let criterion_dir = target_dir().join("criterion");
    let mut c = Criterion::default()
        .output_directory(&criterion_dir)
        .configure_from_args();
    bench_decode(&mut c, &files);
    bench_gpu(&mut c, &files);
    c.final_summary();
    run_reference(&paths, &criterion_dir);
}
