//! Baxter and the simulator's world, drawn offscreen on Mesa: the neutral pose against its golden
//! image; the simulated Xtion and head camera against the pinhole projection of what they see;
//! the head camera's view of the room; the detections against what the Xtion shows.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Test helpers fail the test by panicking.

use std::path::PathBuf;

#[path = "util/pixels.rs"]
mod pixels;

use pixels::blob;

use embody::camera_feed::intrinsics_of;
use embody::robot_scene::{RobotScene, Viewpoint, camera_optical_in_base, xtion_optical_in_base};
use embody::theme;
use embody_render::testing::{TestGpu, Tolerance, assert_snapshot, device, shared_baxter_dir};
use embody_render::{CameraIntrinsics, OffscreenTarget, SceneCamera, SceneRenderer, look_at};
use embody_robot::{
    Baxter, BaxterCamera, HeadMountedCamera, ObjectColor, ObjectConfig, ObjectDetector,
    ObjectSupport, PackagePaths, Pose, RobotState, SceneConfig, SceneObject, SceneState, SimBaxter,
    SimConfig, SimLink,
};
use image::RgbaImage;
use nalgebra::{Point2, Point3, Vector3};

/// The head camera's optical frame in the base frame, Baxter at rest with the head at `pan`.
fn head_camera_optical_in_base(baxter: &Baxter, pan: f64) -> nalgebra::Isometry3<f32> {
    let mut state = RobotState::at_rest(baxter, 0.0);
    state.head.pan = pan;
    camera_optical_in_base(baxter, &state, BaxterCamera::Head).unwrap()
}

fn snapshots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

#[test]
fn the_head_camera_looks_forward_and_slightly_down() {
    let baxter = Baxter::embedded().unwrap();
    let optical = head_camera_optical_in_base(&baxter, 0.0);
    let r = optical.rotation;
    let forward = r * Vector3::z();
    let right = r * Vector3::x();
    let down = r * Vector3::y();
    assert!(forward.x > 0.9 && forward.z < 0.0, "forward {forward}");
    assert!(right.y < -0.99, "right is -y in the base: {right}");
    assert!(down.z < -0.9, "down {down}");
    // Panning left (positive) turns the view to +y.
    let panned = head_camera_optical_in_base(&baxter, 0.5).rotation * Vector3::z();
    assert!(panned.y > 0.4, "{panned}");
}

/// Renders Baxter at rest with the sim's world from a fixed three-quarter view, 160x120.
fn render_neutral(gpu: &TestGpu, baxter: &Baxter) -> image::RgbaImage {
    let sim = SimBaxter::new(baxter.clone(), SimConfig::default());
    let mut renderer = SceneRenderer::new(&gpu.device, OffscreenTarget::COLOR_FORMAT);
    let robot = RobotScene::new(&gpu.device, &mut renderer, baxter);
    let scene = robot.scene(
        baxter,
        &RobotState::at_rest(baxter, 0.0),
        Some(sim.scene()),
        Viewpoint::Outside,
    );
    let intrinsics = CameraIntrinsics::new(150.0, 150.0, 79.5, 59.5, 160, 120).unwrap();
    let mut camera = SceneCamera::new(&gpu.device, &renderer, "overview", intrinsics);
    let eye = look_at(
        Point3::new(2.6, 1.6, 1.4),
        Point3::new(0.4, 0.0, 0.1),
        Vector3::z(),
    )
    .unwrap();
    camera
        .render_rgba(&gpu.device, &gpu.queue, &renderer, &eye, &scene)
        .unwrap()
}

/// Lavapipe and llvmpipe rasterise alike but for a few edge pixels (measured in the render crate's
/// goldens: 19 of 19,200 on lines, 0 on meshes): at most 0.5 % of the pixels may differ by more
/// than 8 levels.
const GOLDEN: Tolerance = Tolerance {
    channel: 8,
    max_differing_pixels: 160 * 120 / 200,
};

