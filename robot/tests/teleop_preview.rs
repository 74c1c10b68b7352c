//! The preview before an arm moves: the posture shown while an arm does not stream is the one
//! streaming then commands, the arm gets there at the safety filter's speed, and a grip press
//! does not start streaming from a posture out of reach. On the in-process simulator, through
//! the teleoperator and the command loop as the workstation runs them.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::sync::Arc;
use std::time::Duration;

use embody_robot::Side;
use embody_robot::{
    ArmPreview, Baxter, CommandLoop, CommandLoopConfig, Hand, IkConfig, JointCommand,
    JointPositions, MappingMode, OperatorFrame, Pose, RobotLink, SimBaxter, SimConfig, SimLink,
    TeleopConfig, TeleopOutput, Teleoperator,
};

const PERIOD_SECS: f64 = 0.01;

struct Rig {
    baxter: Baxter,
    sim: SimLink,
    teleop: Teleoperator,
    command_loop: CommandLoop,
    t: f64,
}

impl Rig {
    fn new(mode: MappingMode) -> Self {
        let baxter = Baxter::embedded().unwrap();
        let sim = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
        // The answer, not the speed, is tested: a budget a debug build never runs out of.
        let loop_config = CommandLoopConfig {
            ik: IkConfig {
                time_budget: Duration::from_secs(1),
                ..IkConfig::teleop()
            },
            ..CommandLoopConfig::at_rate(1.0 / PERIOD_SECS)
        };
        let config = TeleopConfig {
            mode,
            ..TeleopConfig::for_baxter(&baxter)
        };
        Self {
            teleop: Teleoperator::new(&baxter, config, loop_config.workspace),
            command_loop: CommandLoop::new(Arc::new(sim.clone()), &baxter, loop_config),
            baxter,
            sim,
            t: 0.0,
        }
    }

    /// One cycle as the workstation runs it: preview, then the step and the loop on the same
    /// frame. Returns the previews and the right arm's commanded posture, if any.
    fn cycle(
        &mut self,
        right: Hand,
    ) -> (
        [Option<ArmPreview>; 2],
        TeleopOutput,
        Option<JointPositions>,
    ) {
        self.sim.step(PERIOD_SECS);
        self.t += PERIOD_SECS;
        let state = self.sim.latest_state().unwrap();
        let frame = OperatorFrame {
            t: self.t,
            head: Pose::translation(0.0, 1.6, 0.0),
            left: None,
            right: Some(right),
        };
        let previews = self.teleop.preview(&frame, &state, &mut self.command_loop);
        let out = self.teleop.step(&frame, &state);
        let report = self.command_loop.cycle(Some(&out.goal), self.t);
        let sent = report.sent.and_then(|c| match c.right.joints {
            JointCommand::Position(q) => Some(q),
            JointCommand::Hold => None,
        });
        (previews, out, sent)
    }

    fn endpoint(&self, joints: &JointPositions) -> nalgebra::Vector3<f64> {
        self.baxter
            .endpoint_in_base(Side::Right, joints)
            .translation
            .vector
    }
}

fn hand(x: f64, y: f64, z: f64) -> Hand {
    Hand {
        pose: Pose::translation(x, y, z),
        grip: 0.0,
        trigger: 0.0,
        touchpad: false,
        menu: false,
    }
}

#[test]
fn relative_mode_previews_the_arm_where_it_is_and_streams_that_posture() {
    let mut rig = Rig::new(MappingMode::Relative);
    let mut right = hand(0.25, 1.2, -0.3);
    let (previews, ..) = rig.cycle(right);
    let preview = previews[1].expect("the right hand is tracked");
    assert!(previews[0].is_none(), "no left hand, no preview");
    assert!(preview.reachable() && !preview.limited(), "{preview:?}");
    let state = rig.sim.latest_state().unwrap();
    let here = state.right.endpoint_in_base.translation.vector;
    assert!((rig.endpoint(&preview.joints) - here).norm() < 1e-3);
    assert!(preview.travel_secs < 0.05, "{} s", preview.travel_secs);
    // The grip press streams what was shown.
    right.grip = 1.0;
    let (_, out, sent) = rig.cycle(right);
    assert!(out.status[1].streaming);
    let sent = sent.expect("streaming commands the arm");
    let apart = (rig.endpoint(&sent) - rig.endpoint(&preview.joints)).norm();
    assert!(apart < 1e-3, "streamed {apart} m from the preview");
    assert!(
        rig.cycle(right).0[1].is_none(),
        "no preview while streaming"
    );
}

