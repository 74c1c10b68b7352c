//! An offscreen target that egui shows as an image: the 3D views draw into it with
//! `embody-render` on egui's own device, and egui samples it. No second renderer, no copy.

use egui_wgpu::RenderState;
use embody_render::OffscreenTarget;

/// One view's target and its egui texture, remade when the view's size changes.
pub(super) struct GpuView {
    label: &'static str,
    target: OffscreenTarget,
    texture: egui::TextureId,
}

impl GpuView {
    pub(super) fn new(render: &RenderState, label: &'static str) -> Self {
        let target = OffscreenTarget::new(&render.device, label, 1, 1);
        let texture = render.renderer.write().register_native_texture(
            &render.device,
            target.color_view(),
            wgpu::FilterMode::Linear,
        );
        Self {
            label,
            target,
            texture,
        }
    }

    /// The target, at `size` pixels (made again if it had another size).
    pub(super) fn target(&mut self, render: &RenderState, size: [u32; 2]) -> &OffscreenTarget {
        let size = size.map(|s| s.clamp(1, 4096));
        if [self.target.width(), self.target.height()] != size {
            self.target = OffscreenTarget::new(&render.device, self.label, size[0], size[1]);
            render
                .renderer
                .write()
                .update_egui_texture_from_wgpu_texture(
                    &render.device,
                    self.target.color_view(),
                    wgpu::FilterMode::Linear,
                    self.texture,
                );
        }
        &self.target
    }

    /// The image widget showing the target at `size` points.
    pub(super) fn image(&self, size: egui::Vec2) -> egui::Image<'static> {
        egui::Image::new(egui::load::SizedTexture::new(self.texture, size))
    }
}
