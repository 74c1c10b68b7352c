//! The scripted grab-and-place teleoperation (the library's [`ScriptedOperator`]), run in-process (`teleop_grab_and_place.rs`) and
//! through ROS (`ros_teleop.rs`): operator frames -> teleop mapping -> the command loop (IK,
//! safety) -> a link to the simulated Baxter. The right hand takes the cube to the box.

use std::sync::Arc;
use std::time::{Duration, Instant};

use embody_robot::{
    Baxter, BothHands, CommandLoop, CommandLoopConfig, GrabAndPlace, Handover, IkConfig,
    MappingMode, ObjectSupport, OperatorAction, OperatorFrame, Pose, Reach, RobotLink, RobotState,
    SceneSetup, ScriptedOperator, Side, SimBaxter, SimConfig, SimLink, Stack, StackObject,
    TeleopConfig, Teleoperator,
};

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

/// The library's scripted operator with one hand on the right controller, its frames through
/// the teleop mapping and the command loop.
pub struct ScriptedTeleop {
    command_loop: CommandLoop,
    teleop: Teleoperator,
    clock: Clock,
    operator: Option<ScriptedOperator>,
    scale: f64,
    /// Cycles in which an arm's target was out of reach.
    pub unreachable_cycles: usize,
    /// The largest distance, metres, of an out-of-reach target from the posture held instead.
    pub worst_unreachable_m: f64,
}

