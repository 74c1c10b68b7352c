//! The ROS adapter ([`RosLink`]) driving `embody sim`'s node through a real roscore, with real
//! `rostopic` peers watching and misbehaving.

#![cfg(feature = "ros")]
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

mod util;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use embody_robot::ros::{RosConfig, RosLink, RosLinkConfig, SimNode, SimNodeConfig};
use embody_robot::{
    ArmCommand, Arrangement, Baxter, CameraSource, Connection, ImageEncoding, JointCommand,
    JointPositions, ObjectDetector, ObjectSupport, RobotCommand, RobotIkService, RobotLink,
    SceneSetup, SceneSetupError, Side, SimBaxter, SimConfig, SimLink, SimWorld,
};
use nalgebra::Point3;

struct Rig {
    sim: SimLink,
    node: Option<SimNode>,
    link: Arc<RosLink>,
    core: util::Roscore,
}

fn rig() -> Option<Rig> {
    let core = util::Roscore::start()?;
    let sim = SimLink::new(SimBaxter::new(
        Baxter::embedded().unwrap(),
        // The kinematic world: these tests check that the adapter reads back exactly what the
        // sim holds, and under physics the objects settle between two readings.
        SimConfig {
            world: SimWorld::Kinematic,
            ..SimConfig::default()
        },
    ));
    let node = sim_node(&sim, &core);
    let link = Arc::new(
        RosLink::connect(RosLinkConfig {
            ros: RosConfig::with_master(&core.uri(), "/embody"),
            ..RosLinkConfig::default()
        })
        .unwrap(),
    );
    let ready = util::wait_for(Duration::from_secs(15), || {
        let state = link.latest_state()?;
        (link.connection() == Connection::Connected && state.left.gripper.calibrated).then_some(())
    });
    assert!(
        ready.is_some(),
        "adapter not ready: {:?}",
        link.connection()
    );
    Some(Rig {
        sim,
        node: Some(node),
        link,
        core,
    })
}

fn sim_node(sim: &SimLink, core: &util::Roscore) -> SimNode {
    SimNode::spawn(
        sim.clone(),
        None,
        SimNodeConfig {
            ros: RosConfig::with_master(&core.uri(), "/embody_sim"),
            ..SimNodeConfig::default()
        },
    )
    .unwrap()
}

fn left_to(q: JointPositions) -> RobotCommand {
    RobotCommand {
        left: ArmCommand {
            joints: JointCommand::Position(q),
            gripper: None,
        },
        ..RobotCommand::HOLD
    }
}

/// Sends `command` every 20 ms on a thread until dropped, as a caller's control loop does.
struct Sender {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<usize>>,
}

