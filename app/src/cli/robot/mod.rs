//! The robot-side commands: `embody sim` (the simulated Baxter as a ROS node) and the thesis's
//! tools `record`, `reproduce` and `clear-table`, each a session with a robot over ROS
//! (`--ros URI`) or the in-process simulator (`--sim`).

mod record;
mod reproduce;
mod sim;

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use clap::Args;
use embody::workstation::{Pending, RobotChoice, RosChoice, Session, SessionError, SimChoice};
use embody_robot::{SceneConfig, SimWorld, StreamedCameras};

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
    /// The simulator's world (with `--sim`), from a TOML scene file (default: the thesis's task
    /// for the right arm).
    #[arg(long, value_name = "FILE")]
    scene: Option<PathBuf>,
    /// With `--sim`: the simulator's objects under a rigid-body engine (`physics`) or
    /// `kinematic` (grasps by radius), for comparison.
    #[arg(long, value_name = "WORLD", default_value_t = SimWorld::default())]
    world: SimWorld,
}

/// Longest wait for the first robot state.
const FIRST_STATE_TIMEOUT: Duration = Duration::from_secs(30);

impl RobotTarget {
    /// The robot these flags name (ROS when neither is given); `commands` says whether the
    /// session will command it (the grippers are then calibrated); the simulator renders the
    /// `cameras` given (and none without).
    fn choice(
        &self,
        node_name: &str,
        commands: bool,
        cameras: Option<&StreamedCameras>,
    ) -> anyhow::Result<RobotChoice> {
        anyhow::ensure!(
            !(self.sim && self.ros.is_some()),
            "--sim and --ros exclude each other"
        );
        anyhow::ensure!(
            self.sim || self.scene.is_none(),
            "--scene is for the simulator (--sim)"
        );
        Ok(if self.sim {
            let scene = match &self.scene {
                Some(path) => SceneConfig::from_toml_file(path)?,
                None => SceneConfig::default(),
            };
            // The command line shows no camera: render none but those it records.
            let defaults = SimChoice::default();
            RobotChoice::Sim(SimChoice {
                scene,
                camera_fps: if cameras.is_some() {
                    defaults.camera_fps
                } else {
                    0.0
                },
                cameras: cameras.cloned().unwrap_or_default(),
                world: self.world,
                ..defaults
            })
        } else {
            RobotChoice::Ros(RosChoice {
                master_uri: self.ros.clone().filter(|uri| !uri.is_empty()),
                node_name: node_name.to_owned(),
                camera_topic: self.camera.clone(),
                commands,
            })
        })
    }

    /// A session with the robot, once its first state has arrived; the simulator renders the
    /// `cameras` given.
    fn session(
        &self,
        node_name: &str,
        commands: bool,
        cameras: Option<&StreamedCameras>,
    ) -> anyhow::Result<Session> {
        let session = Session::start(&self.choice(node_name, commands, cameras)?)?;
        session.wait_for_state(FIRST_STATE_TIMEOUT)?;
        Ok(session)
    }
}

/// Waits for `pending`, stopping the session's activity on Ctrl-C (the arm holds; the
/// activity then ends and its result arrives).
fn wait_for<T>(
    session: &Session,
    stop: &AtomicBool,
    pending: &Pending<T>,
) -> Result<T, SessionError> {
    let mut stopping = false;
    pending.wait_calling(|| {
        if stop.load(Ordering::Relaxed) && !stopping {
            stopping = true;
            session.stop();
        }
    })
}

/// A flag set by Ctrl-C (SIGINT or SIGTERM).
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
