//! [`SceneRenderer`]: the mesh and line pipelines and the meshes on the GPU; [`SceneView`]: one
//! view's buffers (the desktop panel, the simulated head camera, …), written each frame.

use std::ops::Range;

use nalgebra::{Matrix3, Matrix4, Vector3};
use wgpu::util::DeviceExt as _;

use crate::{OffscreenTarget, RenderError, TriangleMesh, Uniform, UniformLayout, ViewCamera};

use super::LineSegment;

/// A mesh uploaded to a [`SceneRenderer`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MeshHandle(usize);

/// One mesh placed in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshInstance {
    /// Which mesh.
    pub mesh: MeshHandle,
    /// Mesh frame to world, scale included (a URDF `<mesh scale>` goes here).
    pub world_from_mesh: Matrix4<f32>,
    /// Linear RGBA.
    pub color: [f32; 4],
}

/// A directional light and ambient light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    /// Direction towards the light, world frame (default from above, in front, to the right of
    /// a robot facing +x).
    pub towards_light_in_world: Vector3<f32>,
    /// Fraction of a surface's colour it shows facing away from the light, 0–1 (default 0.35).
    pub ambient: f32,
}

impl Default for Lighting {
    fn default() -> Self {
        Self {
            towards_light_in_world: Vector3::new(0.5, -0.3, 1.0),
            ambient: 0.35,
        }
    }
}

