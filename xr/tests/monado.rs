//! Against a real OpenXR runtime: Monado in process, simulated headset and controllers, the
//! null compositor on lavapipe (see `embody_xr::testing`).

use std::sync::Arc;
use std::time::{Duration, Instant};

use embody_render::{CameraIntrinsics, CameraPlaneSettings, DecodedFrame, PlaneMode, StereoLayout};
use embody_robot::{
    Baxter, MappingMode, RobotState, Side, TeleopConfig, TeleopMapping, base_from_stage,
};
use embody_xr::testing::monado;
use embody_xr::{
    CameraFeed, FrameInputs, FrameReport, HeadsetConfig, HudStatus, SessionConfig, SessionEnd,
    SessionState, Step, XrHeadset, XrSession,
};
use image::{Rgba, RgbaImage};

/// Long enough for session creation and a few 50 ms frames on a loaded 2-core machine.
const PATIENCE: Duration = Duration::from_secs(30);

fn session() -> XrSession {
    XrSession::new(&SessionConfig::default()).unwrap_or_else(|e| panic!("session: {e}"))
}

/// Steps until `done` says a frame is what was waited for; panics past [`PATIENCE`].
fn step_until(
    session: &mut XrSession,
    inputs: &FrameInputs,
    mut done: impl FnMut(&XrSession, &FrameReport) -> bool,
) -> FrameReport {
    let started = Instant::now();
    while started.elapsed() < PATIENCE {
        match session.step(inputs).unwrap_or_else(|e| panic!("step: {e}")) {
            Step::NotRunning => std::thread::sleep(Duration::from_millis(5)),
            Step::Frame(report) => {
                if done(session, &report) {
                    return *report;
                }
            }
            Step::Ended(end) => panic!("session ended early: {end:?}"),
        }
    }
    panic!(
        "not done in {PATIENCE:?}: state {:?}, furthest {:?}, {} frames",
        session.state(),
        session.furthest_state(),
        session.frames()
    );
}

#[test]
fn a_vulkan_session_reaches_focused_and_maps_both_controllers_onto_baxter() {
    let Some(_monado) = monado("focused_controllers") else {
        return;
    };
    let mut session = session();
    assert!(
        session.base_is_stage(),
        "Monado's simulated HMD has a STAGE space"
    );
    let mut unfocused_frames = 0;
    let report = step_until(&mut session, &FrameInputs::default(), |s, r| {
        if s.state() != SessionState::Focused {
            unfocused_frames += 1;
            assert!(r.operator.is_none(), "input read while {:?}", s.state());
        }
        s.state() == SessionState::Focused && r.controllers_located && r.operator.is_some()
    });
    // The first frame runs before the runtime says SYNCHRONIZED (it does so at its end).
    assert!(unfocused_frames >= 1);
    let frame = report.operator.unwrap();
    let (left, right) = (frame.left.unwrap(), frame.right.unwrap());
    // The simulated controllers are held apart, left hand to the left (stage -x).
    assert!(
        left.pose.translation.x < right.pose.translation.x,
        "left {:?} right {:?}",
        left.pose.translation,
        right.pose.translation
    );
    assert!(frame.t > 0.0 && frame.t.is_finite());

    // Through the stage-to-Baxter mapping: absolute mode, both grips squeezed (the simulated
    // controllers press nothing, so the buttons are set here).
    let baxter = Baxter::embedded().unwrap();
    let config = TeleopConfig {
        mode: MappingMode::Absolute,
        ..TeleopConfig::for_baxter(&baxter)
    };
    let mut mapping = TeleopMapping::new(&baxter, config);
    let mut pressed = frame;
    for hand in [pressed.left.as_mut(), pressed.right.as_mut()]
        .into_iter()
        .flatten()
    {
        hand.grip = 1.0;
    }
    let targets = mapping.map(&pressed, &RobotState::at_rest(&baxter, 0.0));
    for side in Side::BOTH {
        let hand = pressed.hand(side).unwrap();
        let target = targets.arms[side as usize].endpoint_in_base.unwrap();
        let relative = hand.pose.translation.vector - pressed.head.translation.vector;
        let expected =
            config.head_in_base[side as usize] + base_from_stage() * relative * config.scale;
        assert!(
            (target.translation.vector - expected).norm() < 1e-9,
            "{side:?}: {} vs {expected}",
            target.translation.vector
        );
    }
    let [l, r] = targets
        .arms
        .map(|a| a.endpoint_in_base.unwrap().translation.vector);
    assert!(
        l.y > r.y,
        "the left hand drives the arm on Baxter's left (+y)"
    );
}

