//! Camera plane render tests: placement in `fill` and `true-scale`, head-motion compensation,
//! undistortion, stereo layouts. Run once per backend (`WGPU_BACKEND=vulkan` / `gl`).

// Helpers outside `#[test]` fns unwrap too: in a test, a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use embody_render::{
    CameraIntrinsics, CameraPlaneRenderer, CameraPlaneSettings, DecodedFrame, Eye, EyeView, Fov,
    OffscreenTarget, PlaneMode, PlumbBob, StereoLayout,
};
use image::{Rgba, RgbaImage};
use nalgebra::Vector2;

use common::{crossings, srgb_to_linear};

struct Rig {
    renderer: CameraPlaneRenderer,
    gpu: embody_render::testing::TestGpu,
}

impl Rig {
    fn new(test: &str) -> Option<Self> {
        let gpu = common::device(test)?;
        let renderer = CameraPlaneRenderer::new(&gpu.device, OffscreenTarget::COLOR_FORMAT, None);
        Some(Self { renderer, gpu })
    }

    fn upload(&mut self, stream: Eye, image: RgbaImage, capture_pan_rad: f32) {
        let frame = DecodedFrame {
            stamp_secs: 0.0,
            capture_pan_rad,
            image,
        };
        self.renderer
            .upload(&self.gpu.device, &self.gpu.queue, stream, &frame);
    }

    /// One eye rendered over black into a `width` x `height` target.
    fn render(
        &mut self,
        view: &EyeView,
        intrinsics: &CameraIntrinsics,
        settings: &CameraPlaneSettings,
        (width, height): (u32, u32),
    ) -> RgbaImage {
        let target = OffscreenTarget::new(&self.gpu.device, "camera plane test", width, height);
        assert!(
            self.renderer
                .prepare(&self.gpu.queue, view, intrinsics, settings)
                .unwrap()
        );
        target.draw(
            &self.gpu.device,
            &self.gpu.queue,
            "camera plane test",
            wgpu::Color::BLACK,
            false,
            |pass| {
                self.renderer.paint(pass, view.eye);
            },
        );
        target.read_rgba(&self.gpu.device, &self.gpu.queue).unwrap()
    }
}

const GREY: Rgba<u8> = Rgba([128, 128, 128, 255]);
const RED: Rgba<u8> = Rgba([255, 0, 0, 255]);
const BLUE: Rgba<u8> = Rgba([0, 0, 255, 255]);
/// Corner markers are this many image pixels square.
const MARK: u32 = 8;

/// A grey image with a red block in its top-left corner and a blue one in its bottom-right.
fn corner_pattern(width: u32, height: u32) -> RgbaImage {
    RgbaImage::from_fn(width, height, |x, y| {
        if x < MARK && y < MARK {
            RED
        } else if x >= width - MARK && y >= height - MARK {
            BLUE
        } else {
            GREY
        }
    })
}

/// A channel along a row (`Some(y)`) or a column, in linear light (the sampler filters in
/// linear light, so edges sit at the linear midpoint).
fn profile(image: &RgbaImage, row: Option<u32>, column: Option<u32>, channel: usize) -> Vec<f32> {
    match (row, column) {
        (Some(y), _) => (0..image.width())
            .map(|x| srgb_to_linear(image.get_pixel(x, y)[channel]))
            .collect(),
        (_, Some(x)) => (0..image.height())
            .map(|y| srgb_to_linear(image.get_pixel(x, y)[channel]))
            .collect(),
        _ => unreachable!(),
    }
}

/// Edge coordinate at which an eye of `fov` rendered `out` pixels wide sees tangent `t`.
fn out_x(fov: &Fov, t: f32, out: u32) -> f32 {
    let f = fov.tangents();
    (t - f.left) / (f.right - f.left) * out as f32
}

fn out_y(fov: &Fov, t: f32, out: u32) -> f32 {
    let f = fov.tangents();
    (t - f.top) / (f.bottom - f.top) * out as f32
}

