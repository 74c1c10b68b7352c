//! The simulated Baxter's head camera: its view rendered offscreen at a fixed rate on its own
//! thread, JPEG-encoded, and handed to the ROS node through a [`CameraFeed`].

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use anyhow::Context as _;
use embody_render::{CameraIntrinsics, HeadlessGpu, OffscreenTarget, SceneCamera, SceneRenderer};
use embody_robot::ros::{self, CameraFeed, JpegImage};
use embody_robot::{Baxter, RobotLink, SimLink};

use crate::pacer::Pacer;
use crate::robot_scene::{RobotScene, Viewpoint, head_camera_optical_in_base};

/// JPEG quality of the published images (Baxter's image_transport default is 80).
const JPEG_QUALITY: u8 = 80;

/// The frame the images are in.
pub const HEAD_CAMERA_FRAME: &str = "head_camera";

/// The camera's intrinsics as `camera_info` carries them.
pub fn camera_info_of(intrinsics: &CameraIntrinsics) -> ros::CameraIntrinsics {
    let p = &intrinsics.pinhole;
    let d = &intrinsics.distortion;
    let k = [p.fx, 0.0, p.cx, 0.0, p.fy, p.cy, 0.0, 0.0, 1.0].map(f64::from);
    ros::CameraIntrinsics {
        width: p.width,
        height: p.height,
        k,
        distortion_model: "plumb_bob".to_owned(),
        d: [d.k1, d.k2, d.p1, d.p2, d.k3].map(f64::from).to_vec(),
    }
}

/// Renders the head camera of the simulator behind `link` every `period` until dropped.
pub struct SimHeadCamera {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl SimHeadCamera {
    /// Sets up the GPU (the adapter `WGPU_BACKEND` picks) and starts the thread; fails when there
    /// is no adapter, so the caller can run without a camera.
    pub fn spawn(
        link: SimLink,
        baxter: Baxter,
        feed: CameraFeed,
        period: Duration,
    ) -> anyhow::Result<Self> {
        let gpu = HeadlessGpu::from_env()?;
        let (device, queue) = gpu.request_device("sim head camera")?;
        let mut renderer = SceneRenderer::new(&device, OffscreenTarget::COLOR_FORMAT);
        let robot = RobotScene::new(&device, &mut renderer, &baxter);
        let intrinsics = CameraIntrinsics::baxter_head_camera();
        let info = camera_info_of(&intrinsics);
        let mut camera = SceneCamera::new(&device, &renderer, "sim head camera", intrinsics);
        tracing::info!(adapter = %gpu.adapter_summary(), "sim head camera");
        let stop = Arc::new(AtomicBool::new(false));
        let running = Arc::clone(&stop);
        let thread = std::thread::Builder::new()
            .name("sim-head-camera".into())
            .spawn(move || {
                let mut pacer = Pacer::new(period);
                while !running.load(Ordering::Relaxed) {
                    pacer.wait();
                    if let Some(state) = link.latest_state() {
                        let world = link.scene();
                        let scene =
                            robot.scene(&baxter, &state, world.as_ref(), Viewpoint::HeadCamera);
                        let optical = head_camera_optical_in_base(&baxter, state.head.pan);
                        match camera.render_jpeg(
                            &device,
                            &queue,
                            &renderer,
                            &optical,
                            &scene,
                            JPEG_QUALITY,
                        ) {
                            Ok(jpeg) => feed.put(JpegImage {
                                jpeg: Arc::new(jpeg),
                                frame_id: HEAD_CAMERA_FRAME.to_owned(),
                                intrinsics: info.clone(),
                            }),
                            Err(e) => tracing::warn!("sim head camera: {e}"),
                        }
                    }
                }
            })
            .context("starting the camera thread")?;
        Ok(Self {
            stop,
            thread: Some(thread),
        })
    }
}

impl Drop for SimHeadCamera {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
