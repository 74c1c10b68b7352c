//! `baxter_interface`'s joint trajectory and gripper action servers, unchanged but for Python
//! 3's syntax, against the sim, driven by `baxter_examples`' own clients.

use std::time::Duration;

use crate::harness::{Running, field, numbers, output_text, start};
use crate::ros_peers::Peer;

/// `watch(topic, kind, example, args)`: subscribes to an action's `result` topic (once the
/// server is up), runs the SDK's `example` with `args` to its end, echoes what it printed, and
/// returns the results the server sent, in order.
const WATCH: &str = r#"
import sys, subprocess, rospy
def watch(topic, kind, example, args):
    results = []
    sub = rospy.Subscriber(topic, kind, results.append)
    until = rospy.get_time() + 90.0
    while sub.get_num_connections() == 0 and rospy.get_time() < until:
        rospy.sleep(0.1)
    print('server_up', sub.get_num_connections() > 0)
    client = subprocess.run([sys.executable, example] + args, capture_output=True, text=True,
                            timeout=120)
    print(client.stdout)
    print(client.stderr, file=sys.stderr)
    print('client_exit', client.returncode)
    rospy.sleep(1.0)
    return results
"#;

/// Starts the SDK's action server `script` with `args` in the background, logging to `log`.
fn server(running: &Running, script: &str, args: &[&str], log: &tempfile::NamedTempFile) -> Peer {
    let path = running.sdk.script("baxter_interface", script);
    let mut all = vec![path.as_str()];
    all.extend_from_slice(args);
    running.sdk.spawn(&running.core, &all, log)
}

/// The SDK's `joint_trajectory_client.py` sends four points over 12 s; the last is its
/// `positions['left']` × 1.25.
const TRAJECTORY: &str = r#"
import sys
from control_msgs.msg import FollowJointTrajectoryActionResult
rospy.init_node('sdk_trajectory_watch')
results = watch('/robot/limb/left/follow_joint_trajectory/result',
                FollowJointTrajectoryActionResult, sys.argv[1], ['-l', 'left'])
for r in results:
    print('result', r.status.status, r.result.error_code)
limb = made(baxter_interface.Limb, 'left')
last = [x * 1.25 for x in [-0.11, -0.62, -1.15, 1.32, 0.80, 1.27, 2.39]]
print('off', max(abs(limb.joint_angle(j) - a) for j, a in zip(limb.joint_names(), last)))
"#;

#[test]
fn the_sdks_joint_trajectory_action_server_moves_the_left_arm_through_the_examples_trajectory() {
    let Some(running) = start() else {
        return;
    };
    let server_log = tempfile::NamedTempFile::new().unwrap();
    // Its default mode, raw position with the inverse dynamics feed-forward.
    let _server = server(
        &running,
        "joint_trajectory_action_server.py",
        &["-l", "left"],
        &server_log,
    );
    let client = running
        .sdk
        .script("baxter_examples", "joint_trajectory_client.py");
    let out = running.sdk.script_run(
        &running.core,
        &format!("{WATCH}{TRAJECTORY}"),
        &[&client],
        Duration::from_secs(240),
    );
    let text = output_text(&out);
    let server_said = std::fs::read_to_string(server_log.path()).unwrap();
    let context = format!("{text}\n--- the server ---\n{server_said}");
    assert_eq!(field(&text, "server_up"), "True", "{context}");
    assert_eq!(field(&text, "client_exit"), "0", "{context}");
    assert!(
        text.contains("Exiting - Joint Trajectory Action Test Complete"),
        "{context}"
    );
    // actionlib's SUCCEEDED (3), control_msgs' SUCCESSFUL (0): the server's own goal check.
    assert_eq!(field(&text, "result"), "3 0", "{context}");
    let off = numbers(&text, "off")[0];
    // The SDK's own joint tolerance, settings.JOINT_ANGLE_TOLERANCE.
    assert!(off < 0.008726646, "the arm ended {off} rad off\n{context}");
    let logged = running.logged();
    for topic in [
        "/robot/limb/left/inverse_dynamics_command",
        "/robot/joint_state_publish_rate",
    ] {
        assert_eq!(
            logged.matches(&format!("{topic}: not supported")).count(),
            1,
            "the sim did not log {topic} once by name:\n{logged}"
        );
    }
}

/// The SDK's `gripper_action_client.py` sends six goals (0, 100, 25, 75, 0, 100 %).
const GRIPPER: &str = r#"
import sys
from control_msgs.msg import GripperCommandActionResult
rospy.init_node('sdk_gripper_watch')
results = watch('/robot/end_effector/right_gripper/gripper_action/result',
                GripperCommandActionResult, sys.argv[1], ['-g', 'right'])
print('statuses', ' '.join(str(r.status.status) for r in results))
print('positions', ' '.join('%.1f' % r.result.position for r in results))
print('efforts', ' '.join('%.1f' % r.result.effort for r in results))
print('reached', ' '.join(str(r.result.reached_goal) for r in results))
"#;

#[test]
fn the_sdks_gripper_action_server_moves_the_right_gripper_to_each_of_the_examples_goals() {
    let Some(running) = start() else {
        return;
    };
    let server_log = tempfile::NamedTempFile::new().unwrap();
    let _server = server(
        &running,
        "gripper_action_server.py",
        &["-g", "right"],
        &server_log,
    );
    let client = running
        .sdk
        .script("baxter_examples", "gripper_action_client.py");
    let out = running.sdk.script_run(
        &running.core,
        &format!("{WATCH}{GRIPPER}"),
        &[&client],
        Duration::from_secs(240),
    );
    let text = output_text(&out);
    let server_said = std::fs::read_to_string(server_log.path()).unwrap();
    let context = format!("{text}\n--- the server ---\n{server_said}");
    assert_eq!(field(&text, "server_up"), "True", "{context}");
    assert_eq!(field(&text, "client_exit"), "0", "{context}");
    assert!(
        text.contains("Exiting - Gripper Action Test Example Complete"),
        "{context}"
    );
    // Each goal SUCCEEDED (3): the server's own check, the fingers within its dead zone (5 %,
    // GripperActionServer.cfg's default) of the goal. The result it sends is the feedback it
    // took just before that check, a gripper state earlier, so this allows twice the zone.
    assert_eq!(field(&text, "statuses"), "3 3 3 3 3 3", "{context}");
    let goals = [0.0, 100.0, 25.0, 75.0, 0.0, 100.0];
    let reached = numbers(&text, "positions");
    assert_eq!(reached.len(), goals.len(), "{context}");
    for (reached, goal) in reached.iter().zip(goals) {
        assert!(
            (reached - goal).abs() < 10.0,
            "{goal}: {reached}\n{context}"
        );
    }
}
