//! Baxter's hand cameras in the simulator, drawn offscreen on Mesa from each hand's camera frame
//! in the URDF: the right hand's image changes as the right arm moves and shows the cube when
//! the hand is above it; the simulator's camera set streams them under Baxter's names, with
//! their calibration.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Test helpers fail the test by panicking.

#[path = "util/pixels.rs"]
mod pixels;

use std::time::{Duration, Instant};

use embody::robot_scene::{RobotScene, Viewpoint, camera_optical_in_base};
use embody::sim_cameras::SimCameras;
use embody::theme;
use embody_render::testing::{TestGpu, device};
use embody_render::{CameraIntrinsics, OffscreenTarget, SceneCamera, SceneRenderer};
use embody_robot::{
    ArmIk, Baxter, BaxterCamera, CameraSource, IkConfig, IkTarget, ImageEncoding, Pose, RobotState,
    SceneConfig, SceneState, Side, SimBaxter, SimConfig, SimLink, StreamedCameras,
    gripper_pointing_down,
};
use image::RgbaImage;
use pixels::blob;

const RIGHT_HAND: BaxterCamera = BaxterCamera::Hand(Side::Right);

/// What the right hand's camera sees of `world` with Baxter at `state`.
fn render_right_hand(
    gpu: &TestGpu,
    baxter: &Baxter,
    world: &SceneState,
    state: &RobotState,
) -> RgbaImage {
    let mut renderer = SceneRenderer::new(&gpu.device, OffscreenTarget::COLOR_FORMAT);
    let robot = RobotScene::new(&gpu.device, &mut renderer, baxter);
    let scene = robot.scene(baxter, state, Some(world), Viewpoint::Outside);
    let intrinsics = CameraIntrinsics::baxter_head_camera();
    let mut camera = SceneCamera::new(&gpu.device, &renderer, "right hand camera", intrinsics);
    let optical = camera_optical_in_base(baxter, state, RIGHT_HAND).unwrap();
    camera
        .render_rgba(&gpu.device, &gpu.queue, &renderer, &optical, &scene)
        .unwrap()
}

/// Baxter at rest but for the right arm, its gripper pointing down `height_m` above `point`.
fn right_hand_above(baxter: &Baxter, point: nalgebra::Point3<f64>, height_m: f64) -> RobotState {
    // A time budget a loaded two-core machine can meet (the default is the teleop loop's).
    let config = IkConfig {
        time_budget: Duration::from_secs(2),
        ..IkConfig::default()
    };
    let mut ik = ArmIk::new(baxter.arm(Side::Right).clone(), config);
    let neutral = Baxter::neutral(Side::Right);
    let target = Pose::from_parts(
        (point.coords + nalgebra::Vector3::new(0.0, 0.0, height_m)).into(),
        gripper_pointing_down(0.0),
    );
    let solution = ik
        .solve(&IkTarget::Pose(target), &neutral, &neutral)
        .unwrap();
    assert!(solution.position_error_m < 0.005, "{solution:?}");
    let mut state = RobotState::at_rest(baxter, 0.0);
    state.right.joints = solution.joints;
    state
}

#[test]
fn the_right_hand_camera_moves_with_the_arm_and_sees_the_cube_from_above() {
    let Some(gpu) = device("sim_right_hand_camera") else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let world = SceneConfig::default().initial_state();
    let cube = world.object("cube").unwrap();
    let at_rest = RobotState::at_rest(&baxter, 0.0);
    let above = right_hand_above(&baxter, cube.centre(), 0.3);
    let rest_image = render_right_hand(&gpu, &baxter, &world, &at_rest);
    let above_image = render_right_hand(&gpu, &baxter, &world, &above);

    // The arm moved: most of the hand camera's image changed.
    let changed = rest_image
        .pixels()
        .zip(above_image.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 16))
        .count() as f64
        / f64::from(rest_image.width() * rest_image.height());
    eprintln!("{:.0} % of the pixels changed", changed * 100.0);
    assert!(changed > 0.25, "{:.0} % changed", changed * 100.0);

    // From 0.3 m above, looking down, the cube lies in the middle of the view (the lens sits
    // 4 cm off the gripper's axis: some 50 px at that distance).
    let seen = blob(&above_image, theme::object(cube.color)).expect("the cube is in the image");
    let (w, h) = (
        f64::from(above_image.width()),
        f64::from(above_image.height()),
    );
    eprintln!("cube: {} pixels about {}", seen.count, seen.centroid);
    assert!(seen.count > 500, "{} pixels", seen.count);
    assert!(
        (seen.centroid.x - w / 2.0).abs() < w / 4.0 && (seen.centroid.y - h / 2.0).abs() < h / 4.0,
        "{}",
        seen.centroid
    );
}

#[test]
fn the_simulator_streams_the_hand_camera_under_baxters_name_with_its_calibration() {
    // A GPU (Mesa's lavapipe here) renders the cameras; without one they cannot run.
    if device("sim_cameras_streamed").is_none() {
        return;
    }
    let baxter = Baxter::embedded().unwrap();
    let link = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
    let _stepping = link.spawn_real_time(Duration::from_millis(10)).unwrap();
    let streamed: StreamedCameras = "head,right_hand".parse().unwrap();
    let cameras = SimCameras::spawn(link, baxter, &streamed, Duration::from_millis(100)).unwrap();
    assert_eq!(
        cameras.camera_names(),
        ["xtion", "head_camera", "right_hand_camera"]
    );
    // However loaded the machine, the first frame comes (waiting is no timing assertion).
    let deadline = Instant::now() + Duration::from_secs(120);
    let frame = loop {
        if let Some(frame) = cameras.latest_frame("right_hand_camera") {
            break frame;
        }
        assert!(Instant::now() < deadline, "no right hand image in 120 s");
        std::thread::sleep(Duration::from_millis(50));
    };
    assert_eq!(frame.frame_id, "right_hand_camera");
    assert!(matches!(&frame.encoding, ImageEncoding::Compressed { format } if format == "jpeg"));
    let info = frame.info.as_ref().expect("camera_info");
    let image = image::load_from_memory(&frame.data).unwrap();
    assert_eq!(
        (image.width(), image.height()),
        (info.width, info.height),
        "{info:?}"
    );
    assert_eq!((info.width, info.height), (640, 400));
}
