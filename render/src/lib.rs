//! `embody-render`: Embody's wgpu renderers.
//!
//! Every renderer draws into whatever `wgpu::TextureView` it is given (an egui-wgpu callback's
//! pass, an OpenXR swapchain image, an [`OffscreenTarget`]), so it does not care who owns the
//! surface. Each is made once per target format and holds its pipelines; a frame only writes
//! buffers and draws.
//!
//! - [`CameraPlaneRenderer`]: the robot's camera image in each eye's view ([`PlaneMode::Fill`] or
//!   [`PlaneMode::TrueScale`]), undistorted in the shader ([`PlumbBob`]), mono or stereo, placed
//!   at the head pan it was captured at. Frames are decoded off the render thread by a
//!   [`FrameDecoder`].
//! - [`SceneRenderer`]: meshes ([`TriangleMesh`]: STL and COLLADA files, boxes, cylinders,
//!   spheres) with per-instance transforms and colours, Lambert shading, and line overlays.
//! - [`SceneCamera`]: renders a scene from a camera pose and intrinsics to an image or JPEG, for
//!   the simulated head camera.
//!
//! Conventions: views use the ROS optical frame (z forward, x right, y down); transforms are
//! named `target_from_source`; metres and radians.
//!
//! The simulated head camera, end to end:
//!
//! ```no_run
//! use embody_render::*;
//! use nalgebra::{Isometry3, Matrix4, Point3, Vector3};
//!
//! # fn main() -> Result<(), RenderError> {
//! let gpu = HeadlessGpu::from_env()?; // WGPU_BACKEND=vulkan or gl
//! let (device, queue) = gpu.request_device("sim")?;
//! let mut renderer = SceneRenderer::new(&device, OffscreenTarget::COLOR_FORMAT);
//! let table = renderer.add_mesh(&device, &TriangleMesh::cuboid([0.8, 1.2, 0.05]));
//! let mut head_camera =
//!     SceneCamera::new(&device, &renderer, "head camera", CameraIntrinsics::baxter_head_camera());
//! let scene = Scene {
//!     instances: vec![MeshInstance {
//!         mesh: table,
//!         world_from_mesh: Matrix4::new_translation(&Vector3::new(0.8, 0.0, -0.2)),
//!         color: [0.5, 0.35, 0.2, 1.0],
//!     }],
//!     ..Default::default()
//! };
//! // The camera's optical frame (z forward, x right, y down) in the world, e.g. from FK.
//! let world_from_optical = look_at(
//!     Point3::new(0.1, 0.0, 0.6),
//!     Point3::new(0.8, 0.0, -0.2),
//!     Vector3::z(),
//! )
//! .expect("not looking straight down");
//! let jpeg = head_camera.render_jpeg(&device, &queue, &renderer, &world_from_optical, &scene, 85)?;
//! # let _ = jpeg;
//! # Ok(())
//! # }
//! ```

mod camera_frame;
mod camera_plane;
mod decoder;
mod error;
mod gpu;
mod gpu_errors;
mod intrinsics;
mod mesh;
mod offscreen;
mod projection;
mod scene;
mod strip_pipeline;
#[cfg(feature = "testing")]
pub mod testing;
mod uniform;
mod view;

pub use camera_frame::{DecodedFrame, EncodedFrame, FramePayload, RawEncoding, RawImage};
pub use camera_plane::{
    CameraPlaneRenderer, CameraPlaneSettings, Eye, EyeView, PlaneCorner, PlaneMode, StereoLayout,
    plane_corners,
};
pub use decoder::{DecoderStats, FrameDecoder, FrameSender};
pub use error::RenderError;
pub use gpu::HeadlessGpu;
pub use gpu_errors::GpuErrorTracker;
pub use intrinsics::{CameraIntrinsics, PlumbBob};
pub use mesh::TriangleMesh;
pub use offscreen::{OffscreenTarget, encode_jpeg, map_for_reading};
pub use projection::{Fov, FovTangents, Pinhole};
pub use scene::{
    Lighting, LineSegment, MeshHandle, MeshInstance, Scene, SceneCamera, SceneRenderer, SceneView,
    axes, box_wireframe,
};
pub use strip_pipeline::StripPipeline;
pub use uniform::{Uniform, UniformLayout};
pub use view::{OrbitCamera, ViewCamera, look_at};
