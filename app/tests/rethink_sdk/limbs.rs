//! The limbs and the assembly as the SDK drives them: `RobotEnable`, `Limb` and `Head`, and
//! `baxter_tools`' `enable_robot.py` and `tuck_arms.py`.

use std::time::Duration;

use embody_robot::{JointPositions, Side};

use crate::harness::{field, joints_json, output_text, start};

const ENABLE_AND_MOVE: &str = r#"
import sys, json, rospy, baxter_interface
from baxter_interface import CHECK_VERSION
rospy.init_node('sdk_enable_and_move')
rs = baxter_interface.RobotEnable(CHECK_VERSION)
print('version_check', rs.version_check())
head = baxter_interface.Head()
head.set_pan(0.5, speed=0.5, timeout=10.0)
print('head_off', abs(head.pan() - 0.5))
head.command_nod(timeout=10.0)
print('nodded', head.nodding())
rs.disable()
print('disabled', rs.state().enabled)
left = made(baxter_interface.Limb, 'left')
before = left.joint_angle('left_s0')
for _ in range(100):
    left.set_joint_positions({'left_s0': before + 0.3})
    rospy.sleep(0.01)
print('moved_while_disabled', abs(left.joint_angle('left_s0') - before))
rs.stop()
print('stopped', rs.state().stopped, rs.state().enabled)
rs.enable()
print('enabled', rs.state().enabled, rs.state().stopped)
for side, target in json.loads(sys.argv[1]).items():
    limb = made(baxter_interface.Limb, side)
    limb.move_to_joint_positions(target, timeout=30.0)
    print('off_' + side, max(abs(limb.joint_angle(j) - a) for j, a in target.items()))
# Velocity mode for a second at 100 Hz, as the SDK's examples drive it, then back to position.
left.set_command_timeout(0.2)
start, w1 = left.joint_angle('left_s0'), left.joint_angle('left_w1')
until = rospy.get_time() + 1.0
while rospy.get_time() < until:
    left.set_joint_velocities({'left_s0': 0.2})
    rospy.sleep(0.01)
left.exit_control_mode()
rospy.sleep(0.5)
print('velocity_moved', left.joint_angle('left_s0') - start, abs(left.joint_angle('left_w1') - w1))
"#;

#[test]
fn the_sdk_enables_disables_stops_resets_and_moves_each_limb() {
    let Some(running) = start() else {
        return;
    };
    let targets = format!(
        "{{\"left\": {}, \"right\": {}}}",
        joints_json(
            Side::Left,
            &JointPositions::from_array([0.3, -0.4, -0.2, 1.0, 0.2, 0.9, -0.3])
        ),
        joints_json(
            Side::Right,
            &JointPositions::from_array([-0.3, -0.4, 0.2, 1.0, -0.2, 0.9, 0.3])
        ),
    );
    let out = running.sdk.script_run(
        &running.core,
        ENABLE_AND_MOVE,
        &[&targets],
        Duration::from_secs(120),
    );
    let text = output_text(&out);
    assert_eq!(field(&text, "version_check"), "True", "{text}");
    let head_off: f64 = field(&text, "head_off").parse().unwrap();
    // The SDK's settings.HEAD_PAN_ANGLE_TOLERANCE.
    assert!(head_off <= 0.1396263401, "{text}");
    // `command_nod` returned: the head said it nodded, then that it had finished.
    assert_eq!(field(&text, "nodded"), "False", "{text}");
    assert_eq!(field(&text, "disabled"), "False", "{text}");
    let moved: f64 = field(&text, "moved_while_disabled").parse().unwrap();
    assert!(moved < 1e-3, "a disabled robot moved {moved} rad");
    assert_eq!(field(&text, "stopped"), "True False", "{text}");
    assert_eq!(field(&text, "enabled"), "True False", "{text}");
    for side in ["left", "right"] {
        let off: f64 = field(&text, &format!("off_{side}")).parse().unwrap();
        // The SDK's own tolerance, settings.JOINT_ANGLE_TOLERANCE.
        assert!(off < 0.008726646, "{side} is {off} rad off\n{text}");
    }
    // 0.2 rad/s for a second: the servo's lag behind the moving target (its 0.22 s time
    // constant) and a loaded machine's late ticks take some of it; no other joint moves.
    let moved: Vec<f64> = field(&text, "velocity_moved")
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(moved[0] > 0.1 && moved[0] < 0.3, "{text}");
    assert!(moved[1] < 0.01, "{text}");
    let logged = running.logged();
    assert!(
        logged.contains("ignored, the robot is disabled"),
        "the sim did not say it ignored commands while disabled:\n{logged}"
    );
}

/// Prints the joint angles of both arms, as `side name=angle ..` lines.
const JOINT_ANGLES: &str = r#"
import rospy, baxter_interface
rospy.init_node('sdk_angles')
for side in ('left', 'right'):
    angles = made(baxter_interface.Limb, side).joint_angles()
    print(side, ' '.join('%s=%f' % (j, angles[j]) for j in sorted(angles)))
"#;

fn angle(text: &str, side: &str, joint: &str) -> f64 {
    field(text, side)
        .split(' ')
        .find_map(|kv| kv.strip_prefix(&format!("{side}_{joint}="))?.parse().ok())
        .unwrap_or_else(|| panic!("no {side}_{joint} in {text}"))
}

#[test]
fn baxter_tools_enable_the_robot_and_tuck_and_untuck_its_arms() {
    let Some(running) = start() else {
        return;
    };
    let limit = Duration::from_secs(120);
    // Disable, enable, stop, reset (disabled), and enable again.
    for flag in ["-d", "-e", "-S", "-r", "-e"] {
        let out = running.sdk.python(
            &running.core,
            &[&running.sdk.script("baxter_tools", "enable_robot.py"), flag],
            limit,
        );
        let text = output_text(&out);
        assert!(out.status.success(), "enable_robot.py {flag}: {text}");
        assert!(!text.contains("Failed"), "enable_robot.py {flag}: {text}");
    }
    // The SDK's tuck and untuck postures (tuck_arms.py), within its own 0.2 rad.
    for (flag, s1, e1) in [("-t", -2.07, 2.55), ("-u", -1.0, 1.94)] {
        let out = running.sdk.python(
            &running.core,
            &[&running.sdk.script("baxter_tools", "tuck_arms.py"), flag],
            limit,
        );
        let text = output_text(&out);
        assert!(out.status.success(), "tuck_arms.py {flag}: {text}");
        assert!(
            text.contains("Finished tuck"),
            "tuck_arms.py {flag}: {text}"
        );
        let angles = output_text(
            &running
                .sdk
                .script_run(&running.core, JOINT_ANGLES, &[], limit),
        );
        for side in ["left", "right"] {
            assert!(
                (angle(&angles, side, "s1") - s1).abs() < 0.2,
                "{flag}: {angles}"
            );
            assert!(
                (angle(&angles, side, "e1") - e1).abs() < 0.2,
                "{flag}: {angles}"
            );
        }
    }
}
