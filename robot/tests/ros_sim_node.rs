//! `embody sim`'s ROS node against a real roscore and real `rostopic`/`rospy` peers.

#![cfg(feature = "ros")]
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

mod util;

use std::time::Duration;

use embody_robot::ros::{RosConfig, SimNode, SimNodeConfig};
use embody_robot::{Baxter, Connection, RobotLink, Side, SimBaxter, SimConfig, SimLink};

fn sim_node(core: &util::Roscore) -> (SimLink, SimNode) {
    let link = SimLink::new(SimBaxter::new(
        Baxter::embedded().unwrap(),
        SimConfig::default(),
    ));
    let config = SimNodeConfig {
        ros: RosConfig::with_master(&core.uri(), "/embody_sim"),
        ..SimNodeConfig::default()
    };
    let node = SimNode::spawn(link.clone(), None, config).unwrap();
    let up = util::wait_for(Duration::from_secs(10), || {
        (node.connection() == Connection::Connected).then_some(())
    });
    assert!(
        up.is_some(),
        "sim node did not connect: {:?}",
        node.connection()
    );
    (link, node)
}

/// The `position` of `joint` in one `rostopic echo` of `/robot/joint_states` (names as a
/// YAML block list, positions as a flow list).
fn echoed_position(echo: &str, joint: &str) -> Option<f64> {
    let names: Vec<&str> = echo
        .lines()
        .skip_while(|l| !l.starts_with("name:"))
        .skip(1)
        .map_while(|l| l.trim().strip_prefix("- "))
        .collect();
    let line = echo.lines().find(|l| l.starts_with("position:"))?;
    let inner = line.split_once('[')?.1.rsplit_once(']')?.0;
    let positions: Vec<&str> = inner.split(',').map(str::trim).collect();
    let i = names.iter().position(|n| *n == joint)?;
    positions.get(i)?.parse().ok()
}

#[test]
fn rostopic_joint_command_moves_the_sim_and_joint_states_show_it() {
    let Some(core) = util::Roscore::start() else {
        return;
    };
    let (link, _node) = sim_node(&core);
    let target = 0.3;
    let command = format!("{{mode: 1, command: [{target}], names: [left_s0]}}");
    let _publisher = core.publish(
        50,
        "/robot/limb/left/joint_command",
        "baxter_core_msgs/JointCommand",
        &command,
    );
    let moved = util::wait_for(Duration::from_secs(20), || {
        let s0 = link.latest_state()?.arm(Side::Left).joints.get(0)?;
        ((s0 - target).abs() < 0.01).then_some(s0)
    });
    assert!(moved.is_some(), "left_s0 did not reach {target}");
    let echo = core.run(
        "rostopic",
        &["echo", "-n", "1", "/robot/joint_states"],
        Duration::from_secs(15),
    );
    let text = String::from_utf8_lossy(&echo.stdout);
    let s0 = echoed_position(&text, "left_s0").unwrap_or_else(|| panic!("no left_s0 in {text}"));
    assert!((s0 - target).abs() < 0.01, "joint_states says {s0}");
    // The right arm was not commanded and stayed in neutral.
    let right_s1 = echoed_position(&text, "right_s1").unwrap();
    assert!((right_s1 - Baxter::neutral(Side::Right).get(1).unwrap()).abs() < 1e-6);
}