/// Edges are found by linear interpolation between pixel centres: a rasterized quad edge or a
/// bilinear-filtered texel edge lands within half a pixel of the true position on llvmpipe and
/// lavapipe; 0.6 px still catches a one-pixel placement error.
const EDGE_TOLERANCE_PX: f32 = 0.6;

fn assert_edges(found: &[f32], expected: &[f32], what: &str) {
    assert_eq!(
        found.len(),
        expected.len(),
        "{what}: found edges {found:?}, expected {expected:?}"
    );
    for (f, e) in found.iter().zip(expected) {
        assert!(
            (f - e).abs() < EDGE_TOLERANCE_PX,
            "{what}: edge at {f}, expected {e} (all {found:?})"
        );
    }
}

fn camera_64x40() -> CameraIntrinsics {
    CameraIntrinsics::new(50.0, 50.0, 31.5, 19.5, 64, 40).unwrap()
}

/// An asymmetric eye, as a headset's left eye is (wider to the left, taller downwards).
fn asymmetric_eye() -> Fov {
    Fov {
        angle_left: -0.95,
        angle_right: 0.7,
        angle_up: 0.75,
        angle_down: -0.85,
    }
}

#[test]
fn fill_stretches_the_image_over_the_whole_view() {
    let Some(mut rig) = Rig::new("fill") else {
        return;
    };
    let (w, h) = (64, 40);
    rig.upload(Eye::Left, corner_pattern(w, h), 0.0);
    let fov = asymmetric_eye();
    let view = EyeView {
        eye: Eye::Left,
        fov,
        head_yaw_rad: 0.0,
    };
    let out = (128, 96);
    let image = rig.render(&view, &camera_64x40(), &CameraPlaneSettings::default(), out);
    // The image's corners are the view's corners.
    assert_eq!(image.get_pixel(0, 0), &RED);
    assert_eq!(image.get_pixel(127, 95), &BLUE);
    // The marker's inner edges scale with the view: 8 of 64 columns, 8 of 40 rows.
    let red_edge = |p: Vec<f32>| crossings(&p, (1.0 + srgb_to_linear(128)) / 2.0);
    let sx = out.0 as f32 / w as f32;
    let sy = out.1 as f32 / h as f32;
    assert_edges(
        &red_edge(profile(&image, Some(4), None, 0)),
        &[MARK as f32 * sx],
        "fill row",
    );
    assert_edges(
        &red_edge(profile(&image, None, Some(4), 0)),
        &[MARK as f32 * sy],
        "fill column",
    );
}

/// True-scale edges of the pattern in an eye of `fov`, with the plane turned by `pan_rad`:
/// each image column at tangent `t` appears at angle `atan(t) - pan`.
fn check_true_scale(rig: &mut Rig, fov: Fov, pan_rad: f32, out: (u32, u32)) {
    let cam = camera_64x40();
    let view = EyeView {
        eye: Eye::Left,
        fov,
        head_yaw_rad: 0.0,
    };
    let settings = CameraPlaneSettings {
        mode: PlaneMode::TrueScale,
        ..Default::default()
    };
    let image = rig.render(&view, &cam, &settings, out);
    let p = &cam.pinhole;
    // Image edge coordinate (pixel i spans [i, i+1]) to normalized camera coordinates.
    let nx = |e: f32| (e - 0.5 - p.cx) / p.fx;
    let ny = |e: f32| (e - 0.5 - p.cy) / p.fy;
    // The plane turned left by `pan`: (x, y, 1) -> (x cos - sin, y, x sin + cos).
    let (s, c) = pan_rad.sin_cos();
    let ex = |e: f32| out_x(&fov, (nx(e) * c - s) / (nx(e) * s + c), out.0);
    let ey = |col: f32, row: f32| out_y(&fov, ny(row) / (nx(col) * s + c), out.1);
    // Along a row through the red marker: black -> red (outer edge), red -> grey (inner edge).
    let row = ey(MARK as f32 / 2.0, MARK as f32 / 2.0) as u32;
    let red = profile(&image, Some(row), None, 0);
    let outer = crossings(&red, 0.5);
    let inner = crossings(&red, (1.0 + srgb_to_linear(128)) / 2.0);
    assert_edges(&outer[..1], &[ex(0.0)], "true-scale left edge");
    // The first crossing of the inner level is on the rise at the outer edge.
    assert_edges(&inner[1..], &[ex(MARK as f32)], "true-scale marker edge");
    // The far side: the blue marker's outer edge is the image's right edge.
    let far = (64.0 - MARK as f32 / 2.0, 40.0 - MARK as f32 / 2.0);
    let row = ey(far.0, far.1) as u32;
    let blue = crossings(&profile(&image, Some(row), None, 2), 0.5);
    assert_edges(&blue[1..], &[ex(64.0)], "true-scale right edge");
}

