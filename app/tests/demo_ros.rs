//! `embody demo --ros` in short (3 demonstrations, 2 reproductions) against `embody sim` on a real
//! roscore: the objects are put down through the sim's scene-setup services, the demonstrations
//! are recorded from the ROS topics, every reproduction is judged by the success criteria, and
//! the demonstrations read back from their MCAPs give the model their CSVs gave.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

#[path = "../../robot/tests/util/mod.rs"]
mod ros_peers;
#[path = "util/short_demo.rs"]
mod short_demo;

use embody::mission::{demo, mcap_model, report};
use embody::workstation::RosChoice;

#[test]
fn a_short_demo_over_ros_is_judged_and_its_mcaps_give_the_csvs_model() {
    let Some(core) = ros_peers::Roscore::start() else {
        return;
    };
    let _sim = core.spawn_peer(env!("CARGO_BIN_EXE_embody"), &["sim", "--camera-fps", "0"]);
    let dir = tempfile::tempdir().unwrap();
    let settings = demo::DemoSettings {
        ros: Some(RosChoice {
            master_uri: Some(core.uri()),
            node_name: "/embody_demo".to_owned(),
            camera_topic: None,
            commands: true,
        }),
        ..short_demo::settings(dir.path())
    };
    let run = demo::run(settings, &|line| eprintln!("{line}")).unwrap();

    assert_eq!(run.demos.len(), 3);
    for d in &run.demos {
        assert!(d.mcap.is_file() && d.csv.is_file(), "{d:?}");
        // Baxter's 100 Hz over ROS, for the operator's whole task.
        assert!(d.samples > 500 && d.duration_secs > 5.0, "{d:?}");
    }
    // Each demonstration's object where the scene setup put it, in its area.
    let demo::Placing::InArea(area) = run.settings.placing else {
        panic!(
            "grab-and-place draws its object in an area: {:?}",
            run.settings.placing
        );
    };
    for d in &run.demos {
        assert!((area.x_m[0]..=area.x_m[1]).contains(&d.object[0]), "{d:?}");
        assert!((area.y_m[0]..=area.y_m[1]).contains(&d.object[1]), "{d:?}");
    }
    assert_eq!(run.trials.len(), 2);
    for t in &run.trials {
        let criteria = t.placed && t.grasps == 1 && t.releases == 1 && !t.dropped;
        assert_eq!(t.cause.is_none(), criteria, "{t:?}");
        assert!(!t.trace.is_empty() && t.steps == t.trace.len(), "{t:?}");
    }
    assert!(
        run.successes() >= 1,
        "the operator's demonstrations over ROS teach the task: {:?}",
        run.trials
    );
    let json = report::json(&run);
    assert_eq!(json["successes"], run.successes());
    assert_eq!(json["trials"].as_array().unwrap().len(), 2);

    // The MCAPs alone: the same samples, and the same model to numerical tolerance.
    let agreement = mcap_model::compare(&run, &dir.path().join("from_mcap")).unwrap();
    eprintln!("{agreement:?}");
    assert_eq!(agreement.demonstrations, 3);
    assert_eq!(agreement.csv_samples, agreement.mcap_samples);
    assert!(agreement.max_sample_difference < 1e-9, "{agreement:?}");
    assert!(agreement.max_weight_difference < 1e-6, "{agreement:?}");
    assert!(agreement.max_mean_difference < 1e-6, "{agreement:?}");
    assert!(agreement.max_covariance_difference < 1e-9, "{agreement:?}");
}
