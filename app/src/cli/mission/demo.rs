//! `embody demo [--out DIR] [--json] [--demos 8] [--trials 20] [--seed 1] [--ros [URI]]`: the
//! scripted operator teaches the simulated Baxter (in this process, or `embody sim` on a ROS
//! master) through teleoperation, the session trains, and reproductions with new object
//! positions are judged; prints the table (or one JSON object) and, with `--out`, writes the
//! recordings, the model and the report folder there.

use std::path::PathBuf;

use clap::Args;
use embody::mission::{demo, report};
use embody::workstation::RosChoice;
use embody_lbd::KChoice;

use crate::cli::learning::args::CriterionArg;

/// The largest K tried, as the thesis's sweep.
const K_MAX: usize = 10;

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
    /// What chooses K (over 1..=10).
    #[arg(long, value_enum, default_value_t = CriterionArg::Aic)]
    criterion: CriterionArg,
    /// `embody sim` on this ROS master (default `ROS_MASTER_URI`) instead of the simulator in
    /// this process; it runs in real time.
    #[arg(long, value_name = "URI", num_args = 0..=1, default_missing_value = "")]
    ros: Option<String>,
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
        ros,
    } = args;
    let (dir, temporary) = match out {
        Some(dir) => (dir, false),
        None => (
            std::env::temp_dir().join(format!("embody-demo-{}", std::process::id())),
            true,
        ),
    };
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
        ..demo::DemoSettings::new(dir.clone())
    };
    settings.training.k = KChoice::Auto {
        criterion: criterion.into(),
        k_max: K_MAX,
    };
    let result = demo::run(settings, &|line| tracing::info!("{line}"));
    let outcome = result.map_err(anyhow::Error::from).and_then(|run| {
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
