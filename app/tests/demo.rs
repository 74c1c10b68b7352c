//! `embody demo` and `embody experiments` in short (3 demonstrations, a few reproductions, a
//! small K sweep): the scripted operator's demonstrations are recorded through the session,
//! every reproduction is judged by the success criteria, and the JSON and the report folders
//! hold what the issue asks for.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

#[path = "util/short_demo.rs"]
mod short_demo;

use embody::mission::demo::DemoSettings;
use embody::mission::{demo, experiments, report, slow_arm};
use embody_lbd::{Criterion, KChoice, TrainingSettings};
use embody_robot::SimWorld;

#[test]
fn a_short_demo_records_trains_reproduces_and_reports() {
    let dir = tempfile::tempdir().unwrap();
    let settings = short_demo::settings(dir.path());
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
        let criteria = t.placed && t.grasps == 1 && t.releases == 1 && !t.dropped;
        assert_eq!(t.cause.is_none(), criteria, "{t:?}");
        assert_eq!(t.result(), if criteria { "success" } else { "failure" });
        assert!(!t.trace.is_empty() && t.steps == t.trace.len(), "{t:?}");
        let (target, hand) = t.trace.last().unwrap();
        assert!(
            (target.z - hand.z - (t.end_target_above_release_m - t.end_hand_above_release_m)).abs()
                < 1e-12,
            "both heights from one release spot: {t:?}"
        );
        assert!(t.closest_to_release_m.is_finite(), "{t:?}");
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

#[test]
fn the_thesis_task_reproduces_at_least_9_of_10_times_under_physics() {
    // The 90 %, in short: the full run (`embody demo`, 8 demonstrations, 20 trials, K by
    // AIC) is the README's. Debug builds fit slowly: CSVs at 25 Hz and one K, 16, as the other
    // tasks' short tests.
    let dir = tempfile::tempdir().unwrap();
    let defaults = DemoSettings::new(dir.path().to_owned());
    let settings = DemoSettings {
        trials: 10,
        record_rate_hz: 25.0,
        training: TrainingSettings {
            k: KChoice::Fixed(16),
            leave_one_out: false,
            ..defaults.training.clone()
        },
        ..defaults
    };
    assert_eq!(settings.world, SimWorld::Physics);
    let run = demo::run(settings, &|line| eprintln!("{line}")).unwrap();
    eprint!("{}", report::text(&run));
    assert_eq!((run.demos.len(), run.trials.len()), (8, 10));
    assert!(run.successes() >= 9, "{:?}", run.trials);
}

/// `text` without what the wall clock decides: the K table's fit times (its sixth column) and
/// the wall-time line.
fn without_timings(text: &str) -> Vec<String> {
    let mut in_k_table = false;
    text.lines()
        .filter(|line| !line.starts_with("wall time"))
        .map(|line| {
            if line.contains("fit [ms]") {
                in_k_table = true;
            } else if line.starts_with("K = ") {
                in_k_table = false;
            }
            let fields: Vec<&str> = line.split_whitespace().collect();
            let k_row = fields.first().is_some_and(|f| f.parse::<usize>().is_ok());
            if in_k_table && k_row {
                let kept: Vec<&str> = fields
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| i != 5)
                    .map(|(_, f)| *f)
                    .collect();
                kept.join(" ")
            } else {
                line.to_owned()
            }
        })
        .collect()
}

#[test]
fn two_lockstep_runs_with_one_seed_print_the_same_tables() {
    let tables = || {
        let dir = tempfile::tempdir().unwrap();
        let run = demo::run(short_demo::settings(dir.path()), &|_| {}).unwrap();
        (report::text(&run), run.trials)
    };
    let (first, first_trials) = tables();
    let (second, second_trials) = tables();
    assert!(first.contains("result"), "{first}");
    assert_eq!(without_timings(&first), without_timings(&second));
    // Down to every step of the hands.
    for (a, b) in first_trials.iter().zip(&second_trials) {
        assert_eq!(a.trace, b.trace);
    }
}

