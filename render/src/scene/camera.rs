//! A camera that renders the scene offscreen: the simulated Baxter's head camera.

use image::RgbaImage;
use nalgebra::Isometry3;

use crate::{CameraIntrinsics, OffscreenTarget, RenderError, ViewCamera, encode_jpeg};

use super::{Scene, SceneRenderer, SceneView};

/// An offscreen camera with fixed intrinsics. Make it once; each frame, [`SceneCamera::render_jpeg`]
/// gives the `CompressedImage` bytes of the scene from the camera's current pose.
pub struct SceneCamera {
    intrinsics: CameraIntrinsics,
    target: OffscreenTarget,
    view: SceneView,
    /// Linear RGBA the image starts from where no mesh is (default a dim grey).
    pub background: wgpu::Color,
}

impl SceneCamera {
    /// A camera of `intrinsics` (distortion is not simulated: the image is a pinhole's) drawing
    /// with `renderer`, which must have been made for [`OffscreenTarget::COLOR_FORMAT`].
    pub fn new(
        device: &wgpu::Device,
        renderer: &SceneRenderer,
        label: &str,
        intrinsics: CameraIntrinsics,
    ) -> Self {
        let cam = &intrinsics.pinhole;
        Self {
            target: OffscreenTarget::new(device, label, cam.width, cam.height),
            view: renderer.create_view(device, label),
            intrinsics,
            background: wgpu::Color {
                r: 0.05,
                g: 0.05,
                b: 0.06,
                a: 1.0,
            },
        }
    }

    /// The camera's intrinsics (for the `camera_info` that goes with its images).
    pub fn intrinsics(&self) -> &CameraIntrinsics {
        &self.intrinsics
    }

    /// Renders `scene` from `world_from_optical`: the camera's **optical** frame (z forward,
    /// x right, y down) in the world, and reads the image back.
    pub fn render_rgba(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        renderer: &SceneRenderer,
        world_from_optical: &Isometry3<f32>,
        scene: &Scene,
    ) -> Result<RgbaImage, RenderError> {
        let camera = ViewCamera::new(*world_from_optical, self.intrinsics.pinhole);
        renderer.prepare(device, queue, &mut self.view, &camera, scene)?;
        let view = &self.view;
        self.target.draw(
            device,
            queue,
            "scene camera",
            self.background,
            true,
            |pass| {
                renderer.paint(pass, view);
            },
        );
        self.target.read_rgba(device, queue)
    }

    /// [`Self::render_rgba`], JPEG-encoded at `quality` (1–100).
    pub fn render_jpeg(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        renderer: &SceneRenderer,
        world_from_optical: &Isometry3<f32>,
        scene: &Scene,
        quality: u8,
    ) -> Result<Vec<u8>, RenderError> {
        let image = self.render_rgba(device, queue, renderer, world_from_optical, scene)?;
        encode_jpeg(&image, quality)
    }
}
