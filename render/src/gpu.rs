//! A GPU without a window: for tests, benchmarks and the simulator's head camera.

use crate::RenderError;

/// A wgpu instance and adapter chosen without any surface. The backends come from
/// `WGPU_BACKEND` (`vulkan`, `gl`, …; default Vulkan then GL), so on Mesa the same code runs on
/// lavapipe (`WGPU_BACKEND=vulkan`) or on llvmpipe through EGL surfaceless (`WGPU_BACKEND=gl`).
pub struct HeadlessGpu {
    /// The instance the adapter came from.
    pub instance: wgpu::Instance,
    /// The adapter chosen.
    pub adapter: wgpu::Adapter,
}

impl HeadlessGpu {
    /// Picks an adapter for the backends in `WGPU_BACKEND`.
    pub fn from_env() -> Result<Self, RenderError> {
        let backends =
            wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN | wgpu::Backends::GL);
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter {
            backends: format!("{backends:?}"),
            reason: e.to_string(),
        })?;
        Ok(Self { instance, adapter })
    }

    /// "name (driver, backend)", for logs and benchmark reports.
    pub fn adapter_summary(&self) -> String {
        let info = self.adapter.get_info();
        format!(
            "{} ({} {}, {:?})",
            info.name, info.driver, info.driver_info, info.backend
        )
    }

    /// A new device and queue on the adapter, with the adapter's own limits.
    pub fn request_device(&self, label: &str) -> Result<(wgpu::Device, wgpu::Queue), RenderError> {
        pollster::block_on(self.adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some(label),
            required_features: wgpu::Features::empty(),
            required_limits: self.adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoDevice {
            adapter: self.adapter.get_info().name,
            reason: e.to_string(),
        })
    }
}
