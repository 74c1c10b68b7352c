//! One OpenXR swapchain per eye, its Vulkan images wrapped as wgpu textures (no copies: the
//! renderer draws into the runtime's images).

use ash::vk::{self, Handle as _};
use image::RgbaImage;

use crate::error::{XrError, runtime};

/// Vulkan formats the camera plane can draw into, best first, with their wgpu twins. sRGB
/// first: the camera's bytes are sRGB, and the compositor takes sRGB images as they are.
const FORMATS: [(vk::Format, wgpu::TextureFormat); 4] = [
    (
        vk::Format::R8G8B8A8_SRGB,
        wgpu::TextureFormat::Rgba8UnormSrgb,
    ),
    (
        vk::Format::B8G8R8A8_SRGB,
        wgpu::TextureFormat::Bgra8UnormSrgb,
    ),
    (vk::Format::R8G8B8A8_UNORM, wgpu::TextureFormat::Rgba8Unorm),
    (vk::Format::B8G8R8A8_UNORM, wgpu::TextureFormat::Bgra8Unorm),
];

/// Picks the first of [`FORMATS`] the runtime offers.
pub(crate) fn choose_format(offered: &[i64]) -> Result<(vk::Format, wgpu::TextureFormat), XrError> {
    FORMATS
        .iter()
        .find(|(vk_format, _)| offered.contains(&i64::from(vk_format.as_raw())))
        .copied()
        .ok_or_else(|| XrError::NoSwapchainFormat {
            offered: offered.to_vec(),
        })
}

/// One eye's swapchain and its images as wgpu textures.
pub(crate) struct EyeSwapchain {
    // Textures first: they must go before the swapchain that owns their images.
    views: Vec<wgpu::TextureView>,
    textures: Vec<wgpu::Texture>,
    handle: openxr::Swapchain<openxr::Vulkan>,
    width: u32,
    height: u32,
    format: wgpu::TextureFormat,
    acquired: Option<usize>,
}

impl EyeSwapchain {
    /// A swapchain of `width` x `height` colour images in `format`.
    pub(crate) fn new(
        session: &openxr::Session<openxr::Vulkan>,
        device: &wgpu::Device,
        label: &str,
        (vk_format, format): (vk::Format, wgpu::TextureFormat),
        width: u32,
        height: u32,
    ) -> Result<Self, XrError> {
        let handle = session
            .create_swapchain(&openxr::SwapchainCreateInfo {
                create_flags: openxr::SwapchainCreateFlags::EMPTY,
                // Transfer source too, so tests can read back what the compositor receives.
                usage_flags: openxr::SwapchainUsageFlags::COLOR_ATTACHMENT
                    | openxr::SwapchainUsageFlags::TRANSFER_SRC,
                format: vk_format.as_raw() as u32,
                sample_count: 1,
                width,
                height,
                face_count: 1,
                array_size: 1,
                mip_count: 1,
            })
            .map_err(runtime("xrCreateSwapchain"))?;
        let images = handle
            .enumerate_images()
            .map_err(runtime("xrEnumerateSwapchainImages"))?;
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let hal_desc = wgpu_hal::TextureDescriptor {
            label: Some(label),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUses::COLOR_TARGET | wgpu::TextureUses::COPY_SRC,
            memory_flags: wgpu_hal::MemoryFlags::empty(),
            view_formats: Vec::new(),
        };
        let desc = wgpu::TextureDescriptor {
            label: Some(label),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        };
        let mut textures = Vec::with_capacity(images.len());
        for image in images {
            // SAFETY: wgpu-hal's Vulkan device is the device of this session (the backend is
            // Vulkan by construction, so `as_hal` gives it).
            let hal_device =
                unsafe { device.as_hal::<wgpu_hal::api::Vulkan>() }.ok_or_else(|| {
                    XrError::Wgpu {
                        call: "Device::as_hal",
                        reason: "the device is not a Vulkan device".to_owned(),
                    }
                })?;
            // SAFETY: the image was created by the runtime on this device with the size,
            // format and usages of `hal_desc`, one layer and one mip, no mutable format. The
            // runtime owns it (the drop callback does nothing) and destroys it with the
            // swapchain, which outlives the texture (field order).
            let hal_texture = unsafe {
                hal_device.texture_from_raw(
                    vk::Image::from_raw(image),
                    &hal_desc,
                    Some(Box::new(|| {})),
                    wgpu_hal::vulkan::TextureMemory::External,
                )
            };
            drop(hal_device);
            // SAFETY: the texture was made on this device's hal device from `desc`'s values;
            // OpenXR hands images over in a layout compatible with COLOR_ATTACHMENT_OPTIMAL.
            let texture = unsafe {
                device.create_texture_from_hal::<wgpu_hal::api::Vulkan>(
                    hal_texture,
                    &desc,
                    wgpu::TextureUses::COLOR_TARGET,
                )
            };
            textures.push(texture);
        }
        Ok(Self {
            views: textures
                .iter()
                .map(|t| t.create_view(&wgpu::TextureViewDescriptor::default()))
                .collect(),
            textures,
            handle,
            width,
            height,
            format,
            acquired: None,
        })
    }

