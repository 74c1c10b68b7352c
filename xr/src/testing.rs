//! For tests and benchmarks: Monado, the open-source OpenXR runtime, built by the project's
//! `shared/monado/build.sh` and run in process with the null compositor (no display, no GPU:
//! Mesa's lavapipe), and either its simulated headset and controllers ([`monado`]) or its
//! remote driver ([`monado_remote`]): a headset and two hands, tracked bare hands included,
//! whose poses and finger curls a test sends over TCP ([`RemoteDriver`]).
//!
//! Without Monado a test fails when `CI=true` and otherwise says it skipped and why. A test
//! binary uses one of the two kinds.

use std::fs::File;
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use embody_robot::Side;

use parking_lot::{Mutex, MutexGuard};

static RUNTIME: OnceLock<Result<PathBuf, String>> = OnceLock::new();
/// One OpenXR instance at a time in a process: the in-process runtime is one system.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// The environment the runtime reads: the null compositor, the simulated headset and two
/// simple controllers (as `shared/monado/README.md` describes).
const MONADO_ENV: [(&str, &str); 4] = [
    ("XRT_COMPOSITOR_NULL", "1"),
    ("SIMULATED_ENABLE", "1"),
    ("SIMULATED_LEFT", "simple"),
    ("SIMULATED_RIGHT", "simple"),
];

fn shared_dir() -> PathBuf {
    std::env::var_os("EMBODY_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"))
}

/// Builds (once, cached) and finds Monado's manifest: `$XR_RUNTIME_JSON` when set, else what
/// `shared/monado/build.sh` prints.
fn find_monado() -> Result<PathBuf, String> {
    if let Some(path) = std::env::var_os("XR_RUNTIME_JSON") {
        return Ok(PathBuf::from(path));
    }
    let script = shared_dir().join("monado/build.sh");
    if !script.is_file() {
        return Err(format!("{} is missing", script.display()));
    }
    let output = Command::new("bash")
        .arg(&script)
        .output()
        .map_err(|e| format!("{}: {e}", script.display()))?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let tail: Vec<&str> = stderr.lines().rev().take(5).collect();
        return Err(format!(
            "{} failed ({}): {}",
            script.display(),
            output.status,
            tail.into_iter().rev().collect::<Vec<_>>().join(" / ")
        ));
    }
    let manifest = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
    if manifest.is_file() {
        Ok(manifest)
    } else {
        Err(format!(
            "build.sh printed {}, not a file",
            manifest.display()
        ))
    }
}

/// Holds Monado for one test: the environment is set and no other test of the process has
/// an OpenXR instance meanwhile (nor, for the remote driver, another process its port).
pub struct MonadoGuard {
    /// The runtime manifest in use.
    pub manifest: PathBuf,
    _port: Option<File>,
    _one: MutexGuard<'static, ()>,
}

/// Monado with its simulated headset and controllers for `test`, or `None` after saying why
/// the test skipped.
///
/// # Panics
/// When Monado cannot be built or found and `CI=true`.
pub fn monado(test: &str) -> Option<MonadoGuard> {
    let one = ONE_AT_A_TIME.lock();
    let manifest = runtime(test)?;
    Some(MonadoGuard {
        manifest,
        _port: None,
        _one: one,
    })
}

/// The remote driver's port, fixed by Monado.
pub const REMOTE_PORT: u16 = 4242;

/// Monado with its remote driver (a headset and two hands, hand tracking on) for `test`, or
/// `None` after saying why the test skipped. Only one process on the machine can hold the
/// driver's port: this waits for a lock file beside the system's temporary folder first.
///
/// # Panics
/// When Monado cannot be built or found and `CI=true`, or the lock file cannot be made.
pub fn monado_remote(test: &str) -> Option<MonadoGuard> {
    let one = ONE_AT_A_TIME.lock();
    let manifest = runtime(test)?;
    let lock_path = std::env::temp_dir().join(format!("embody-monado-remote-{REMOTE_PORT}.lock"));
    let port = File::create(&lock_path)
        .and_then(|file| file.lock().map(|()| file))
        .unwrap_or_else(|e| panic!("{test}: {}: {e}", lock_path.display()));
    // SAFETY: under the lock every OpenXR test takes before it starts a session, so no thread
    // of this crate reads the environment meanwhile.
    unsafe {
        std::env::set_var("P_OVERRIDE_ACTIVE_CONFIG", "remote");
        for (key, _) in MONADO_ENV.iter().skip(1) {
            std::env::remove_var(key);
        }
    }
    Some(MonadoGuard {
        manifest,
        _port: Some(port),
        _one: one,
    })
}