/// A 64x48 image in four colours: red, green (top); blue, white (bottom).
fn quadrants() -> RgbaImage {
    RgbaImage::from_fn(64, 48, |x, y| match (x < 32, y < 24) {
        (true, true) => Rgba([255, 0, 0, 255]),
        (false, true) => Rgba([0, 255, 0, 255]),
        (true, false) => Rgba([0, 0, 255, 255]),
        (false, false) => Rgba([255, 255, 255, 255]),
    })
}

#[test]
fn vulkan_frames_end_with_a_projection_layer_whose_images_hold_the_camera_plane() {
    let Some(_monado) = monado("camera_plane_in_swapchain") else {
        return;
    };
    let mut session = XrSession::new(&SessionConfig {
        hud_visible: false,
        ..SessionConfig::default()
    })
    .unwrap_or_else(|e| panic!("session: {e}"));
    let feed = CameraFeed {
        frames: [
            Some(Arc::new(DecodedFrame {
                stamp_secs: 1.0,
                capture_pan_rad: 0.0,
                image: quadrants(),
            })),
            None,
        ],
        intrinsics: CameraIntrinsics::new(60.0, 60.0, 31.5, 23.5, 64, 48).unwrap(),
        plane: CameraPlaneSettings {
            mode: PlaneMode::Fill,
            // The simulated head turns; without compensation the plane fills each eye exactly.
            head_motion_compensation: false,
            ..CameraPlaneSettings::default()
        },
    };
    let inputs = FrameInputs {
        camera: Some(feed),
        capture: true,
        ..FrameInputs::default()
    };
    let report = step_until(&mut session, &inputs, |_, r| {
        r.rendered && r.captured.is_some()
    });
    assert!(session.frames() >= 1);
    for (eye, image) in report.captured.unwrap().iter().enumerate() {
        let (w, h) = image.dimensions();
        let at = |fx: f32, fy: f32| {
            image
                .get_pixel((fx * w as f32) as u32, (fy * h as f32) as u32)
                .0
        };
        for ((fx, fy), want) in [
            ((0.25, 0.25), [255, 0, 0, 255]),
            ((0.75, 0.25), [0, 255, 0, 255]),
            ((0.25, 0.75), [0, 0, 255, 255]),
            ((0.75, 0.75), [255, 255, 255, 255]),
        ] {
            let got = at(fx, fy);
            // The bytes pass through sRGB textures both ways unchanged, up to rounding.
            let close = got.iter().zip(want).all(|(a, b)| a.abs_diff(b) <= 2);
            assert!(
                close,
                "eye {eye} at ({fx}, {fy}) of {w}x{h}: {got:?}, want {want:?}"
            );
        }
    }
}

