//! The camera plane: the robot's camera image in each eye's view, undistorted, placed by field of
//! view (`fill` or `true-scale`) and at the head pan it was captured at.

mod placement;

pub use placement::{PlaneCorner, PlaneMode, plane_corners};

use crate::{
    CameraIntrinsics, DecodedFrame, Fov, RenderError, StripPipeline, Uniform, UniformLayout,
};

/// One of the two eyes; also names the image stream an eye reads in [`StereoLayout::TwoStreams`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Eye {
    /// The left eye, and the only stream of a mono or side-by-side camera.
    Left,
    /// The right eye.
    Right,
}

impl Eye {
    fn index(self) -> usize {
        match self {
            Self::Left => 0,
            Self::Right => 1,
        }
    }
}

/// How camera images map to eyes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StereoLayout {
    /// One camera shown to both eyes. Each eye places the plane in its own view, so the image
    /// sits at infinity and has no false disparity.
    #[default]
    Mono,
    /// One image holding the left view in its left half and the right view in its right half;
    /// the intrinsics describe one half.
    SideBySide,
    /// Two streams, [`Eye::Left`] and [`Eye::Right`], one per eye.
    TwoStreams,
}

/// Settings of the camera plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraPlaneSettings {
    /// How big the image appears (default [`PlaneMode::Fill`]).
    pub mode: PlaneMode,
    /// How images map to eyes (default [`StereoLayout::Mono`]).
    pub layout: StereoLayout,
    /// Place the plane at the frame's capture-time head pan rather than locking it to the head
    /// (default true).
    pub head_motion_compensation: bool,
    /// Distance of the plane from the eye, metres (default 0.05, just beyond the 0.02 m near
    /// plane used here). The image's angular size does not depend on it.
    pub distance_m: f32,
}

impl Default for CameraPlaneSettings {
    fn default() -> Self {
        Self {
            mode: PlaneMode::Fill,
            layout: StereoLayout::Mono,
            head_motion_compensation: true,
            distance_m: 0.05,
        }
    }
}

/// One eye's view this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EyeView {
    /// Which eye.
    pub eye: Eye,
    /// Its field of view, as OpenXR gives it (or a desktop viewport's).
    pub fov: Fov,
    /// The operator's head yaw now, radians, positive to the left, in the same zero as the
    /// robot's head pan (the teleop mapping's): equal to a frame's capture pan when the robot's
    /// head had caught up.
    pub head_yaw_rad: f32,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct PlaneUniform {
    clip_from_view: [[f32; 4]; 4],
    corners: [[f32; 4]; 4],
    normalized: [[f32; 4]; 4],
    focal_principal: [f32; 4],
    size_and_u: [f32; 4],
    k1_k2_p1_p2: [f32; 4],
    k3: [f32; 4],
    u_range: [f32; 4],
}

struct StreamTexture {
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
    capture_pan_rad: f32,
    stamp_secs: f64,
}

struct EyeSlot {
    uniform: Uniform<PlaneUniform>,
    /// The stream this eye showed at its last `prepare`, if it had a frame.
    stream: Option<usize>,
}

/// Draws the camera plane into any render pass; one per target format, made once.
pub struct CameraPlaneRenderer {
    pipeline: wgpu::RenderPipeline,
    texture_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    texture_format: wgpu::TextureFormat,
    eyes: [EyeSlot; 2],
    streams: [Option<StreamTexture>; 2],
}

/// Near and far planes of the plane's own projection; only the plane uses them (it writes no depth).
const NEAR_M: f32 = 0.02;
const FAR_M: f32 = 100.0;

