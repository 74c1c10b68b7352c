//! The scripted grab-and-place teleoperation, run in-process (`teleop_grab_and_place.rs`) and
//! through ROS (`ros_teleop.rs`): operator frames -> teleop mapping -> the command loop (IK,
//! safety) -> a link to the simulated Baxter. The right hand takes the cube to the box.

use std::sync::Arc;
use std::time::{Duration, Instant};

use embody_robot::{
    Baxter, CommandLoop, CommandLoopConfig, Hand, IkConfig, MappingMode, ObjectSupport,
    OperatorFrame, Pose, Reach, RobotLink, Side, SimLink, TeleopConfig, Teleoperator,
    base_from_stage,
};
use nalgebra::Vector3;

/// The command loop's period.
pub const PERIOD: Duration = Duration::from_millis(10);

/// How the script's time passes.
pub enum Clock {
    /// The test steps the simulator by one period per cycle (deterministic).
    FixedStep { sim: SimLink, t: f64 },
    /// Real time at 100 Hz (slower if the debug build's IK takes longer).
    RealTime { start: Instant, next: Instant },
}

impl Clock {
    pub fn real_time() -> Self {
        Self::RealTime {
            start: Instant::now(),
            next: Instant::now(),
        }
    }

    fn now(&self) -> f64 {
        match self {
            Self::FixedStep { t, .. } => *t,
            Self::RealTime { start, .. } => start.elapsed().as_secs_f64(),
        }
    }

    /// Waits for the next cycle (real time) or steps the simulation through this one.
    fn wait(&mut self) {
        match self {
            Self::FixedStep { .. } => {}
            Self::RealTime { next, .. } => {
                std::thread::sleep(next.saturating_duration_since(Instant::now()));
                *next = Instant::now().max(*next) + PERIOD;
            }
        }
    }

    fn advance(&mut self) {
        if let Self::FixedStep { sim, t } = self {
            sim.step(PERIOD.as_secs_f64());
            *t += PERIOD.as_secs_f64();
        }
    }
}

/// An operator with one hand on the right controller.
pub struct ScriptedOperator {
    command_loop: CommandLoop,
    teleop: Teleoperator,
    clock: Clock,
    head: Pose,
    hand: Hand,
    /// The hand's stage position and the endpoint's base position at the grip press.
    engage: Option<(Vector3<f64>, Vector3<f64>)>,
    scale: f64,
    /// Cycles in which the right arm's target was out of reach.
    pub unreachable_cycles: usize,
}

impl ScriptedOperator {
    /// `ik_budget`: debug builds are far slower than the 2 ms teleop budget assumes, so tests
    /// give IK time and check the behaviour, not the speed (the bench does that).
    pub fn new(
        baxter: &Baxter,
        link: Arc<dyn RobotLink>,
        clock: Clock,
        ik_budget: Duration,
    ) -> Self {
        let config = TeleopConfig {
            mode: MappingMode::Relative,
            ..TeleopConfig::for_baxter(baxter)
        };
        let loop_config = CommandLoopConfig {
            ik: IkConfig {
                time_budget: ik_budget,
                ..IkConfig::teleop()
            },
            ..CommandLoopConfig::default()
        };
        Self {
            teleop: Teleoperator::new(baxter, config, loop_config.workspace),
            command_loop: CommandLoop::new(link, baxter, loop_config),
            clock,
            head: Pose::translation(0.0, 1.6, 0.0),
            hand: Hand {
                pose: Pose::translation(0.25, 1.2, -0.35),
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

    /// One cycle.
    fn cycle(&mut self) {
        self.clock.wait();
        let state = self.command_loop.link().latest_state().unwrap();
        let t = self.clock.now();
        let frame = OperatorFrame {
            t,
            head: self.head,
            left: None,
            right: Some(self.hand),
        };
        let out = self.teleop.step(&frame, &state);
        let report = self.command_loop.cycle(Some(&out.goal), t);
        assert_eq!(report.link_error, None);
        if matches!(
            report.reach[Side::Right as usize],
            Reach::Unreachable { .. }
        ) {
            self.unreachable_cycles += 1;
        }
        self.clock.advance();
    }

    fn hold(&mut self, secs: f64) {
        for _ in 0..(secs / PERIOD.as_secs_f64()).round() as usize {
            self.cycle();
        }
    }

    /// Moves the hand over `secs` so that the endpoint's target goes to `endpoint_in_base`.
    fn move_endpoint_to(&mut self, endpoint_in_base: Vector3<f64>, secs: f64) {
        let (hand0, endpoint0) = self.engage.unwrap();
        let goal =
            hand0 + base_from_stage().inverse() * (endpoint_in_base - endpoint0) / self.scale;
        let start = self.hand.pose.translation.vector;
        let steps = (secs / PERIOD.as_secs_f64()).round() as usize;
        for k in 1..=steps {
            let s = k as f64 / steps as f64;
            let s = s * s * (3.0 - 2.0 * s); // smooth start and stop, as a hand moves
            self.hand.pose.translation.vector = start + (goal - start) * s;
            self.cycle();
        }
    }

    /// Grip to stream, over the cube, touchpad to point the gripper down, down, trigger to
    /// close, over the box, release. `sim` is the simulator behind the link, for the checks.
    pub fn grab_and_place(&mut self, sim: &SimLink) {
        self.hold(0.2);
        self.hand.grip = 1.0; // start streaming (relative, so nothing jumps)
        self.cycle();
        let endpoint = self
            .command_loop
            .link()
            .latest_state()
            .unwrap()
            .right
            .endpoint_in_base;
        self.engage = Some((
            self.hand.pose.translation.vector,
            endpoint.translation.vector,
        ));
        let scene = sim.scene().unwrap();
        let cube = scene
            .object("cube")
            .unwrap()
            .pose_in_base
            .translation
            .vector;
        let bin = scene.container.bottom_center_in_base.coords;

        self.move_endpoint_to(cube + Vector3::new(0.0, 0.0, 0.15), 3.0);
        // Gripper pointing down for the grasp (at the neutral pose, far out to the side,
        // pointing down is out of reach).
        self.hand.touchpad = true;
        self.cycle();
        self.hand.touchpad = false;
        self.cycle();
        self.hold(1.5);
        self.move_endpoint_to(cube - Vector3::new(0.0, 0.0, 0.015), 1.5);
        self.hold(1.0);
        self.hand.trigger = 1.0; // close on the cube
        self.hold(0.8);
        assert_eq!(
            sim.scene().unwrap().object("cube").unwrap().support,
            ObjectSupport::Held(Side::Right)
        );
        self.move_endpoint_to(cube + Vector3::new(0.0, 0.0, 0.2), 1.5);
        self.move_endpoint_to(bin + Vector3::new(0.0, 0.0, 0.2), 2.5);
        self.hold(1.0);
        self.hand.trigger = 0.0; // open over the box
        self.hold(1.0);
        let scene = sim.scene().unwrap();
        assert!(scene.is_in_container("cube"), "{:?}", scene.object("cube"));
    }
}
