//! `embody demo` in short (3 demonstrations, 2 reproductions, a small K sweep): the scripted
//! operator's demonstrations are recorded through the session, every reproduction is judged by
//! the success criteria, and the JSON and the report folder hold what the issue asks for.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use embody::mission::{demo, report};
use embody_lbd::{Criterion, KChoice, TrainingSettings};

#[test]
fn a_short_demo_records_trains_reproduces_and_reports() {
    let dir = tempfile::tempdir().unwrap();
    let settings = demo::DemoSettings {
        demos: 3,
        trials: 2,
        seed: 3,
        // Debug builds fit slowly: a short sweep without the leave-one-out column.
        training: TrainingSettings {
            k: KChoice::Auto {
                criterion: Criterion::Aic,
                k_max: 6,
            },
            leave_one_out: false,
            ..TrainingSettings::default()
        },
        ..demo::DemoSettings::new(dir.path().to_owned())
    };
    let run = demo::run(settings, &|line| eprintln!("{line}")).unwrap();

    assert_eq!(run.demos.len(), 3);
    for d in &run.demos {
        assert!(d.mcap.is_file() && d.csv.is_file(), "{d:?}");
        assert!(d.samples > 500 && d.duration_secs > 5.0, "{d:?}");
    }
    assert_eq!(run.demonstrations.len(), 3);
    assert!(dir.path().join("model.json").is_file());
    let k = run.training.model.selection.k;
    assert!((1..=6).contains(&k));

    assert_eq!(run.trials.len(), 2);
    for t in &run.trials {
        // Success is exactly: in the box, grasped once, released once, never dropped.
        let criteria = t.in_box && t.grasps == 1 && t.releases == 1 && !t.dropped;
        assert_eq!(t.cause.is_none(), criteria, "{t:?}");
        assert_eq!(t.result, if criteria { "success" } else { "failure" });
        assert!(!t.trace.is_empty() && t.steps == t.trace.len(), "{t:?}");
    }
    assert!(
        run.successes() >= 1,
        "the operator's demonstrations teach the task: {:?}",
        run.trials
    );

    let json = report::json(&run);
    assert_eq!(json["trials"].as_array().unwrap().len(), 2);
    assert_eq!(json["successes"], run.successes());
    assert_eq!(json["success_rate"], run.success_rate());
    assert_eq!(json["k"], k);
    for t in json["trials"].as_array().unwrap() {
        assert_eq!(t["object"].as_array().unwrap().len(), 3, "{t}");
        assert_eq!(t["box"].as_array().unwrap().len(), 3, "{t}");
        assert!(t["result"].is_string(), "{t}");
        assert!(
            t["cause"].is_null() == (t["result"] == "success"),
            "a cause exactly for a failure: {t}"
        );
    }

    let folder = dir.path().join("report");
    let written = report::write(&run, &folder).unwrap();
    for name in [
        "report.md",
        "report.json",
        "k_table.png",
        "paths_top.png",
        "height.png",
    ] {
        let path = folder.join(name);
        assert!(written.contains(&path), "{name} in {written:?}");
        assert!(std::fs::metadata(&path).unwrap().len() > 0, "{name}");
    }
    let png = image::open(folder.join("k_table.png")).unwrap();
    assert_eq!((png.width(), png.height()), (1000, 700));
}
