//! Rethink's own Baxter SDK 1.2.0 (`../shared/rethink_sdk`) against `embody sim` on a real
//! roscore, run with Debian's Python 3 rospy. The test copies the SDK into a temporary folder
//! changing only what Python 3 cannot parse or lacks (`except X, e:` → `except X as e:`,
//! `print x` → `print(x)`, Python 2's `dict.viewitems()` → `items()`), and generates its
//! `baxter_core_msgs` from the upstream definitions in `../shared/baxter` with Debian's genpy.
//! Without `../shared` (or `EMBODY_SHARED`) it fails under `CI=true`, else skips saying why.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

#[path = "../../robot/tests/util/mod.rs"]
mod ros_peers;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::Duration;

use embody_robot::{
    ArmIk, Baxter, IkConfig, IkTarget, JointPositions, Pose, SceneConfig, Side,
    gripper_pointing_down,
};

/// The SDK's copy, converted, with its generated messages.
struct Sdk {
    dir: tempfile::TempDir,
}

impl Sdk {
    /// Copies and converts the SDK; `None` (saying why) when `../shared` lacks it.
    fn prepare() -> Option<Self> {
        let shared = std::env::var_os("EMBODY_SHARED")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
        let (sdk, messages) = (
            shared.join("rethink_sdk"),
            shared.join("baxter/baxter_core_msgs"),
        );
        if !sdk.join("baxter_interface").is_dir() || !messages.join("msg").is_dir() {
            let why = format!(
                "{} or {} not found (set EMBODY_SHARED)",
                sdk.display(),
                messages.display()
            );
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "{why} under CI"
            );
            eprintln!("SKIPPED: {why}");
            return None;
        }
        let dir = tempfile::tempdir().unwrap();
        for part in [
            "baxter_interface/src",
            "baxter_tools/src",
            "baxter_tools/scripts",
            "baxter_examples/scripts",
        ] {
            copy_as_python3(&sdk.join(part), &dir.path().join(part));
        }
        ros_peers::generate_baxter_python_messages(&messages, &dir.path().join("messages"));
        Some(Self { dir })
    }

    fn python_path(&self) -> OsString {
        let parts = ["messages", "baxter_interface/src", "baxter_tools/src"]
            .map(|p| self.dir.path().join(p));
        std::env::join_paths(parts).unwrap()
    }

    /// Runs the test's Python `script` (after [`PRELUDE`]) with `args`, at most `limit`.
    fn script_run(
        &self,
        core: &ros_peers::Roscore,
        script: &str,
        args: &[&str],
        limit: Duration,
    ) -> Output {
        let code = format!("{PRELUDE}{script}");
        let mut all = vec!["-c", code.as_str()];
        all.extend_from_slice(args);
        self.python(core, &all, limit)
    }

    /// Runs `python3 args` with the SDK on the path, at most `limit`.
    fn python(&self, core: &ros_peers::Roscore, args: &[&str], limit: Duration) -> Output {
        let path = self.python_path();
        core.run_with_env(
            "/usr/bin/python3",
            args,
            &[("PYTHONPATH", path.as_os_str())],
            limit,
        )
    }

    /// One of the scripts of `package` (`baxter_tools`, `baxter_examples`).
    fn script(&self, package: &str, script: &str) -> String {
        let path = self.dir.path().join(package).join("scripts").join(script);
        path.to_str().unwrap().to_owned()
    }
}

/// Copies `from` into `to`, each Python file with its Python 2 syntax made Python 3's.
fn copy_as_python3(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_as_python3(&path, &target);
        } else if path.extension().is_some_and(|e| e == "py") {
            let text = std::fs::read_to_string(&path).unwrap();
            std::fs::write(&target, python3_syntax(&text)).unwrap();
        }
    }
}

/// `except X, e:` → `except X as e:`, `print x` → `print(x)`, `.viewitems()` → `.items()`.
fn python3_syntax(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let body = line.trim_start();
        let indent = &line[..line.len() - body.len()];
        let converted = if let Some(rest) = body.strip_prefix("except ")
            && let Some((caught, tail)) = rest.split_once(':')
            && let Some((kinds, name)) = caught.rsplit_once(", ")
            && name.chars().all(|c| c.is_alphanumeric() || c == '_')
        {
            format!("{indent}except {kinds} as {name}:{tail}")
        } else if let Some(rest) = body.strip_prefix("print ")
            && !rest.starts_with('(')
        {
            format!("{indent}print({rest})")
        } else {
            line.replace(".viewitems()", ".items()")
        };
        out.push_str(&converted);
        out.push('\n');
    }
    out
}

/// One sim and its SDK peers at a time: two cores run one well, two of them side by side
/// late.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// A roscore, `embody sim` on it, and the SDK.
struct Running {
    core: ros_peers::Roscore,
    _sim: ros_peers::Peer,
    sdk: Sdk,
    /// The sim's log (its standard error).
    log: tempfile::NamedTempFile,
    /// Dropped last.
    _one: std::sync::MutexGuard<'static, ()>,
}

impl Running {
    fn logged(&self) -> String {
        std::fs::read_to_string(self.log.path()).unwrap()
    }
}

/// [`Running`] with the sim's cameras off.
fn start() -> Option<Running> {
    start_with_cameras("0")
}

