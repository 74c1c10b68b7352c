//! The workstation in a real window, as a newcomer meets it: `embody` under Xvfb on its built-in
//! simulated Baxter, driven through the panel's buttons by the accessibility tree a screen reader
//! sees (scripts/window-first-hour.py, AT-SPI): the window opens, Demonstrate for me records
//! six, Train chooses a K, Reproduce puts the cube in the box, and no XDG_RUNTIME_DIR noise comes
//! first. Without Xvfb, a session bus or pyatspi (scripts/setup-debian.sh) it says so and skips;
//! under `CI=true` it fails.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::path::Path;
use std::process::Command;

/// The run's limit: five minutes for the release build (`cargo test --release`), as a newcomer's
/// `cargo run --release`; an unoptimised build's simulator, recorder and training take longer.
const LIMIT_SECS: u32 = if cfg!(debug_assertions) { 900 } else { 300 };

/// What the run needs and is missing, if anything.
fn missing() -> Option<String> {
    let runs = |program: &str, args: &[&str]| {
        Command::new(program)
            .args(args)
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let needs = [
        ("Xvfb", runs("Xvfb", &["-help"])),
        ("dbus-run-session", runs("dbus-run-session", &["--version"])),
        (
            "python3-pyatspi",
            runs("/usr/bin/python3", &["-c", "import pyatspi"]),
        ),
    ];
    let absent: Vec<&str> = needs
        .iter()
        .filter(|(_, ok)| !ok)
        .map(|(n, _)| *n)
        .collect();
    (!absent.is_empty()).then(|| absent.join(", "))
}

#[test]
fn a_newcomer_goes_from_the_window_to_the_cube_in_the_box_through_the_buttons() {
    if let Some(absent) = missing() {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "window: {absent} missing (scripts/setup-debian.sh installs them)"
        );
        eprintln!("window: skipped, {absent} missing (scripts/setup-debian.sh installs them)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts/window-first-hour.py");
    let output = Command::new("dbus-run-session")
        .arg("--")
        .arg("/usr/bin/python3")
        .arg(&script)
        .arg(env!("CARGO_BIN_EXE_embody"))
        .arg(dir.path())
        .arg(LIMIT_SECS.to_string())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    let report: serde_json::Value = stdout
        .lines()
        .rev()
        .find_map(|l| serde_json::from_str(l).ok())
        .unwrap_or_else(|| {
            panic!(
                "no report: {stdout}{}",
                String::from_utf8_lossy(&output.stderr)
            )
        });
    // Each phase's wall seconds, for the log.
    eprintln!("window: {report}");
    assert!(output.status.success(), "{report:#}");
    assert_eq!(report["in_box"], true, "{report:#}");
    assert!(
        report["k"].as_str().is_some_and(|k| k.contains("K = ")),
        "{report:#}"
    );
    assert_eq!(report["xdg_noise"], false, "{report:#}");
    assert!(
        report["first_stderr_line"]
            .as_str()
            .is_some_and(|l| l.contains("embody")),
        "Embody's line comes first: {report:#}"
    );
}
