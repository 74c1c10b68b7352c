//! The `embody lbd` commands, run as a user runs them.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Test helpers fail the test by panicking.

#[path = "util/cli.rs"]
mod cli;

use std::path::Path;
use std::process::{Command, Output};

use cli::json_of;

fn embody(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_embody"))
        .args(args)
        .output()
        .expect("the embody binary runs")
}

/// `embody lbd reproduce MODEL --json` for an object and a box inside the demos' area: the run
/// and the object it printed, whether the reproduction succeeded or not.
fn reproduce_json(model: &Path, trajectory: &Path) -> (Output, serde_json::Value) {
    let output = embody(&[
        "lbd",
        "reproduce",
        path(model),
        "--p-o",
        "0.65,-0.2,-0.05",
        "--p-f",
        "0.55,-0.6,0",
        "--out",
        path(trajectory),
        "--json",
    ]);
    let printed = serde_json::from_slice(&output.stdout).expect("one JSON object on stdout");
    (output, printed)
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn demo_then_align_train_reproduce_on_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    let demo = json_of(&embody(&[
        "lbd",
        "demo",
        "--demos",
        "4",
        "--trials",
        "1",
        "--k",
        "4",
        "--no-loo",
        "--json",
        "--out",
        path(&out),
    ]));
    assert_eq!(demo["k"], 4);
    assert_eq!(demo["trials"].as_array().unwrap().len(), 1);

    let aligned = dir.path().join("aligned");
    let align = json_of(&embody(&[
        "lbd",
        "align",
        path(&out.join("demos")),
        "--method",
        "events",
        "--out",
        path(&aligned),
        "--json",
    ]));
    assert_eq!(align["demonstrations"].as_array().unwrap().len(), 4);
    for name in ["1.csv", "2.csv", "3.csv", "4.csv"] {
        assert!(aligned.join(name).is_file(), "{name} written");
    }

    let model = dir.path().join("model.json");
    let train = json_of(&embody(&[
        "lbd",
        "train",
        path(&out.join("demos")),
        "--k",
        "auto",
        "--criterion",
        "bic",
        "--k-max",
        "3",
        "--k-cap",
        "3",
        "--no-loo",
        "--out",
        path(&model),
        "--json",
    ]));
    assert_eq!(train["criterion"], "bic");
    let table = train["table"].as_array().unwrap();
    assert_eq!(table.len(), 3);
    // At the cap the edge is said; inside the range nothing is. No held-out column, no folds.
    let edge = match train["k"].as_u64() {
        Some(3) => serde_json::json!({ "capped": { "cap": 3 } }),
        _ => serde_json::Value::Null,
    };
    assert_eq!(train["edge"], edge);
    assert_eq!(train["validation"], serde_json::Value::Null);
    let best = table
        .iter()
        .min_by(|a, b| {
            a["bic"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["bic"].as_f64().unwrap())
        })
        .unwrap();
    assert_eq!(train["k"], best["k"]);
    for key in ["k", "loglik", "aic", "bic", "loo", "fit_ms"] {
        assert!(table[0].get(key).is_some(), "table rows have `{key}`");
    }

    let trajectory = dir.path().join("traj.csv");
    let (output, reproduce) = reproduce_json(&model, &trajectory);
    // A model of four demonstrations with K <= 3 may miss the grasp: the exit code says which.
    assert_eq!(
        output.status.success(),
        reproduce["outcome"]["success"] == true,
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(reproduce["outcome"]["steps"].as_u64().unwrap() > 10);
    let text = std::fs::read_to_string(&trajectory).unwrap();
    assert!(text.starts_with("t,x,y,z,grip,"), "{}", &text[..40]);
}

#[test]
fn bad_files_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos");
    std::fs::create_dir(&demos).unwrap();
    std::fs::write(
        demos.join("1.csv"),
        "time,right_x,right_y,right_z,right_grip,p_o_x,p_o_y,p_o_z,p_f_x,p_f_y,p_f_z\n0,1,2,x,0,4,5,6,7,8,9\n",
    )
    .unwrap();
    let model = dir.path().join("model.json");
    let output = embody(&["lbd", "train", path(&demos), "--out", path(&model)]);
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("1.csv:2:4: `right_z`: `x` is not a number"),
        "{stderr}"
    );
    assert!(!model.exists(), "nothing written on failure");

    std::fs::write(&model, "{\"format\": \"embody-lbd-model\", \"version\": 1").unwrap();
    let output = embody(&[
        "lbd",
        "reproduce",
        path(&model),
        "--p-o",
        "0,0,0",
        "--p-f",
        "0,0,0",
        "--out",
        path(&dir.path().join("t.csv")),
    ]);
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("model.json:1:"), "{stderr}");

    let output = embody(&[
        "lbd",
        "reproduce",
        path(&model),
        "--p-o",
        "0,nan,0",
        "--p-f",
        "0,0,0",
        "--out",
        "t.csv",
    ]);
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("three finite numbers"));
}