/// What one view draws this frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Meshes.
    pub instances: Vec<MeshInstance>,
    /// Meshes seen through (a preview of a posture): drawn after [`Self::instances`], blended
    /// by their colour's alpha, hidden behind opaque meshes and not hiding each other.
    pub translucent: Vec<MeshInstance>,
    /// Line overlays.
    pub lines: Vec<LineSegment>,
    /// The light.
    pub lighting: Lighting,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ViewUniform {
    clip_from_world: [[f32; 4]; 4],
    light: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MeshVertex {
    position: [f32; 3],
    normal: [f32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct InstanceData {
    world_from_mesh: [[f32; 4]; 4],
    normal_from_mesh: [[f32; 3]; 3],
    color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct LineVertex {
    position: [f32; 3],
    color: [f32; 4],
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// A buffer that grows (to the next power of two) when a frame needs more.
struct GrowingBuffer {
    label: String,
    usage: wgpu::BufferUsages,
    buffer: wgpu::Buffer,
}

impl GrowingBuffer {
    fn new(device: &wgpu::Device, label: String, usage: wgpu::BufferUsages) -> Self {
        let buffer = Self::create(device, &label, usage, 4096);
        Self {
            label,
            usage,
            buffer,
        }
    }

    fn create(
        device: &wgpu::Device,
        label: &str,
        usage: wgpu::BufferUsages,
        size: u64,
    ) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let needed = bytes.len() as u64;
        if needed > self.buffer.size() {
            self.buffer = Self::create(device, &self.label, self.usage, needed.next_power_of_two());
        }
        queue.write_buffer(&self.buffer, 0, bytes);
    }
}

/// The mesh pipelines' passes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Pass {
    /// Lit, writing depth.
    Opaque,
    /// Translucent meshes' depth only.
    TranslucentDepth,
    /// Translucent meshes blended over what is drawn, where their depth is the nearest.
    Translucent,
}

/// One view's GPU buffers; make one per place that shows the scene and keep it.
pub struct SceneView {
    uniform: Uniform<ViewUniform>,
    instances: GrowingBuffer,
    lines: GrowingBuffer,
    /// Runs of instances sharing a mesh, in the instance buffer's order: the opaque, then
    /// the translucent.
    batches: Vec<(MeshHandle, Range<u32>)>,
    translucent_batches: Vec<(MeshHandle, Range<u32>)>,
    line_vertex_count: u32,
}

/// Draws meshes and lines into passes with a colour target of one format and an
/// [`OffscreenTarget::DEPTH_FORMAT`] depth attachment. Holds the uploaded meshes.
pub struct SceneRenderer {
    mesh_pipeline: wgpu::RenderPipeline,
    translucent_depth_pipeline: wgpu::RenderPipeline,
    translucent_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    view_layout: UniformLayout<ViewUniform>,
    meshes: Vec<GpuMesh>,
}

impl SceneRenderer {
    /// Builds the pipelines for `target_format`.
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Self {
        let view_layout = UniformLayout::<ViewUniform>::new(
            device,
            "scene view",
            wgpu::ShaderStages::VERTEX_FRAGMENT,
        );
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene pipeline layout"),
            bind_group_layouts: &[Some(view_layout.layout())],
            immediate_size: 0,
        });
        let mesh_shader = device.create_shader_module(wgpu::include_wgsl!("mesh.wgsl"));
        let line_shader = device.create_shader_module(wgpu::include_wgsl!("line.wgsl"));
        let mesh_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let instance_attributes = wgpu::vertex_attr_array![
            2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
            6 => Float32x3, 7 => Float32x3, 8 => Float32x3, 9 => Float32x4,
        ];
        let line_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
        let mesh_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &mesh_attributes,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<InstanceData>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &instance_attributes,
            }),
        ];
        let line_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<LineVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &line_attributes,
        })];
        let pipeline = |label: &str,
                        shader: &wgpu::ShaderModule,
                        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
                        topology,
                        pass: Pass| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    // URDF meshes do not agree on winding; draw both sides.
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: OffscreenTarget::DEPTH_FORMAT,
                    depth_write_enabled: Some(pass != Pass::Translucent),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: shader,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: target_format,
                        blend: (pass == Pass::Translucent)
                            .then_some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: if pass == Pass::TranslucentDepth {
                            wgpu::ColorWrites::empty()
                        } else {
                            wgpu::ColorWrites::ALL
                        },
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        Self {
            mesh_pipeline: pipeline(
                "scene mesh pipeline",
                &mesh_shader,
                &mesh_buffers,
                wgpu::PrimitiveTopology::TriangleList,
                Pass::Opaque,
            ),
            translucent_depth_pipeline: pipeline(
                "scene translucent depth pipeline",
                &mesh_shader,
                &mesh_buffers,
                wgpu::PrimitiveTopology::TriangleList,
                Pass::TranslucentDepth,
            ),
            translucent_pipeline: pipeline(
                "scene translucent mesh pipeline",
                &mesh_shader,
                &mesh_buffers,
                wgpu::PrimitiveTopology::TriangleList,
                Pass::Translucent,
            ),
            line_pipeline: pipeline(
                "scene line pipeline",
                &line_shader,
                &line_buffers,
                wgpu::PrimitiveTopology::LineList,
                Pass::Opaque,
            ),
            view_layout,
            meshes: Vec::new(),
        }
    }

    /// Uploads a mesh once; instances refer to it by the handle.
    pub fn add_mesh(&mut self, device: &wgpu::Device, mesh: &TriangleMesh) -> MeshHandle {
        let vertices: Vec<MeshVertex> = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .map(|(&position, &normal)| MeshVertex { position, normal })
            .collect();
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&format!("mesh {} vertices", mesh.name)),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&format!("mesh {} indices", mesh.name)),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        self.meshes.push(GpuMesh {
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
        });
        MeshHandle(self.meshes.len() - 1)
    }

    /// A view's buffers, labelled `label`.
    pub fn create_view(&self, device: &wgpu::Device, label: &str) -> SceneView {
        SceneView {
            uniform: self.view_layout.create(device, label),
            instances: GrowingBuffer::new(
                device,
                format!("{label} mesh instances"),
                wgpu::BufferUsages::VERTEX,
            ),
            lines: GrowingBuffer::new(
                device,
                format!("{label} line vertices"),
                wgpu::BufferUsages::VERTEX,
            ),
            batches: Vec::new(),
            translucent_batches: Vec::new(),
            line_vertex_count: 0,
        }
    }

    /// Writes `view`'s buffers for `scene` seen from `camera`. Fails, drawing nothing, on a
    /// handle this renderer did not make.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        view: &mut SceneView,
        camera: &ViewCamera,
        scene: &Scene,
    ) -> Result<(), RenderError> {
        view.batches.clear();
        view.translucent_batches.clear();
        view.line_vertex_count = 0;
        if let Some(bad) = scene
            .instances
            .iter()
            .chain(&scene.translucent)
            .find(|i| i.mesh.0 >= self.meshes.len())
        {
            return Err(RenderError::UnknownMesh {
                index: bad.mesh.0,
                count: self.meshes.len(),
            });
        }
        let towards_light = nalgebra::Unit::try_new(scene.lighting.towards_light_in_world, 1e-9)
            .map_or(Vector3::z(), |u| u.into_inner());
        let uniform = ViewUniform {
            clip_from_world: camera.clip_from_world().into(),
            light: [
                towards_light.x,
                towards_light.y,
                towards_light.z,
                scene.lighting.ambient.clamp(0.0, 1.0),
            ],
        };
        view.uniform.write(queue, &uniform);

        let mut data = Vec::with_capacity(scene.instances.len() + scene.translucent.len());
        view.batches = batched(&scene.instances, &mut data);
        view.translucent_batches = batched(&scene.translucent, &mut data);
        view.instances
            .write(device, queue, bytemuck::cast_slice(&data));

        let vertices: Vec<LineVertex> = scene
            .lines
            .iter()
            .flat_map(|l| {
                [l.start, l.end].map(|p| LineVertex {
                    position: p.into(),
                    color: l.color,
                })
            })
            .collect();
        view.lines
            .write(device, queue, bytemuck::cast_slice(&vertices));
        view.line_vertex_count = vertices.len() as u32;
        Ok(())
    }

    /// Draws `view` as prepared.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, view: &SceneView) {
        pass.set_bind_group(0, view.uniform.bind_group(), &[]);
        // Translucent meshes: first their nearest surface into the depth buffer, then only that
        // surface blended, so each pixel blends once (back faces and overlaps would darken it).
        for (pipeline, batches) in [
            (&self.mesh_pipeline, &view.batches),
            (&self.translucent_depth_pipeline, &view.translucent_batches),
            (&self.translucent_pipeline, &view.translucent_batches),
        ] {
            if batches.is_empty() {
                continue;
            }
            pass.set_pipeline(pipeline);
            pass.set_vertex_buffer(1, view.instances.buffer.slice(..));
            for (handle, instances) in batches {
                let Some(mesh) = self.meshes.get(handle.0) else {
                    continue;
                };
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, instances.clone());
            }
        }
        if view.line_vertex_count > 0 {
            pass.set_pipeline(&self.line_pipeline);
            pass.set_vertex_buffer(0, view.lines.buffer.slice(..));
            pass.draw(0..view.line_vertex_count, 0..1);
        }
    }
}

