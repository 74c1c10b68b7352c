//! The robot-side commands: `embody sim` (the simulated Baxter as a ROS node) and the thesis's
//! tools `record`, `reproduce` and `clear-table`, each against a robot over ROS (`--ros URI`)
//! or the in-process simulator (`--sim`).

mod record;
mod reproduce;
mod sim;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use clap::Args;
use embody_robot::ros::{Connection, RosConfig};
use embody_robot::{
    Baxter, RealTimeSim, RobotLink, RosLink, RosLinkConfig, SimBaxter, SimConfig, SimLink,
};

pub use record::{RecordArgs, run as record};
pub use reproduce::{ClearTableArgs, ReproduceArgs, clear_table, run as reproduce};
pub use sim::{SimArgs, run as sim};

/// Which robot a command talks to.
#[derive(Args, Clone, Debug)]
pub struct RobotTarget {
    /// A Baxter over ROS 1 at this master (default `ROS_MASTER_URI`; the node's own address
    /// comes from `ROS_IP` or `ROS_HOSTNAME`).
    #[arg(long, value_name = "URI", num_args = 0..=1, default_missing_value = "")]
    ros: Option<String>,
    /// The simulated Baxter in this process.
    #[arg(long)]
    sim: bool,
    /// The camera's image topic over ROS (`/cameras/head_camera/image` on Baxter,
    /// `/camera/rgb/image_color` for an Xtion); `<topic>/compressed` is used too.
    #[arg(long, value_name = "TOPIC")]
    camera: Option<String>,
}

impl RobotTarget {
    /// The master to use: the flag's, else `ROS_MASTER_URI`, else the default.
    fn ros_config(uri: &str, node_name: &str) -> RosConfig {
        if uri.is_empty() {
            RosConfig::from_env(node_name)
        } else {
            RosConfig::with_master(uri, node_name)
        }
    }
}

/// A connected robot and what keeps it running.
pub struct Robot {
    /// The link commands go through.
    pub link: Arc<dyn RobotLink>,
    /// The ROS link, when there is one (for `--ik robot` and detections).
    pub ros: Option<Arc<RosLink>>,
    _sim: Option<RealTimeSim>,
}

/// Longest wait for the first robot state.
const FIRST_STATE_TIMEOUT: Duration = Duration::from_secs(30);

/// Connects to the robot `target` names (ROS when neither flag is given) and waits for its
/// first state; `commands` says whether the caller will command it (the grippers are then
/// calibrated).
pub fn connect(target: &RobotTarget, node_name: &str, commands: bool) -> anyhow::Result<Robot> {
    anyhow::ensure!(
        !(target.sim && target.ros.is_some()),
        "--sim and --ros exclude each other"
    );
    let robot = if target.sim {
        let baxter = Baxter::embedded().context("Embody's Baxter description")?;
        let link = SimLink::new(SimBaxter::new(baxter, SimConfig::default()));
        let stepping = link.spawn_real_time(Duration::from_millis(10))?;
        for side in embody_robot::Side::BOTH {
            link.calibrate_gripper(side)?;
        }
        Robot {
            link: Arc::new(link),
            ros: None,
            _sim: Some(stepping),
        }
    } else {
        let uri = target.ros.clone().unwrap_or_default();
        let config = RosLinkConfig {
            ros: RobotTarget::ros_config(&uri, node_name),
            calibrate_grippers: commands,
            camera_topic: target.camera.clone(),
            ..RosLinkConfig::default()
        };
        tracing::info!(master = %config.ros.master_uri, "connecting to Baxter over ROS");
        let link = Arc::new(RosLink::connect(config)?);
        Robot {
            link: link.clone(),
            ros: Some(link),
            _sim: None,
        }
    };
    let start = Instant::now();
    let mut last_reason = String::new();
    while robot.link.latest_state().is_none() {
        if let Some(ros) = &robot.ros
            && let Connection::Down { reason } = ros.connection()
            && reason != last_reason
        {
            tracing::warn!("{reason} (retrying)");
            last_reason = reason;
        }
        anyhow::ensure!(
            start.elapsed() < FIRST_STATE_TIMEOUT,
            "no robot state after {FIRST_STATE_TIMEOUT:?}: is the robot (or `embody sim`) running on the master?"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    Ok(robot)
}

/// A flag set by Ctrl-C (SIGINT or SIGTERM), watched by the command loops.
pub fn stop_on_ctrl_c() -> anyhow::Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()?;
    std::thread::Builder::new()
        .name("embody-signals".to_owned())
        .spawn(move || {
            runtime.block_on(async {
                let mut terminate =
                    tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()).ok();
                let terminated = async {
                    match terminate.as_mut() {
                        Some(signal) => signal.recv().await,
                        None => std::future::pending().await,
                    }
                };
                tokio::select! {
                    _ = tokio::signal::ctrl_c() => {}
                    _ = terminated => {}
                }
            });
            flag.store(true, Ordering::Relaxed);
        })?;
    Ok(stop)
}
