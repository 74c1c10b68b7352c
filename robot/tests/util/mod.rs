//! Real ROS 1 peers for the tests: a `roscore` on its own free port on 127.0.0.1 (killed with
//! its children on drop), and `rostopic`/`rospy` processes that can use Baxter's message types
//! (genpy generates them from Embody's own `.msg` files into the test's temporary directory).

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)] // Test helpers: failing loudly is right.

pub mod lerobot;
pub mod teleop_script;

use std::net::{TcpListener, TcpStream};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A `roscore` on 127.0.0.1, in its own process group so that rosmaster and rosout stop with it.
pub struct Roscore {
    child: Option<Child>,
    port: u16,
    home: tempfile::TempDir,
}

impl Roscore {
    /// Starts `roscore` on a free port and waits until the master accepts connections; `None`
    /// (with a message) when ROS is not installed, a failure under CI (`CI=true`), whose
    /// `.ci/run` installs it.
    pub fn start() -> Option<Self> {
        if Command::new("roscore").arg("--help").output().is_err() {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "roscore is not installed under CI (scripts/setup-debian.sh installs ros-core)"
            );
            eprintln!("SKIPPED: roscore is not installed (apt-get install ros-core)");
            return None;
        }
        let port = free_port();
        let home = tempfile::tempdir().expect("temp dir");
        let mut core = Self {
            child: None,
            port,
            home,
        };
        core.spawn();
        generate_baxter_python_messages(
            &message_root().join("baxter_core_msgs"),
            &core.python_path(),
        );
        Some(core)
    }

    /// `http://127.0.0.1:PORT`.
    pub fn uri(&self) -> String {
        format!("http://127.0.0.1:{}", self.port)
    }

    fn python_path(&self) -> PathBuf {
        self.home.path().join("python")
    }

    fn spawn(&mut self) {
        let log = std::fs::File::create(self.home.path().join("roscore.log")).expect("log file");
        let err = log.try_clone().expect("log file");
        let child = self
            .command("roscore")
            .args(["-p", &self.port.to_string()])
            .stdout(log)
            .stderr(err)
            .process_group(0)
            .spawn()
            .expect("start roscore");
        self.child = Some(child);
        // Up when the master answers, not when the port does: the port was free when drawn, and
        // until rosmaster binds it another process's socket may hold it for a moment (a CI run
        // saw a connection reset, then refused, then the master).
        let deadline = Instant::now() + Duration::from_secs(20);
        while self.master_pid().is_none() {
            assert!(Instant::now() < deadline, "roscore did not come up");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// Kills the master at once (SIGKILL, as a crash would), then stops roscore and rosout.
    pub fn kill(&mut self) {
        let Some(mut child) = self.child.take() else {
            return;
        };
        // roslaunch starts rosmaster and rosout in process groups of their own.
        if let Some(pid) = self.master_pid() {
            let _ = kill().args(["-KILL", &pid.to_string()]).status();
        }
        // On SIGINT roslaunch stops its children (rosout) before it exits.
        let group = format!("-{}", child.id());
        let _ = kill().args(["-INT", "--", &group]).status();
        let deadline = Instant::now() + Duration::from_secs(10);
        while Instant::now() < deadline {
            if let Ok(Some(_)) = child.try_wait() {
                break;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = kill().args(["-KILL", "--", &group]).status();
        let _ = child.wait();
        let deadline = Instant::now() + Duration::from_secs(5);
        while TcpStream::connect(("127.0.0.1", self.port)).is_ok() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// The master's process id, from its XML-RPC `getPid`.
    fn master_pid(&self) -> Option<u32> {
        use std::io::{Read, Write};
        let body = "<?xml version=\"1.0\"?><methodCall><methodName>getPid</methodName><params>\
                    <param><value><string>/test</string></value></param></params></methodCall>";
        let mut stream = TcpStream::connect(("127.0.0.1", self.port)).ok()?;
        stream.set_read_timeout(Some(Duration::from_secs(2))).ok()?;
        let request = format!(
            "POST /RPC2 HTTP/1.0\r\nContent-Type: text/xml\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        );
        stream.write_all(request.as_bytes()).ok()?;
        let mut response = String::new();
        stream.read_to_string(&mut response).ok()?;
        // The third value of the answer is the pid: <i4>1234</i4> or <int>1234</int>.
        let value = response
            .rsplit_once("<i4>")
            .or_else(|| response.rsplit_once("<int>"))?
            .1;
        value.split('<').next()?.trim().parse().ok()
    }

    /// Kills and starts roscore again on the same port (a fresh master, no registrations).
    pub fn restart(&mut self) {
        self.kill();
        self.spawn();
    }

    /// `program` set up to talk to this master from 127.0.0.1, with Baxter's Python messages.
    pub fn command(&self, program: &str) -> Command {
        let mut command = Command::new(program);
        command
            .env("ROS_MASTER_URI", self.uri())
            .env("ROS_IP", "127.0.0.1")
            .env_remove("ROS_HOSTNAME")
            .env("ROS_HOME", self.home.path())
            .env("ROS_LOG_DIR", self.home.path().join("log"))
            .env("PYTHONPATH", self.python_path())
            .stdin(Stdio::null());
        command
    }

    /// Runs `program args` with a time limit; the output so far if it runs over.
    pub fn run(&self, program: &str, args: &[&str], limit: Duration) -> Output {
        self.run_with_env(program, args, &[], limit)
    }

    /// [`Self::run`] with `env` set as well (replacing what [`Self::command`] sets).
    pub fn run_with_env(
        &self,
        program: &str,
        args: &[&str],
        env: &[(&str, &std::ffi::OsStr)],
        limit: Duration,
    ) -> Output {
        let child = self
            .command(program)
            .args(args)
            .envs(env.iter().copied())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .process_group(0)
            .spawn()
            .expect("start peer");
        wait_with_limit(child, limit)
    }

    /// `rostopic pub -r RATE topic kind message` in the background: a peer publishing `message`
    /// (YAML) of type `kind` at `rate_hz`.
    pub fn publish(&self, rate_hz: u32, topic: &str, kind: &str, message: &str) -> Peer {
        let rate = rate_hz.to_string();
        self.spawn_peer("rostopic", &["pub", "-r", &rate, topic, kind, message])
    }

    /// Starts `program args` in the background (killed by [`Peer`]'s drop).
    pub fn spawn_peer(&self, program: &str, args: &[&str]) -> Peer {
        self.spawn_peer_logged(program, args, Stdio::null())
    }

    /// [`Self::spawn_peer`] with its standard error (where tracing logs) going to `log`.
    pub fn spawn_peer_logged(&self, program: &str, args: &[&str], log: impl Into<Stdio>) -> Peer {
        let child = self
            .command(program)
            .args(args)
            .stdout(Stdio::null())
            .stderr(log)
            .process_group(0)
            .spawn()
            .expect("start peer");
        Peer(Some(child))
    }
}

impl Drop for Roscore {
    fn drop(&mut self) {
        self.kill();
    }
}

/// A background ROS process, killed with its group on drop.
pub struct Peer(Option<Child>);

impl Drop for Peer {
    fn drop(&mut self) {
        if let Some(mut child) = self.0.take() {
            let _ = kill()
                .args(["-KILL", "--", &format!("-{}", child.id())])
                .status();
            let _ = child.wait();
        }
    }
}

fn wait_with_limit(mut child: Child, limit: Duration) -> Output {
    let deadline = Instant::now() + limit;
    while Instant::now() < deadline {
        if let Ok(Some(_)) = child.try_wait() {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = kill()
        .args(["-INT", "--", &format!("-{}", child.id())])
        .status();
    std::thread::sleep(Duration::from_millis(200));
    let _ = kill()
        .args(["-KILL", "--", &format!("-{}", child.id())])
        .status();
    child.wait_with_output().expect("peer output")
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

/// Embody's `assets/ros` folder.
pub fn message_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/ros")
}

/// Generates the `baxter_core_msgs` Python package into `python` from the `msg`/`srv` folders
/// in `definitions` (Embody's own subset, or upstream's), with Embody's standard messages for
/// the types they use.
pub fn generate_baxter_python_messages(definitions: &Path, python: &Path) {
    let root = message_root();
    let package = python.join("baxter_core_msgs");
    let mut include: Vec<String> = ["std_msgs", "geometry_msgs", "sensor_msgs"]
        .iter()
        .map(|p| format!("-I{p}:{}", root.join(p).join("msg").display()))
        .collect();
    include.push(format!(
        "-Ibaxter_core_msgs:{}",
        definitions.join("msg").display()
    ));
    for (kind, script) in [("msg", "genmsg_py.py"), ("srv", "gensrv_py.py")] {
        let script = format!("/usr/lib/genpy/{script}");
        let out = package.join(kind);
        let files: Vec<PathBuf> = std::fs::read_dir(definitions.join(kind))
            .expect("message folder")
            .map(|e| e.expect("entry").path())
            .collect();
        let status = Command::new("/usr/bin/python3")
            .arg(&script)
            .args(["-p", "baxter_core_msgs", "-o"])
            .arg(&out)
            .args(&include)
            .args(&files)
            .status()
            .expect("genpy (apt-get install python3-genpy)");
        assert!(status.success(), "genpy failed");
        let status = Command::new("/usr/bin/python3")
            .arg(&script)
            .args(["--initpy", "-p", "baxter_core_msgs", "-o"])
            .arg(&out)
            .status()
            .expect("genpy");
        assert!(status.success(), "genpy --initpy failed");
    }
    std::fs::write(package.join("__init__.py"), "").expect("write __init__.py");
}

/// Polls `f` every 20 ms until it returns `Some`, at most `limit`.
pub fn wait_for<T>(limit: Duration, mut f: impl FnMut() -> Option<T>) -> Option<T> {
    let deadline = Instant::now() + limit;
    loop {
        if let Some(v) = f() {
            return Some(v);
        }
        if Instant::now() >= deadline {
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// `kill`, quiet about processes that are already gone.
fn kill() -> Command {
    let mut command = Command::new("kill");
    command.stderr(Stdio::null());
    command
}