/// [`Running`] with the sim's cameras rendering `fps` images a second.
fn start_with_cameras(fps: &str) -> Option<Running> {
    let one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let sdk = Sdk::prepare()?;
    let core = ros_peers::Roscore::start()?;
    let log = tempfile::NamedTempFile::new().unwrap();
    let sim = core.spawn_peer_logged(
        env!("CARGO_BIN_EXE_embody"),
        &["sim", "--camera-fps", fps],
        log.reopen().unwrap(),
    );
    // Up once it has set its parameters (after it connected), as a robot is once booted.
    let up = ros_peers::wait_for(Duration::from_secs(60), || {
        let version = core.run(
            "rosparam",
            &["get", "/rethink/software_version"],
            Duration::from_secs(10),
        );
        version.status.success().then_some(())
    });
    assert!(up.is_some(), "embody sim did not come up");
    Some(Running {
        core,
        _sim: sim,
        sdk,
        log,
        _one: one,
    })
}

fn output_text(output: &Output) -> String {
    format!(
        "{}\n--- stderr ---\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

/// The value after `key ` on the line starting with it.
fn field<'a>(text: &'a str, key: &str) -> &'a str {
    text.lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix(' '))
        .unwrap_or_else(|| panic!("no {key:?} in\n{text}"))
}

/// `{"joint": angle, ..}` for `side`, as the SDK's `Limb` takes them.
fn joints_json(side: Side, q: &JointPositions) -> String {
    let pairs: Vec<String> = side
        .joint_names()
        .iter()
        .zip(q.to_array())
        .map(|(name, value)| format!("\"{name}\": {value}"))
        .collect();
    format!("{{{}}}", pairs.join(", "))
}

/// What the test's scripts share: `made(Kind, args..)` makes an SDK object, trying again (and
/// saying so) when its wait for the robot's first state times out. `Limb` waits 1 s, and on a
/// loaded two-core machine a new rospy subscriber can take longer to connect.
const PRELUDE: &str = r#"
import rospy, baxter_interface
def made(make, *args):
    for _ in range(3):
        try:
            return make(*args)
        except OSError as e:
            print('retried', make.__name__, e)
    return make(*args)
"#;

const ENABLE_AND_MOVE: &str = r#"
import sys, json, rospy, baxter_interface
from baxter_interface import CHECK_VERSION
rospy.init_node('sdk_enable_and_move')
rs = baxter_interface.RobotEnable(CHECK_VERSION)
print('version_check', rs.version_check())
head = baxter_interface.Head()
head.set_pan(0.5, speed=0.5, timeout=10.0)
print('head_off', abs(head.pan() - 0.5))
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
gripper.open(block=True)
rospy.sleep(0.5)
print('opened', gripper.gripping(), gripper.position())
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

const NAVIGATORS_CUFFS_AND_CAMERAS: &str = r#"
import rospy, baxter_interface
from baxter_core_msgs.srv import ListCameras
rospy.init_node('sdk_io')
for at in ('left', 'right', 'torso_left', 'torso_right'):
    navigator = made(baxter_interface.Navigator, at)
    print('navigator', at, navigator.wheel, navigator.button0, navigator.button1,
          navigator.button2)
light = baxter_interface.DigitalIO('torso_left_inner_light')
light.set_output(True)
print('light', light.is_output, light.state)
cuff = baxter_interface.DigitalIO('left_lower_cuff')
print('cuff', cuff.is_output, cuff.state)
rospy.wait_for_service('/cameras/list', 10)
print('cameras', ' '.join(sorted(rospy.ServiceProxy('/cameras/list', ListCameras)().cameras)))
camera = baxter_interface.CameraController('head_camera')
camera.resolution = (640, 400)
camera.close()
print('camera', 'opened and closed')
"#;

#[test]
fn the_sdks_navigators_cuffs_lights_and_camera_controller_find_the_sim() {
    let Some(running) = start_with_cameras("2") else {
        return;
    };
    let out = running.sdk.script_run(
        &running.core,
        NAVIGATORS_CUFFS_AND_CAMERAS,
        &[],
        Duration::from_secs(120),
    );
    let text = output_text(&out);
    for at in ["left", "right", "torso_left", "torso_right"] {
        assert!(
            text.contains(&format!("navigator {at} 0 False False False")),
            "{text}"
        );
    }
    assert_eq!(field(&text, "light"), "True True", "{text}");
    assert_eq!(field(&text, "cuff"), "False False", "{text}");
    let logged = running.logged();
    // The sim's camera set (rendered offscreen, on Mesa without a GPU).
    assert!(
        field(&text, "cameras")
            .split(' ')
            .any(|c| c == "head_camera"),
        "{text}"
    );
    assert_eq!(field(&text, "camera"), "opened and closed", "{text}");
    assert!(
        logged.contains("/cameras/open head_camera: the settings (640x400"),
        "the sim did not say it ignores camera settings:\n{logged}"
    );
}

#[test]
fn baxter_examples_ik_service_client_finds_a_solution_for_each_limb() {
    let Some(running) = start() else {
        return;
    };
    let client = running
        .sdk
        .script("baxter_examples", "ik_service_client.py");
    for limb in ["left", "right"] {
        let out = running.sdk.python(
            &running.core,
            &[&client, "-l", limb],
            Duration::from_secs(60),
        );
        let text = output_text(&out);
        assert!(out.status.success(), "{limb}: {text}");
        assert!(
            text.contains("SUCCESS - Valid Joint Solution Found"),
            "{limb}: {text}"
        );
    }
}

#[test]
fn python2_syntax_is_all_that_changes() {
    let source = "try:\n    x\nexcept (OSError, IOError), e:\n    print e.strerror\n\
                  for a, b in d.viewitems():\n    print('kept')\n";
    assert_eq!(
        python3_syntax(source),
        "try:\n    x\nexcept (OSError, IOError) as e:\n    print(e.strerror)\n\
         for a, b in d.items():\n    print('kept')\n"
    );
}
