//! One teleop cycle for both arms (mapping, then the command loop: IK warm-started, the safety
//! filter, the send to the simulator's link) on a 20 s stream of
//! operator frames at 100 Hz, both hands streaming and moving with the grippers pointing down,
//! the simulated Baxter following.
//!
//! Prints the per-cycle time distribution and, as the reference, `k`'s `JacobianIkSolver`
//! solving the same two arm targets from the same seeds (IK alone, without mapping or safety).
//! Then runs criterion on the cycle.

#![allow(clippy::expect_used)] // Set-up of our own fixtures; a failure is a broken build.

mod common;

use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use embody_robot::{
    ArmIk, Baxter, CommandLoop, CommandLoopConfig, CycleReport, Hand, IkConfig, IkTarget,
    JointCommand, JointPositions, MappingMode, OperatorFrame, Pose, Reach, RobotCommand, RobotLink,
    RobotState, Side, SimBaxter, SimConfig, SimLink, TeleopConfig, Teleoperator,
    gripper_pointing_down,
};
use k::InverseKinematicsSolver;
use nalgebra::{UnitQuaternion, Vector3};

const DT: f64 = 0.01;
const CYCLES: usize = 2000;

/// Both hands tracing slow horizontal circles (6 cm radius, rising and falling 4 cm) in front
/// of the operator, as when moving over a table; grip pressed from frame 1 and touchpad clicked
/// at frame 2 (gripper pointing down).
fn frame(i: usize) -> OperatorFrame {
    let t = i as f64 * DT;
    let hand = |x: f64, phase: f64| {
        let (s, c) = (t * 1.5 + phase).sin_cos();
        Hand {
            pose: Pose::from_parts(
                Vector3::new(x + 0.06 * c, 1.2 + 0.04 * s, -0.35 + 0.06 * s).into(),
                UnitQuaternion::from_euler_angles(0.2 * s, 0.1 * c, 0.0),
            ),
            grip: if i == 0 { 0.0 } else { 1.0 },
            trigger: 0.0,
            touchpad: i == 2,
            menu: false,
        }
    };
    OperatorFrame {
        t,
        head: Pose::translation(0.0, 1.6, 0.0),
        left: Some(hand(-0.2, 0.0)),
        right: Some(hand(0.2, 1.0)),
    }
}

struct Rig {
    link: SimLink,
    teleop: Teleoperator,
    command_loop: CommandLoop,
    baxter: Baxter,
}

/// The rig, with both arms first brought from the neutral posture (far out to the sides) to a
/// working posture in front, joints well inside their ranges, as an operator would start.
fn rig() -> Rig {
    let baxter = Baxter::embedded().expect("embedded URDF");
    let config = TeleopConfig {
        mode: MappingMode::Relative,
        ..TeleopConfig::for_baxter(&baxter)
    };
    let loop_config = CommandLoopConfig::default();
    let link = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
    let mut start = RobotCommand::HOLD;
    for side in Side::BOTH {
        // Neutral, but with the shoulder turned to face forward (the arm mounts point 45° out),
        // every joint well inside its range.
        let mut front = Baxter::neutral(side).to_array();
        front[0] = if side == Side::Left { -0.785 } else { 0.785 };
        let front = JointPositions::from_array(front);
        // Then the endpoint drawn in to 0.65 m in front, pointing down, away from the reach
        // boundary.
        let y = if side == Side::Left { 0.3 } else { -0.3 };
        let config = IkConfig {
            restarts: 0,
            ..IkConfig::default()
        };
        let mut ik = ArmIk::new(baxter.arm(side).clone(), config);
        let target = IkTarget::Pose(Pose::from_parts(
            Vector3::new(0.65, y, 0.05).into(),
            gripper_pointing_down(0.0),
        ));
        let joints = ik
            .solve(&target, &front, &front)
            .expect("working posture in reach")
            .joints;
        start.arm_mut(side).joints = JointCommand::Position(joints);
    }
    for _ in 0..800 {
        let _ = link.send(&start);
        link.step(DT);
    }
    Rig {
        teleop: Teleoperator::new(&baxter, config, loop_config.workspace),
        command_loop: CommandLoop::new(Arc::new(link.clone()), &baxter, loop_config),
        link,
        baxter,
    }
}