/// Builds and finds Monado once per process and sets the environment it reads.
fn runtime(test: &str) -> Option<PathBuf> {
    let found = RUNTIME.get_or_init(|| {
        let manifest = find_monado()?;
        let xdg = std::env::temp_dir().join("embody-xr-runtime-dir");
        std::fs::create_dir_all(&xdg).map_err(|e| format!("{}: {e}", xdg.display()))?;
        // SAFETY: done once, under the lock every OpenXR test takes before it starts a
        // session, so no thread of this crate reads the environment meanwhile.
        unsafe {
            std::env::set_var("XR_RUNTIME_JSON", &manifest);
            for (key, value) in MONADO_ENV {
                std::env::set_var(key, value);
            }
            if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
                std::env::set_var("XDG_RUNTIME_DIR", &xdg);
            }
        }
        Ok(manifest)
    });
    match found {
        Ok(manifest) => Some(manifest.clone()),
        Err(reason) if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!("{test}: Monado is required under CI and could not be had: {reason}")
        }
        Err(reason) => {
            use std::io::Write as _;
            // Past the harness's capture, so a passing run shows it.
            let _ = writeln!(
                std::io::stderr().lock(),
                "SKIPPED {test}: no Monado ({reason})"
            );
            None
        }
    }
}

/// `struct r_remote_data` of Monado's `src/xrt/drivers/remote/r_interface.h` (C layout): the
/// header, the head (two views and the centre pose, 128 bytes), then the left and the right
/// controller (120 bytes each).
const REMOTE_DATA_SIZE: usize = 376;
/// Where each controller's data starts.
const REMOTE_CONTROLLER_AT: [usize; 2] = [136, 256];
/// Within a controller: the pose (orientation x, y, z, w, then position), the five finger
/// curls (little, ring, middle, index, thumb), and the two flags.
const POSE_AT: usize = 0;
const CURLS_AT: usize = 52;
const HAND_TRACKING_ACTIVE_AT: usize = 104;
const ACTIVE_AT: usize = 105;

/// A test's end of Monado's remote driver: the devices' state, sent whole on each change.
pub struct RemoteDriver {
    stream: TcpStream,
    data: [u8; REMOTE_DATA_SIZE],
}

impl RemoteDriver {
    /// Connects to the driver of a session being made (it listens once the instance has its
    /// system), waiting up to `timeout`, and takes the state it announces.
    pub fn connect(timeout: Duration) -> std::io::Result<Self> {
        let deadline = Instant::now() + timeout;
        let mut stream = loop {
            match TcpStream::connect(("127.0.0.1", REMOTE_PORT)) {
                Ok(stream) => break stream,
                Err(e) if Instant::now() > deadline => return Err(e),
                Err(_) => std::thread::sleep(Duration::from_millis(50)),
            }
        };
        stream.set_nodelay(true)?;
        // The driver writes its reset state, then its latest: start from the latest.
        let mut data = [0; REMOTE_DATA_SIZE];
        stream.read_exact(&mut data)?;
        stream.read_exact(&mut data)?;
        Ok(Self { stream, data })
    }

    /// Puts `side`'s hand at `position` (stage, metres) with an identity orientation and the
    /// given finger curls (0 open to 1 curled: little, ring, middle, index, thumb), tracked.
    pub fn set_hand(&mut self, side: Side, position: [f32; 3], curls: [f32; 5]) {
        let at = REMOTE_CONTROLLER_AT[side as usize];
        let floats = [0.0, 0.0, 0.0, 1.0, position[0], position[1], position[2]];
        for (i, value) in floats.iter().enumerate() {
            self.put(at + POSE_AT + 4 * i, *value);
        }
        for (i, curl) in curls.iter().enumerate() {
            self.put(at + CURLS_AT + 4 * i, *curl);
        }
        self.data[at + HAND_TRACKING_ACTIVE_AT] = 1;
        self.data[at + ACTIVE_AT] = 1;
    }

    /// Puts `side`'s controller down (`false`: its pose and buttons are no longer tracked) or
    /// picks it up again, leaving the bare hand as it is.
    pub fn set_controller_held(&mut self, side: Side, held: bool) {
        self.data[REMOTE_CONTROLLER_AT[side as usize] + ACTIVE_AT] = u8::from(held);
    }

    /// Sends the state to the driver.
    pub fn send(&mut self) -> std::io::Result<()> {
        self.stream.write_all(&self.data)
    }

    fn put(&mut self, at: usize, value: f32) {
        self.data[at..at + 4].copy_from_slice(&value.to_ne_bytes());
    }
}
