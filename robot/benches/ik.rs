#![allow(clippy::expect_used)] // Set-up of our own fixtures; a failure is a broken build.

//! Embody's arm IK against `k`'s `JacobianIkSolver` on the same 1000 reachable targets (forward
//! kinematics of random configurations of Baxter's left arm), warm (seed within ±0.1 rad of the
//! answer, as in teleop) and cold (seed at the neutral posture).
//!
//! Prints a table of success rate (1 mm and 0.01 rad, checked by forward kinematics) and
//! per-solve times, then runs criterion on single solves cycling through the targets.

mod common;

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use embody_robot::{ArmChain, ArmIk, Baxter, IkConfig, IkTarget, JointPositions, Pose, Side};
use k::InverseKinematicsSolver;
use nalgebra::SVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const TARGETS: usize = 1000;
const SUCCESS_M: f64 = 1e-3;
const SUCCESS_RAD: f64 = 0.01;

struct Case {
    target: Pose,
    warm_seed: JointPositions,
}

fn cases(chain: &ArmChain) -> Vec<Case> {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let (lo, hi) = (*chain.lower_limits(), *chain.upper_limits());
    (0..TARGETS)
        .map(|_| {
            let truth = SVector::<f64, 7>::from_fn(|i, _| rng.random_range(lo[i]..=hi[i]));
            let noise = SVector::<f64, 7>::from_fn(|_, _| rng.random_range(-0.1..=0.1));
            Case {
                target: chain.forward(&truth),
                warm_seed: JointPositions::from_vector(chain.clamp(&(truth + noise))),
            }
        })
        .collect()
}

fn reached(chain: &ArmChain, joints: &SVector<f64, 7>, target: &Pose) -> bool {
    let pose = chain.forward(joints);
    (pose.translation.vector - target.translation.vector).norm() <= SUCCESS_M
        && pose.rotation.angle_to(&target.rotation) <= SUCCESS_RAD
}

/// `k`'s solver on the same URDF and endpoint.
struct KSolver {
    arm: k::SerialChain<f64>,
    solver: k::JacobianIkSolver<f64>,
}

impl KSolver {
    fn new() -> Self {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/baxter/baxter.urdf");
        let chain = k::Chain::<f64>::from_urdf_file(path).expect("Baxter URDF loads in k");
        let end = chain.find("left_endpoint").expect("left_endpoint joint");
        let arm = k::SerialChain::from_end(end);
        // Tolerances equal to the success criterion; 100 iterations instead of the default 10,
        // so that k gets every chance to converge.
        let solver = k::JacobianIkSolver::new(SUCCESS_M, SUCCESS_RAD, 0.5, 100);
        Self { arm, solver }
    }

    fn solve(&self, seed: &JointPositions, target: &Pose) -> Option<SVector<f64, 7>> {
        self.arm.set_joint_positions_clamped(&seed.to_array());
        let k_target = common::k_pose(target);
        self.solver.solve(&self.arm, &k_target).ok()?;
        Some(SVector::from_iterator(self.arm.joint_positions()))
    }
}

struct Row {
    success: f64,
    median: Duration,
    p99: Duration,
    mean: Duration,
}

fn measure(
    chain: &ArmChain,
    cases: &[Case],
    mut solve: impl FnMut(&Case) -> Option<SVector<f64, 7>>,
) -> Row {
    let mut times = Vec::with_capacity(cases.len());
    let mut ok = 0;
    for case in cases {
        let start = Instant::now();
        let joints = solve(case);
        times.push(start.elapsed());
        if joints.is_some_and(|q| reached(chain, &q, &case.target)) {
            ok += 1;
        }
    }
    let mean = times.iter().sum::<Duration>() / times.len() as u32;
    times.sort();
    Row {
        success: ok as f64 / cases.len() as f64,
        median: times[times.len() / 2],
        p99: times[times.len() * 99 / 100],
        mean,
    }
}

fn print_table(rows: &[(&str, &Row)]) {
    println!("\n| solver | success (1 mm, 0.01 rad) | median | p99 | mean |");
    println!("|---|---|---|---|---|");
    for (name, r) in rows {
        println!(
            "| {name} | {:.1}% | {:.1} µs | {:.1} µs | {:.1} µs |",
            100.0 * r.success,
            r.median.as_secs_f64() * 1e6,
            r.p99.as_secs_f64() * 1e6,
            r.mean.as_secs_f64() * 1e6,
        );
    }
}

fn bench(c: &mut Criterion) {
    let baxter = Baxter::embedded().expect("embedded URDF");
    let chain = baxter.arm(Side::Left).clone();
    let cases = cases(&chain);
    let neutral = Baxter::neutral(Side::Left);
    let mut warm = ArmIk::new(chain.clone(), IkConfig::teleop());
    let mut cold = ArmIk::new(chain.clone(), IkConfig::default());
    let k = KSolver::new();

    let ours_warm = measure(&chain, &cases, |case| {
        let t = IkTarget::Pose(case.target);
        warm.solve(&t, &case.warm_seed, &case.warm_seed)
            .ok()
            .map(|s| *s.joints.as_vector())
    });
    let ours_cold = measure(&chain, &cases, |case| {
        let t = IkTarget::Pose(case.target);
        cold.solve(&t, &neutral, &neutral)
            .ok()
            .map(|s| *s.joints.as_vector())
    });
    let k_warm = measure(&chain, &cases, |case| {
        k.solve(&case.warm_seed, &case.target)
    });
    let k_cold = measure(&chain, &cases, |case| k.solve(&neutral, &case.target));
    print_table(&[
        ("embody warm", &ours_warm),
        ("k warm", &k_warm),
        ("embody cold", &ours_cold),
        ("k cold", &k_cold),
    ]);
    let ratio = |ours: &Row, theirs: &Row| theirs.mean.as_secs_f64() / ours.mean.as_secs_f64();
    println!(
        "mean-time ratio k / embody: warm {:.1}x, cold {:.1}x\n",
        ratio(&ours_warm, &k_warm),
        ratio(&ours_cold, &k_cold)
    );

    let mut group = c.benchmark_group("ik_left_arm");
    let mut i = 0;
    group.bench_function("embody_warm", |b| {
        b.iter(|| {
            i = (i + 1) % cases.len();
            let case = &cases[i];
            let t = IkTarget::Pose(case.target);
            black_box(warm.solve(&t, &case.warm_seed, &case.warm_seed)).ok()
        })
    });
    group.bench_function("k_warm", |b| {
        b.iter(|| {
            i = (i + 1) % cases.len();
            let case = &cases[i];
            black_box(k.solve(&case.warm_seed, &case.target))
        })
    });
    group.bench_function("embody_cold", |b| {
        b.iter(|| {
            i = (i + 1) % cases.len();
            let t = IkTarget::Pose(cases[i].target);
            black_box(cold.solve(&t, &neutral, &neutral)).ok()
        })
    });
    group.bench_function("k_cold", |b| {
        b.iter(|| {
            i = (i + 1) % cases.len();
            black_box(k.solve(&neutral, &cases[i].target))
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