#[test]
fn neutral_baxter_matches_its_golden_image() {
    let Some(gpu) = device("neutral_baxter") else {
        return;
    };
    let image = render_neutral(&gpu, &Baxter::embedded().unwrap());
    assert_snapshot(&snapshots(), "baxter_neutral", &image, GOLDEN);
}

#[test]
fn neutral_baxter_with_the_upstream_meshes_matches_its_golden_image() {
    let Some(upstream) = shared_baxter_dir("neutral_baxter_meshes") else {
        return;
    };
    let Some(gpu) = device("neutral_baxter_meshes") else {
        return;
    };
    // `package://baxter_description/...` resolves under the folder that holds the package.
    let packages = PackagePaths::from_roots([upstream.clone()]);
    let baxter = Baxter::from_urdf_file(&upstream.join("baxter.urdf"), &packages).unwrap();
    let image = render_neutral(&gpu, &baxter);
    assert_snapshot(&snapshots(), "baxter_neutral_meshes", &image, GOLDEN);
}

/// The eight corners of a box.
fn corners(centre: Point3<f64>, size: Vector3<f64>) -> impl Iterator<Item = Point3<f64>> {
    (0..8).map(move |i| {
        let sign = |bit: usize| if i & bit == 0 { -0.5 } else { 0.5 };
        centre + Vector3::new(sign(1) * size.x, sign(2) * size.y, sign(4) * size.z)
    })
}

/// Renders `world` with Baxter at rest, head at `pan`, through the Xtion.
fn render_xtion(gpu: &TestGpu, baxter: &Baxter, world: &SceneState, pan: f64) -> RgbaImage {
    let xtion = HeadMountedCamera::xtion();
    let mut renderer = SceneRenderer::new(&gpu.device, OffscreenTarget::COLOR_FORMAT);
    let robot = RobotScene::new(&gpu.device, &mut renderer, baxter);
    let mut state = RobotState::at_rest(baxter, 0.0);
    state.head.pan = pan;
    let scene = robot.scene(baxter, &state, Some(world), Viewpoint::Outside);
    let intrinsics = intrinsics_of(&xtion.info).unwrap();
    let mut camera = SceneCamera::new(&gpu.device, &renderer, "xtion", intrinsics);
    let optical = xtion_optical_in_base(&xtion, baxter, pan);
    camera
        .render_rgba(&gpu.device, &gpu.queue, &renderer, &optical, &scene)
        .unwrap()
}

/// A box's silhouette is the hull of its corners' projections, so the pixels of its colour fill
/// the corners' bounding box: each edge within `tolerance_px` of the projection's.
fn assert_blob_matches_projection(
    image: &RgbaImage,
    scene: &str,
    seen_box: &WorldBox,
    tolerance_px: f64,
) {
    let WorldBox {
        name,
        color,
        centre,
        size,
    } = seen_box;
    let (centre, size) = (*centre, *size);
    let name = format!("{scene}: {name}");
    let baxter = Baxter::embedded().unwrap();
    let xtion = HeadMountedCamera::xtion();
    let optical = xtion.optical_in_base(&baxter, 0.0);
    let projected: Vec<Point2<f64>> = corners(centre, size)
        .map(|c| xtion.project(&optical, &c).unwrap())
        .collect();
    let centre_px = xtion.project(&optical, &centre).unwrap();
    assert!(
        xtion.is_in_image(&centre_px),
        "{name}'s centre at {centre_px}"
    );
    let lo = projected
        .iter()
        .fold(Point2::new(f64::MAX, f64::MAX), |a, p| a.inf(p));
    let hi = projected
        .iter()
        .fold(Point2::new(f64::MIN, f64::MIN), |a, p| a.sup(p));
    let seen = blob(image, *color).unwrap_or_else(|| panic!("{name} is not in the image"));
    eprintln!(
        "{name}: centre projects to {centre_px}; corners span {lo}..{hi}; {} pixels span {}..{}, centroid {}",
        seen.count, seen.min, seen.max, seen.centroid
    );
    let error = (seen.min - lo).abs().sup(&(seen.max - hi).abs()).max();
    assert!(
        error <= tolerance_px,
        "{name}: pixels span {}..{}, projection {lo}..{hi} ({error:.2} px off)",
        seen.min,
        seen.max
    );
    assert!(
        (seen.min.x..=seen.max.x).contains(&centre_px.x)
            && (seen.min.y..=seen.max.y).contains(&centre_px.y),
        "{name}'s centre projects outside its pixels"
    );
}

