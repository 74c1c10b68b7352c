//! What the simulator's tests share: a simulated Baxter, commands that take a hand somewhere
//! (through the IK), and a grasp from above.

use nalgebra::Vector3;

use crate::{
    ArmCommand, ArmIk, Baxter, GripperCommand, IkConfig, IkTarget, JointCommand, Pose,
    RobotCommand, Side, SimBaxter, SimConfig, SimWorld, gripper_pointing_down,
};

/// A simulated Baxter in the kinematic world (what the arms', commands' and kinematic grasps'
/// tests are about).
pub(super) fn sim() -> SimBaxter {
    sim_in(SimWorld::Kinematic)
}

/// A simulated Baxter in `world`, the default scene.
pub(super) fn sim_in(world: SimWorld) -> SimBaxter {
    SimBaxter::new(
        Baxter::embedded().unwrap(),
        SimConfig {
            world,
            ..SimConfig::default()
        },
    )
}

pub(super) fn run(sim: &mut SimBaxter, command: &RobotCommand, secs: f64) {
    for _ in 0..(secs / 0.01).round() as usize {
        let _ = sim.apply(command);
        sim.step(0.01);
    }
}

pub(super) fn right_to(
    sim: &SimBaxter,
    x: f64,
    y: f64,
    z: f64,
    gripper: Option<GripperCommand>,
) -> RobotCommand {
    let command = arm_to(sim, Side::Right, [x, y, z], gripper);
    RobotCommand {
        right: command,
        ..RobotCommand::HOLD
    }
}

/// `side`'s hand to `at`, gripper pointing down, and its gripper to `gripper`.
pub(super) fn arm_to(
    sim: &SimBaxter,
    side: Side,
    at: [f64; 3],
    gripper: Option<GripperCommand>,
) -> ArmCommand {
    let [x, y, z] = at;
    let mut ik = ArmIk::new(
        sim.baxter().arm(side).clone(),
        IkConfig {
            time_budget: std::time::Duration::from_secs(1),
            ..IkConfig::default()
        },
    );
    let seed = sim.state().arm(side).joints;
    let pose = Pose::from_parts(Vector3::new(x, y, z).into(), gripper_pointing_down(0.0));
    let joints = ik
        .solve(&IkTarget::Pose(pose), &seed, &seed)
        .unwrap()
        .joints;
    ArmCommand {
        joints: JointCommand::Position(joints),
        gripper,
    }
}

/// `command` with the right gripper moved to `gripper`.
pub(super) fn with_right_gripper(command: &RobotCommand, gripper: GripperCommand) -> RobotCommand {
    RobotCommand {
        right: ArmCommand {
            gripper: Some(gripper),
            ..command.right
        },
        ..*command
    }
}

/// Brings the right hand from 15 cm above object `name` down onto it and closes the
/// gripper; the object's position before, and the command the hand is left on.
pub(super) fn grasp_from_above(sim: &mut SimBaxter, name: &str) -> (Vector3<f64>, RobotCommand) {
    grasp_from_above_off(sim, name, 0.0)
}

/// [`grasp_from_above`] with the hand `off_x_m` off the object's centre along the base's x.
pub(super) fn grasp_from_above_off(
    sim: &mut SimBaxter,
    name: &str,
    off_x_m: f64,
) -> (Vector3<f64>, RobotCommand) {
    let p = sim
        .scene()
        .object(name)
        .unwrap()
        .pose_in_base
        .translation
        .vector;
    let x = p.x + off_x_m;
    let above = right_to(sim, x, p.y, p.z + 0.15, None);
    run(sim, &above, 3.0);
    let down = right_to(sim, x, p.y, p.z - 0.015, None);
    run(sim, &down, 2.0);
    let grab = with_right_gripper(&down, GripperCommand::CLOSE);
    run(sim, &grab, 0.5);
    (p, grab)
}

/// [`grasp_from_above_off`], then the closed hand straight up 15 cm for `secs`; the object's
/// position before.
pub(super) fn grasp_and_lift(
    sim: &mut SimBaxter,
    name: &str,
    off_x_m: f64,
    secs: f64,
) -> Vector3<f64> {
    let (start, _) = grasp_from_above_off(sim, name, off_x_m);
    let lift = right_to(
        sim,
        start.x + off_x_m,
        start.y,
        start.z + 0.15,
        Some(GripperCommand::CLOSE),
    );
    run(sim, &lift, secs);
    start
}

/// A simulator (kinematic world) with 4 × 4 × 5 cm cubes `a` and `b` on the table at these
/// places.
pub(super) fn sim_with_cubes(a_xy: [f64; 2], b_xy: [f64; 2]) -> SimBaxter {
    use crate::sim::scene::{ObjectColor, ObjectConfig, SceneConfig};
    let cube = |name: &str, position_xy| ObjectConfig {
        name: name.to_owned(),
        size: Vector3::new(0.04, 0.04, 0.05),
        position_xy,
        color: ObjectColor::Green,
        material: crate::Material::WOOD,
    };
    let config = SimConfig {
        scene: SceneConfig {
            objects: vec![cube("a", a_xy), cube("b", b_xy)],
            ..SceneConfig::default()
        },
        world: SimWorld::Kinematic,
        ..SimConfig::default()
    };
    SimBaxter::new(Baxter::embedded().unwrap(), config)
}
