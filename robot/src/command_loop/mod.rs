//! The one loop between every command source (teleoperation, reproduction, clearing the table,
//! the tests and the benches) and the robot: goals in, through IK, the safety filter (its
//! watchdog called every cycle) and one policy for targets out of reach, to the [`RobotLink`].
//!
//! The policy for a target out of reach is the same for every source: the arm holds at the last
//! posture that reached its target, and the cycle's report says how far the target was.
//!
//! A loop that watches the robot's continuity ([`CommandLoop::watch_continuity`]) holds the arms
//! at the first [`Discontinuity`] and drives nothing until [`CommandLoop::resume`]: a goal planned
//! from the robot's old state is not applied to a robot that restarted or jumped.

mod config;
mod goal;
mod preview;
mod report;

use std::sync::Arc;
use std::time::Instant;

pub use config::CommandLoopConfig;
pub use goal::{ArmGoal, Goal};
pub use preview::{ArmPreview, PreviewTarget};
pub use report::{CycleReport, CycleTiming, Reach};

use crate::{
    ArmCommand, ArmIk, Baxter, ContinuityMonitor, Discontinuity, IkConfig, IkError, IkTarget,
    JointCommand, JointPositions, LinkError, RobotCommand, RobotLink, RobotState, SafetyFilter,
    SafetyReport, Side, StateReceiver,
};

/// Every state the robot sends, checked for a discontinuity.
struct ContinuityWatch {
    states: StateReceiver,
    monitor: ContinuityMonitor,
    /// States the receiver had lost at the last check.
    dropped: u64,
    /// The discontinuity that holds the loop, until resumed.
    broken: Option<Discontinuity>,
}

impl ContinuityWatch {
    /// Checks the states that arrived since the last call, and the silence since the last one,
    /// at `now_secs` on the loop's clock.
    fn check(&mut self, now_secs: f64) -> Option<Discontinuity> {
        if self.broken.is_none() {
            self.broken = self.first_break(now_secs);
        }
        self.broken.clone()
    }

    fn first_break(&mut self, now_secs: f64) -> Option<Discontinuity> {
        while let Some(state) = self.states.try_recv() {
            let dropped = self.states.dropped();
            if dropped != self.dropped {
                // A gap of this process's making (the queue overflowed while the loop stalled)
                // says nothing about the robot: start again from this state.
                tracing::warn!(
                    lost = dropped - self.dropped,
                    "the command loop fell behind the robot's states; continuity is checked from now"
                );
                self.dropped = dropped;
                self.monitor.rebase(now_secs);
            }
            if let Err(broken) = self.monitor.observe(&state, now_secs) {
                return Some(broken);
            }
        }
        self.monitor.check_silence(now_secs).err()
    }
}

/// The command loop. Call [`Self::cycle`] at [`CommandLoopConfig::rate_hz`].
pub struct CommandLoop {
    link: Arc<dyn RobotLink>,
    config: CommandLoopConfig,
    safety: SafetyFilter,
    ik: [ArmIk; 2],
    /// The last solution per arm: the next solve's seed.
    seed: [Option<JointPositions>; 2],
    /// The last posture that reached its target: where an arm holds when the next is out of reach.
    last_reachable: [Option<JointPositions>; 2],
    /// The last preview's posture per arm: the next preview's seed, and the first streamed
    /// cycle's, so streaming commands what was shown.
    previewed: [Option<JointPositions>; 2],
    continuity: Option<ContinuityWatch>,
}

impl std::fmt::Debug for CommandLoop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CommandLoop")
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

impl CommandLoop {
    /// A loop that commands `link`, a robot with `baxter`'s model.
    pub fn new(link: Arc<dyn RobotLink>, baxter: &Baxter, config: CommandLoopConfig) -> Self {
        Self {
            link,
            safety: SafetyFilter::new(baxter, config.safety()),
            // A posture within the reach tolerance is followed, so no restart is tried for one.
            ik: Side::BOTH.map(|side| {
                let ik = IkConfig {
                    restart_beyond: config.reach_tolerance,
                    ..config.ik
                };
                ArmIk::new(baxter.arm(side).clone(), ik)
            }),
            config,
            seed: [None; 2],
            last_reachable: [None; 2],
            previewed: [None; 2],
            continuity: None,
        }
    }