/// A box in the world as the test looks for it.
struct WorldBox {
    name: String,
    color: [f32; 4],
    centre: Point3<f64>,
    size: Vector3<f64>,
}

/// Each object and the box of `world`.
fn boxes_of(world: &SceneState) -> Vec<WorldBox> {
    let c = &world.container;
    let container = WorldBox {
        name: "the box".to_owned(),
        color: theme::CONTAINER,
        centre: c.bottom_center_in_base + Vector3::new(0.0, 0.0, c.outer_size.z / 2.0),
        size: c.outer_size,
    };
    world
        .objects
        .iter()
        .map(|o| WorldBox {
            name: o.name.clone(),
            color: theme::object(o.color),
            centre: o.centre(),
            size: o.size,
        })
        .chain([container])
        .collect()
}

/// The Xtion's golden image: 640x480, so a tolerance of 0.5 % of its pixels, as the others.
const XTION_GOLDEN: Tolerance = Tolerance {
    channel: 8,
    max_differing_pixels: 640 * 480 / 200,
};

#[test]
fn the_xtion_sees_each_object_and_the_box_where_projection_puts_them() {
    let Some(gpu) = device("sim_xtion") else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let sample =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/scenes/clear-table.toml");
    for (name, config) in [
        ("default", SceneConfig::default()),
        (
            "clear-table.toml",
            SceneConfig::from_toml_file(&sample).unwrap(),
        ),
    ] {
        let world = config.initial_state();
        let image = render_xtion(&gpu, &baxter, &world, 0.0);
        if name == "default" {
            assert_snapshot(&snapshots(), "sim_xtion", &image, XTION_GOLDEN);
        }
        // Rasterisation covers a pixel whose centre is inside: edges fall within a pixel of
        // the projection's, and the brief's bound is 2.
        for seen_box in boxes_of(&world) {
            assert_blob_matches_projection(&image, name, &seen_box, 2.0);
        }
    }
}

#[test]
fn an_object_out_of_the_xtions_view_is_neither_shown_nor_detected() {
    let Some(gpu) = device("sim_xtion_out_of_view") else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let mut scene = SceneConfig::default();
    scene.objects.push(ObjectConfig {
        name: "far left".to_owned(),
        size: Vector3::new(0.05, 0.05, 0.05),
        position_xy: [0.6, 0.65],
        color: ObjectColor::Purple,
        material: embody_robot::Material::WOOD,
    });
    let config = SimConfig {
        scene,
        ..SimConfig::default()
    };
    let link = SimLink::new(SimBaxter::new(baxter.clone(), config));
    let world = link.with_sim(|sim| sim.scene().clone());
    let image = render_xtion(&gpu, &baxter, &world, 0.0);
    assert!(
        blob(&image, theme::object(ObjectColor::Green)).is_some(),
        "the cube is seen"
    );
    assert!(
        blob(&image, theme::object(ObjectColor::Purple)).is_none(),
        "the object on the far left is not"
    );
    let ids: Vec<u32> = link.detected_objects().iter().map(|d| d.id).collect();
    assert_eq!(ids, vec![1], "only the cube is detected");
}

/// The head camera's image at head pan `pan`, Baxter at rest in the default world.
fn render_head_camera(gpu: &TestGpu, baxter: &Baxter, world: &SceneState, pan: f64) -> RgbaImage {
    let mut renderer = SceneRenderer::new(&gpu.device, OffscreenTarget::COLOR_FORMAT);
    let robot = RobotScene::new(&gpu.device, &mut renderer, baxter);
    let mut state = RobotState::at_rest(baxter, 0.0);
    state.head.pan = pan;
    let scene = robot.scene(baxter, &state, Some(world), Viewpoint::HeadCamera);
    let intrinsics = CameraIntrinsics::baxter_head_camera();
    let mut camera = SceneCamera::new(&gpu.device, &renderer, "head camera", intrinsics);
    let optical = head_camera_optical_in_base(baxter, pan);
    camera
        .render_rgba(&gpu.device, &gpu.queue, &renderer, &optical, &scene)
        .unwrap()
}

