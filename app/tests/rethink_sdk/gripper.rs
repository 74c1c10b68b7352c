//! The SDK's `Gripper` closing on the scene's cube.

use std::time::Duration;

use embody_robot::{
    ArmIk, Baxter, IkConfig, IkTarget, JointPositions, Material, Pose, SceneConfig, Side,
    SimConfig, gripper_pointing_down,
};

use crate::harness::{field, joints_json, numbers, output_text, start};

const GRIP_THE_CUBE: &str = r#"
import sys, json, rospy, baxter_interface
from baxter_interface import CHECK_VERSION
rospy.init_node('sdk_gripper')
baxter_interface.RobotEnable(CHECK_VERSION).enable()
left = baxter_interface.Gripper('left', CHECK_VERSION)
gripper = baxter_interface.Gripper('right', CHECK_VERSION)
print('types', left.type(), gripper.type())
print('calibrated', gripper.calibrate(), gripper.calibrated())
limb = made(baxter_interface.Limb, 'right')
above, at = json.loads(sys.argv[1]), json.loads(sys.argv[2])
limb.move_to_joint_positions(above, timeout=30.0)
limb.move_to_joint_positions(at, timeout=30.0)
gripper.set_holding_force(60.0)
gripper.close(block=True)
print('closed', gripper.gripping(), gripper.missed(), gripper.force(), gripper.position())
rospy.sleep(0.2)
print('held_wrench', ' '.join('%.6f' % v for v in limb.endpoint_effort()['force']),
      ' '.join('%.6f' % v for v in limb.endpoint_effort()['torque']))
print('held_efforts', ' '.join('%.6f' % limb.joint_effort(j) for j in limb.joint_names()))
gripper.open(block=True)
rospy.sleep(0.5)
print('opened', gripper.gripping(), gripper.position())
print('open_wrench', ' '.join('%.6f' % v for v in limb.endpoint_effort()['force']))
"#;

#[test]
fn the_sdks_gripper_calibrates_closes_on_the_cube_reports_gripping_and_opens() {
    let Some(running) = start() else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let cube = SceneConfig::default().initial_state();
    let centre = cube.object("cube").unwrap().centre();
    // A time budget a loaded two-core machine can meet (the default is the teleop loop's).
    let config = IkConfig {
        time_budget: Duration::from_secs(2),
        ..IkConfig::default()
    };
    let mut ik = ArmIk::new(baxter.arm(Side::Right).clone(), config);
    let neutral = Baxter::neutral(Side::Right);
    let mut solve = |dz: f64, seed: &JointPositions| {
        let target = Pose::from_parts(
            (centre.coords + nalgebra::Vector3::new(0.0, 0.0, dz)).into(),
            gripper_pointing_down(0.0),
        );
        ik.solve(&IkTarget::Pose(target), seed, &neutral)
            .unwrap()
            .joints
    };
    let above = solve(0.1, &neutral);
    let at = solve(0.0, &above);
    let out = running.sdk.script_run(
        &running.core,
        GRIP_THE_CUBE,
        &[
            &joints_json(Side::Right, &above),
            &joints_json(Side::Right, &at),
        ],
        Duration::from_secs(150),
    );
    let text = output_text(&out);
    assert_eq!(field(&text, "types"), "electric electric", "{text}");
    assert_eq!(field(&text, "calibrated"), "True True", "{text}");
    let closed: Vec<&str> = field(&text, "closed").split(' ').collect();
    assert_eq!(
        closed[..2],
        ["True", "False"],
        "gripping, not missed\n{text}"
    );
    // Holding on the cube with the holding force configured, the fingers stopped on its 4 cm.
    assert_eq!(closed[2], "60.0", "{text}");
    let position: f64 = closed[3].parse().unwrap();
    assert!(position > 5.0 && position < 95.0, "{text}");
    let opened: Vec<&str> = field(&text, "opened").split(' ').collect();
    assert_eq!(opened[0], "False", "{text}");
    assert!(opened[1].parse::<f64>().unwrap() > 95.0, "{text}");
    // The endpoint carries the cube's weight: a wooden block's density times its volume, under
    // the sim's gravity; and nothing once it let go.
    let size = SceneConfig::default().objects[0].size;
    let weight =
        Material::WOOD_DENSITY_KG_M3 * size.x * size.y * size.z * SimConfig::default().gravity;
    let held = numbers(&text, "held_wrench");
    assert!((held[2] + weight).abs() < 1e-5, "{weight} N\n{text}");
    assert!(held[0].abs() < 1e-9 && held[1].abs() < 1e-9, "{text}");
    assert!(
        numbers(&text, "open_wrench").iter().all(|f| f.abs() < 1e-9),
        "{text}"
    );
    // The joints hold the arm against gravity: nothing about s0's vertical axis, a good deal
    // at the shoulder's s1.
    let efforts = numbers(&text, "held_efforts");
    assert!(efforts[0].abs() < 1e-6, "{text}");
    assert!(efforts[1].abs() > 5.0, "{text}");
}
