//! A scripted teleoperation of grab-and-place through the whole in-process chain: operator
//! frames -> teleop mapping -> IK -> safety filter -> simulated Baxter. The cube must end up in
//! the container.

#![allow(clippy::unwrap_used)] // A test: a failed set-up step should fail it.

use embody_robot::{
    Baxter, Hand, IkConfig, MappingMode, OperatorFrame, Pose, RobotLink, SafetyConfig,
    SafetyFilter, Side, SimBaxter, SimConfig, SimLink, TeleopConfig, Teleoperator, base_from_stage,
};
use nalgebra::Vector3;
use std::time::Duration;

const DT: f64 = 0.01;

struct Session {
    link: SimLink,
    teleop: Teleoperator,
    safety: SafetyFilter,
    t: f64,
    head: Pose,
    hand: Hand,
    /// The hand's stage position and the endpoint's base position at the grip press.
    engage: Option<(Vector3<f64>, Vector3<f64>)>,
    scale: f64,
    unreachable_cycles: usize,
}

impl Session {
    fn new() -> Self {
        let baxter = Baxter::embedded().unwrap();
        let config = TeleopConfig {
            mode: MappingMode::Relative,
            ..TeleopConfig::for_baxter(&baxter)
        };
        let safety_config = SafetyConfig::default();
        // Debug builds are far slower than the 2 ms teleop budget assumes: give IK time, so the
        // test checks the behaviour, not the speed (the bench does that).
        let ik = IkConfig {
            time_budget: Duration::from_secs(1),
            ..IkConfig::teleop()
        };
        let teleop = Teleoperator::new(&baxter, config, safety_config.workspace).with_ik_config(ik);
        let safety = SafetyFilter::new(&baxter, safety_config);
        let link = SimLink::new(SimBaxter::new(baxter, SimConfig::default()));
        Self {
            link,
            teleop,
            safety,
            t: 0.0,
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
            unreachable_cycles: 0,
        }
    }

    /// One 100 Hz cycle.
    fn cycle(&mut self) {
        let state = self.link.latest_state().unwrap();
        let frame = OperatorFrame {
            t: self.t,
            head: self.head,
            left: Some(self.hand),
            right: None,
        };
        let out = self.teleop.step(&frame, &state);
        if out.status[0].unreachable.is_some() {
            self.unreachable_cycles += 1;
        }
        let (safe, _) = self.safety.filter(&out.command, &state, self.t);
        self.link.send(&safe).unwrap();
        self.link.step(DT);
        self.t += DT;
    }

    fn hold(&mut self, secs: f64) {
        for _ in 0..(secs / DT).round() as usize {
            self.cycle();
        }
    }

    /// Press a button for one cycle (`set` on, cycle, `set` off).
    fn click(&mut self, set: fn(&mut Hand, bool)) {
        set(&mut self.hand, true);
        self.cycle();
        set(&mut self.hand, false);
        self.cycle();
    }

    /// Moves the hand over `secs` so that the endpoint's target goes to `endpoint_in_base`.
    fn move_endpoint_to(&mut self, endpoint_in_base: Vector3<f64>, secs: f64) {
        let (hand0, endpoint0) = self.engage.unwrap();
        let stage_from_base = base_from_stage().inverse();
        let goal = hand0 + stage_from_base * (endpoint_in_base - endpoint0) / self.scale;
        let start = self.hand.pose.translation.vector;
        let steps = (secs / DT).round() as usize;
        for k in 1..=steps {
            let s = k as f64 / steps as f64;
            let s = s * s * (3.0 - 2.0 * s); // smooth start and stop, as a hand moves
            self.hand.pose.translation.vector = start + (goal - start) * s;
            self.cycle();
        }
    }
}

#[test]
fn scripted_teleop_puts_the_cube_in_the_box() {
    let mut s = Session::new();
    s.link.calibrate_gripper(Side::Left).unwrap();
    s.hold(0.2);

    // Grip: start streaming (relative, so nothing jumps).
    s.hand.grip = 1.0;
    s.cycle();
    let endpoint = s.link.latest_state().unwrap().left.endpoint_in_base;
    s.engage = Some((s.hand.pose.translation.vector, endpoint.translation.vector));

    let scene = s.link.scene().unwrap();
    let cube = scene
        .object("cube")
        .unwrap()
        .pose_in_base
        .translation
        .vector;
    let bin = scene.container.bottom_center_in_base.coords;
    let grasp = cube - Vector3::new(0.0, 0.0, 0.015);

    s.move_endpoint_to(cube + Vector3::new(0.0, 0.0, 0.15), 3.0);
    // Touchpad: gripper pointing down for the grasp (at the neutral pose, far out to the side,
    // pointing down is out of reach).
    s.click(|h, on| h.touchpad = on);
    s.hold(1.5);
    s.move_endpoint_to(grasp, 1.5);
    s.hold(1.0);
    s.hand.trigger = 1.0; // close on the cube
    s.hold(0.6);
    assert_eq!(
        s.link.scene().unwrap().object("cube").unwrap().support,
        embody_robot::ObjectSupport::Held(Side::Left)
    );
    s.move_endpoint_to(cube + Vector3::new(0.0, 0.0, 0.2), 1.5);
    s.move_endpoint_to(bin + Vector3::new(0.0, 0.0, 0.2), 2.5);
    s.hold(1.0);
    s.hand.trigger = 0.0; // open over the box
    s.hold(1.0);

    let scene = s.link.scene().unwrap();
    assert!(scene.is_in_container("cube"), "{:?}", scene.object("cube"));
    assert_eq!(
        s.unreachable_cycles, 0,
        "every target of the script is in reach"
    );
}
