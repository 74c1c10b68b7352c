//! `embody reproduce --ros` against `embody sim` on a real roscore, when things go wrong: the
//! robot restarts mid-reproduction, its joint state jumps, the gripper closes on nothing. Each
//! ends the command with a non-zero exit and the reason, and a discontinuity leaves the arm
//! holding until a new command resumes it. And when nothing goes wrong, the gripper's state says
//! the cube was grasped and let go over the box. `clear-table` names the object that failed.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

#[path = "../../robot/tests/util/mod.rs"]
mod ros_peers;
mod util;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

use embody_lbd::{KChoice, ReadSettings, TrainingSettings};
use embody_robot::SceneConfig;

/// One reproduction at a time: three simulators and reproducers on two loaded cores would be a
/// test of the machine.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// The model of the default scene's demonstrations at K = 8 (the session tests' choice),
/// trained once for every test here.
fn model() -> &'static Path {
    static MODEL: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, path) = MODEL.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let demos = dir.path().join("demos");
        std::fs::create_dir(&demos).unwrap();
        util::demos::write_demos(&demos, 6, 1.0);
        let read = embody_lbd::read_demonstration_folder(&demos, &ReadSettings::default()).unwrap();
        let settings = TrainingSettings {
            k: KChoice::Fixed(8),
            leave_one_out: false,
            ..TrainingSettings::default()
        };
        let training = embody_lbd::train(&read.demonstrations, &settings).unwrap();
        let path = dir.path().join("model.json");
        training.model.write(&path).unwrap();
        (dir, path)
    });
    path
}

fn embody(core: &ros_peers::Roscore) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_embody"));
    command
        .env("ROS_MASTER_URI", core.uri())
        .env("ROS_IP", "127.0.0.1")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    command
}