impl Sender {
    fn start(link: &Arc<RosLink>, command: RobotCommand) -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let (link, thread_stop) = (Arc::clone(link), Arc::clone(&stop));
        let thread = std::thread::spawn(move || {
            let mut refused = 0;
            while !thread_stop.load(Ordering::Relaxed) {
                if link.send(&command).is_err() {
                    refused += 1;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
            refused
        });
        Self {
            stop,
            thread: Some(thread),
        }
    }

    /// Stops; returns how many sends were refused.
    fn stop(mut self) -> usize {
        self.stop.store(true, Ordering::Relaxed);
        self.thread.take().unwrap().join().unwrap()
    }
}

impl Drop for Sender {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

fn left_s0(sim: &SimLink) -> f64 {
    sim.latest_state().unwrap().left.joints.get(0).unwrap()
}

/// s0 far from neutral: at Baxter's default speed ratio the arm needs over 3 s to get there.
const TARGET_S0: f64 = 1.5;

fn target() -> JointPositions {
    let mut q = Baxter::neutral(Side::Left).to_array();
    q[0] = TARGET_S0;
    JointPositions::from_array(q)
}

#[test]
fn rostopic_sees_commands_at_100_hz_while_streaming_and_none_when_not() {
    let Some(rig) = rig() else { return };
    let sender = Sender::start(&rig.link, left_to(target()));
    let hz = rig.core.run(
        "rostopic",
        &["hz", "-w", "100", "/robot/limb/left/joint_command"],
        Duration::from_secs(6),
    );
    let text = String::from_utf8_lossy(&hz.stdout);
    let rate: f64 = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("average rate: "))
        .next_back()
        .and_then(|r| r.parse().ok())
        .unwrap_or_else(|| panic!("no rate in {text}"));
    assert!((90.0..=110.0).contains(&rate), "{rate} Hz");
    assert_eq!(sender.stop(), 0, "no send was refused");
    rig.link.send(&RobotCommand::HOLD).unwrap();
    assert!(!rig.link.is_streaming(Side::Right));
    let quiet = util::wait_for(Duration::from_secs(1), || {
        (!rig.link.is_streaming(Side::Left)).then_some(())
    });
    assert!(quiet.is_some());
    let echo = rig.core.run(
        "rostopic",
        &["echo", "-n", "1", "/robot/limb/left/joint_command"],
        Duration::from_secs(4),
    );
    let text = String::from_utf8_lossy(&echo.stdout);
    assert!(!text.contains("mode:"), "a command after Hold: {text}");
    // The arm followed the stream.
    assert!(left_s0(&rig.sim) > 0.1, "{}", left_s0(&rig.sim));
}

#[test]
fn wrong_md5sums_are_refused_and_nothing_crashes() {
    let Some(rig) = rig() else { return };
    // A peer publishes the wrong types on a command topic and on the state topic.
    let _bad_command = rig.core.publish(
        50,
        "/robot/limb/left/joint_command",
        "std_msgs/Float64",
        "data: 1.0",
    );
    let _bad_state = rig
        .core
        .publish(50, "/robot/joint_states", "std_msgs/String", "data: hello");
    // rostopic takes a moment to start and connect; let the refusals happen.
    std::thread::sleep(Duration::from_secs(3));
    assert_eq!(rig.link.connection(), Connection::Connected);
    assert_eq!(
        rig.node.as_ref().unwrap().connection(),
        Connection::Connected
    );
    // Still flowing: a fresh one arrives (one sample's age alone is at the mercy of the load).
    let fresh = util::wait_for(Duration::from_secs(2), || {
        (rig.link.joint_state_age()? < Duration::from_millis(250)).then_some(())
    });
    assert!(
        fresh.is_some(),
        "joint states stopped: {:?} old",
        rig.link.joint_state_age()
    );
    let sender = Sender::start(&rig.link, left_to(target()));
    let moved = util::wait_for(Duration::from_secs(10), || {
        (left_s0(&rig.sim) > 0.1).then_some(())
    });
    assert!(moved.is_some(), "the sim still follows the adapter");
    assert_eq!(sender.stop(), 0);
}

#[test]
fn roscore_restart_mid_run_holds_the_arms_then_reconnects() {
    let Some(mut rig) = rig() else { return };
    let sender = Sender::start(&rig.link, left_to(target()));
    let moving = util::wait_for(Duration::from_secs(10), || {
        (left_s0(&rig.sim) > 0.05).then_some(())
    });
    assert!(moving.is_some());

    rig.core.kill();
    let down = util::wait_for(Duration::from_secs(5), || {
        matches!(rig.link.connection(), Connection::Down { .. }).then_some(())
    });
    assert!(down.is_some(), "{:?}", rig.link.connection());
    assert!(!rig.link.is_streaming(Side::Left));
    assert!(rig.link.send(&left_to(target())).is_err());
    // Holding: after Baxter's 0.2 s the arm no longer moves.
    std::thread::sleep(Duration::from_millis(400));
    let held = left_s0(&rig.sim);
    std::thread::sleep(Duration::from_millis(300));
    assert!((left_s0(&rig.sim) - held).abs() < 1e-9, "the arm moved");
    assert!(
        held < TARGET_S0 - 0.05,
        "stopped short of the target ({held})"
    );

    let restarted = Instant::now();
    rig.core.restart();
    let back = util::wait_for(Duration::from_secs(20), || {
        (rig.link.connection() == Connection::Connected
            && rig.node.as_ref().unwrap().connection() == Connection::Connected
            && rig.link.is_streaming(Side::Left))
        .then_some(())
    });
    assert!(
        back.is_some(),
        "not reconnected: {:?}",
        rig.link.connection()
    );
    let resumed = util::wait_for(Duration::from_secs(15), || {
        (left_s0(&rig.sim) > held + 0.02).then_some(())
    });
    assert!(resumed.is_some(), "the arm did not resume");
    eprintln!(
        "reconnected and moving {:?} after the restart",
        restarted.elapsed()
    );
    sender.stop();
}

#[test]
fn the_adapter_solves_with_baxters_ik_service() {
    let Some(rig) = rig() else { return };
    let baxter = Baxter::embedded().unwrap();
    let state = rig.link.latest_state().unwrap();
    let target = nalgebra::Translation3::new(0.0, 0.05, -0.05) * state.right.endpoint_in_base;
    let solution = rig
        .link
        .solve_ik_on_robot(Side::Right, &target, &state.right.joints)
        .unwrap();
    let reached = baxter.endpoint_in_base(Side::Right, &solution.joints);
    assert!((reached.translation.vector - target.translation.vector).norm() < 1e-3);
    let far = nalgebra::Translation3::new(3.0, 0.0, 0.0) * target;
    assert_eq!(
        rig.link
            .solve_ik_on_robot(Side::Right, &far, &state.right.joints),
        Err(embody_robot::RobotIkError::NoSolution)
    );
}

/// `embody sim`'s scene-setup services, called through the adapter, move the simulator's own
/// objects and box, and tell what the simulator sees.
#[test]
fn the_adapter_puts_the_sims_objects_and_box_down_through_its_services() {
    let Some(rig) = rig() else { return };
    let placed = rig.link.place_object("cube", [0.7, -0.15]).unwrap();
    let scene = rig.sim.scene().unwrap();
    let in_sim = Point3::from(
        scene
            .object("cube")
            .unwrap()
            .pose_in_base
            .translation
            .vector,
    );
    assert!((placed - in_sim).norm() < 1e-12);
    assert!((placed.x - 0.7).abs() < 1e-12 && (placed.y + 0.15).abs() < 1e-12);
    let bottom = rig.link.place_box([0.52, -0.42]).unwrap();
    let container = rig.sim.scene().unwrap().container;
    assert_eq!(bottom, container.bottom_center_in_base);
    let arrangement = rig.link.arrangement().unwrap();
    assert_eq!(
        arrangement,
        Arrangement::of_scene(&rig.sim.scene().unwrap())
    );
    assert_eq!(
        arrangement.object("cube").unwrap().support,
        ObjectSupport::Table
    );
    assert_eq!(
        rig.link.place_object("no such thing", [0.7, -0.15]),
        Err(SceneSetupError::NoSuchObject {
            name: "no such thing".to_owned()
        })
    );
}

#[test]
fn robot_gone_mid_run_stops_streaming_on_the_stale_state_then_resumes() {
    let Some(mut rig) = rig() else { return };
    let sender = Sender::start(&rig.link, left_to(target()));
    let streaming = util::wait_for(Duration::from_secs(5), || {
        rig.link.is_streaming(Side::Left).then_some(())
    });
    assert!(streaming.is_some());
    // The robot goes (its node leaves the master), the master stays.
    rig.node = None;
    let stopped = util::wait_for(Duration::from_secs(3), || {
        (!rig.link.is_streaming(Side::Left)).then_some(())
    });
    assert!(stopped.is_some(), "still streaming without a robot");
    assert!(rig.link.joint_state_age().unwrap() > Duration::from_millis(250));
    assert!(matches!(
        rig.link.send(&left_to(target())),
        Err(embody_robot::LinkError::Down { .. })
    ));
    assert_eq!(
        rig.link.connection(),
        Connection::Connected,
        "the master is still there"
    );
    // The robot returns: states flow again and the stream resumes by itself.
    rig.node = Some(sim_node(&rig.sim, &rig.core));
    let resumed = util::wait_for(Duration::from_secs(15), || {
        rig.link.is_streaming(Side::Left).then_some(())
    });
    assert!(resumed.is_some(), "streaming did not resume");
    sender.stop();
}

#[test]
fn objects_from_find_object_2d_topics_land_in_the_base_frame() {
    let Some(rig) = rig() else { return };
    let cube = rig
        .sim
        .scene()
        .unwrap()
        .object("cube")
        .unwrap()
        .pose_in_base;
    let seen = util::wait_for(Duration::from_secs(5), || {
        rig.link.detected_objects().first().copied()
    });
    let seen = seen.expect("no detection from /objectsStamped and /tf");
    assert_eq!(seen.id, 1);
    let error = (seen.position_in_base.coords - cube.translation.vector).norm();
    assert!(error < 1e-6, "{error} m off");
}

/// A link on `core` showing the camera `topic`, with no robot.
fn camera_link(core: &util::Roscore, topic: &str) -> RosLink {
    RosLink::connect(RosLinkConfig {
        ros: RosConfig::with_master(&core.uri(), "/embody"),
        camera_topic: Some(topic.to_owned()),
        ..RosLinkConfig::default()
    })
    .unwrap()
}

#[test]
fn camera_frames_and_intrinsics_arrive_from_a_rostopic_peer() {
    let Some(core) = util::Roscore::start() else {
        return;
    };
    let link = camera_link(&core, "/cameras/head_camera/image");
    let _image = core.publish(
        10,
        "/cameras/head_camera/image/compressed",
        "sensor_msgs/CompressedImage",
        "{header: {frame_id: head_camera}, format: jpeg, data: [255, 216, 255, 224]}",
    );
    let _info = core.publish(
        10,
        "/cameras/head_camera/camera_info",
        "sensor_msgs/CameraInfo",
        "{width: 1280, height: 800, K: [406.0, 0.0, 640.0, 0.0, 406.0, 400.0, 0.0, 0.0, 1.0]}",
    );
    let topic = "/cameras/head_camera/image";
    assert_eq!(link.camera_names(), vec![topic.to_owned()]);
    let frame = util::wait_for(Duration::from_secs(15), || {
        link.latest_frame(topic).filter(|f| f.info.is_some())
    })
    .expect("no camera frame with its camera_info");
    assert_eq!(*frame.data, vec![255, 216, 255, 224]);
    assert_eq!(frame.frame_id, "head_camera");
    assert!(matches!(
        frame.encoding,
        ImageEncoding::Compressed { ref format } if format == "jpeg"
    ));
    let info = frame.info.unwrap();
    assert_eq!((info.width, info.height, info.k[0]), (1280, 800, 406.0));
}

#[test]
fn a_camera_chosen_while_running_is_subscribed_and_the_last_one_dropped() {
    let Some(core) = util::Roscore::start() else {
        return;
    };
    let head = "/cameras/head_camera/image";
    let xtion = "/camera/rgb/image_color";
    let link = camera_link(&core, head);
    let _head = core.publish(
        10,
        "/cameras/head_camera/image/compressed",
        "sensor_msgs/CompressedImage",
        "{header: {frame_id: head_camera}, format: jpeg, data: [255, 216]}",
    );
    let _xtion = core.publish(
        10,
        xtion,
        "sensor_msgs/Image",
        "{header: {frame_id: camera_rgb_optical_frame}, height: 1, width: 2, \
             encoding: rgb8, step: 6, data: [1, 2, 3, 4, 5, 6]}",
    );
    util::wait_for(Duration::from_secs(15), || link.latest_frame(head))
        .expect("no frame from the head camera");
    let names = util::wait_for(Duration::from_secs(15), || {
        Some(link.camera_names()).filter(|names| names.len() == 2)
    })
    .expect("the master's second image topic is not offered");
    assert_eq!(names, [head, xtion], "the chosen camera comes first");

    link.choose_camera(xtion);
    let frame = util::wait_for(Duration::from_secs(15), || link.latest_frame(xtion))
        .expect("no frame from the camera chosen");
    assert_eq!(frame.frame_id, "camera_rgb_optical_frame");
    assert_eq!(*frame.data, vec![1, 2, 3, 4, 5, 6]);
    assert_eq!(link.latest_frame(head), None);
    assert_eq!(link.camera_names()[0], xtion);
    let unsubscribed = util::wait_for(Duration::from_secs(10), || {
        let info = core.run(
            "rostopic",
            &["info", "/cameras/head_camera/image/compressed"],
            Duration::from_secs(10),
        );
        let info = String::from_utf8_lossy(&info.stdout).into_owned();
        (!info.split("Subscribers:").nth(1)?.contains("/embody ")).then_some(())
    });
    assert!(
        unsubscribed.is_some(),
        "the head camera's subscription stays on the master"
    );
}