/// Appends `instances` to `data`, sorted by mesh, and returns the runs that share one.
fn batched(
    instances: &[MeshInstance],
    data: &mut Vec<InstanceData>,
) -> Vec<(MeshHandle, Range<u32>)> {
    let mut order: Vec<&MeshInstance> = instances.iter().collect();
    order.sort_by_key(|i| i.mesh);
    let mut batches: Vec<(MeshHandle, Range<u32>)> = Vec::new();
    for instance in order {
        let index = data.len() as u32;
        data.push(InstanceData {
            world_from_mesh: instance.world_from_mesh.into(),
            normal_from_mesh: normal_matrix(&instance.world_from_mesh).into(),
            color: instance.color,
        });
        match batches.last_mut() {
            Some((mesh, range)) if *mesh == instance.mesh => range.end = index + 1,
            _ => batches.push((instance.mesh, index..index + 1)),
        }
    }
    batches
}

/// Normals transform by the inverse transpose (right under non-uniform scale); a singular
/// transform keeps its own 3x3 part, which flattens the mesh anyway.
fn normal_matrix(world_from_mesh: &Matrix4<f32>) -> Matrix3<f32> {
    let linear = world_from_mesh.fixed_view::<3, 3>(0, 0).into_owned();
    linear
        .try_inverse()
        .map_or(linear, |inverse| inverse.transpose())
}
