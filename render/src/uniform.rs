//! One value in a uniform buffer at binding 0, with its bind group: what each of Embody's
//! pipelines binds per view or per eye.

use std::marker::PhantomData;

/// The layout of a bind group that holds one `U` as a uniform buffer at binding 0.
pub struct UniformLayout<U> {
    layout: wgpu::BindGroupLayout,
    label: String,
    value: PhantomData<U>,
}

impl<U: bytemuck::Pod> UniformLayout<U> {
    /// A layout whose uniform the `visibility` stages read; `label` names it and the buffers
    /// made from it in GPU debuggers.
    pub fn new(device: &wgpu::Device, label: &str, visibility: wgpu::ShaderStages) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(&format!("{label} uniform layout")),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<U>() as u64),
                },
                count: None,
            }],
        });
        Self {
            layout,
            label: label.to_owned(),
            value: PhantomData,
        }
    }

    /// The layout, for a pipeline layout.
    pub fn layout(&self) -> &wgpu::BindGroupLayout {
        &self.layout
    }

    /// A buffer for one `U` and its bind group; `name` (`left eye`) tells them apart.
    pub fn create(&self, device: &wgpu::Device, name: &str) -> Uniform<U> {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(&format!("{} {name} uniform", self.label)),
            size: size_of::<U>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(&format!("{} {name} bind group", self.label)),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: buffer.as_entire_binding(),
            }],
        });
        Uniform {
            buffer,
            bind_group,
            value: PhantomData,
        }
    }
}

/// A uniform buffer holding one `U`, and the bind group that binds it.
pub struct Uniform<U> {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    value: PhantomData<U>,
}

impl<U: bytemuck::Pod> Uniform<U> {
    /// Queues `value` to be the buffer's contents from the next submission.
    pub fn write(&self, queue: &wgpu::Queue, value: &U) {
        queue.write_buffer(&self.buffer, 0, bytemuck::bytes_of(value));
    }

    /// The bind group to set.
    pub fn bind_group(&self) -> &wgpu::BindGroup {
        &self.bind_group
    }
}