#[test]
fn rospy_client_gets_a_valid_answer_from_the_ik_service() {
    let Some(core) = util::Roscore::start() else {
        return;
    };
    let (link, _node) = sim_node(&core);
    let baxter = Baxter::embedded().unwrap();
    let neutral = link.latest_state().unwrap().left.endpoint_in_base;
    let target = nalgebra::Translation3::new(0.05, -0.05, -0.05) * neutral;
    let (p, q) = (target.translation.vector, target.rotation.quaternion());
    let script = format!(
        r#"
import rospy
from baxter_core_msgs.srv import SolvePositionIK, SolvePositionIKRequest
from geometry_msgs.msg import PoseStamped, Pose, Point, Quaternion
from std_msgs.msg import Header
rospy.init_node('ik_client', anonymous=True)
name = '/ExternalTools/left/PositionKinematicsNode/IKService'
rospy.wait_for_service(name, 10)
ik = rospy.ServiceProxy(name, SolvePositionIK)
req = SolvePositionIKRequest()
req.pose_stamp.append(PoseStamped(header=Header(frame_id='base'), pose=Pose(
    position=Point({}, {}, {}), orientation=Quaternion({}, {}, {}, {}))))
resp = ik(req)
print('valid', resp.isValid[0], resp.result_type[0])
print('names', ' '.join(resp.joints[0].name))
print('joints', ' '.join(repr(v) for v in resp.joints[0].position))
"#,
        p.x, p.y, p.z, q.i, q.j, q.k, q.w
    );
    let out = core.run(
        "/usr/bin/python3",
        &["-c", &script],
        Duration::from_secs(30),
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("valid True 2"),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let names = text.lines().find_map(|l| l.strip_prefix("names ")).unwrap();
    assert_eq!(
        names.split(' ').collect::<Vec<_>>(),
        Side::Left.joint_names()
    );
    let joints: Vec<f64> = text
        .lines()
        .find_map(|l| l.strip_prefix("joints "))
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let solved = embody_robot::JointPositions::from_array(joints.try_into().unwrap());
    let reached = baxter.endpoint_in_base(Side::Left, &solved);
    let error = (reached.translation.vector - target.translation.vector).norm();
    assert!(error < 1e-3, "IK answer is {error} m off");
}

/// A rospy subscriber that writes how many `/robot/joint_states` it has received to `path`.
const COUNTING_SUBSCRIBER: &str = r#"
import sys, rospy
from sensor_msgs.msg import JointState
rospy.init_node('counter', anonymous=True)
count = [0]
def received(_):
    count[0] += 1
    if count[0] % 10 == 0:
        with open(sys.argv[1] + '.tmp', 'w') as f:
            f.write(str(count[0]))
        import os
        os.replace(sys.argv[1] + '.tmp', sys.argv[1])
rospy.Subscriber('/robot/joint_states', JointState, received)
rospy.spin()
"#;

fn count_in(path: &std::path::Path) -> Option<u64> {
    std::fs::read_to_string(path).ok()?.trim().parse().ok()
}

#[test]
fn a_master_restart_keeps_established_connections_and_registers_everything_again() {
    let Some(mut core) = util::Roscore::start() else {
        return;
    };
    let (_link, node) = sim_node(&core);
    let dir = tempfile::tempdir().unwrap();
    let counted = dir.path().join("count");
    let path = counted.to_str().unwrap();
    let _counter = core.spawn_peer("/usr/bin/python3", &["-c", COUNTING_SUBSCRIBER, path]);
    let before = util::wait_for(Duration::from_secs(20), || {
        count_in(&counted).filter(|n| *n >= 50)
    });
    assert!(before.is_some(), "the rospy subscriber got nothing");

    core.restart();
    // rospy does not register again with a new master: only the kept connection feeds it.
    let at_restart = count_in(&counted).unwrap();
    let flowing = util::wait_for(Duration::from_secs(5), || {
        count_in(&counted).filter(|n| *n >= at_restart + 200)
    });
    assert!(
        flowing.is_some(),
        "the connection from before the restart stopped at {:?}",
        count_in(&counted)
    );
    let registered = util::wait_for(Duration::from_secs(10), || {
        (node.connection() == Connection::Connected).then_some(())
    });
    assert!(registered.is_some(), "{:?}", node.connection());
    // The new master knows the publishers and services again: a newcomer finds them.
    let echo = core.run(
        "rostopic",
        &["echo", "-n", "1", "/robot/joint_states"],
        Duration::from_secs(15),
    );
    let text = String::from_utf8_lossy(&echo.stdout);
    assert!(
        echoed_position(&text, "left_s0").is_some(),
        "a new subscriber got no state: {text}"
    );
    // The parameters a Baxter sets, set again on the new master.
    let version = core.run(
        "rosparam",
        &["get", "/rethink/software_version"],
        Duration::from_secs(15),
    );
    assert_eq!(String::from_utf8_lossy(&version.stdout).trim(), "1.2.0");
    let urdf = core.run(
        "/usr/bin/python3",
        &[
            "-c",
            "import sys, rosgraph; sys.stdout.write(rosgraph.Master('/t').getParam('/robot_description'))",
        ],
        Duration::from_secs(15),
    );
    assert!(
        String::from_utf8_lossy(&urdf.stdout) == embody_robot::BAXTER_URDF,
        "{}",
        String::from_utf8_lossy(&urdf.stderr)
    );
    let services = core.run("rosservice", &["list"], Duration::from_secs(15));
    let services = String::from_utf8_lossy(&services.stdout);
    assert!(
        services.contains("/ExternalTools/left/PositionKinematicsNode/IKService"),
        "{services}"
    );
}

#[test]
fn every_joint_state_reaches_the_state_stream_stamped_and_numbered_with_others_listening() {
    use embody_robot::StateStream as _;
    use embody_robot::ros::{RosLink, RosLinkConfig};
    let Some(core) = util::Roscore::start() else {
        return;
    };
    let (_sim, _node) = sim_node(&core);
    let _listeners: Vec<_> = (0..10)
        .map(|_| core.spawn_peer("rostopic", &["hz", "/robot/joint_states"]))
        .collect();
    // Python takes a while to start on two cores: count from when all ten listen.
    let listening = util::wait_for(Duration::from_secs(60), || {
        let info = core.run(
            "rostopic",
            &["info", "/robot/joint_states"],
            Duration::from_secs(10),
        );
        let text = String::from_utf8_lossy(&info.stdout).into_owned();
        let subscribers = text
            .split("Subscribers:")
            .nth(1)?
            .matches("/rostopic_")
            .count();
        (subscribers >= 10).then_some(())
    });
    assert!(listening.is_some(), "the listeners did not subscribe");
    let link = RosLink::connect(RosLinkConfig {
        ros: RosConfig::with_master(&core.uri(), "/embody_recorder"),
        calibrate_grippers: false,
        ..RosLinkConfig::default()
    })
    .unwrap();
    let first = util::wait_for(Duration::from_secs(15), || link.latest_state());
    assert!(first.is_some(), "no state: {:?}", link.connection());
    let states = link.stream_states(200);
    let mut stamps = Vec::new();
    let until = std::time::Instant::now() + Duration::from_secs(2);
    while std::time::Instant::now() < until {
        if let Ok(state) = states.recv_timeout(Duration::from_millis(100)) {
            stamps.push(state.stamp_secs);
        }
    }
    assert_eq!(states.dropped(), 0);
    assert!(stamps.len() > 150, "{} states in 2 s", stamps.len());
    assert!(
        stamps.windows(2).all(|w| w[1] > w[0]),
        "each message once, in order"
    );
    // The header's stamp (ROS time), not the arrival on the receiver's clock.
    let wall = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_secs_f64();
    assert!((wall - stamps[stamps.len() - 1]).abs() < 5.0);
    // And the sim numbers its joint states, as roscpp and rospy number every message.
    let echo = core.run(
        "rostopic",
        &["echo", "-n", "2", "/robot/joint_states/header/seq"],
        Duration::from_secs(15),
    );
    let seqs: Vec<u64> = String::from_utf8_lossy(&echo.stdout)
        .lines()
        .filter_map(|l| l.trim().parse().ok())
        .collect();
    assert_eq!(seqs.len(), 2, "{seqs:?}");
    assert_eq!(seqs[1], seqs[0] + 1, "{seqs:?}");
}
