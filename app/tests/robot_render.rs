//! Baxter and the simulator's world, drawn offscreen on Mesa: the neutral pose against its golden
//! image, and the simulated head camera against the pinhole projection of what it sees.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Test helpers fail the test by panicking.

use std::path::PathBuf;

use embody::robot_scene::{RobotScene, Viewpoint, head_camera_optical_in_base};
use embody_render::testing::{TestGpu, Tolerance, assert_snapshot, device, shared_baxter_dir};
use embody_render::{CameraIntrinsics, OffscreenTarget, SceneCamera, SceneRenderer, look_at};
use embody_robot::{
    Baxter, ObjectSupport, PackagePaths, Pose, RobotState, SceneObject, SimBaxter, SimConfig,
};
use nalgebra::{Point3, Vector3};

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

#[test]
fn the_sim_head_camera_sees_the_object_where_projection_puts_it() {
    let Some(gpu) = device("sim_head_camera") else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let sim = SimBaxter::new(baxter.clone(), SimConfig::default());
    // Baxter's head camera looks ahead, 10 degrees down: the default table is below its view (the
    // thesis used a separate camera for the table), so put a box where the head sees it.
    let mut world = sim.scene().clone();
    let object = SceneObject {
        name: "box ahead".into(),
        size: Vector3::new(0.08, 0.08, 0.08),
        pose_in_base: Pose::translation(1.4, -0.2, 0.35),
        support: ObjectSupport::Table,
    };
    world.objects = vec![object.clone()];
    let mut renderer = SceneRenderer::new(&gpu.device, OffscreenTarget::COLOR_FORMAT);
    let robot = RobotScene::new(&gpu.device, &mut renderer, &baxter);
    let scene = robot.scene(&baxter, &sim.state(), Some(&world), Viewpoint::HeadCamera);
    let intrinsics = CameraIntrinsics::baxter_head_camera();
    let pinhole = intrinsics.pinhole;
    let mut camera = SceneCamera::new(&gpu.device, &renderer, "head camera", intrinsics);
    let base_from_optical = head_camera_optical_in_base(&baxter, sim.state().head.pan);
    let image = camera
        .render_rgba(
            &gpu.device,
            &gpu.queue,
            &renderer,
            &base_from_optical,
            &scene,
        )
        .unwrap();

    // Where the pinhole model puts the object's centre.
    let centre = base_from_optical.inverse_transform_point(&Point3::from(
        object.pose_in_base.translation.vector.cast::<f32>(),
    ));
    assert!(centre.z > 0.0, "the object is in front of the camera");
    let expected = (
        pinhole.fx * centre.x / centre.z + pinhole.cx,
        pinhole.fy * centre.y / centre.z + pinhole.cy,
    );
    // Where it is in the image: the centroid of the object's red.
    let (mut sum_x, mut sum_y, mut count) = (0.0, 0.0, 0.0);
    for (x, y, px) in image.enumerate_pixels() {
        let [r, g, b, _] = px.0;
        if r > 100 && r > g.saturating_add(40) && r > b.saturating_add(40) {
            sum_x += x as f32 + 0.5;
            sum_y += y as f32 + 0.5;
            count += 1.0;
        }
    }
    assert!(count > 20.0, "the object covers {count} pixels");
    let seen = (sum_x / count, sum_y / count);
    // The centroid of a box's visible faces is not its centre's projection: its top face shows
    // more than its front (1.2 px here on a 24 px box), so allow an eighth of its apparent size.
    let apparent = object.size.x as f32 * pinhole.fx / centre.z;
    let error = ((seen.0 - expected.0).powi(2) + (seen.1 - expected.1).powi(2)).sqrt();
    eprintln!(
        "object seen at {seen:?}, projected at {expected:?}: {error:.2} px of {apparent:.1} px"
    );
    assert!(
        error < apparent / 8.0,
        "object seen at {seen:?}, projected at {expected:?} ({error:.1} px, apparent size {apparent:.1} px)"
    );
}