fn cycle(rig: &mut Rig, i: usize, state: &RobotState) -> CycleReport {
    let out = rig.teleop.step(&frame(i), state);
    rig.command_loop.cycle(Some(&out.goal), i as f64 * DT)
}

fn percentile(sorted: &[Duration], p: usize) -> f64 {
    sorted[(sorted.len() * p / 100).min(sorted.len() - 1)].as_secs_f64() * 1e6
}

fn k_arm(side: Side) -> k::SerialChain<f64> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/baxter/baxter.urdf");
    let chain = k::Chain::<f64>::from_urdf_file(path).expect("Baxter URDF loads in k");
    let end = chain
        .find(&format!("{}_endpoint", side.name()))
        .expect("endpoint joint");
    k::SerialChain::from_end(end)
}

fn bench(c: &mut Criterion) {
    let mut rig = rig();
    let k_arms = Side::BOTH.map(k_arm);
    let k_solver = k::JacobianIkSolver::new(1e-3, 1e-2, 0.5, 100);
    let mut ours = Vec::with_capacity(CYCLES);
    let mut theirs = Vec::with_capacity(CYCLES);
    let mut k_failures = 0;
    let mut unreachable = 0;
    for i in 0..CYCLES {
        let state = rig.link.latest_state().expect("sim state");
        let start = Instant::now();
        let report = cycle(&mut rig, i, &state);
        ours.push(start.elapsed());
        unreachable += report
            .reach
            .iter()
            .filter(|r| matches!(r, Reach::Unreachable { .. }))
            .count();
        let sent = report.sent.unwrap_or(RobotCommand::HOLD);

        // The reference: k solving the same IK targets from the same seeds.
        let mut k_time = Duration::ZERO;
        for side in Side::BOTH {
            if let JointCommand::Position(q) = sent.arm(side).joints {
                let target = rig.baxter.endpoint_in_base(side, &q);
                let arm = &k_arms[side as usize];
                arm.set_joint_positions_clamped(&state.arm(side).joints.to_array());
                let target = common::k_pose(&target);
                let start = Instant::now();
                if k_solver.solve(arm, &target).is_err() {
                    k_failures += 1;
                }
                k_time += start.elapsed();
            }
        }
        theirs.push(k_time);
        rig.link.step(DT);
    }
    ours.sort();
    theirs.sort();
    println!("\n| both arms, per 100 Hz cycle | median | p99 | max |");
    println!("|---|---|---|---|");
    println!(
        "| embody: mapping + command loop (IK, safety, send) | {:.1} µs | {:.1} µs | {:.1} µs |",
        percentile(&ours, 50),
        percentile(&ours, 99),
        ours[ours.len() - 1].as_secs_f64() * 1e6
    );
    println!(
        "| k: IK alone, same targets and seeds | {:.1} µs | {:.1} µs | {:.1} µs |",
        percentile(&theirs, 50),
        percentile(&theirs, 99),
        theirs[theirs.len() - 1].as_secs_f64() * 1e6
    );
    println!(
        "ratio k / embody: median {:.1}x, p99 {:.1}x; unreachable arm-cycles: embody {unreachable}, k failures {k_failures} of {}\n",
        percentile(&theirs, 50) / percentile(&ours, 50),
        percentile(&theirs, 99) / percentile(&ours, 99),
        2 * CYCLES
    );

    // Criterion on the cycle alone (the robot state held fixed), after the frames that press the
    // grip and the touchpad, so every measured cycle streams with the gripper pointing down.
    let mut rig = self::rig();
    let state = rig.link.latest_state().expect("sim state");
    for i in 0..3 {
        cycle(&mut rig, i, &state);
    }
    let mut k = 0;
    c.bench_function("teleop_cycle_both_arms", |b| {
        b.iter(|| {
            k += 1;
            black_box(cycle(&mut rig, 3 + k % (CYCLES - 3), &state))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
