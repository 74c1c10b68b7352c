//! `embody` with no command opens the workstation: where there is no display it says so in one
//! line, names the headless run, and fails without starting anything.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use std::process::Command;

#[test]
fn with_no_display_it_exits_with_one_line_naming_the_headless_run() {
    let output = Command::new(env!("CARGO_BIN_EXE_embody"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        // anyhow would add a backtrace to the line.
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    assert!(
        lines[0].contains("no display") && lines[0].contains("embody demo"),
        "{stderr}"
    );
    assert!(output.stdout.is_empty());
}

#[test]
fn without_a_runtime_directory_the_gpu_probe_prints_no_xdg_noise() {
    // `embody doctor` opens a wgpu instance (its GL backend probes Wayland), as the window does.
    let output = Command::new(env!("CARGO_BIN_EXE_embody"))
        .arg("doctor")
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        stdout.contains("wgpu adapter"),
        "the probe ran: {stdout}{stderr}"
    );
    assert!(!stderr.contains("XDG_RUNTIME_DIR"), "{stderr}");
}
