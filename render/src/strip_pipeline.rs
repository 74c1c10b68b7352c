//! The pipeline of a shape made in the vertex shader alone: a triangle strip with no vertex
//! buffers (`vs_main`), shaded by `fs_main` into one colour target. The camera plane and the
//! headset's status lights are drawn so.

/// What differs between the strip pipelines.
pub struct StripPipeline<'a> {
    /// Names it in GPU debuggers.
    pub label: &'a str,
    /// The module with `vs_main` and `fs_main`.
    pub shader: &'a wgpu::ShaderModule,
    /// The bind groups' layouts, in group order.
    pub bind_group_layouts: &'a [&'a wgpu::BindGroupLayout],
    /// The pass's depth attachment, if it has one.
    pub depth_stencil: Option<wgpu::DepthStencilState>,
    /// The colour target: its format and blending.
    pub target: wgpu::ColorTargetState,
}

impl StripPipeline<'_> {
    /// Builds it.
    pub fn build(self, device: &wgpu::Device) -> wgpu::RenderPipeline {
        let layouts: Vec<Option<&wgpu::BindGroupLayout>> =
            self.bind_group_layouts.iter().copied().map(Some).collect();
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(&format!("{} pipeline layout", self.label)),
            bind_group_layouts: &layouts,
            immediate_size: 0,
        });
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&format!("{} pipeline", self.label)),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: self.shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleStrip,
                ..Default::default()
            },
            depth_stencil: self.depth_stencil,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: self.shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(self.target)],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}
