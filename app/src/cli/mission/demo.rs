//! `embody demo [--out DIR] [--json] [--demos 8] [--trials 20] [--seed 1] [--k-max 10]
//! [--task FILE] [--scene FILE] [--ros [URI]]`: the scripted operator teaches the simulated
//! Baxter (in this process, or `embody sim` on a ROS master) through teleoperation, the session
//! trains, and reproductions with new object positions are judged; prints the table (or one JSON
//! object) and, with `--out`, writes the recordings, the model and the report folder there. Any
//! task of picks and places runs (`--task assets/tasks/stack.toml`); over ROS, grab-and-place.

use std::path::{Path, PathBuf};

use clap::Args;
use embody::mission::{demo, report};
use embody::workstation::RosChoice;
use embody_lbd::{KChoice, Task};
use embody_robot::{SceneConfig, SimWorld};

use crate::cli::learning::args::{CriterionArg, TaskOption};

/// `embody demo`.
#[derive(Args)]
pub struct DemoArgs {
    /// Folder for the recordings (`demos/`), the model (`model.json`) and the report
    /// (`report/`: `report.md`, `report.json`, the plots); without it they go to a temporary
    /// folder that is removed at the end.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Demonstrations to record.
    #[arg(long, default_value_t = 8)]
    demos: usize,
    /// Reproductions with new object positions.
    #[arg(long, default_value_t = 20)]
    trials: usize,
    /// Seed of the object positions and the operator's variation.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// What chooses K (over 1..=K-MAX).
    #[arg(long, value_enum, default_value_t = CriterionArg::Aic)]
    criterion: CriterionArg,
    /// The largest K tried: 10, as the thesis's sweep (the stack task's synthetic set wants 16).
    #[arg(long, default_value_t = 10)]
    k_max: usize,
    #[command(flatten)]
    task: TaskOption,
    /// The simulator's scene for the task (one object per detected frame, in order); default
    /// `../scenes/<task name>.toml` beside the task file where there is one, else the default
    /// scene.
    #[arg(long, value_name = "FILE")]
    scene: Option<PathBuf>,
    /// `embody sim` on this ROS master (default `ROS_MASTER_URI`) instead of the simulator in
    /// this process; it runs in real time.
    #[arg(long, value_name = "URI", num_args = 0..=1, default_missing_value = "")]
    ros: Option<String>,
    /// The simulator's objects: under a rigid-body engine (`physics`, the default: grasps by
    /// contact and friction, objects tip, slide and are pushed) or `kinematic` (grasps by radius,
    /// objects welded to the hand and dropped upright).
    #[arg(long, value_name = "WORLD", default_value_t = SimWorld::default(), conflicts_with = "ros")]
    world: SimWorld,
}

/// Runs `embody demo`.
pub fn run(args: DemoArgs) -> anyhow::Result<()> {
    let DemoArgs {
        out,
        json,
        demos,
        trials,
        seed,
        criterion,
        k_max,
        task,
        scene,
        ros,
        world,
    } = args;
    let task_file = task.path.clone();
    let task = task.task()?;
    let (dir, temporary) = match out {
        Some(dir) => (dir, false),
        None => (
            std::env::temp_dir().join(format!("embody-demo-{}", std::process::id())),
            true,
        ),
    };
    let k = KChoice::Auto {
        criterion: criterion.into(),
        k_max,
    };
    let progress = |line: &str| tracing::info!("{line}");
    if ros.is_some() && task != Task::grab_and_place() {
        anyhow::bail!(
            "--ros runs the grab-and-place mission only; the task `{}` runs on the simulator in \
             this process",
            task.name()
        );
    }
    let scene = scene_for(&task, task_file.as_deref(), scene.as_deref())?;
    let mut settings = demo::DemoSettings {
        demos,
        trials,
        seed,
        ros: ros.map(|uri| RosChoice {
            master_uri: Some(uri).filter(|uri| !uri.is_empty()),
            node_name: "/embody_demo".to_owned(),
            camera_topic: None,
            commands: true,
        }),
        world,
        ..demo::DemoSettings::for_task(task, scene, dir.clone())
    };
    settings.training.k = k;
    let outcome = demo::run(settings, &progress)
        .map_err(anyhow::Error::from)
        .and_then(|run| {
            if !temporary {
                report::write(&run, &dir.join("report"))?;
            }
            Ok(run)
        });
    if temporary && let Err(e) = std::fs::remove_dir_all(&dir) {
        tracing::warn!("removing {}: {e}", dir.display());
    }
    let run = outcome?;
    if json {
        println!("{}", serde_json::to_string(&report::json(&run))?);
    } else {
        print!("{}", report::text(&run));
        if !temporary {
            println!("written to {}", dir.display());
        }
    }
    Ok(())
}

/// The scene `--scene` names, else the one named for the task beside its file, else the default.
fn scene_for(
    task: &Task,
    task_file: Option<&Path>,
    scene: Option<&Path>,
) -> anyhow::Result<SceneConfig> {
    let beside = task_file
        .and_then(Path::parent)
        .map(|dir| dir.join("../scenes").join(format!("{}.toml", task.name())))
        .filter(|p| p.is_file());
    Ok(match scene.map(Path::to_owned).or(beside) {
        Some(path) => SceneConfig::from_toml_file(&path)?,
        None => SceneConfig::default(),
    })
}