impl CameraPlaneRenderer {
    /// Builds the pipeline for passes that draw into `target_format`, with a depth attachment
    /// of `depth_format` if they have one. The plane writes no depth and ignores it: draw it
    /// first, as the background of the eye's view.
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        depth_format: Option<wgpu::TextureFormat>,
    ) -> Self {
        let shader = device.create_shader_module(wgpu::include_wgsl!("camera_plane.wgsl"));
        let uniform_layout = UniformLayout::<PlaneUniform>::new(
            device,
            "camera plane",
            wgpu::ShaderStages::VERTEX_FRAGMENT,
        );
        let texture_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("camera plane texture layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline = StripPipeline {
            label: "camera plane",
            shader: &shader,
            bind_group_layouts: &[uniform_layout.layout(), &texture_layout],
            depth_stencil: depth_format.map(|format| wgpu::DepthStencilState {
                format,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            target: target_format.into(),
        }
        .build(device);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("camera plane sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let eye_slot = |name: &str| EyeSlot {
            uniform: uniform_layout.create(device, &format!("{name} eye")),
            stream: None,
        };
        // Camera images are sRGB-encoded: into an sRGB target they go through an sRGB texture
        // (decoded, then re-encoded), into a linear target as plain bytes; either way the
        // image's bytes reach the target unchanged.
        let texture_format = if target_format.is_srgb() {
            wgpu::TextureFormat::Rgba8UnormSrgb
        } else {
            wgpu::TextureFormat::Rgba8Unorm
        };
        Self {
            pipeline,
            texture_layout,
            sampler,
            texture_format,
            eyes: [eye_slot("left"), eye_slot("right")],
            streams: [None, None],
        }
    }

    /// Uploads a decoded frame for `stream` ([`Eye::Left`] for mono and side-by-side cameras).
    /// The texture is made again only when the image size changes.
    pub fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        stream: Eye,
        frame: &DecodedFrame,
    ) {
        let (width, height) = frame.image.dimensions();
        let size = wgpu::Extent3d {
            width: width.max(1),
            height: height.max(1),
            depth_or_array_layers: 1,
        };
        let reuse = self.streams[stream.index()]
            .as_ref()
            .is_some_and(|s| s.texture.size() == size);
        if !reuse {
            self.streams[stream.index()] = Some(self.make_stream_texture(device, stream, size));
        }
        let Some(slot) = self.streams[stream.index()].as_mut() else {
            return;
        };
        if width == 0 || height == 0 {
            return;
        }
        queue.write_texture(
            slot.texture.as_image_copy(),
            frame.image.as_raw(),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * width),
                rows_per_image: Some(height),
            },
            size,
        );
        slot.capture_pan_rad = frame.capture_pan_rad;
        slot.stamp_secs = frame.stamp_secs;
    }

    fn make_stream_texture(
        &self,
        device: &wgpu::Device,
        stream: Eye,
        size: wgpu::Extent3d,
    ) -> StreamTexture {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(&format!("camera plane {stream:?} frame")),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.texture_format,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(&format!("camera plane {stream:?} frame bind group")),
            layout: &self.texture_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        StreamTexture {
            texture,
            bind_group,
            capture_pan_rad: 0.0,
            stamp_secs: f64::NEG_INFINITY,
        }
    }

    /// Capture stamp of the frame last uploaded for `stream`, if any.
    pub fn frame_stamp_secs(&self, stream: Eye) -> Option<f64> {
        self.streams[stream.index()].as_ref().map(|s| s.stamp_secs)
    }

    /// Writes the eye's plane for this frame. Returns `Ok(false)` (and [`Self::paint`] draws
    /// nothing for that eye) until the eye's stream has a frame; fails, drawing nothing, on a
    /// field of view or intrinsics that cannot be drawn (NaN, past ±90°, zero focal length).
    pub fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        view: &EyeView,
        intrinsics: &CameraIntrinsics,
        settings: &CameraPlaneSettings,
    ) -> Result<bool, RenderError> {
        let stream = match settings.layout {
            StereoLayout::Mono | StereoLayout::SideBySide => 0,
            StereoLayout::TwoStreams => view.eye.index(),
        };
        let slot = &mut self.eyes[view.eye.index()];
        slot.stream = None;
        let fov = view.fov.validated()?;
        intrinsics.pinhole.validated()?;
        let Some(frame) = &self.streams[stream] else {
            return Ok(false);
        };
        slot.stream = Some(stream);
        let pan_offset_rad = if settings.head_motion_compensation {
            frame.capture_pan_rad - view.head_yaw_rad
        } else {
            0.0
        };
        let corners = plane_corners(
            settings.mode,
            &fov,
            intrinsics,
            settings.distance_m,
            pan_offset_rad,
        );
        let (u_offset, u_scale) = match (settings.layout, view.eye) {
            (StereoLayout::SideBySide, Eye::Left) => (0.0, 0.5),
            (StereoLayout::SideBySide, Eye::Right) => (0.5, 0.5),
            _ => (0.0, 1.0),
        };
        // Only the angles of the eye's view matter for the clip transform, not its pixel count.
        let clip_from_view = view
            .fov
            .to_pinhole(1000, 1000)
            .clip_from_view(NEAR_M, FAR_M);
        let cam = &intrinsics.pinhole;
        let lens = &intrinsics.distortion;
        let half_texel = 0.5 / frame.texture.width() as f32;
        let uniform = PlaneUniform {
            clip_from_view: clip_from_view.into(),
            corners: corners.map(|c| [c.in_view.x, c.in_view.y, c.in_view.z, 1.0]),
            normalized: corners.map(|c| [c.normalized.x, c.normalized.y, 0.0, 0.0]),
            focal_principal: [cam.fx, cam.fy, cam.cx, cam.cy],
            size_and_u: [cam.width as f32, cam.height as f32, u_offset, u_scale],
            k1_k2_p1_p2: [lens.k1, lens.k2, lens.p1, lens.p2],
            k3: [lens.k3, 0.0, 0.0, 0.0],
            u_range: [
                u_offset + half_texel,
                u_offset + u_scale - half_texel,
                0.0,
                0.0,
            ],
        };
        slot.uniform.write(queue, &uniform);
        Ok(true)
    }

    /// Draws the eye's plane as prepared.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, eye: Eye) {
        let slot = &self.eyes[eye.index()];
        let Some(frame) = slot.stream.and_then(|s| self.streams[s].as_ref()) else {
            return;
        };
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, slot.uniform.bind_group(), &[]);
        pass.set_bind_group(1, &frame.bind_group, &[]);
        pass.draw(0..4, 0..1);
    }
}
