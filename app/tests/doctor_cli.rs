//! `embody doctor --json` against Monado (see `embody_xr::testing`): one JSON object with the
//! OpenXR keys, a session that reached FOCUSED, its frames, both controllers.

#[path = "util/cli.rs"]
mod cli;

use std::process::Command;

use cli::json_of;

#[test]
fn doctor_json_reports_a_focused_monado_session() {
    // Sets the runtime's environment, which the child inherits.
    let Some(_monado) = embody_xr::testing::monado("doctor_cli") else {
        return;
    };
    let output = Command::new(env!("CARGO_BIN_EXE_embody"))
        .args(["doctor", "--json"])
        .output()
        .unwrap();
    let report = json_of(&output);
    let openxr = &report["openxr"];
    assert!(
        openxr["runtime"]
            .as_str()
            .is_some_and(|r| r.contains("Monado")),
        "{report}"
    );
    assert_eq!(openxr["session_state"], "FOCUSED", "{report}");
    assert!(openxr["frames"].as_u64().is_some_and(|f| f > 0), "{report}");
    assert_eq!(openxr["controllers_located"], true, "{report}");
    // The simulated controllers are no hands (the remote driver's are: tests/hands.rs).
    assert_eq!(openxr["hand_tracking"], false, "{report}");
    for key in ["display", "wgpu_adapter", "baxter_meshes"] {
        assert!(report[key]["ok"].is_boolean(), "{key} in {report}");
    }
}