#[test]
fn recorder_jitter_is_a_warning_and_a_failed_reproduction_an_exit_code() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    json_of(&embody(&[
        "lbd",
        "demo",
        "--demos",
        "3",
        "--trials",
        "0",
        "--k",
        "3",
        "--no-loo",
        "--json",
        "--out",
        path(&out),
    ]));

    // A recorder that stores the detected object at every sample: p_o_x off by 1 mm on line 3.
    let demos = out.join("demos");
    let file = demos.join("2.csv");
    let text = std::fs::read_to_string(&file).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut fields: Vec<String> = lines[2].split(',').map(str::to_owned).collect();
    let p_o_x: f64 = fields[5].parse().unwrap();
    fields[5] = (p_o_x + 0.001).to_string();
    lines[2] = fields.join(",");
    std::fs::write(&file, lines.join("\n") + "\n").unwrap();
    let aligned = dir.path().join("aligned");
    let align = |extra: &[&str]| {
        let mut args = vec!["lbd", "align", path(&demos), "--out", path(&aligned)];
        args.extend_from_slice(extra);
        embody(&args)
    };
    let output = align(&["--json"]);
    json_of(&output);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("WARN"), "{stderr}");
    assert!(
        stderr.contains("2.csv: `p_o_x` strays up to 1.000 mm from its first sample"),
        "{stderr}"
    );
    let output = align(&["--frame-tolerance", "0.0005"]);
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("2.csv:3:6: `p_o_x`: "), "{stderr}");

    // A model whose gripper never closes: the grasp spot is ten metres from the object.
    let model = out.join("model.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    json["gripper"]["grasp"]["mean"] = serde_json::json!([10.0, 10.0, 10.0]);
    std::fs::write(&model, json.to_string()).unwrap();
    let trajectory = dir.path().join("traj.csv");
    let (output, printed) = reproduce_json(&model, &trajectory);
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(printed["outcome"]["success"], false);
    // Neither event happens: the grasp and the release are never measured.
    assert_eq!(
        printed["outcome"]["event_errors_m"],
        serde_json::json!([null, null])
    );
    assert!(String::from_utf8_lossy(&output.stderr).contains("the reproduction FAILED"));
    assert!(
        trajectory.is_file(),
        "the trajectory is written for a look at why"
    );
}

#[test]
fn a_task_file_names_the_frames_to_train_and_reproduce() {
    let dir = tempfile::tempdir().unwrap();
    let tasks = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks");
    let stack = tasks.join("stack.toml");
    let task = embody_lbd::Task::read(&stack).unwrap();
    // A small set, so the test stays short: what it checks is the wiring, not the fit.
    let synthetic = embody_lbd::SyntheticTask {
        demonstrations: 4,
        sample_rate_hz: 10.0,
        ..embody_lbd::SyntheticTask::stack(task)
    };
    let demos = dir.path().join("demos");
    embody_lbd::write_demonstration_folder(&demos, &synthetic.generate().unwrap()).unwrap();
    let model = dir.path().join("stack.json");
    let train = |task: &Path| {
        embody(&[
            "lbd",
            "train",
            path(&demos),
            "--task",
            path(task),
            "--k",
            "4",
            "--no-loo",
            "--out",
            path(&model),
            "--json",
        ])
    };
    // The stack's files are not grab-and-place's: the default task refuses them by name.
    let output = train(&tasks.join("grab-and-place.toml"));
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("missing column `p_o_x`"));
    assert_eq!(json_of(&train(&stack))["k"], 4);

    let trajectory = dir.path().join("t.csv");
    let reproduce = |extra: &[&str]| {
        let mut args = vec!["lbd", "reproduce", path(&model), "--json"];
        args.extend(extra);
        args.extend(["--out", path(&trajectory)]);
        embody(&args)
    };
    let frames = [
        "--frame",
        "a=0.6,-0.3,-0.05",
        "--frame",
        "b=0.55,-0.65,-0.05",
        "--frame",
        "c=0.75,-0.25,-0.05",
    ];
    let output = reproduce(&frames);
    // The run's outcome may fail with so few samples; its JSON is printed either way.
    let reproduced: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let errors = reproduced["outcome"]["event_errors_m"].as_array().unwrap();
    assert_eq!(errors.len(), 4, "{reproduced}");

    let output = reproduce(&frames[..4]);
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("give the position of the frame `c`"));
    let grab_and_place = tasks.join("grab-and-place.toml");
    let mut wrong = frames.to_vec();
    wrong.extend(["--task", path(&grab_and_place)]);
    let output = reproduce(&wrong);
    assert!(String::from_utf8_lossy(&output.stderr).contains("was trained for the task `stack`"));
}

#[test]
fn an_oriented_task_writes_the_orientation_in_the_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/grab-and-place-oriented.toml");
    let synthetic = embody_lbd::SyntheticTask {
        task: embody_lbd::Task::read(&file).unwrap(),
        demonstrations: 4,
        sample_rate_hz: 10.0,
        event_yaws_rad: vec![0.6, -0.4],
        ..embody_lbd::SyntheticSettings::default().task()
    };
    let demos = dir.path().join("demos");
    embody_lbd::write_demonstration_folder(&demos, &synthetic.generate().unwrap()).unwrap();
    let model = dir.path().join("oriented.json");
    let trained = embody(&[
        "lbd",
        "train",
        path(&demos),
        "--task",
        path(&file),
        "--k",
        "6",
        "--no-loo",
        "--out",
        path(&model),
    ]);
    assert!(
        trained.status.success(),
        "{}",
        String::from_utf8_lossy(&trained.stderr)
    );
    let trajectory = dir.path().join("t.csv");
    embody(&[
        "lbd",
        "reproduce",
        path(&model),
        "--p-o",
        "0.65,-0.2,-0.175",
        "--p-f",
        "0.55,-0.4,-0.2",
        "--out",
        path(&trajectory),
    ]);
    let text = std::fs::read_to_string(&trajectory).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(header[header.len() - 4..], ["qx", "qy", "qz", "qw"]);
    // The last command: the hand turned -0.4 rad about the vertical from pointing down, as at
    // every demonstrated release.
    let last: Vec<f64> = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let q = &last[last.len() - 4..];
    let rotation = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        q[3], q[0], q[1], q[2],
    ));
    let turn = (rotation * embody_lbd::grasp_reference().inverse()).scaled_axis();
    assert!((turn.z + 0.4).abs() < 0.01, "{turn:?}");
}