#[test]
fn true_scale_shows_the_camera_at_its_own_angular_size() {
    let Some(mut rig) = Rig::new("true_scale") else {
        return;
    };
    rig.upload(Eye::Left, corner_pattern(64, 40), 0.0);
    check_true_scale(&mut rig, Fov::symmetric(1.9, 1.6), 0.0, (160, 120));
    check_true_scale(&mut rig, asymmetric_eye(), 0.0, (150, 130));
}

#[test]
fn true_scale_image_is_placed_at_the_capture_pan() {
    let Some(mut rig) = Rig::new("head_motion") else {
        return;
    };
    // Captured with the head 0.15 rad to the left of where the operator looks now.
    rig.upload(Eye::Left, corner_pattern(64, 40), 0.15);
    check_true_scale(&mut rig, Fov::symmetric(1.9, 1.6), 0.15, (160, 120));
    // Without compensation the plane follows the head.
    let cam = camera_64x40();
    let view = EyeView {
        eye: Eye::Left,
        fov: Fov::symmetric(1.9, 1.6),
        head_yaw_rad: 0.0,
    };
    let locked = CameraPlaneSettings {
        mode: PlaneMode::TrueScale,
        head_motion_compensation: false,
        ..Default::default()
    };
    let image = rig.render(&view, &cam, &locked, (160, 120));
    let outer = crossings(&profile(&image, Some(40), None, 0), 0.5);
    let expected = out_x(
        &Fov::symmetric(1.9, 1.6),
        (-0.5 - cam.pinhole.cx) / cam.pinhole.fx,
        160,
    );
    assert_edges(&outer[..1], &[expected], "head-locked left edge");
}

/// Camera of the undistortion test: 160x100, a typical wide webcam lens (barrel).
fn distorted_camera() -> CameraIntrinsics {
    CameraIntrinsics::new(100.0, 100.0, 79.5, 49.5, 160, 100)
        .unwrap()
        .with_distortion(PlumbBob::from_ros([-0.25, 0.05, 0.002, -0.001, 0.0]))
        .unwrap()
}

const VERTICAL_LINES: [f32; 5] = [-0.6, -0.3, 0.0, 0.3, 0.6];
const HORIZONTAL_LINES: [f32; 3] = [-0.3, 0.0, 0.3];
const LINE_HALF_WIDTH: f32 = 0.02;

/// What a camera with `lens` sees of a grid of straight dark lines on white: for each image
/// pixel (4x4 supersampled), the ideal point it shows is found by undistorting.
fn distorted_grid(cam: &CameraIntrinsics) -> RgbaImage {
    let p = &cam.pinhole;
    RgbaImage::from_fn(p.width, p.height, |u, v| {
        let mut dark = 0;
        for sy in 0..4 {
            for sx in 0..4 {
                let pixel = (
                    u as f32 - 0.375 + sx as f32 * 0.25,
                    v as f32 - 0.375 + sy as f32 * 0.25,
                );
                let distorted = Vector2::new((pixel.0 - p.cx) / p.fx, (pixel.1 - p.cy) / p.fy);
                let ideal = cam.distortion.undistort(distorted);
                let on_line = VERTICAL_LINES
                    .iter()
                    .any(|x| (ideal.x - x).abs() < LINE_HALF_WIDTH)
                    || HORIZONTAL_LINES
                        .iter()
                        .any(|y| (ideal.y - y).abs() < LINE_HALF_WIDTH);
                dark += u32::from(on_line);
            }
        }
        let value = (255 - dark * 255 / 16) as u8;
        Rgba([value, value, value, 255])
    })
}

