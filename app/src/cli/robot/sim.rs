//! `embody sim`: the simulated Baxter served on a ROS master with Baxter's topics, types and
//! rates, with the thesis's Xtion and the Baxter cameras it streams (the head's by default),
//! until Ctrl-C.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Duration;

use anyhow::Context as _;
use clap::Args;
use embody::sim_cameras;
use embody_robot::ros::{RosConfig, SimNode, SimNodeConfig};
use embody_robot::{
    Baxter, CameraSource, Connection, SceneConfig, SimBaxter, SimConfig, SimLink, SimWorld,
    StreamedCameras, XTION_CAMERA, XTION_FRAME,
};

/// `embody sim [--ros URI] [--scene FILE]`.
#[derive(Args)]
pub struct SimArgs {
    /// The master to serve on (default `ROS_MASTER_URI`).
    #[arg(long, value_name = "URI", default_value = "")]
    ros: String,
    /// The frame the simulated `find_object_2d` reports object poses in.
    #[arg(long, default_value = XTION_FRAME)]
    camera_frame: String,
    /// Images per second of each camera, rendered offscreen (0: no cameras).
    #[arg(long, default_value_t = 25.0)]
    camera_fps: f64,
    /// Which of Baxter's cameras stream, one or two of `head`, `left_hand` and `right_hand`,
    /// each on Baxter's topic (`/cameras/right_hand_camera/image`: JPEG on `<topic>/compressed`,
    /// and `camera_info`).
    #[arg(long, value_name = "LIST", default_value_t = StreamedCameras::default())]
    cameras: StreamedCameras,
    /// The Xtion's image topic, the thesis's (JPEG on `<topic>/compressed`, and the sibling
    /// `camera_info`).
    #[arg(long, default_value = "/camera/rgb/image_color")]
    xtion_topic: String,
    /// The world, from a TOML scene file (default: the thesis's task for the right arm).
    #[arg(long, value_name = "FILE")]
    scene: Option<PathBuf>,
    /// The simulator's objects: under a rigid-body engine (`physics`, the default: grasps by
    /// contact and friction, objects tip, slide and are pushed) or `kinematic` (grasps by radius,
    /// objects welded to the hand and dropped upright).
    #[arg(long, value_name = "WORLD", default_value_t = SimWorld::default())]
    world: SimWorld,
}

/// Serves the simulator until Ctrl-C.
pub fn run(args: SimArgs) -> anyhow::Result<()> {
    let SimArgs {
        ros,
        camera_frame,
        camera_fps,
        cameras: streamed,
        xtion_topic,
        scene,
        world,
    } = args;
    let scene = match &scene {
        Some(path) => SceneConfig::from_toml_file(path)?,
        None => SceneConfig::default(),
    };
    let stop = super::stop_on_ctrl_c()?;
    let baxter = Baxter::embedded().context("Embody's Baxter description")?;
    let config = SimConfig {
        scene,
        world,
        ..SimConfig::default()
    };
    let link = SimLink::new(SimBaxter::new(baxter.clone(), config));
    let mut config = SimNodeConfig {
        ros: if ros.is_empty() {
            RosConfig::from_env("/embody_sim")
        } else {
            RosConfig::with_master(&ros, "/embody_sim")
        },
        camera_topics: std::iter::once((XTION_CAMERA.to_owned(), xtion_topic))
            .chain(
                streamed
                    .cameras()
                    .iter()
                    .map(|c| (c.name().to_owned(), c.image_topic())),
            )
            .collect(),
        ..SimNodeConfig::default()
    };
    config.camera.frame_id = camera_frame;
    // The cameras render on the GPU when there is one; without it the sim runs blind.
    let cameras = sim_cameras::spawn_if_possible(&link, &baxter, &streamed, camera_fps);
    tracing::info!(master = %config.ros.master_uri, "serving the simulated Baxter");
    let node = SimNode::spawn(
        link,
        cameras.clone().map(|c| c as Arc<dyn CameraSource>),
        config,
    )?;
    let mut shown = Connection::Connecting;
    while !stop.load(Ordering::Relaxed) {
        let now = node.connection();
        if now != shown {
            match &now {
                Connection::Connected => tracing::info!("on the ROS master"),
                Connection::Down { reason } => tracing::warn!("{reason}; retrying"),
                Connection::Connecting | _ => {}
            }
            shown = now;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    tracing::info!("stopping");
    Ok(())
}
