#![allow(clippy::expect_used)] // Set-up of our own fixtures; a failure is a broken build.

//! One step of the simulated Baxter with 10 objects on the table and both arms moving, in the
//! physical world (rapier) against the kinematic one, on one core: criterion on each, then the
//! mean-time ratio physics / kinematic from the same run.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use embody_robot::{
    ArmCommand, Baxter, JointCommand, JointPositions, Material, ObjectColor, ObjectConfig,
    RobotCommand, SceneConfig, Side, SimBaxter, SimConfig, SimWorld,
};
use nalgebra::Vector3;

/// The simulator's step: Baxter's 100 Hz.
const DT: f64 = 0.01;
/// Steps between the arms' two targets: they are always on the way to one.
const SWING_STEPS: usize = 100;
/// Steps timed for the ratio.
const RATIO_STEPS: usize = 3000;

/// Ten 4 × 4 × 5 cm cubes in two rows on the table, clear of the box and of each other.
fn scene() -> SceneConfig {
    SceneConfig {
        objects: (0..10)
            .map(|i| ObjectConfig {
                name: format!("cube{i}"),
                size: Vector3::new(0.04, 0.04, 0.05),
                position_xy: [0.7 + 0.1 * (i / 5) as f64, -0.25 + 0.12 * (i % 5) as f64],
                color: ObjectColor::Green,
                material: Material::WOOD,
            })
            .collect(),
        ..SceneConfig::default()
    }
}

/// Both arms toward one of two postures about the neutral one (`swing` 0 or 1).
fn swing(swing: usize) -> RobotCommand {
    let arm = |side: Side| {
        let mut q = Baxter::neutral(side).to_array();
        let sign = if swing == 0 { 1.0 } else { -1.0 };
        q[0] += 0.3 * sign;
        q[3] += 0.2 * sign;
        ArmCommand {
            joints: JointCommand::Position(JointPositions::from_array(q)),
            gripper: None,
        }
    };
    RobotCommand {
        left: arm(Side::Left),
        right: arm(Side::Right),
        ..RobotCommand::HOLD
    }
}

/// A simulator in `world`, settled for a second.
fn settled(world: SimWorld) -> SimBaxter {
    let baxter = Baxter::embedded().expect("the embedded Baxter");
    let mut sim = SimBaxter::new(
        baxter,
        SimConfig {
            world,
            scene: scene(),
            ..SimConfig::default()
        },
    );
    for _ in 0..100 {
        sim.step(DT);
    }
    sim
}

/// One step: the arms' command (as the command loop sends one per step), then the step.
fn step(sim: &mut SimBaxter, n: &mut usize) {
    let _ = sim.apply(&swing((*n / SWING_STEPS) % 2));
    sim.step(DT);
    *n += 1;
}

fn mean_step_secs(world: SimWorld) -> f64 {
    let mut sim = settled(world);
    let mut n = 0;
    let started = Instant::now();
    for _ in 0..RATIO_STEPS {
        step(&mut sim, &mut n);
    }
    black_box(sim.scene());
    started.elapsed().as_secs_f64() / RATIO_STEPS as f64
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim_step_10_objects_both_arms");
    for world in SimWorld::ALL {
        let mut sim = settled(world);
        let mut n = 0;
        group.bench_function(world.name(), |b| b.iter(|| step(&mut sim, &mut n)));
    }
    group.finish();
    let physics = mean_step_secs(SimWorld::Physics);
    let kinematic = mean_step_secs(SimWorld::Kinematic);
    println!(
        "\nmean step over {RATIO_STEPS} steps: physics {:.1} µs, kinematic {:.1} µs; ratio physics / kinematic {:.1}x\n",
        physics * 1e6,
        kinematic * 1e6,
        physics / kinematic
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