/// For each vertical line, its column (darkness centroid) in every row away from the horizontal
/// lines; returns (worst deviation from the best straight line, worst distance from where the
/// pinhole puts it), pixels.
fn line_straightness(image: &RgbaImage, cam: &CameraIntrinsics) -> (f32, f32) {
    let p = &cam.pinhole;
    let mut worst_residual = 0.0_f32;
    let mut worst_offset = 0.0_f32;
    for x in VERTICAL_LINES {
        let expected = p.fx * x + p.cx;
        let mut samples = Vec::new();
        for v in 8..p.height - 8 {
            let ny = (v as f32 - p.cy) / p.fy;
            if HORIZONTAL_LINES.iter().any(|y| (ny - y).abs() < 0.06) {
                continue;
            }
            let (lo, hi) = (
                (expected - 8.0).max(0.0) as u32,
                ((expected + 8.0) as u32).min(p.width - 1),
            );
            let (mut sum, mut weight) = (0.0, 0.0);
            for u in lo..=hi {
                let d = 1.0 - srgb_to_linear(image.get_pixel(u, v)[0]);
                sum += d * u as f32;
                weight += d;
            }
            assert!(weight > 0.5, "line at x = {x} missing in row {v}");
            samples.push((v as f32, sum / weight));
        }
        // Least-squares line u = a + b v.
        let n = samples.len() as f32;
        let (sv, su) = samples
            .iter()
            .fold((0.0, 0.0), |(a, b), (v, u)| (a + v, b + u));
        let (mv, mu) = (sv / n, su / n);
        let b = samples
            .iter()
            .map(|(v, u)| (v - mv) * (u - mu))
            .sum::<f32>()
            / samples.iter().map(|(v, _)| (v - mv).powi(2)).sum::<f32>();
        for (v, u) in &samples {
            worst_residual = worst_residual.max((u - (mu + b * (v - mv))).abs());
            worst_offset = worst_offset.max((u - expected).abs());
        }
    }
    (worst_residual, worst_offset)
}

#[test]
fn undistortion_straightens_lines() {
    let Some(mut rig) = Rig::new("undistortion") else {
        return;
    };
    let cam = distorted_camera();
    let input = distorted_grid(&cam);
    // The input really is bent: its lines are curves.
    let (bent, _) = line_straightness(&input, &cam);
    rig.upload(Eye::Left, input, 0.0);
    // An eye with exactly the camera's view, one output pixel per ideal camera pixel.
    let view = EyeView {
        eye: Eye::Left,
        fov: cam.pinhole.fov(),
        head_yaw_rad: 0.0,
    };
    let settings = CameraPlaneSettings {
        mode: PlaneMode::TrueScale,
        ..Default::default()
    };
    let image = rig.render(&view, &cam, &settings, (160, 100));
    let (residual, offset) = line_straightness(&image, &cam);
    // Without the lens model the same render leaves the curves in.
    let pinhole_only = CameraIntrinsics {
        distortion: PlumbBob::default(),
        ..cam
    };
    let (uncorrected, _) = line_straightness(
        &rig.render(&view, &pinhole_only, &settings, (160, 100)),
        &cam,
    );
    // The measurement's own floor: a grid drawn without distortion, through the same renderer.
    rig.upload(Eye::Left, distorted_grid(&pinhole_only), 0.0);
    let (floor, _) = line_straightness(
        &rig.render(&view, &pinhole_only, &settings, (160, 100)),
        &cam,
    );
    eprintln!(
        "line residual: input {bent:.2} px, undistorted {residual:.3} px (offset {offset:.3} px), \
         not undistorted {uncorrected:.2} px, undistorted grid {floor:.3} px"
    );
    assert!(
        bent > 2.0 && uncorrected > 2.0,
        "the test grid is not distorted enough: {bent}, {uncorrected}"
    );
    assert!(
        floor < 0.05,
        "the straightness measurement itself is off by {floor} px"
    );
    // Sampling the distorted image bilinearly at non-integer positions moves a 4 px line's
    // centroid by a fraction of a pixel depending on its sub-pixel phase (0.22 px measured on
    // llvmpipe and lavapipe); 0.3 px is still more than ten times below the 4.9 px bend removed.
    assert!(
        residual < 0.3,
        "undistorted lines still bend by {residual} px"
    );
    assert!(
        offset < 0.35,
        "undistorted lines sit {offset} px from the pinhole's columns"
    );
}