#[test]
fn absolute_mode_streams_the_previewed_posture_reached_at_the_safety_filters_speed() {
    let mut rig = Rig::new(MappingMode::Absolute);
    // Calibrate on this hand (it maps onto the neutral endpoint), then hold it 10 cm lower
    // and 10 cm nearer the body: the preview is 13 cm from where the arm is.
    let mut right = hand(0.25, 1.2, -0.3);
    right.menu = true;
    rig.cycle(right);
    right = hand(0.25, 1.1, -0.2);
    let mut preview = None;
    for _ in 0..5 {
        preview = rig.cycle(right).0[1];
    }
    let preview = preview.unwrap();
    assert!(preview.reachable(), "{preview:?}");
    let start = rig.endpoint(&rig.sim.latest_state().unwrap().right.joints);
    let shown = rig.endpoint(&preview.joints);
    assert!(
        ((shown - start).norm() - 0.13 * 2f64.sqrt()).abs() < 0.01,
        "{shown} from {start}"
    );
    assert!(preview.travel_secs > 0.1, "{} s", preview.travel_secs);

    right.grip = 1.0;
    let mut last = None;
    let mut cycles = 0;
    loop {
        let (_, out, sent) = rig.cycle(right);
        assert!(out.status[1].streaming);
        let sent = sent.unwrap();
        cycles += 1;
        if last == Some(sent) || cycles > 1000 {
            break;
        }
        last = Some(sent);
    }
    let commanded = rig.endpoint(&last.unwrap());
    let apart = (commanded - shown).norm();
    assert!(apart < 1e-3, "streams {apart} m from the preview");
    // The safety filter moves the slowest joint at its limit: the commands get there in the
    // preview's travel time, to within a cycle.
    let took = (cycles - 1) as f64 * PERIOD_SECS;
    assert!(
        (took - preview.travel_secs).abs() <= PERIOD_SECS + 1e-9,
        "took {took} s, preview said {} s",
        preview.travel_secs
    );
}

#[test]
fn a_grip_press_does_not_stream_from_a_posture_out_of_reach() {
    let mut rig = Rig::new(MappingMode::Absolute);
    let mut right = hand(0.25, 1.2, -0.3);
    right.menu = true;
    rig.cycle(right);
    // 1.5 m farther forward: beyond the workspace box and the arm's reach.
    right = hand(0.25, 1.2, -1.8);
    let mut preview = None;
    for _ in 0..5 {
        preview = rig.cycle(right).0[1];
    }
    let preview = preview.unwrap();
    assert!(
        preview.target.outside_workspace && !preview.reachable(),
        "{preview:?}"
    );
    assert!(preview.limited());
    let before = rig.sim.latest_state().unwrap().right.joints;
    right.grip = 1.0;
    let (previews, out, sent) = rig.cycle(right);
    assert!(out.status[1].engage_refused && !out.status[1].streaming);
    assert!(previews[1].is_some(), "still previewing");
    assert_eq!(sent, None, "the arm is not commanded");
    for _ in 0..20 {
        rig.cycle(right);
    }
    let after = rig.sim.latest_state().unwrap().right.joints;
    assert!((after.as_vector() - before.as_vector()).norm() < 1e-6);
    // Back within reach, a new press streams.
    right = hand(0.25, 1.2, -0.3);
    right.grip = 0.0;
    rig.cycle(right);
    right.grip = 1.0;
    let (_, out, sent) = rig.cycle(right);
    assert!(out.status[1].streaming && !out.status[1].engage_refused);
    assert!(sent.is_some());
}
