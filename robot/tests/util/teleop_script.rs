//! The scripted grab-and-place teleoperation (the library's [`ScriptedOperator`]), run in-process (`teleop_grab_and_place.rs`) and
//! through ROS (`ros_teleop.rs`): operator frames -> teleop mapping -> the command loop (IK,
//! safety) -> a link to the simulated Baxter. The right hand takes the cube to the box.

use std::sync::Arc;
use std::time::{Duration, Instant};

use embody_robot::{
    Baxter, CommandLoop, CommandLoopConfig, GrabAndPlace, IkConfig, MappingMode, ObjectSupport,
    OperatorAction, Pose, Reach, RobotLink, ScriptedOperator, Side, SimBaxter, SimConfig, SimLink,
    Stack, StackObject, TeleopConfig, Teleoperator,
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
    /// Cycles in which the right arm's target was out of reach.
    pub unreachable_cycles: usize,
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
        }
    }

    /// The operator on a simulator of `config` in this process, its right gripper calibrated,
    /// stepped one period per cycle, with IK given 1 s; and the simulator, for the checks.
    pub fn in_process(config: SimConfig) -> (Self, SimLink) {
        let baxter = Baxter::embedded().unwrap();
        let sim = SimLink::new(SimBaxter::new(baxter.clone(), config));
        sim.calibrate_gripper(Side::Right).unwrap();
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

    /// One cycle; `false` once the operator has done every action.
    fn cycle(&mut self) -> bool {
        self.clock.wait();
        let state = self.command_loop.link().latest_state().unwrap();
        let t = self.clock.now();
        let Some(frame) = self.operator.as_mut().and_then(|o| o.frame(t, &state)) else {
            return false;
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
        true
    }

    /// Runs `actions` to their end.
    fn run(&mut self, actions: Vec<OperatorAction>) {
        match &mut self.operator {
            Some(operator) => operator.then(actions),
            None => {
                self.operator = Some(ScriptedOperator::new(
                    Side::Right,
                    self.scale,
                    Pose::translation(0.0, 1.6, 0.0),
                    Pose::translation(0.25, 1.2, -0.35),
                    actions,
                ));
            }
        }
        while self.cycle() {}
    }

    /// Grip to stream, over the cube, touchpad to point the gripper down (at the neutral pose,
    /// far out to the side, pointing down is out of reach), down, trigger to close, over the
    /// box, release. `sim` is the simulator behind the link, for the checks.
    pub fn grab_and_place(&mut self, sim: &SimLink) {
        let scene = sim.scene().unwrap();
        let cube = scene
            .object("cube")
            .unwrap()
            .pose_in_base
            .translation
            .vector;
        let task = GrabAndPlace::plain(cube.into(), scene.container.bottom_center_in_base);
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
                centre: o.pose_in_base.translation.vector.into(),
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
