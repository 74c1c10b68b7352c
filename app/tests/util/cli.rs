//! Running `embody` as a user does, for the tests of its commands.

use std::process::Output;

/// The one JSON object a successful `--json` run prints; fails the test with the run's stderr
/// when it did not succeed.
#[allow(clippy::expect_used)] // A test helper: failing the test is right.
pub fn json_of(output: &Output) -> serde_json::Value {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("one JSON object on stdout")
}
