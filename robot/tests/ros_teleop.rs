//! The scripted grab-and-place teleoperation of `teleop_grab_and_place.rs`, now through ROS:
//! operator frames -> teleop -> IK -> safety -> [`RosLink`] -> roscore -> `embody sim`'s node,
//! in real time. The cube must end up in the box.

#![cfg(feature = "ros")]
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

mod util;

use std::time::{Duration, Instant};

use embody_robot::ros::{Connection, RosConfig, SimNode, SimNodeConfig};
use embody_robot::{
    Baxter, Hand, IkConfig, MappingMode, ObjectSupport, OperatorFrame, Pose, RobotLink, RosLink,
    RosLinkConfig, SafetyConfig, SafetyFilter, Side, SimBaxter, SimConfig, SimLink, TeleopConfig,
    Teleoperator, base_from_stage,
};
use nalgebra::Vector3;

const PERIOD: Duration = Duration::from_millis(10);

struct Operator {
    link: RosLink,
    sim: SimLink,
    teleop: Teleoperator,
    safety: SafetyFilter,
    start: Instant,
    next: Instant,
    head: Pose,
    hand: Hand,
    engage: Option<(Vector3<f64>, Vector3<f64>)>,
    scale: f64,
}

impl Operator {
    /// One cycle at the real 100 Hz (slower if the debug build's IK takes longer).
    fn cycle(&mut self) {
        std::thread::sleep(self.next.saturating_duration_since(Instant::now()));
        self.next = Instant::now().max(self.next) + PERIOD;
        let state = self.link.latest_state().unwrap();
        let t = self.start.elapsed().as_secs_f64();
        let frame = OperatorFrame {
            t,
            head: self.head,
            left: Some(self.hand),
            right: None,
        };
        let out = self.teleop.step(&frame, &state);
        let (safe, _) = self.safety.filter(&out.command, &state, t);
        self.link.send(&safe).unwrap();
    }

    fn hold(&mut self, secs: f64) {
        let until = Instant::now() + Duration::try_from_secs_f64(secs).unwrap();
        while Instant::now() < until {
            self.cycle();
        }
    }

    fn move_endpoint_to(&mut self, endpoint_in_base: Vector3<f64>, secs: f64) {
        let (hand0, endpoint0) = self.engage.unwrap();
        let goal =
            hand0 + base_from_stage().inverse() * (endpoint_in_base - endpoint0) / self.scale;
        let start = self.hand.pose.translation.vector;
        let begin = Instant::now();
        loop {
            let s = (begin.elapsed().as_secs_f64() / secs).min(1.0);
            let s = s * s * (3.0 - 2.0 * s);
            self.hand.pose.translation.vector = start + (goal - start) * s;
            self.cycle();
            if s >= 1.0 {
                break;
            }
        }
    }
}

#[test]
fn teleop_through_ros_puts_the_cube_in_the_box() {
    let Some(core) = util::Roscore::start() else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let sim = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
    let _node = SimNode::spawn(
        sim.clone(),
        SimNodeConfig {
            ros: RosConfig::with_master(&core.uri(), "/embody_sim"),
            ..SimNodeConfig::default()
        },
    )
    .unwrap();
    let link = RosLink::connect(RosLinkConfig {
        ros: RosConfig::with_master(&core.uri(), "/embody"),
        ..RosLinkConfig::default()
    })
    .unwrap();
    // The adapter calibrates the grippers by itself when it first sees them uncalibrated.
    let ready = util::wait_for(Duration::from_secs(15), || {
        let state = link.latest_state()?;
        (link.connection() == Connection::Connected && state.left.gripper.calibrated).then_some(())
    });
    assert!(ready.is_some(), "adapter not ready");

    let config = TeleopConfig {
        mode: MappingMode::Relative,
        ..TeleopConfig::for_baxter(&baxter)
    };
    let safety_config = SafetyConfig::default();
    let ik = IkConfig {
        time_budget: Duration::from_millis(50),
        ..IkConfig::teleop()
    };
    let mut op = Operator {
        teleop: Teleoperator::new(&baxter, config, safety_config.workspace).with_ik_config(ik),
        safety: SafetyFilter::new(&baxter, safety_config),
        link,
        sim,
        start: Instant::now(),
        next: Instant::now(),
        head: Pose::translation(0.0, 1.6, 0.0),
        hand: Hand {
            pose: Pose::translation(-0.25, 1.2, -0.35),
            grip: 0.0,
            trigger: 0.0,
            touchpad: false,
            menu: false,
        },
        engage: None,
        scale: config.scale,
    };
    op.hold(0.2);
    op.hand.grip = 1.0;
    op.cycle();
    let endpoint = op.link.latest_state().unwrap().left.endpoint_in_base;
    op.engage = Some((op.hand.pose.translation.vector, endpoint.translation.vector));

    let scene = op.sim.scene().unwrap();
    let cube = scene
        .object("cube")
        .unwrap()
        .pose_in_base
        .translation
        .vector;
    let bin = scene.container.bottom_center_in_base.coords;
    op.move_endpoint_to(cube + Vector3::new(0.0, 0.0, 0.15), 3.0);
    op.hand.touchpad = true;
    op.cycle();
    op.hand.touchpad = false;
    op.cycle();
    op.hold(1.5);
    op.move_endpoint_to(cube - Vector3::new(0.0, 0.0, 0.015), 1.5);
    op.hold(1.0);
    op.hand.trigger = 1.0;
    op.hold(0.8);
    assert_eq!(
        op.sim.scene().unwrap().object("cube").unwrap().support,
        ObjectSupport::Held(Side::Left)
    );
    op.move_endpoint_to(cube + Vector3::new(0.0, 0.0, 0.2), 1.5);
    op.move_endpoint_to(bin + Vector3::new(0.0, 0.0, 0.2), 2.5);
    op.hold(1.0);
    op.hand.trigger = 0.0;
    op.hold(1.0);
    let scene = op.sim.scene().unwrap();
    assert!(scene.is_in_container("cube"), "{:?}", scene.object("cube"));
}