impl ScriptedTeleop {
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
            operator: None,
            scale: config.scale,
            unreachable_cycles: 0,
            worst_unreachable_m: 0.0,
        }
    }

    /// The operator on a simulator of `config` in this process, its grippers calibrated,
    /// stepped one period per cycle, with IK given 1 s; and the simulator, for the checks.
    pub fn in_process(config: SimConfig) -> (Self, SimLink) {
        let baxter = Baxter::embedded().unwrap();
        let sim = SimLink::new(SimBaxter::new(baxter.clone(), config));
        sim.calibrate_gripper(Side::Right).unwrap();
        sim.calibrate_gripper(Side::Left).unwrap();
        let clock = Clock::FixedStep {
            sim: sim.clone(),
            t: 0.0,
        };
        let operator = Self::new(
            &baxter,
            Arc::new(sim.clone()),
            clock,
            Duration::from_secs(1),
        );
        (operator, sim)
    }

    /// One cycle with the frame `frame_of` gives for the time and the robot's state; `false`
    /// once it gives none.
    fn cycle(
        &mut self,
        mut frame_of: impl FnMut(f64, &RobotState) -> Option<OperatorFrame>,
    ) -> bool {
        self.clock.wait();
        let state = self.command_loop.link().latest_state().unwrap();
        let t = self.clock.now();
        let Some(frame) = frame_of(t, &state) else {
            return false;
        };
        let out = self.teleop.step(&frame, &state);
        let report = self.command_loop.cycle(Some(&out.goal), t);
        assert_eq!(report.link_error, None);
        let misses = report.reach.iter().filter_map(|reach| match reach {
            Reach::Unreachable {
                position_error_m, ..
            } => Some(*position_error_m),
            _ => None,
        });
        let worst = misses.fold(None, |worst: Option<f64>, e| {
            Some(worst.map_or(e, |w| w.max(e)))
        });
        if let Some(worst) = worst {
            self.unreachable_cycles += 1;
            self.worst_unreachable_m = self.worst_unreachable_m.max(worst);
        }
        self.clock.advance();
        true
    }

    /// An operator's hand at rest, by the body.
    fn hand_operator(&self, side: Side, actions: Vec<OperatorAction>) -> ScriptedOperator {
        let x = match side {
            Side::Right => 0.25,
            Side::Left => -0.25,
        };
        ScriptedOperator::new(
            side,
            self.scale,
            Pose::translation(0.0, 1.6, 0.0),
            Pose::translation(x, 1.2, -0.35),
            actions,
        )
    }

    /// Runs `actions` to their end.
    fn run(&mut self, actions: Vec<OperatorAction>) {
        match &mut self.operator {
            Some(operator) => operator.then(actions),
            None => self.operator = Some(self.hand_operator(Side::Right, actions)),
        }
        let mut operator = self.operator.take();
        while self.cycle(|t, state| operator.as_mut().and_then(|o| o.frame(t, state))) {}
        self.operator = operator;
    }

    /// The handover (`assets/tasks/handover.toml`) of the object `cube`, both hands: the right
    /// picks it and holds it up at `meet`, the left takes it there, the right lets go, the left
    /// takes it to the box. `sim` is the simulator behind the link, for the checks.
    pub fn handover(&mut self, sim: &SimLink, meet: nalgebra::Point3<f64>) {
        let scene = sim.scene().unwrap();
        let cube = scene.object("cube").unwrap().centre();
        let task = Handover::plain(cube, meet, scene.container.bottom_center_in_base);
        let (right, left) = task.actions();
        let mut both = BothHands {
            right: self.hand_operator(Side::Right, right),
            left: self.hand_operator(Side::Left, left),
        };
        let support = || sim.scene().unwrap().object("cube").unwrap().support;
        let mut supports = vec![support()];
        while self.cycle(|t, state| both.frame(t, state)) {
            if supports.last() != Some(&support()) {
                supports.push(support());
            }
        }
        assert!(both.is_done());
        // Held by the right, then by the left (which closed while the right held it), then in
        // the box.
        let held = [
            ObjectSupport::Held(Side::Right),
            ObjectSupport::Held(Side::Left),
        ];
        let i = supports.iter().position(|s| *s == held[0]).unwrap();
        assert_eq!(supports[i + 1], held[1], "{supports:?}");
        let scene = sim.scene().unwrap();
        assert!(
            scene.is_in_container("cube"),
            "{supports:?} {:?}",
            scene.object("cube")
        );
    }

    /// Grip to stream, over the cube, touchpad to point the gripper down (at the neutral pose,
    /// far out to the side, pointing down is out of reach), down, trigger to close, over the
    /// box, release. `sim` is the simulator behind the link, for the checks.
    pub fn grab_and_place(&mut self, sim: &SimLink) {
        let scene = sim.scene().unwrap();
        let cube = scene.object("cube").unwrap().centre();
        let task = GrabAndPlace::plain(cube, scene.container.bottom_center_in_base);
        self.run(task.pick());
        assert_eq!(
            sim.scene().unwrap().object("cube").unwrap().support,
            ObjectSupport::Held(Side::Right)
        );
        self.run(task.place());
        let scene = sim.scene().unwrap();
        assert!(scene.is_in_container("cube"), "{:?}", scene.object("cube"));
    }

    /// The stack task (`assets/tasks/stack.toml`) on the objects `a`, `b` and `c`: A onto B,
    /// then C onto A. `sim` is the simulator behind the link, for the checks.
    pub fn stack(&mut self, sim: &SimLink) {
        let scene = sim.scene().unwrap();
        let object = |name: &str| {
            let o = scene.object(name).unwrap();
            StackObject {
                centre: o.centre(),
                height_m: o.size.z,
            }
        };
        let task = Stack::plain(object("a"), object("b"), object("c"));
        let support = |name: &str| sim.scene().unwrap().object(name).unwrap().support;
        self.run(task.first.pick());
        assert_eq!(support("a"), ObjectSupport::Held(Side::Right));
        self.run(task.first.place());
        assert_eq!(support("a"), ObjectSupport::OnObject);
        self.run(task.second.pick());
        assert_eq!(support("c"), ObjectSupport::Held(Side::Right));
        self.run(task.second.place());
        let scene = sim.scene().unwrap();
        let [a, b, c] = ["a", "b", "c"].map(|n| scene.object(n).unwrap().clone());
        assert!(scene.is_on("a", "b"), "A on B: {a:?} {b:?}");
        assert!(scene.is_on("c", "a"), "C on A: {c:?} {a:?}");
    }
}
