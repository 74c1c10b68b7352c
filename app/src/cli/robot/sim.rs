//! `embody sim`: the simulated Baxter served on a ROS master with Baxter's topics, types and
//! rates, with the thesis's Xtion and Baxter's head camera, until Ctrl-C.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Duration;

use anyhow::Context as _;
use clap::Args;
use embody::sim_cameras::{self, HEAD_CAMERA};
use embody_robot::ros::{RosConfig, SimNode, SimNodeConfig, names};
use embody_robot::{
    Baxter, CameraSource, Connection, SceneConfig, SimBaxter, SimConfig, SimLink, SimWorld,
    XTION_CAMERA, XTION_FRAME,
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
    /// The head camera's image topic (JPEG on `<topic>/compressed`, and `camera_info`).
    #[arg(long, default_value = names::HEAD_CAMERA_IMAGE)]
    camera_topic: String,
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
        camera_topic,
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
        camera_topics: vec![
            (XTION_CAMERA.to_owned(), xtion_topic),
            (HEAD_CAMERA.to_owned(), camera_topic),
        ],
        ..SimNodeConfig::default()
    };
    config.camera.frame_id = camera_frame;
    // The cameras render on the GPU when there is one; without it the sim runs blind.
    let cameras = sim_cameras::spawn_if_possible(&link, &baxter, camera_fps);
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