    /// Checks every state from `states` with `monitor` (made on the loop's clock) from now on:
    /// at the first discontinuity the loop holds the arms and follows no goal until
    /// [`Self::resume`].
    pub fn watch_continuity(&mut self, states: StateReceiver, monitor: ContinuityMonitor) {
        self.continuity = Some(ContinuityWatch {
            dropped: states.dropped(),
            states,
            monitor,
            broken: None,
        });
    }

    /// The discontinuity that holds the loop, if one does.
    pub fn discontinuity(&self) -> Option<&Discontinuity> {
        self.continuity.as_ref()?.broken.as_ref()
    }

    /// Follows goals again after a discontinuity, from `now_secs` on the loop's clock, with the
    /// robot's next state as the new reference (what arrived meanwhile is discarded).
    pub fn resume(&mut self, now_secs: f64) {
        if let Some(watch) = &mut self.continuity {
            while watch.states.try_recv().is_some() {}
            watch.dropped = watch.states.dropped();
            watch.monitor.rebase(now_secs);
            watch.broken = None;
        }
        self.forget();
    }

    /// The settings.
    pub fn config(&self) -> &CommandLoopConfig {
        &self.config
    }

    /// The link commands go through.
    pub fn link(&self) -> &Arc<dyn RobotLink> {
        &self.link
    }

    /// One cycle at `now_secs` (the clock the goals are stamped on): `goal` through IK and the
    /// safety filter to the link. `None`, or a goal older than the timeout, holds once the
    /// watchdog fires.
    pub fn cycle(&mut self, goal: Option<&Goal>, now_secs: f64) -> CycleReport {
        let mut report = CycleReport {
            sent: None,
            reach: [Reach::NoTarget; 2],
            safety: SafetyReport::default(),
            stale_goal: false,
            link_error: None,
            discontinuity: None,
            timing: CycleTiming::default(),
        };
        if let Some(watch) = &mut self.continuity {
            let was_broken = watch.broken.is_some();
            report.discontinuity = watch.check(now_secs);
            if report.discontinuity.is_some() {
                if !was_broken {
                    // Once: the arms hold where they are, and nothing is streamed after.
                    report.link_error = self.hold().err();
                    report.sent = Some(RobotCommand::HOLD);
                }
                return report;
            }
        }
        let fresh =
            goal.filter(|g| now_secs - g.stamp_secs <= self.config.goal_timeout.as_secs_f64());
        let Some(state) = self.link.latest_state() else {
            return report;
        };
        let Some(goal) = fresh else {
            report.stale_goal = goal.is_some();
            self.forget();
            if let Some(hold) = self.safety.watchdog(now_secs) {
                report.safety.watchdog = true;
                report.link_error = self.link.send(&hold).err();
                report.sent = Some(hold);
            }
            return report;
        };
        let started = Instant::now();
        let mut command = RobotCommand {
            head: goal.head,
            ..RobotCommand::HOLD
        };
        for side in Side::BOTH {
            let (joints, reach) = self.resolve(side, &goal.arms[side as usize], &state);
            report.reach[side as usize] = reach;
            *command.arm_mut(side) = ArmCommand {
                joints,
                gripper: goal.grippers[side as usize],
            };
        }
        let solved = Instant::now();
        let (safe, safety) = self.safety.filter(&command, &state, now_secs);
        report.safety = safety;
        report.link_error = self.link.send(&safe).err();
        report.sent = Some(safe);
        report.timing = CycleTiming {
            ik_secs: solved.duration_since(started).as_secs_f64(),
            command_secs: solved.elapsed().as_secs_f64(),
        };
        report
    }

    /// The posture `side`'s arm would be commanded if it streamed to `target` now, with the
    /// robot at `state`. Call it each cycle the arm does not stream; the first streamed cycle
    /// starts from the last preview.
    pub fn preview(
        &mut self,
        side: Side,
        target: &PreviewTarget,
        state: &RobotState,
    ) -> ArmPreview {
        let i = side as usize;
        let now = state.arm(side).joints;
        let seed = self.previewed[i].unwrap_or(now);
        let (joints, reach) = self.solve(side, &IkTarget::Pose(target.endpoint_in_base), &seed);
        let joints = joints.unwrap_or(seed);
        self.previewed[i] = Some(joints);
        ArmPreview {
            target: *target,
            joints,
            reach,
            travel_secs: self.safety.travel_secs(side, &now, &joints),
        }
    }