#[test]
fn the_plane_sits_at_the_head_pan_it_was_captured_at() {
    let Some(_monado) = monado("head_pan_of_capture") else {
        return;
    };
    let mut session = XrSession::new(&SessionConfig {
        hud_visible: false,
        ..SessionConfig::default()
    })
    .unwrap_or_else(|e| panic!("session: {e}"));
    let feed = |capture_pan_rad: f32| CameraFeed {
        frames: [
            Some(Arc::new(DecodedFrame {
                stamp_secs: f64::from(capture_pan_rad),
                capture_pan_rad,
                image: RgbaImage::from_pixel(32, 24, Rgba([255, 255, 255, 255])),
            })),
            None,
        ],
        intrinsics: CameraIntrinsics::new(30.0, 30.0, 15.5, 11.5, 32, 24).unwrap(),
        plane: CameraPlaneSettings::default(),
    };
    let mut inputs = FrameInputs::default();
    let first = step_until(&mut session, &inputs, |_, r| r.head_yaw_rad.is_some());
    let yaw = first.head_yaw_rad.unwrap() as f32;
    // Captured with the head half a radian further left than it is now: the picture sits to
    // the left, and the right of each eye's view shows what the camera did not see (black).
    inputs.camera = Some(feed(yaw + 0.5));
    inputs.capture = true;
    let report = step_until(&mut session, &inputs, |_, r| r.captured.is_some());
    let moved = (report.head_yaw_rad.unwrap() as f32 - yaw).abs();
    assert!(
        moved < 0.2,
        "the simulated head turned {moved} rad in a frame"
    );
    for image in report.captured.unwrap().iter() {
        let (w, h) = image.dimensions();
        let row = h / 2;
        assert_eq!(
            image.get_pixel(2, row).0,
            [255, 255, 255, 255],
            "left: the picture"
        );
        assert_eq!(
            image.get_pixel(w - 3, row).0,
            [0, 0, 0, 255],
            "right: uncovered"
        );
    }
}

#[test]
fn a_stereo_feed_shows_one_stream_per_eye() {
    let Some(_monado) = monado("stereo_per_eye") else {
        return;
    };
    let mut session = XrSession::new(&SessionConfig {
        hud_visible: false,
        ..SessionConfig::default()
    })
    .unwrap_or_else(|e| panic!("session: {e}"));
    let plain = |stamp_secs, color| {
        Some(Arc::new(DecodedFrame {
            stamp_secs,
            capture_pan_rad: 0.0,
            image: RgbaImage::from_pixel(32, 24, Rgba(color)),
        }))
    };
    let inputs = FrameInputs {
        camera: Some(CameraFeed {
            frames: [plain(1.0, [255, 0, 0, 255]), plain(1.0, [0, 0, 255, 255])],
            intrinsics: CameraIntrinsics::new(30.0, 30.0, 15.5, 11.5, 32, 24).unwrap(),
            plane: CameraPlaneSettings {
                layout: StereoLayout::TwoStreams,
                head_motion_compensation: false,
                ..CameraPlaneSettings::default()
            },
        }),
        capture: true,
        ..FrameInputs::default()
    };
    let report = step_until(&mut session, &inputs, |_, r| r.captured.is_some());
    let [left, right] = report.captured.unwrap();
    let centre = |image: &RgbaImage| image.get_pixel(image.width() / 2, image.height() / 2).0;
    assert_eq!(
        centre(&left),
        [255, 0, 0, 255],
        "the left stream in the left eye"
    );
    assert_eq!(
        centre(&right),
        [0, 0, 255, 255],
        "the right stream in the right eye"
    );
}

#[test]
fn the_head_up_status_shows_when_visible_and_not_when_hidden() {
    let Some(_monado) = monado("hud") else {
        return;
    };
    let mut session = session();
    let inputs = FrameInputs {
        hud: HudStatus {
            streaming: [true, true],
            ..HudStatus::default()
        },
        capture: true,
        ..FrameInputs::default()
    };
    // No camera: black, so the only green is the streaming lights.
    let green = |image: &RgbaImage| {
        image
            .pixels()
            .filter(|p| p.0[1] > 150 && p.0[0] < 100 && p.0[2] < 100)
            .count()
    };
    assert!(session.hud_visible());
    let shown = step_until(&mut session, &inputs, |_, r| r.captured.is_some());
    let [left, right] = shown.captured.unwrap();
    assert!(
        green(&left) > 0 && green(&right) > 0,
        "two green lights per eye"
    );
    // Below the centre, where the row sits.
    let lowest = left
        .enumerate_pixels()
        .filter(|(_, _, p)| p.0[1] > 150 && p.0[0] < 100)
        .map(|(_, y, _)| y)
        .min();
    assert!(lowest.is_some_and(|y| y > left.height() / 2), "{lowest:?}");
    session.set_hud_visible(false);
    let hidden = step_until(&mut session, &inputs, |_, r| r.captured.is_some());
    let [left, _] = hidden.captured.unwrap();
    assert_eq!(green(&left), 0);
}

