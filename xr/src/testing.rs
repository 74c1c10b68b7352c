//! For tests and benchmarks: Monado, the open-source OpenXR runtime, built by the project's
//! `shared/monado/build.sh` and run in process with its simulated headset and controllers and
//! the null compositor (no display, no GPU: Mesa's lavapipe).
//!
//! Without Monado a test fails when `CI=true` and otherwise says it skipped and why.

use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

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
/// an OpenXR instance meanwhile.
pub struct MonadoGuard {
    /// The runtime manifest in use.
    pub manifest: PathBuf,
    _one: MutexGuard<'static, ()>,
}

/// Monado for `test`, or `None` after saying why the test skipped.
///
/// # Panics
/// When Monado cannot be built or found and `CI=true`.
pub fn monado(test: &str) -> Option<MonadoGuard> {
    let one = ONE_AT_A_TIME.lock();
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
        Ok(manifest) => Some(MonadoGuard {
            manifest: manifest.clone(),
            _one: one,
        }),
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
