//! The camera view: the robot's live feed drawn by the camera-plane renderer (undistorted with
//! the camera's calibration), its frame rate and age. Frames are decoded off the UI thread.

use std::time::{SystemTime, UNIX_EPOCH};

use egui_wgpu::RenderState;
use embody_render::{
    CameraIntrinsics, CameraPlaneRenderer, CameraPlaneSettings, Eye, EyeView, FrameDecoder,
    OffscreenTarget, RenderError,
};
use embody_robot::{CameraSource, LatencySample, LatencyStage, RateMeter};

use super::gpu_view::GpuView;
use crate::camera_feed;
use crate::workstation::unix_now_secs;

/// One camera's view.
pub(super) struct CameraView {
    gpu: GpuView,
    plane: CameraPlaneRenderer,
    decoder: FrameDecoder,
    /// The stamp of the last frame handed to the decoder.
    submitted: Option<f64>,
    /// Frames that reached the GPU.
    uploads: u64,
    /// The capture stamp of the frame last uploaded, until it is first drawn.
    undrawn_stamp: Option<f64>,
    /// What the image shows now (frames uploaded, pixels, head pan): a frame that would draw
    /// the same leaves it as it is.
    drawn: Option<(u64, [u32; 2], f64)>,
    intrinsics: Option<CameraIntrinsics>,
    rate: RateMeter,
    error: Option<String>,
}

impl CameraView {
    pub(super) fn new(render: &RenderState, repaint: egui::Context) -> Result<Self, RenderError> {
        Ok(Self {
            gpu: GpuView::new(render, "camera view"),
            plane: CameraPlaneRenderer::new(&render.device, OffscreenTarget::COLOR_FORMAT, None),
            decoder: FrameDecoder::spawn_with_waker("embody-camera-decoder", move || {
                repaint.request_repaint();
            })?,
            submitted: None,
            uploads: 0,
            undrawn_stamp: None,
            drawn: None,
            intrinsics: None,
            rate: RateMeter::new(),
            error: None,
        })
    }

    /// Shows `camera` of `cameras`; `head_pan` places frames that do not carry their own. A
    /// `live` feed shows its frames' age (a replayed one has none worth showing) and returns
    /// the latencies of a frame uploaded or first drawn now, from its capture stamp.
    pub(super) fn show(
        &mut self,
        ui: &mut egui::Ui,
        render: &RenderState,
        cameras: &dyn CameraSource,
        camera: &str,
        head_pan: f64,
        live: bool,
    ) -> Vec<LatencySample> {
        let mut latency = Vec::new();
        let mut since_capture = |stage, stamp_secs: f64| {
            if live {
                latency.push(LatencySample {
                    stage,
                    latency_secs: unix_now_secs() - stamp_secs,
                });
            }
        };
        let frame = cameras.latest_frame(camera);
        let mut age_secs = None;
        if let Some(frame) = &frame {
            age_secs = SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .ok()
                .map(|now| now.as_secs_f64() - frame.stamp_secs);
            if self.submitted != Some(frame.stamp_secs) {
                self.submitted = Some(frame.stamp_secs);
                self.rate.tick();
                match camera_feed::encoded_frame(frame, head_pan) {
                    Ok(encoded) => self.decoder.submit(encoded),
                    Err(e) => self.error = Some(e.to_string()),
                }
                if let Some(info) = &frame.info {
                    match camera_feed::intrinsics_of(info) {
                        Ok(intrinsics) => self.intrinsics = Some(intrinsics),
                        Err(e) => self.error = Some(format!("{camera}'s calibration: {e}")),
                    }
                }
            }
        }
        if let Some(decoded) = self.decoder.take_latest() {
            self.plane
                .upload(&render.device, &render.queue, Eye::Left, &decoded);
            self.uploads += 1;
            since_capture(LatencyStage::CameraToPanelUpload, decoded.stamp_secs);
            self.undrawn_stamp = Some(decoded.stamp_secs);
            if self.intrinsics.is_none() {
                self.intrinsics = camera_feed::uncalibrated(decoded.image.dimensions()).ok();
            }
        }
        ui.horizontal(|ui| {
            ui.label(format!("{camera}: {:.1} fps", self.rate.per_sec()));
            if let Some(age) = age_secs.filter(|_| live) {
                ui.label(format!("age {:.0} ms", age * 1000.0));
            }
            let failed = self.decoder.stats().failed;
            if failed > 0 {
                ui.colored_label(
                    ui.visuals().warn_fg_color,
                    format!("{failed} frames did not decode"),
                );
            }
        });
        if let Some(error) = &self.error {
            ui.colored_label(ui.visuals().error_fg_color, error);
        }
        let (Some(intrinsics), true) = (self.intrinsics, self.uploads > 0) else {
            ui.label(if frame.is_some() {
                "decoding…"
            } else {
                "no frame yet"
            });
            return latency;
        };
        let available = ui.available_size();
        let aspect = intrinsics.pinhole.width as f32 / intrinsics.pinhole.height.max(1) as f32;
        let size = if available.x / available.y.max(1.0) > aspect {
            egui::vec2(available.y * aspect, available.y)
        } else {
            egui::vec2(available.x, available.x / aspect)
        };
        let pixels = (size * ui.ctx().pixels_per_point()).round();
        let pixels = [pixels.x as u32, pixels.y as u32];
        let response = ui.add(self.gpu.image(size));
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "Camera view"));
        let drawn = Some((self.uploads, pixels, head_pan));
        if self.drawn == drawn {
            return latency;
        }
        self.drawn = drawn;
        let target = self.gpu.target(render, pixels);
        let view = EyeView {
            eye: Eye::Left,
            fov: intrinsics.pinhole.fov(),
            head_yaw_rad: head_pan as f32,
        };
        let settings = CameraPlaneSettings {
            // The view is the camera's own: nothing to compensate on a desk.
            head_motion_compensation: false,
            ..CameraPlaneSettings::default()
        };
        match self
            .plane
            .prepare(&render.queue, &view, &intrinsics, &settings)
        {
            Ok(_) => {
                target.draw(
                    &render.device,
                    &render.queue,
                    "camera view",
                    wgpu::Color::BLACK,
                    false,
                    |pass| self.plane.paint(pass, Eye::Left),
                );
                if let Some(stamp) = self.undrawn_stamp.take() {
                    since_capture(LatencyStage::CameraToPanelShown, stamp);
                }
            }
            Err(e) => self.error = Some(format!("drawing {camera}: {e}")),
        }
        latency
    }
}