#[test]
fn the_doctor_reports_the_runtime_a_focused_session_its_frames_and_the_controllers() {
    let Some(_monado) = monado("doctor") else {
        return;
    };
    let report = embody_xr::doctor::probe(&embody_xr::doctor::DoctorOptions::default());
    let x = &report.openxr;
    assert!(x.error.is_none(), "{:?}", x.error);
    assert!(
        x.runtime.as_deref().is_some_and(|r| r.contains("Monado")),
        "{x:?}"
    );
    assert_eq!(x.session_state, SessionState::Focused);
    // 2 s at the null compositor's 20 Hz; a loaded machine may drop some.
    assert!(x.frames >= 10, "{x:?}");
    assert!(x.controllers_located);
    let json = serde_json::to_value(&report).unwrap();
    for key in ["runtime", "session_state", "frames", "controllers_located"] {
        assert!(json["openxr"].get(key).is_some(), "openxr.{key} in {json}");
    }
    assert_eq!(json["openxr"]["session_state"], "FOCUSED");
}

#[test]
fn a_session_ends_cleanly_on_request() {
    let Some(_monado) = monado("ends_on_request") else {
        return;
    };
    let mut session = session();
    step_until(&mut session, &FrameInputs::default(), |_, _| true);
    assert!(
        session.request_exit().unwrap(),
        "a running session can be asked to stop"
    );
    let started = Instant::now();
    let end = loop {
        assert!(started.elapsed() < PATIENCE, "no EXITING after the request");
        match session.step(&FrameInputs::default()).unwrap() {
            Step::Ended(end) => break end,
            Step::NotRunning | Step::Frame(_) => {}
        }
    };
    assert_eq!(end, SessionEnd::Exiting);
    assert_eq!(session.state(), SessionState::Exiting);
    assert!(
        !session.request_exit().unwrap(),
        "an ended session has nothing left to stop"
    );
}

fn wait_for(
    headset: &XrHeadset,
    what: &str,
    mut done: impl FnMut(&embody_xr::HeadsetStatus) -> bool,
) {
    let started = Instant::now();
    loop {
        let status = headset.status();
        if done(&status) {
            return;
        }
        assert!(started.elapsed() < PATIENCE, "{what}: {status:?}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn the_headset_survives_instance_loss_and_an_exit_request() {
    let Some(_monado) = monado("headset_survives") else {
        return;
    };
    let config = || HeadsetConfig {
        retry_interval: Duration::from_millis(200),
        ..HeadsetConfig::default()
    };
    let headset = XrHeadset::start(config()).unwrap_or_else(|e| panic!("headset: {e}"));
    wait_for(&headset, "first session focused", |s| {
        s.state == Some(SessionState::Focused) && s.frames > 5
    });
    assert!(headset.latest_operator_frame().is_some());
    headset.simulate_instance_loss();
    wait_for(&headset, "a second session after the loss", |s| {
        s.sessions == 2 && s.state == Some(SessionState::Focused)
    });
    let frames = headset.status().frames;
    wait_for(&headset, "frames after the loss", |s| s.frames > frames + 5);
    headset.request_exit();
    wait_for(&headset, "exited on request", |s| s.exited);
    drop(headset);
    // The app goes on: a new headset starts as the first did.
    let again = XrHeadset::start(config()).unwrap_or_else(|e| panic!("headset again: {e}"));
    wait_for(&again, "focused again", |s| {
        s.state == Some(SessionState::Focused)
    });
}