#[test]
fn a_nan_field_of_view_is_an_error_and_draws_nothing() {
    let Some(mut rig) = Rig::new("nan_fov") else {
        return;
    };
    rig.upload(Eye::Left, corner_pattern(64, 40), 0.0);
    let view = EyeView {
        eye: Eye::Left,
        fov: Fov::symmetric(f32::NAN, 1.0),
        head_yaw_rad: 0.0,
    };
    let result = rig.renderer.prepare(
        &rig.gpu.queue,
        &view,
        &camera_64x40(),
        &CameraPlaneSettings::default(),
    );
    assert!(
        matches!(result, Err(embody_render::RenderError::InvalidFov { .. })),
        "{result:?}"
    );
}

fn solid(width: u32, height: u32, color: Rgba<u8>) -> RgbaImage {
    RgbaImage::from_pixel(width, height, color)
}

#[test]
fn stereo_layouts_give_each_eye_its_view() {
    let Some(mut rig) = Rig::new("stereo") else {
        return;
    };
    let cam = CameraIntrinsics::new(20.0, 20.0, 15.5, 9.5, 32, 20).unwrap();
    let centre = |image: &RgbaImage| *image.get_pixel(image.width() / 2, image.height() / 2);
    let eye = |eye| EyeView {
        eye,
        fov: Fov::symmetric(1.2, 1.0),
        head_yaw_rad: 0.0,
    };
    let settings = |layout| CameraPlaneSettings {
        layout,
        ..Default::default()
    };

    // Mono: both eyes see the one stream.
    rig.upload(Eye::Left, solid(32, 20, RED), 0.0);
    for e in [Eye::Left, Eye::Right] {
        assert_eq!(
            centre(&rig.render(&eye(e), &cam, &settings(StereoLayout::Mono), (40, 30))),
            RED
        );
    }
    // Side by side: left half red, right half blue; no bleeding across the seam at the edges.
    let sbs = RgbaImage::from_fn(64, 20, |x, _| if x < 32 { RED } else { BLUE });
    rig.upload(Eye::Left, sbs, 0.0);
    let left = rig.render(
        &eye(Eye::Left),
        &cam,
        &settings(StereoLayout::SideBySide),
        (40, 30),
    );
    let right = rig.render(
        &eye(Eye::Right),
        &cam,
        &settings(StereoLayout::SideBySide),
        (40, 30),
    );
    assert!(left.pixels().all(|p| *p == RED), "left eye saw blue");
    assert!(right.pixels().all(|p| *p == BLUE), "right eye saw red");
    // Two streams.
    rig.upload(Eye::Left, solid(32, 20, GREY), 0.0);
    rig.upload(Eye::Right, solid(32, 20, BLUE), 0.0);
    assert_eq!(
        centre(&rig.render(
            &eye(Eye::Left),
            &cam,
            &settings(StereoLayout::TwoStreams),
            (40, 30)
        )),
        GREY
    );
    assert_eq!(
        centre(&rig.render(
            &eye(Eye::Right),
            &cam,
            &settings(StereoLayout::TwoStreams),
            (40, 30)
        )),
        BLUE
    );
}
