//! Drawing both eyes: the camera plane and the head-up status into the swapchain images, in
//! one submission.

use std::time::{Duration, Instant};

use embody_render::{Eye, EyeView};
use image::RgbaImage;

use super::XrSession;
use crate::convert::{fov_from_xr, unix_now_secs};
use crate::error::XrError;
use crate::frame::FrameInputs;
use crate::hands;
use crate::hud::hud_rects;

impl XrSession {
    /// Draws both eyes into their swapchain images: the camera plane, then the status. Returns
    /// the images when asked for, the time spent waiting for them, and the capture stamp and
    /// upload time (Unix seconds) of a first stream's frame uploaded now.
    pub(super) fn draw_eyes(
        &mut self,
        inputs: &FrameInputs,
        views: &[openxr::View],
        head_yaw_rad: f32,
        driving: [Option<hands::ArmInput>; 2],
    ) -> Result<DrawnEyes, XrError> {
        let mut image_wait = Duration::ZERO;
        let mut uploaded = None;
        let device = &self.gpu.device;
        let queue = &self.gpu.queue;
        if let Some(feed) = &inputs.camera {
            for (i, stream) in [Eye::Left, Eye::Right].into_iter().enumerate() {
                let Some(frame) = &feed.frames[i] else {
                    continue;
                };
                if self.uploaded_stamps[i] != Some(frame.stamp_secs) {
                    self.plane.upload(device, queue, stream, frame);
                    self.uploaded_stamps[i] = Some(frame.stamp_secs);
                    if i == 0 {
                        uploaded = Some((frame.stamp_secs, unix_now_secs()));
                    }
                }
            }
        }
        let mut has_plane = [false; 2];
        for (i, eye) in [Eye::Left, Eye::Right].into_iter().enumerate() {
            let fov = fov_from_xr(&views[i].fov);
            if let Some(feed) = &inputs.camera {
                let view = EyeView {
                    eye,
                    fov,
                    head_yaw_rad,
                };
                has_plane[i] = match self
                    .plane
                    .prepare(queue, &view, &feed.intrinsics, &feed.plane)
                {
                    Ok(drawn) => drawn,
                    Err(e) => {
                        tracing::debug!("camera plane not drawn: {e}");
                        false
                    }
                };
            }
            if self.hud_visible {
                self.hud
                    .prepare(queue, i, &hud_rects(&inputs.hud, driving, &fov));
            }
        }
        // Both images first, then one submission for both eyes.
        let waiting = Instant::now();
        let [left, right] = &mut self.eyes;
        let targets = [left.acquire()?, right.acquire()?];
        image_wait += waiting.elapsed();
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("xr eyes"),
        });
        for (i, (eye, target)) in [Eye::Left, Eye::Right].into_iter().zip(targets).enumerate() {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("xr eye"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
            if has_plane[i] {
                self.plane.paint(&mut pass, eye);
            }
            if self.hud_visible {
                self.hud.paint(&mut pass, i);
            }
        }
        queue.submit([encoder.finish()]);
        let mut images: Vec<RgbaImage> = Vec::new();
        for eye in &mut self.eyes {
            if inputs.capture {
                images.push(eye.read_acquired(device, queue)?);
            }
            eye.release()?;
        }
        Ok((
            <[RgbaImage; 2]>::try_from(images).ok(),
            image_wait,
            uploaded,
        ))
    }
}

/// What [`XrSession::draw_eyes`] gives back: the images when asked for, the wait for them, and
/// a new camera frame's capture stamp and upload time.
type DrawnEyes = (Option<[RgbaImage; 2]>, Duration, Option<(f64, f64)>);
