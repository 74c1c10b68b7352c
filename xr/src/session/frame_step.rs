//! One frame: wait, begin, locate the head and views, read the controllers and bare hands,
//! draw, and end it with a head-locked projection layer.

use std::time::{Duration, Instant};

use embody_robot::{OperatorFrame, Side, head_yaw, wrap_angle};

use super::{VIEW_CONFIGURATION, XrSession};
use crate::convert::{pose_from_xr, unix_now_secs};
use crate::error::{XrError, runtime};
use crate::frame::{CameraShown, FrameInputs, FrameReport, FrameTimings};
use crate::hands;

impl XrSession {
    pub(super) fn frame(&mut self, inputs: &FrameInputs) -> Result<FrameReport, XrError> {
        let state = self.frame_waiter.wait().map_err(runtime("xrWaitFrame"))?;
        let started = Instant::now();
        let started_unix_secs = unix_now_secs();
        self.frame_stream.begin().map_err(runtime("xrBeginFrame"))?;
        let time = state.predicted_display_time;
        let period = Duration::from_nanos(state.predicted_display_period.as_nanos().max(0) as u64);
        let horizon = self
            .clock
            .secs_until(&self.runtime.instance, time)
            .and_then(|s| Duration::try_from_secs_f64(s).ok());
        let (view_flags, views) = self
            .session
            .locate_views(VIEW_CONFIGURATION, time, &self.view_space)
            .map_err(runtime("xrLocateViews"))?;
        let head = self
            .view_space
            .locate(&self.base_space, time)
            .map_err(runtime("xrLocateSpace"))?;
        let tracked = openxr::SpaceLocationFlags::POSITION_VALID
            | openxr::SpaceLocationFlags::ORIENTATION_VALID;
        let head_in_base = head
            .location_flags
            .contains(tracked)
            .then(|| pose_from_xr(&head.pose))
            .flatten();
        let mut operator = None;
        let mut controllers_located = false;
        let mut tracked = [None; 2];
        let mut driving = [None; 2];
        if self.lifecycle.focused() {
            let hands =
                self.controls
                    .read(&self.session, &self.hand_spaces, &self.base_space, time)?;
            controllers_located = hands.iter().all(|h| h.hand.is_some());
            let toggle = hands.iter().any(|h| h.toggle_hud);
            if toggle && !self.hud_toggle_held {
                self.hud_visible = !self.hud_visible;
            }
            self.hud_toggle_held = toggle;
            for side in Side::BOTH {
                if let Some(pulse) = &inputs.haptics[side as usize] {
                    self.controls.pulse(&self.session, side, pulse)?;
                }
            }
            let t = self.clock.secs(&self.runtime.instance, time, period);
            if let Some(hand_tracking) = &mut self.hands {
                tracked = hand_tracking.read(&self.base_space, time, t)?;
            }
            let chosen = [0, 1].map(|i| {
                hands::choose(
                    self.input,
                    hands[i].hand,
                    tracked[i].map(|t: hands::TrackedHand| t.hand),
                )
            });
            driving = chosen.map(|c| c.map(|(_, input)| input));
            operator = head_in_base.map(|head| OperatorFrame {
                t,
                head,
                left: chosen[0].map(|(hand, _)| hand),
                right: chosen[1].map(|(hand, _)| hand),
            });
        }
        let views_valid = view_flags.contains(
            openxr::ViewStateFlags::ORIENTATION_VALID | openxr::ViewStateFlags::POSITION_VALID,
        ) && views.len() >= 2;
        let head_yaw_rad =
            head_in_base.map(|h| wrap_angle(head_yaw(&h) - inputs.head_yaw_zero_rad));
        let mut timings = FrameTimings {
            locate_and_input: started.elapsed(),
            ..FrameTimings::default()
        };
        let mut captured = None;
        let mut camera_shown = None;
        let rendered = state.should_render && views_valid;
        if rendered {
            let yaw = head_yaw_rad.unwrap_or(0.0) as f32;
            let drawing = Instant::now();
            let (image_wait, uploaded);
            (captured, image_wait, uploaded) = self.draw_eyes(inputs, &views, yaw, driving)?;
            // Shown at this frame's predicted display time (a period ahead without the time
            // conversion extension).
            let ahead = horizon.unwrap_or(period).as_secs_f64();
            camera_shown = uploaded.map(|(stamp_secs, upload_unix_secs)| CameraShown {
                stamp_secs,
                capture_to_upload_secs: upload_unix_secs - stamp_secs,
                capture_to_shown_secs: started_unix_secs + ahead - stamp_secs,
            });
            timings.image_wait = image_wait;
            timings.draw = drawing.elapsed().saturating_sub(image_wait);
            let projection_views = [0, 1].map(|i| {
                openxr::CompositionLayerProjectionView::new()
                    .pose(views[i].pose)
                    .fov(views[i].fov)
                    .sub_image(
                        openxr::SwapchainSubImage::new()
                            .swapchain(self.eyes[i].handle())
                            .image_array_index(0)
                            .image_rect(self.eyes[i].rect()),
                    )
            });
            // Head-locked: the layer lives in VIEW space, so the compositor keeps it fixed to
            // the head; head motion is compensated in the plane's placement instead.
            let layer = openxr::CompositionLayerProjection::new()
                .space(&self.view_space)
                .views(&projection_views);
            let ending = Instant::now();
            self.frame_stream
                .end(time, self.blend_mode, &[&layer])
                .map_err(runtime("xrEndFrame"))?;
            timings.end_frame = ending.elapsed();
        } else {
            let ending = Instant::now();
            self.frame_stream
                .end(time, self.blend_mode, &[])
                .map_err(runtime("xrEndFrame"))?;
            timings.end_frame = ending.elapsed();
        }
        self.frames += 1;
        Ok(FrameReport {
            operator,
            head_yaw_rad,
            controllers_located,
            rendered,
            timings,
            display_period: period,
            prediction_horizon: horizon,
            captured,
            camera_shown,
            hands: tracked,
            driving,
        })
    }
}