/// The slow arm's positions in short.
const SLOW_TRIALS: usize = 2;
/// A ratio at which fixed timing misses every grasp (from 0.06 down in docs/mission.md's run of 8
/// demonstrations). Under physics (2026-12-24 23:35 UTC, and 2026-12-25 06:22 with the time
/// scaling that stops) adaptive timing succeeded at 1 of 2 positions here (the other knocked
/// before the grasp), fixed timing at none (never grasped, knocked before the grasp).
const SLOWEST: f64 = 0.06;

#[test]
fn short_experiments_report_each_section_with_its_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let mut settings = experiments::ExperimentSettings::new(dir.path().to_owned());
    settings.trials = 3;
    settings.slow_trials = SLOW_TRIALS;
    settings.slow_ratios = vec![SLOWEST];
    settings.box_trials = 1;
    settings.constant_demos = 3;
    settings.constant_k = 2;
    settings.constant_trials = 1;
    settings.gripper_trials = 1;
    settings.mission.demos = 3;
    settings.mission.seed = 4;
    // K up to 6 as in the short demo (with up to 4, and the leave-one-out column, no
    // reproduction of this test grasped at all).
    settings.mission.training = TrainingSettings {
        k: KChoice::Auto {
            criterion: Criterion::Aic,
            k_max: 6,
        },
        k_cap: 6,
        leave_one_out: false,
        ..TrainingSettings::default()
    };
    let settings_compared = settings.in_the_other_world();
    let found = experiments::run(settings, &|line| eprintln!("{line}")).unwrap();
    let run = &found.run;
    assert_eq!(run.trials.len(), 3);
    // The reproductions' objects come from the demonstrated area grown by 5 cm.
    let demo::Placing::InArea(area) = run.settings.placing.grown(experiments::AREA_MARGIN_M) else {
        panic!(
            "the experiments draw the objects in an area: {:?}",
            run.settings.placing
        );
    };
    assert_eq!(run.settings.trial_placing, demo::Placing::InArea(area));
    for t in &run.trials {
        assert!((area.x_m[0]..=area.x_m[1]).contains(&t.object[0]), "{t:?}");
        assert!((area.y_m[0]..=area.y_m[1]).contains(&t.object[1]), "{t:?}");
    }
    let steps: usize = run.trials.iter().map(|t| t.steps).sum();
    assert_eq!(found.steps_timed, steps);
    assert_eq!(found.timing.len(), 5);
    let whole = found.timing.last().unwrap();
    for part in &found.timing {
        assert!(
            part.median_ms <= part.p99_ms && part.p99_ms <= part.max_ms,
            "{part:?}"
        );
        assert!(
            part.mean_ms <= whole.mean_ms + 1e-9,
            "{part:?} within {whole:?}"
        );
    }

    let json = experiments::json(&found, None);
    assert_eq!(json["trials"].as_array().unwrap().len(), 3);
    assert_eq!(json["successes"], run.successes());
    assert_eq!(json["success_rate"], run.success_rate());
    assert_eq!(json["timing"].as_array().unwrap().len(), 5);
    // The slow arm: fixed timing runs ahead of the arm and skips the grasp; adaptive timing
    // waits for it and succeeds (the thesis's stated limitation, and its remedy).
    assert!(slow_arm::SPEED_RATIOS.contains(&SLOWEST));
    assert_eq!(found.slow_arm.len(), 1);
    let slowest = &found.slow_arm[0];
    assert_eq!(slowest.speed_ratio, SLOWEST);
    assert_eq!(slowest.trials.len(), SLOW_TRIALS);
    let (adaptive, fixed) = (slowest.adaptive(), slowest.fixed());
    let slow_json = &json["slow_arm"]["ratios"][0];
    assert_eq!(slow_json["adaptive"]["successes"], adaptive.successes);
    assert_eq!(slow_json["fixed"]["successes"], fixed.successes);
    assert!(
        adaptive.successes + 1 >= SLOW_TRIALS && adaptive.successes > fixed.successes,
        "{adaptive:?} against {fixed:?}"
    );
    // Its hand, far behind its target, either passes the grasp spot by or, under physics,
    // runs into the object on its late way down.
    assert!(
        fixed.failures.iter().all(|(cause, _)| matches!(
            cause,
            demo::FailureCause::NeverGrasped | demo::FailureCause::Knocked
        )),
        "fixed timing fails by missing the grasp: {fixed:?}"
    );
    let moved = found.box_moved.as_ref().unwrap();
    assert_eq!((moved.demos.len(), moved.trials.len()), (3, 1));
    let in_area = |b: [f64; 3]| {
        let area = experiments::BOX_AREA;
        (area.x_m[0]..=area.x_m[1]).contains(&b[0]) && (area.y_m[0]..=area.y_m[1]).contains(&b[1])
    };
    assert!(
        moved.demos.iter().all(|d| in_area(d.r#box)),
        "{:?}",
        moved.demos
    );
    assert!(
        moved.trials.iter().all(|t| in_area(t.r#box)),
        "{:?}",
        moved.trials
    );
    assert_eq!(json["box_moved"]["successes"], moved.successes());
    for slow in &slowest.trials {
        assert_eq!(
            slow.adaptive.object, slow.fixed.object,
            "one position, both timings"
        );
    }

    // 1. The constant object and box: every demonstration's object at the one spot, the K asked.
    let (constant, over_time) = found.constant.as_ref().unwrap();
    assert_eq!((constant.demos.len(), constant.trials.len()), (3, 1));
    let [x, y] = experiments::CONSTANT_OBJECT_XY;
    for d in constant
        .demos
        .iter()
        .map(|d| d.object)
        .chain(constant.trials.iter().map(|t| t.object))
    {
        assert!((d[0] - x).abs() < 1e-9 && (d[1] - y).abs() < 1e-9, "{d:?}");
    }
    assert_eq!(constant.training.model.selection.k, 2);
    assert_eq!(over_time.secs.len(), constant.training.model.aligned_length);
    assert_eq!(over_time.frames.len(), 3);

    // 2. The band of the hand seen from the object is narrow at the grasp, from the box at the
    // release (the object moved, the box did not).
    let events = found.events.unwrap();
    assert!(events.grasp_step < events.release_step, "{events:?}");
    let band = |name: &str| found.bands.iter().find(|b| b.frame == name).unwrap();
    let (object, boxed) = (band("object"), band("box"));
    assert!(object.at_grasp_mm < boxed.at_grasp_mm, "{:?}", found.bands);
    assert!(
        boxed.at_release_mm < object.at_release_mm,
        "{:?}",
        found.bands
    );

    // 4. One regression per K of the sweep.
    assert_eq!(found.per_k.len(), run.training.model.selection.table.len());

    // 3. Each gripper control at the same position; the counts add up.
    assert_eq!(
        found.gripper.len(),
        embody::mission::gripper_trials::CONTROLS.len()
    );
    for s in embody::mission::gripper_trials::summaries(&found.gripper) {
        assert_eq!(s.trials, 1, "{s:?}");
        assert!(s.drops <= s.trials && s.successes <= s.trials, "{s:?}");
    }
    let objects: Vec<[f64; 3]> = found.gripper.iter().map(|t| t.trial.object).collect();
    assert!(objects.windows(2).all(|w| w[0] == w[1]), "{objects:?}");

    // 6. The teleoperation's lag on every arm axis, within what was looked for.
    let teleop = found.teleop.as_ref().unwrap();
    assert!(teleop.frames > 500, "{}", teleop.frames);
    for lag in teleop.arm_lag_secs {
        let lag = lag.expect("the arm moves on every axis");
        assert!(
            (0.0..=embody::mission::teleop_lag::MAX_LAG_SECS).contains(&lag),
            "{lag}"
        );
    }

    // 7. Clear the table: one reproduction per object found until one fails; clear only when
    // all three went in.
    let cleared = found.clear_table.as_ref().unwrap();
    assert_eq!(cleared.objects.len(), 3);
    let n = cleared.reproductions.len();
    assert!((1..=3).contains(&n), "{n}");
    assert!(
        cleared.reproductions[..n - 1]
            .iter()
            .all(|t| t.cause.is_none()),
        "it stops at the first failure"
    );
    assert_eq!(
        cleared.clear,
        cleared.successes() == 3,
        "{:?}",
        cleared.reproductions
    );

    // The MCAPs recorded in-process make the CSVs again: the same samples, the same model.
    let mcap = found.mcap;
    assert_eq!(
        (mcap.demonstrations, mcap.csv_samples),
        (3, mcap.mcap_samples)
    );
    assert!(mcap.max_sample_difference < 1e-9, "{mcap:?}");
    assert!(mcap.max_mean_difference < 1e-6, "{mcap:?}");
    assert_eq!(json["mcap_model"]["k"], run.training.model.selection.k);

    // The same in the other world, for the side-by-side section: here only its randomised
    // trials, at the same positions (the same seed).
    let mut in_other = settings_compared;
    (
        in_other.constant_demos,
        in_other.box_trials,
        in_other.gripper_trials,
    ) = (0, 0, 0);
    (in_other.slow_trials, in_other.clear_table) = (0, false);
    assert_eq!(in_other.mission.world, embody_robot::SimWorld::Kinematic);
    let other = experiments::run(in_other, &|line| eprintln!("{line}")).unwrap();
    assert_eq!(
        experiments::world_of(&found),
        embody_robot::SimWorld::Physics
    );
    assert_eq!(
        experiments::world_of(&other),
        embody_robot::SimWorld::Kinematic
    );
    let positions = |e: &experiments::Experiments| -> Vec<[f64; 3]> {
        e.run.trials.iter().map(|t| t.object).collect()
    };
    assert_eq!(
        positions(&found),
        positions(&other),
        "the same trials' positions"
    );
    let sides = experiments::json(&found, Some(&other));
    let row = |world: usize| {
        sides["worlds"]["worlds"][world]["experiments"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["experiment"] == "randomised trials")
            .unwrap()
            .clone()
    };
    assert_eq!(sides["worlds"]["worlds"][1]["world"], "kinematic");
    for (world, e) in [(0, &found), (1, &other)] {
        assert_eq!(row(world)["successes"], e.run.successes());
        assert_eq!(row(world)["out_of"], 3);
    }
    // Every difference listed is a trial whose outcome the world changed.
    for d in sides["worlds"]["differences"].as_array().unwrap() {
        assert_ne!(d["physics"], d["kinematic"], "{d}");
    }
    let changed = |e: &experiments::Experiments, i: usize| e.run.trials[i].cause;
    let differing = (0..3)
        .filter(|&i| changed(&found, i) != changed(&other, i))
        .count();
    let listed = sides["worlds"]["differences"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["experiment"] == "randomised trials")
        .count();
    assert_eq!(listed, differing);

    let folder = dir.path().join("report");
    experiments::write(&found, Some(&other), &folder).unwrap();
    let md = std::fs::read_to_string(folder.join("experiments.md")).unwrap();
    assert!(md.contains("## The two worlds side by side"), "{md}");
    assert!(
        md.contains(&format!(
            "| randomised trials | {}/3 |",
            found.run.successes()
        )),
        "{md}"
    );
    for section in [
        "## 1. A constant object and box",
        "## 2. The object moved",
        "## The gripper from time and from space",
        "## Teleoperation's responsiveness",
        "## Clear the table",
        "## Success over 3 randomised trials",
        "## The K sweep",
        "## Reproduction timing",
        "## The box moved too",
        "## A slow arm",
        "## The model from the MCAP recordings",
    ] {
        assert!(md.contains(section), "{section} in\n{md}");
    }
    for name in [
        "trials_top.png",
        "k_table.png",
        "k_loo.png",
        "timing.png",
        "box_moved_top.png",
        "constant_gmm.png",
        "constant_gmr.png",
        "constant_gripper.png",
        "frames_gmr.png",
        "reproductions_3d.png",
        "k_gmr.png",
        "teleop.png",
        "clear_table_top.png",
    ] {
        assert!(md.contains(name), "{name} linked");
        assert!(
            std::fs::metadata(folder.join(name)).unwrap().len() > 0,
            "{name}"
        );
    }
}