    /// Holds both arms now, whatever the goal was (stop, the end of a task).
    pub fn hold(&mut self) -> Result<(), LinkError> {
        self.forget();
        self.link.send(&RobotCommand::HOLD)
    }

    fn forget(&mut self) {
        self.seed = [None; 2];
        self.last_reachable = [None; 2];
        self.previewed = [None; 2];
    }

    fn resolve(&mut self, side: Side, goal: &ArmGoal, state: &RobotState) -> (JointCommand, Reach) {
        let i = side as usize;
        let target = match goal {
            ArmGoal::Hold => {
                self.seed[i] = None;
                self.last_reachable[i] = None;
                return (JointCommand::Hold, Reach::NoTarget);
            }
            ArmGoal::Joints(q) => {
                self.seed[i] = Some(*q);
                self.last_reachable[i] = Some(*q);
                return (JointCommand::Position(*q), Reach::NoTarget);
            }
            ArmGoal::Endpoint(target) => target,
        };
        let hold_last = self.last_reachable[i].map_or(JointCommand::Hold, JointCommand::Position);
        let seed = self.seed[i]
            .or(self.previewed[i].take())
            .unwrap_or(state.arm(side).joints);
        let (posture, reach) = self.solve(side, target, &seed);
        let Some(posture) = posture else {
            return (hold_last, reach);
        };
        // The next solve starts here even when it is out of reach, so that a target just past
        // one cycle's iterations is reached over the next few.
        self.seed[i] = Some(posture);
        if matches!(reach, Reach::Reached { .. }) {
            self.last_reachable[i] = Some(posture);
            (JointCommand::Position(posture), reach)
        } else {
            (hold_last, reach)
        }
    }