/// A process killed on drop.
struct Running(Child);

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn spawn_sim(core: &ros_peers::Roscore) -> Running {
    Running(
        embody(core)
            .args(["sim", "--camera-fps", "0"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    )
}

/// `x,y,z` of the default scene's cube, `dy` metres beside it along y.
fn cube(dy: f64) -> String {
    let scene = SceneConfig::default().initial_state();
    let p = scene.object("cube").unwrap().centre();
    format!("{},{},{}", p.x, p.y + dy, p.z)
}

/// The box's bottom centre.
fn box_position() -> String {
    let p = SceneConfig::default()
        .initial_state()
        .container
        .bottom_center_in_base;
    format!("{},{},{}", p.x, p.y, p.z)
}

fn reproduce(core: &ros_peers::Roscore, p_o: &str, extra: &[&str]) -> Child {
    embody(core)
        .arg("reproduce")
        .arg(model())
        .args(["--ros", "--p-o", p_o, "--p-f", &box_position()])
        .args(extra)
        .spawn()
        .unwrap()
}

/// Waits at most `limit` for `child` to exit; kills it if it does not.
fn exit_within(mut child: Child, limit: Duration) -> (Output, bool) {
    let deadline = Instant::now() + limit;
    let mut exited = false;
    while Instant::now() < deadline {
        if let Ok(Some(_)) = child.try_wait() {
            exited = true;
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = child.kill();
    (child.wait_with_output().unwrap(), exited)
}

/// Prints `moved JOINT DELTA` and exits once a right-arm joint of `/robot/joint_states` is more
/// than `argv[1]` radians from where it was in the first message.
const WAIT_FOR_MOTION: &str = r#"
import sys, rospy
from sensor_msgs.msg import JointState
threshold = float(sys.argv[1])
first = {}
def received(msg):
    for name, position in zip(msg.name, msg.position):
        if not name.startswith('right_'):
            continue
        start = first.setdefault(name, position)
        if abs(position - start) > threshold:
            print('moved', name, position - start, flush=True)
            rospy.signal_shutdown('moved')
rospy.init_node('motion', anonymous=True)
rospy.Subscriber('/robot/joint_states', JointState, received)
rospy.spin()
"#;

/// Whether the right arm moves more than `threshold_rad` within `limit`.
fn right_arm_moves(core: &ros_peers::Roscore, threshold_rad: f64, limit: Duration) -> bool {
    let out = core.run(
        "/usr/bin/python3",
        &["-c", WAIT_FOR_MOTION, &threshold_rad.to_string()],
        limit,
    );
    String::from_utf8_lossy(&out.stdout).contains("moved")
}

fn text(out: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_robot_restarted_mid_reproduction_stops_it_and_the_fresh_arm_is_driven_only_when_asked() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    model();
    let Some(core) = ros_peers::Roscore::start() else {
        return;
    };
    let sim = spawn_sim(&core);
    let reproducer = reproduce(&core, &cube(0.0), &[]);
    let moving = right_arm_moves(&core, 0.15, Duration::from_secs(90));
    // Killed as a crash would (SIGKILL), and back at its neutral pose two seconds later.
    drop(sim);
    std::thread::sleep(Duration::from_secs(2));
    let sim = spawn_sim(&core);
    let fresh_arm_moved = right_arm_moves(&core, 0.02, Duration::from_secs(8));
    let (out, exited) = exit_within(reproducer, Duration::from_secs(10));
    let (stdout, stderr) = text(&out);
    assert!(moving, "the reproduction never moved the arm: {stderr}");
    assert!(
        exited,
        "the reproduction went on after the restart: {stdout}\n{stderr}"
    );
    assert!(!out.status.success(), "{stdout}");
    assert!(
        stdout.contains("reproduction interrupted: the robot sent no state for"),
        "{stdout}"
    );
    assert!(
        stderr.contains("the task did not succeed: the reproduction interrupted"),
        "{stderr}"
    );
    assert!(!fresh_arm_moved, "the fresh arm was driven: {stdout}");

    // Resumed when asked: the command it printed drives the fresh arm again.
    let resume_at = stderr
        .split("--resume-at ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .expect("a resume command");
    let _resumed = Running(reproduce(
        &core,
        &cube(0.0),
        &["--resume-at", resume_at, "--timeout", "30"],
    ));
    let driven = right_arm_moves(&core, 0.15, Duration::from_secs(60));
    drop(sim);
    assert!(driven, "the resumed reproduction did not move the arm");
}

#[test]
fn a_joint_state_jump_stops_the_reproduction() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    model();
    let Some(core) = ros_peers::Roscore::start() else {
        return;
    };
    let sim = spawn_sim(&core);
    let reproducer = reproduce(&core, &cube(0.0), &[]);
    let moving = right_arm_moves(&core, 0.15, Duration::from_secs(90));
    // A second publisher's joint state, far from where the arm is.
    let _jump = core.run(
        "rostopic",
        &[
            "pub",
            "-1",
            "/robot/joint_states",
            "sensor_msgs/JointState",
            "{name: [right_s0, right_s1, right_e0, right_e1, right_w0, right_w1, right_w2], \
             position: [-1.6, -2.0, -3.0, 2.5, -3.0, -1.5, -3.0]}",
        ],
        Duration::from_secs(15),
    );
    let (out, exited) = exit_within(reproducer, Duration::from_secs(20));
    drop(sim);
    let (stdout, stderr) = text(&out);
    assert!(moving, "the reproduction never moved the arm: {stderr}");
    assert!(
        exited,
        "the reproduction went on after the jump: {stdout}\n{stderr}"
    );
    assert!(!out.status.success());
    assert!(
        stdout.contains("reproduction interrupted: right_")
            && stdout.contains("no commanded motion explains it"),
        "{stdout}"
    );
}

/// A whole reproduction for the cube `dy` metres beside where it lies, against `embody sim` on a
/// fresh roscore (three minutes at most): its output and its text, or `None` without ROS.
fn reproduce_to_the_end(dy: f64) -> Option<(Output, String, String)> {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    model();
    let core = ros_peers::Roscore::start()?;
    let sim = spawn_sim(&core);
    let reproducer = reproduce(&core, &cube(dy), &["--timeout", "150"]);
    let (out, exited) = exit_within(reproducer, Duration::from_secs(180));
    drop(sim);
    let (stdout, stderr) = text(&out);
    assert!(exited, "{stdout}\n{stderr}");
    Some((out, stdout, stderr))
}

#[test]
fn a_gripper_that_closes_on_nothing_fails_the_reproduction() {
    // 15 cm beside the cube: the hand goes there, closes on air and carries nothing to the box.
    let Some((out, stdout, stderr)) = reproduce_to_the_end(0.15) else {
        return;
    };
    assert!(
        !out.status.success(),
        "a run that grasped nothing succeeded: {stdout}"
    );
    assert!(
        stdout.contains("reproduction finished"),
        "{stdout}\n{stderr}"
    );
    assert!(stdout.contains("object not grasped"), "{stdout}");
    assert!(
        stderr.contains("the gripper never reported gripping"),
        "{stderr}"
    );
}

#[test]
fn a_fault_free_reproduction_grasps_the_cube_and_succeeds() {
    let Some((out, stdout, stderr)) = reproduce_to_the_end(0.0) else {
        return;
    };
    assert!(
        stdout.contains("reproduction finished")
            && stdout.contains("object grasped, in the box (the gripper's state)"),
        "{stdout}\n{stderr}"
    );
    assert!(out.status.success(), "{stderr}");
}

/// `clear-table` says which object failed and why (here in the simulator, each reproduction
/// given one second).
#[test]
fn clear_table_fails_naming_the_object_and_the_reason() {
    let out = Command::new(env!("CARGO_BIN_EXE_embody"))
        .arg("clear-table")
        .arg(model())
        .args(["--sim", "--timeout", "1"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let (stdout, stderr) = text(&out);
    assert!(!out.status.success(), "{stdout}");
    assert!(
        stdout.contains("object 1: reproduction timed out"),
        "{stdout}"
    );
    assert!(
        stderr.contains(
            "the table is not clear after 1 sub-tasks: object 1: the reproduction timed out"
        ),
        "{stderr}"
    );
}
