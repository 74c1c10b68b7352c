//! The simulated Baxter's cameras: the thesis's Xtion and those of Baxter's own that it streams
//! (the head's, a hand's), each rendered offscreen from its optical frame on a link of the URDF
//! at a fixed rate on one thread, JPEG-encoded, and offered as a [`CameraSource`] (to the panel,
//! the headset, the recorder, and `embody sim`'s ROS node).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use anyhow::Context as _;
use embody_render::{CameraIntrinsics, HeadlessGpu, OffscreenTarget, SceneCamera, SceneRenderer};
use embody_robot::SceneSetup;
use embody_robot::{
    Baxter, BaxterCamera, CameraFrame, CameraInfo, CameraSource, HEAD_LINK, HeadMountedCamera,
    ImageEncoding, Pose, RobotLink, SimLink, StreamedCameras, XTION_CAMERA, XTION_FRAME,
};
use parking_lot::Mutex;

use crate::pacer::Pacer;
use crate::robot_scene::{RobotScene, Viewpoint};

/// JPEG quality of the images (Baxter's image_transport default is 80).
const JPEG_QUALITY: u8 = 80;

/// The calibration `camera_info` carries for `intrinsics`.
pub fn camera_info_of(intrinsics: &CameraIntrinsics) -> CameraInfo {
    let p = &intrinsics.pinhole;
    let d = &intrinsics.distortion;
    let k = [p.fx, 0.0, p.cx, 0.0, p.fy, p.cy, 0.0, 0.0, 1.0].map(f64::from);
    CameraInfo {
        width: p.width,
        height: p.height,
        k,
        distortion_model: "plumb_bob".to_owned(),
        d: [d.k1, d.k2, d.p1, d.p2, d.k3].map(f64::from).to_vec(),
    }
}

/// One simulated camera: where its optical frame sits on which link, what it draws, and its
/// offscreen target.
struct SimCamera {
    name: &'static str,
    frame_id: &'static str,
    viewpoint: Viewpoint,
    /// The link it rides on, as an index into [`Baxter::link_poses`].
    link: usize,
    optical_in_link: Pose,
    camera: SceneCamera,
    info: CameraInfo,
}