    /// IK for `target` from `seed` (pulled toward it), judged by the reach tolerance: the
    /// posture found (the closest when out of reach; `None` when the input was not finite).
    fn solve(
        &mut self,
        side: Side,
        target: &IkTarget,
        seed: &JointPositions,
    ) -> (Option<JointPositions>, Reach) {
        let i = side as usize;
        // An arm that has reached a target since it last held follows the stream from where it
        // is: a restart would take it to another family of postures, sweeping the hand (and
        // what it holds) across the workspace on the way.
        let solved = if self.last_reachable[i].is_some() {
            self.ik[i].solve_seeded(target, seed, seed)
        } else {
            self.ik[i].solve(target, seed, seed)
        };
        let (posture, position_error_m, orientation_error_rad) = match solved {
            Ok(s) => (s.joints, s.position_error_m, s.orientation_error_rad),
            Err(IkError::Unreachable {
                closest,
                position_error_m,
                orientation_error_rad,
            }) => (closest, position_error_m, orientation_error_rad),
            Err(IkError::NonFinite) => return (None, Reach::NonFinite),
        };
        let (position_tolerance, orientation_tolerance) = self.config.reach_tolerance;
        let reach = if position_error_m <= position_tolerance
            && orientation_error_rad <= orientation_tolerance
        {
            Reach::Reached {
                position_error_m,
                orientation_error_rad,
            }
        } else {
            Reach::Unreachable {
                position_error_m,
                orientation_error_rad,
            }
        };
        (Some(posture), reach)
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;
    use crate::{
        ContinuityLimits, IkConfig, IkTarget, Pose, SimBaxter, SimConfig, SimLink, StateStream,
        gripper_pointing_down,
    };
    use nalgebra::Point3;

    fn setup(rate_hz: f64) -> (SimLink, CommandLoop, Baxter) {
        let baxter = Baxter::embedded().unwrap();
        let link = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
        // The answer, not the speed, is tested: a budget a debug build never runs out of.
        let config = CommandLoopConfig {
            ik: IkConfig {
                time_budget: Duration::from_secs(1),
                ..IkConfig::default()
            },
            ..CommandLoopConfig::at_rate(rate_hz)
        };
        let command_loop = CommandLoop::new(Arc::new(link.clone()), &baxter, config);
        (link, command_loop, baxter)
    }

    fn right_to(target: IkTarget, stamp_secs: f64) -> Goal {
        let mut goal = Goal::hold(stamp_secs);
        *goal.arm_mut(Side::Right) = ArmGoal::Endpoint(target);
        goal
    }

    #[test]
    fn an_unreachable_target_holds_at_the_last_reachable_posture() {
        let (link, mut command_loop, _) = setup(100.0);
        let state = link.latest_state().unwrap();
        let here = state.right.endpoint_in_base;
        let near = Pose::from_parts(
            (here.translation.vector + nalgebra::Vector3::new(0.0, 0.0, 0.02)).into(),
            here.rotation,
        );
        let report = command_loop.cycle(Some(&right_to(IkTarget::Pose(near), 0.0)), 0.0);
        assert!(
            matches!(report.reach[1], Reach::Reached { .. }),
            "{report:?}"
        );
        let JointCommand::Position(reached) = report.sent.unwrap().right.joints else {
            panic!("not commanded: {report:?}");
        };
        let far = IkTarget::Position(Point3::new(3.0, -3.0, 0.0));
        let report = command_loop.cycle(Some(&right_to(far, 0.01)), 0.01);
        let Reach::Unreachable {
            position_error_m, ..
        } = report.reach[1]
        else {
            panic!("{report:?}");
        };
        assert!(position_error_m > 2.0, "{position_error_m}");
        // Held where the last reachable target put it (the safety filter limits the step from
        // the measured posture toward it).
        let JointCommand::Position(held) = report.sent.unwrap().right.joints else {
            panic!("{report:?}");
        };
        assert!((held.as_vector() - reached.as_vector()).norm() < 0.05);
        let nan = IkTarget::Position(Point3::new(f64::NAN, 0.0, 0.0));
        let report = command_loop.cycle(Some(&right_to(nan, 0.02)), 0.02);
        assert_eq!(report.reach[1], Reach::NonFinite);
    }

    #[test]
    fn a_stale_goal_holds_the_arms_once() {
        let (link, mut command_loop, _) = setup(100.0);
        let target = Pose::from_parts(
            Point3::new(0.6, -0.4, 0.1).coords.into(),
            gripper_pointing_down(0.0),
        );
        let goal = right_to(IkTarget::Pose(target), 0.0);
        let report = command_loop.cycle(Some(&goal), 0.0);
        assert!(report.sent.is_some());
        link.step(0.01);
        // The same goal, 50 ms and then 150 ms later: followed, then past the 100 ms timeout.
        assert!(!command_loop.cycle(Some(&goal), 0.05).stale_goal);
        let report = command_loop.cycle(Some(&goal), 0.16);
        assert!(report.stale_goal);
        assert!(report.safety.watchdog);
        assert_eq!(report.sent, Some(RobotCommand::HOLD));
        let again = command_loop.cycle(Some(&goal), 0.17);
        assert_eq!(again.sent, None, "held once, then quiet");
    }

    #[test]
    fn a_restarted_robot_holds_the_loop_until_resumed() {
        let (link, mut command_loop, baxter) = setup(10.0);
        link.calibrate_gripper(Side::Right).unwrap();
        command_loop.watch_continuity(
            link.stream_states(100),
            ContinuityMonitor::new(&baxter, ContinuityLimits::default(), 0.0),
        );
        let far = JointPositions::from_vector(
            link.latest_state()
                .unwrap()
                .right
                .joints
                .as_vector()
                .add_scalar(0.8),
        );
        let mut goal = Goal::hold(0.0);
        *goal.arm_mut(Side::Right) = ArmGoal::Joints(far);
        let now = std::cell::Cell::new(0.0);
        let cycle = |command_loop: &mut CommandLoop, goal: &Goal| {
            for _ in 0..10 {
                link.step(0.01);
            }
            now.set(now.get() + 0.1);
            command_loop.cycle(
                Some(&Goal {
                    stamp_secs: now.get(),
                    ..*goal
                }),
                now.get(),
            )
        };
        for _ in 0..10 {
            let report = cycle(&mut command_loop, &goal);
            assert_eq!(report.discontinuity, None);
        }
        let moved = link.latest_state().unwrap().right.joints;
        // The robot restarts: neutral pose, grippers uncalibrated.
        link.with_sim(|sim| *sim = SimBaxter::new(baxter.clone(), SimConfig::default()));
        let report = cycle(&mut command_loop, &goal);
        assert!(
            matches!(report.discontinuity, Some(Discontinuity::JointJump { .. })),
            "{report:?}"
        );
        assert_eq!(report.sent, Some(RobotCommand::HOLD));
        let fresh = link.latest_state().unwrap().right.joints;
        assert!((fresh.as_vector() - moved.as_vector()).abs().max() > 0.3);
        // Held: the fresh arm is not driven toward the goal, cycle after cycle.
        for _ in 0..5 {
            let report = cycle(&mut command_loop, &goal);
            assert!(report.discontinuity.is_some());
            assert_eq!(report.sent, None);
        }
        let still = link.latest_state().unwrap().right.joints;
        assert!((still.as_vector() - fresh.as_vector()).norm() < 1e-9);
        command_loop.resume(now.get());
        let report = cycle(&mut command_loop, &goal);
        assert_eq!(report.discontinuity, None);
        assert!(matches!(
            report.sent.unwrap().right.joints,
            JointCommand::Position(_)
        ));
    }

    #[test]
    fn a_slow_loop_moves_as_far_per_cycle_as_its_rate_allows() {
        // At 10 Hz a cycle may move 100 ms of the velocity limit, ten times a 100 Hz cycle.
        let step_at = |rate_hz: f64| {
            let (link, mut command_loop, _) = setup(rate_hz);
            let start = link.latest_state().unwrap().right.joints;
            let far = JointPositions::from_vector(start.as_vector().add_scalar(1.0));
            let mut goal = Goal::hold(0.0);
            *goal.arm_mut(Side::Right) = ArmGoal::Joints(far);
            command_loop.cycle(Some(&goal), 0.0);
            let period = 1.0 / rate_hz;
            let report = command_loop.cycle(
                Some(&Goal {
                    stamp_secs: period,
                    ..goal
                }),
                period,
            );
            let JointCommand::Position(q) = report.sent.unwrap().right.joints else {
                panic!("{report:?}");
            };
            (q.as_vector() - start.as_vector()).abs().max()
        };
        let (fast, slow) = (step_at(100.0), step_at(10.0));
        assert!(slow > 5.0 * fast, "10 Hz step {slow}, 100 Hz step {fast}");
    }

    #[test]
    fn an_arm_following_its_targets_holds_rather_than_jump_to_another_posture() {
        // The left arm reaching across to the right with its shoulder (s0) and wrist roll (w2)
        // at their limits, as the learned handover left it (issue 23) when pointing down was the
        // other half turn (yaw π): 2 cm further, pointing down so, is out of this posture's reach
        // but not of the arm's.
        let (link, mut command_loop, baxter) = setup(100.0);
        let across =
            JointPositions::from_array([-1.7017, 0.4188, 2.2250, 1.2621, -2.2491, 1.9983, -3.059]);
        let here = baxter.endpoint_in_base(Side::Left, &across);
        let aside = Pose::from_parts(
            (here.translation.vector - nalgebra::Vector3::y() * 0.02).into(),
            gripper_pointing_down(std::f64::consts::PI),
        );
        let mut ik = ArmIk::new(baxter.arm(Side::Left).clone(), command_loop.config.ik);
        let elsewhere = ik.solve(&IkTarget::Pose(aside), &across, &across).unwrap();
        assert!((elsewhere.joints.as_vector() - across.as_vector()).norm() > 3.0);
        // The arm follows its targets to `across` ...
        let mut goal = Goal::hold(0.0);
        *goal.arm_mut(Side::Left) = ArmGoal::Joints(across);
        for i in 0..300 {
            let now = f64::from(i) * 0.01;
            command_loop.cycle(
                Some(&Goal {
                    stamp_secs: now,
                    ..goal
                }),
                now,
            );
            link.step(0.01);
        }
        // ... and then holds there: the restart's posture lies more than 3 rad away.
        *goal.arm_mut(Side::Left) = ArmGoal::Endpoint(IkTarget::Pose(aside));
        let report = command_loop.cycle(
            Some(&Goal {
                stamp_secs: 3.0,
                ..goal
            }),
            3.0,
        );
        assert!(
            matches!(report.reach[0], Reach::Unreachable { .. }),
            "{report:?}"
        );
        let JointCommand::Position(held) = report.sent.unwrap().left.joints else {
            panic!("{report:?}");
        };
        assert!(
            (held.as_vector() - across.as_vector()).norm() < 0.01,
            "{held:?}"
        );
    }
}
