//! `embody doctor [--json]`: what this machine offers, each item with its reason when missing.

use std::path::PathBuf;
use std::time::Duration;

use clap::Args;
use embody::baxter_meshes::shared_dir;
use embody_robot::ros::{RosConfig, probe_master};

/// `embody doctor`.
#[derive(Args)]
pub struct DoctorArgs {
    /// Print one JSON object instead of lines.
    #[arg(long)]
    json: bool,
    /// Baxter's upstream description [default: $EMBODY_SHARED/baxter, else ../shared/baxter].
    #[arg(long)]
    baxter_dir: Option<PathBuf>,
    /// Check the ROS master too (default `ROS_MASTER_URI`): whether it answers and whether a
    /// Baxter publishes its joint states there.
    #[arg(long, value_name = "URI", num_args = 0..=1, default_missing_value = "")]
    ros: Option<String>,
}

/// How long the master may take to answer.
const MASTER_TIMEOUT: Duration = Duration::from_secs(3);

/// Probes and prints.
pub fn run(args: DoctorArgs) -> anyhow::Result<()> {
    let DoctorArgs {
        json,
        baxter_dir,
        ros,
    } = args;
    let baxter_dir =
        baxter_dir.or_else(|| Some(shared_dir().join("baxter")).filter(|d| d.is_dir()));
    let report = embody_xr::doctor::probe(&embody_xr::doctor::DoctorOptions {
        baxter_dir,
        ..Default::default()
    });
    let master = ros.map(|uri| {
        let uri = Some(uri)
            .filter(|u| !u.is_empty())
            .unwrap_or_else(|| RosConfig::from_env("/embody_doctor").master_uri);
        probe_master(&uri, MASTER_TIMEOUT)
    });
    if json {
        let mut value = serde_json::to_value(&report)?;
        if let (Some(master), Some(object)) = (&master, value.as_object_mut()) {
            let entry = match master {
                Ok(probe) => serde_json::json!({"ok": true, "detail": probe}),
                Err(reason) => serde_json::json!({"ok": false, "detail": reason}),
            };
            object.insert("ros_master".to_owned(), entry);
        }
        println!("{value}");
    } else {
        println!("{}", report.to_text());
        match &master {
            Some(Ok(probe)) => println!(
                "ok      ROS master: {} answers, {} topics, {}",
                probe.master_uri,
                probe.topics,
                if probe.robot_publishing {
                    "a robot publishes its joint states"
                } else {
                    "no robot publishes joint states yet"
                }
            ),
            Some(Err(reason)) => println!("missing ROS master: {reason}"),
            None => {}
        }
    }
    Ok(())
}