    /// Acquires and waits for the next image; returns its view.
    pub(crate) fn acquire(&mut self) -> Result<&wgpu::TextureView, XrError> {
        let index = self
            .handle
            .acquire_image()
            .map_err(runtime("xrAcquireSwapchainImage"))? as usize;
        self.handle
            .wait_image(openxr::Duration::INFINITE)
            .map_err(runtime("xrWaitSwapchainImage"))?;
        self.acquired = Some(index);
        self.views.get(index).ok_or_else(|| XrError::Runtime {
            call: "xrAcquireSwapchainImage",
            result: format!("image index {index} past the {} images", self.views.len()),
        })
    }

    /// Releases the image acquired last (its drawing must have been submitted).
    pub(crate) fn release(&mut self) -> Result<(), XrError> {
        if self.acquired.take().is_some() {
            self.handle
                .release_image()
                .map_err(runtime("xrReleaseSwapchainImage"))?;
        }
        Ok(())
    }

    /// The swapchain, for the projection layer.
    pub(crate) fn handle(&self) -> &openxr::Swapchain<openxr::Vulkan> {
        &self.handle
    }

    /// The image rectangle the eye's view covers: all of it.
    pub(crate) fn rect(&self) -> openxr::Rect2Di {
        openxr::Rect2Di {
            offset: openxr::Offset2Di { x: 0, y: 0 },
            extent: openxr::Extent2Di {
                width: self.width as i32,
                height: self.height as i32,
            },
        }
    }

    /// Copies the acquired image back as RGBA and returns it to the colour-attachment layout
    /// OpenXR expects at release.
    pub(crate) fn read_acquired(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<RgbaImage, XrError> {
        let readback_error = |reason: String| XrError::Readback { reason };
        let texture = self
            .acquired
            .and_then(|i| self.textures.get(i))
            .ok_or_else(|| readback_error("no image acquired".to_owned()))?;
        let row_bytes = self.width * 4;
        let padded = row_bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("xr swapchain readback"),
            size: u64::from(padded) * u64::from(self.height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("xr swapchain readback"),
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(self.height),
                },
            },
            texture.size(),
        );
        // An empty pass that keeps the pixels moves the image back to the attachment layout.
        if let Some(view) = self.acquired.and_then(|i| self.views.get(i)) {
            encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("xr swapchain back to attachment"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
        }
        queue.submit([encoder.finish()]);
        let slice = buffer.slice(..);
        embody_render::map_for_reading(device, &slice)
            .map_err(|e| readback_error(e.to_string()))?;
        let bgra = matches!(
            self.format,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        );
        let mut pixels = Vec::with_capacity((row_bytes * self.height) as usize);
        {
            let mapped = slice
                .get_mapped_range()
                .map_err(|e| readback_error(e.to_string()))?;
            for row in mapped.chunks(padded as usize) {
                let row = &row[..row_bytes as usize];
                if bgra {
                    for px in row.chunks_exact(4) {
                        pixels.extend_from_slice(&[px[2], px[1], px[0], px[3]]);
                    }
                } else {
                    pixels.extend_from_slice(row);
                }
            }
        }
        buffer.unmap();
        RgbaImage::from_raw(self.width, self.height, pixels)
            .ok_or_else(|| readback_error("row copy has the wrong size".to_owned()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_rgba_is_preferred_and_nothing_usable_is_an_error() {
        let offered = [
            i64::from(vk::Format::B8G8R8A8_UNORM.as_raw()),
            i64::from(vk::Format::R8G8B8A8_SRGB.as_raw()),
        ];
        assert_eq!(
            choose_format(&offered).unwrap().1,
            wgpu::TextureFormat::Rgba8UnormSrgb
        );
        assert!(matches!(
            choose_format(&[i64::from(vk::Format::R16G16B16A16_SFLOAT.as_raw())]),
            Err(XrError::NoSwapchainFormat { .. })
        ));
    }
}