/// The newest frame of each camera, written by the render thread, in [`SimCameras`]' order.
type Slots = Arc<Mutex<Vec<(&'static str, Option<CameraFrame>)>>>;

/// Renders the simulator's cameras every `period` until dropped: the thesis's Xtion on the head
/// ([`XTION_CAMERA`], 640x480, the default) and the Baxter cameras streamed (each 640x400,
/// named as Baxter names them: `head_camera`, `left_hand_camera`, `right_hand_camera`).
pub struct SimCameras {
    slots: Slots,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl SimCameras {
    /// Sets up the GPU (the adapter `WGPU_BACKEND` picks) and starts the thread; fails when there
    /// is no adapter, so the caller can run without cameras.
    pub fn spawn(
        link: SimLink,
        baxter: Baxter,
        streamed: &StreamedCameras,
        period: Duration,
    ) -> anyhow::Result<Self> {
        let gpu = HeadlessGpu::from_env()?;
        let (device, queue) = gpu.request_device("sim cameras")?;
        let mut renderer = SceneRenderer::new(&device, OffscreenTarget::COLOR_FORMAT);
        let robot = RobotScene::new(&device, &mut renderer, &baxter);
        let link_index = |name: &str| {
            baxter
                .model()
                .link_index(name)
                .with_context(|| format!("Baxter's model has no link {name}"))
        };
        let xtion = HeadMountedCamera::xtion();
        let xtion_intrinsics =
            crate::camera_feed::intrinsics_of(&xtion.info).context("the Xtion's calibration")?;
        let mut cameras = vec![SimCamera {
            name: XTION_CAMERA,
            frame_id: XTION_FRAME,
            viewpoint: Viewpoint::Outside,
            link: link_index(HEAD_LINK)?,
            optical_in_link: xtion.optical_in_head,
            info: xtion.info.clone(),
            camera: SceneCamera::new(&device, &renderer, "sim xtion", xtion_intrinsics),
        }];
        for &baxter_camera in streamed.cameras() {
            // The Gazebo model gives the hand cameras the head camera's field of view.
            let intrinsics = CameraIntrinsics::baxter_head_camera();
            let name = baxter_camera.name();
            cameras.push(SimCamera {
                name,
                frame_id: name,
                viewpoint: match baxter_camera {
                    BaxterCamera::Head => Viewpoint::HeadCamera,
                    BaxterCamera::Hand(_) => Viewpoint::Outside,
                },
                link: link_index(name)?,
                optical_in_link: baxter_camera.optical_in_link(),
                info: camera_info_of(&intrinsics),
                camera: SceneCamera::new(&device, &renderer, name, intrinsics),
            });
        }
        tracing::info!(adapter = %gpu.adapter_summary(), %streamed, "sim cameras");
        let slots: Slots = Arc::new(Mutex::new(cameras.iter().map(|c| (c.name, None)).collect()));
        let stop = Arc::new(AtomicBool::new(false));
        let running = Arc::clone(&stop);
        let written = Arc::clone(&slots);
        let thread = std::thread::Builder::new()
            .name("sim-cameras".into())
            .spawn(move || {
                let mut pacer = Pacer::new(period);
                while !running.load(Ordering::Relaxed) {
                    pacer.wait();
                    let Some(state) = link.latest_state() else {
                        continue;
                    };
                    let world = link.scene();
                    let link_poses = baxter.link_poses(&state);
                    for (slot, sim) in cameras.iter_mut().enumerate() {
                        let Some(link_in_base) = link_poses.get(sim.link) else {
                            continue;
                        };
                        let optical = (link_in_base * sim.optical_in_link).cast::<f32>();
                        let scene = robot.scene(&baxter, &state, world.as_ref(), sim.viewpoint);
                        match sim.camera.render_jpeg(
                            &device,
                            &queue,
                            &renderer,
                            &optical,
                            &scene,
                            JPEG_QUALITY,
                        ) {
                            Ok(jpeg) => {
                                let frame = CameraFrame {
                                    stamp_secs: wall_clock_secs(),
                                    frame_id: sim.frame_id.to_owned(),
                                    encoding: ImageEncoding::Compressed {
                                        format: "jpeg".to_owned(),
                                    },
                                    data: Arc::new(jpeg),
                                    info: Some(sim.info.clone()),
                                    head_pan_at_capture: Some(state.head.pan),
                                };
                                if let Some(written) = written.lock().get_mut(slot) {
                                    written.1 = Some(frame);
                                }
                            }
                            Err(e) => tracing::warn!("sim {}: {e}", sim.name),
                        }
                    }
                }
            })
            .context("starting the camera thread")?;
        Ok(Self {
            slots,
            stop,
            thread: Some(thread),
        })
    }
}

/// Seconds since the Unix epoch, as a ROS stamp.
fn wall_clock_secs() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

impl CameraSource for SimCameras {
    fn camera_names(&self) -> Vec<String> {
        self.slots
            .lock()
            .iter()
            .map(|(n, _)| (*n).to_owned())
            .collect()
    }

    fn latest_frame(&self, camera: &str) -> Option<CameraFrame> {
        let slots = self.slots.lock();
        slots.iter().find(|(n, _)| *n == camera)?.1.clone()
    }
}

impl Drop for SimCameras {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take()
            && thread.join().is_err()
        {
            tracing::error!("the sim camera thread panicked");
        }
    }
}

/// The simulator's cameras (the Xtion and `streamed`) at `fps` frames per second, or `None`
/// (with a warning) when `fps` is 0 or there is no GPU adapter: the simulator then runs blind.
pub fn spawn_if_possible(
    link: &SimLink,
    baxter: &Baxter,
    streamed: &StreamedCameras,
    fps: f64,
) -> Option<Arc<SimCameras>> {
    let period = Duration::try_from_secs_f64(1.0 / fps)
        .ok()
        .filter(|_| fps > 0.0)?;
    match SimCameras::spawn(link.clone(), baxter.clone(), streamed, period) {
        Ok(cameras) => Some(Arc::new(cameras)),
        Err(e) => {
            tracing::warn!("no simulated cameras: {e:#}");
            None
        }
    }
}