/// Grey levels (Rec. 601 luma of the sRGB values), 0-255.
fn grey_levels(image: &RgbaImage) -> Vec<f64> {
    image
        .pixels()
        .map(|p| {
            let [r, g, b, _] = p.0.map(f64::from);
            0.299 * r + 0.587 * g + 0.114 * b
        })
        .collect()
}

fn standard_deviation(values: &[f64]) -> f64 {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

#[test]
fn the_head_camera_sees_the_room_and_its_view_moves_when_the_head_pans() {
    let Some(gpu) = device("sim_head_camera_room") else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let world = SceneConfig::default().initial_state();
    let ahead = grey_levels(&render_head_camera(&gpu, &baxter, &world, 0.0));
    let panned = grey_levels(&render_head_camera(&gpu, &baxter, &world, 0.4));
    let spread = standard_deviation(&ahead);
    let changed = ahead
        .iter()
        .zip(&panned)
        .filter(|(a, b)| (*a - *b).abs() > 16.0)
        .count() as f64
        / ahead.len() as f64;
    eprintln!(
        "head camera: grey-level standard deviation {spread:.1} ahead, {:.1} panned; {:.0} % of pixels change by more than 16 levels",
        standard_deviation(&panned),
        changed * 100.0
    );
    assert!(spread > 8.0, "grey-level standard deviation {spread:.1}");
    assert!(standard_deviation(&panned) > 8.0);
    // A pan of 0.4 rad turns the view by half its width: most of the image changes.
    assert!(
        changed > 0.25,
        "{:.0} % of the pixels changed",
        changed * 100.0
    );
}

#[test]
fn the_sim_head_camera_sees_the_object_where_projection_puts_it() {
    let Some(gpu) = device("sim_head_camera") else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let sim = SimBaxter::new(baxter.clone(), SimConfig::default());
    // Baxter's head camera looks ahead, 10 degrees down: the table is below its view (the
    // thesis used the Xtion for the table), so put a box where the head sees it.
    let mut world = sim.scene().clone();
    let object = SceneObject {
        name: "box ahead".into(),
        size: Vector3::new(0.08, 0.08, 0.08),
        pose_in_base: Pose::translation(1.4, -0.2, 0.35),
        support: ObjectSupport::Table,
        color: ObjectColor::Orange,
    };
    world.objects = vec![object.clone()];
    let image = render_head_camera(&gpu, &baxter, &world, 0.0);
    let pinhole = CameraIntrinsics::baxter_head_camera().pinhole;
    let base_from_optical = head_camera_optical_in_base(&baxter, 0.0);

    // Where the pinhole model puts the object's centre.
    let centre = base_from_optical.inverse_transform_point(&Point3::from(
        object.pose_in_base.translation.vector.cast::<f32>(),
    ));
    assert!(centre.z > 0.0, "the object is in front of the camera");
    let expected = Point2::new(
        f64::from(pinhole.fx * centre.x / centre.z + pinhole.cx),
        f64::from(pinhole.fy * centre.y / centre.z + pinhole.cy),
    );
    let seen = blob(&image, theme::object(object.color)).expect("the object is in the image");
    assert!(seen.count > 20, "the object covers {} pixels", seen.count);
    // The centroid of a box's visible faces is not its centre's projection: its top face shows
    // more than its front, so allow an eighth of its apparent size.
    let apparent = object.size.x * f64::from(pinhole.fx / centre.z);
    let error = (seen.centroid - expected).norm();
    eprintln!(
        "object seen at {}, projected at {expected}: {error:.2} px of {apparent:.1} px",
        seen.centroid
    );
    assert!(
        error < apparent / 8.0,
        "object seen at {}, projected at {expected} ({error:.1} px, apparent size {apparent:.1} px)",
        seen.centroid
    );
}
