//! One OpenXR session on the shared Vulkan device: its lifecycle, and one frame at a time
//! (wait, begin, locate, input, draw into the swapchains, end with a projection layer).

use std::time::{Duration, Instant};

use embody_render::{CameraPlaneRenderer, Eye, EyeView};
use embody_robot::{OperatorFrame, Side, head_yaw, wrap_angle};
use image::RgbaImage;

use crate::convert::{XrClock, fov_from_xr, pose_from_xr, unix_now_secs};
use crate::error::{XrError, runtime};
use crate::frame::{CameraShown, FrameInputs, FrameReport, FrameTimings, SessionEnd, Step};
use crate::hands::{self, HandConfig, HandTracking, InputChoice};
use crate::hud::{HudRenderer, hud_rects};
use crate::input::Controls;
use crate::lifecycle::{Lifecycle, LifecycleStep, SessionState};
use crate::runtime::{RuntimeInfo, XrRuntime, load_entry};
use crate::swapchain::{EyeSwapchain, choose_format};
use crate::vulkan::SharedVulkan;

const VIEW_CONFIGURATION: openxr::ViewConfigurationType =
    openxr::ViewConfigurationType::PRIMARY_STEREO;

/// Settings of a session.
#[derive(Clone, Debug)]
pub struct SessionConfig {
    /// The application name the runtime shows (default "embody").
    pub app_name: String,
    /// The process's monotonic clock origin: [`OperatorFrame::t`] counts seconds from it.
    pub clock_origin: Instant,
    /// Show the head-up status at start (default true); the operator toggles it.
    pub hud_visible: bool,
    /// Bare hands' gestures and filter.
    pub hands: HandConfig,
    /// What drives the arms at start (default: controllers, else hands).
    pub input: InputChoice,
}

impl Default for SessionConfig {
    fn default() -> Self {
        Self {
            app_name: "embody".to_owned(),
            clock_origin: Instant::now(),
            hud_visible: true,
            hands: HandConfig::default(),
            input: InputChoice::default(),
        }
    }
}

/// An OpenXR session drawing the camera plane into its swapchains.
///
/// Fields drop in order: GPU users, then the OpenXR objects (swapchains and spaces before the
/// session), then the Vulkan device, then the OpenXR instance that made it.
pub struct XrSession {
    plane: CameraPlaneRenderer,
    hud: HudRenderer,
    eyes: [EyeSwapchain; 2],
    hand_spaces: [openxr::Space; 2],
    view_space: openxr::Space,
    base_space: openxr::Space,
    frame_stream: openxr::FrameStream<openxr::Vulkan>,
    frame_waiter: openxr::FrameWaiter,
    session: openxr::Session<openxr::Vulkan>,
    controls: Controls,
    hands: Option<HandTracking>,
    input: InputChoice,
    gpu: SharedVulkan,
    runtime: XrRuntime,
    base_is_stage: bool,
    blend_mode: openxr::EnvironmentBlendMode,
    lifecycle: Lifecycle,
    events: openxr::EventDataBuffer,
    uploaded_stamps: [Option<f64>; 2],
    clock: XrClock,
    hud_visible: bool,
    hud_toggle_held: bool,
    frames: u64,
}

impl XrSession {
    /// Loads the loader, creates an instance, the shared Vulkan device and a session with its
    /// swapchains and actions. Fails with one cause when any of it is missing.
    pub fn new(config: &SessionConfig) -> Result<Self, XrError> {
        let entry = load_entry()?;
        let xr = XrRuntime::open(&entry, &config.app_name)?;
        let controls = Controls::new(&xr.instance)?;
        let gpu = SharedVulkan::new(&xr)?;
        // SAFETY: the binding holds the instance, physical device, device and queue family
        // that the runtime itself created and chose for this system; the device outlives the
        // session (field order), and its queue is only used from this session's thread.
        let (session, frame_waiter, frame_stream) = unsafe {
            xr.instance
                .create_session::<openxr::Vulkan>(xr.system, &gpu.binding)
        }
        .map_err(runtime("xrCreateSession"))?;
        let hand_spaces = controls.attach(&session)?;
        let hands = if xr.info.hand_tracking {
            Some(HandTracking::new(&session, config.hands)?)
        } else {
            None
        };
        let spaces = session
            .enumerate_reference_spaces()
            .map_err(runtime("xrEnumerateReferenceSpaces"))?;
        let base_is_stage = spaces.contains(&openxr::ReferenceSpaceType::STAGE);
        let base_kind = if base_is_stage {
            openxr::ReferenceSpaceType::STAGE
        } else {
            openxr::ReferenceSpaceType::LOCAL
        };
        let reference = |kind| {
            session
                .create_reference_space(kind, openxr::Posef::IDENTITY)
                .map_err(runtime("xrCreateReferenceSpace"))
        };
        let base_space = reference(base_kind)?;
        let view_space = reference(openxr::ReferenceSpaceType::VIEW)?;
        let instance = &xr.instance;
        let blend_mode = instance
            .enumerate_environment_blend_modes(xr.system, VIEW_CONFIGURATION)
            .map_err(runtime("xrEnumerateEnvironmentBlendModes"))?
            .first()
            .copied()
            .unwrap_or(openxr::EnvironmentBlendMode::OPAQUE);
        let views = instance
            .enumerate_view_configuration_views(xr.system, VIEW_CONFIGURATION)
            .map_err(runtime("xrEnumerateViewConfigurationViews"))?;
        let offered: Vec<i64> = session
            .enumerate_swapchain_formats()
            .map_err(runtime("xrEnumerateSwapchainFormats"))?
            .into_iter()
            .map(i64::from)
            .collect();
        let format = choose_format(&offered)?;
        let eye = |index: usize, label: &str| {
            let view = views.get(index).ok_or_else(|| XrError::Runtime {
                call: "xrEnumerateViewConfigurationViews",
                result: format!("{} views for a stereo configuration", views.len()),
            })?;
            EyeSwapchain::new(
                &session,
                &gpu.device,
                label,
                format,
                view.recommended_image_rect_width,
                view.recommended_image_rect_height,
            )
        };
        let eyes = [eye(0, "xr left eye")?, eye(1, "xr right eye")?];
        let plane = CameraPlaneRenderer::new(&gpu.device, format.1, None);
        let hud = HudRenderer::new(&gpu.device, format.1);
        let convert = xr.instance.exts().khr_convert_timespec_time.is_some();
        tracing::info!(
            runtime = %xr.info.name,
            system = %xr.info.system_name,
            adapter = %gpu.adapter_summary(),
            stage = base_is_stage,
            "OpenXR session created"
        );
        Ok(Self {
            plane,
            hud,
            eyes,
            hand_spaces,
            view_space,
            base_space,
            frame_stream,
            frame_waiter,
            session,
            controls,
            hands,
            input: config.input,
            gpu,
            runtime: xr,
            base_is_stage,
            blend_mode,
            lifecycle: Lifecycle::default(),
            events: openxr::EventDataBuffer::new(),
            uploaded_stamps: [None, None],
            clock: XrClock::new(config.clock_origin, convert),
            hud_visible: config.hud_visible,
            hud_toggle_held: false,
            frames: 0,
        })
    }

    /// The runtime and its headset.
    pub fn runtime_info(&self) -> &RuntimeInfo {
        &self.runtime.info
    }

    /// "name (driver, backend)" of the Vulkan adapter the runtime chose.
    pub fn adapter_summary(&self) -> String {
        self.gpu.adapter_summary()
    }

    /// The state the runtime last reported.
    pub fn state(&self) -> SessionState {
        self.lifecycle.state()
    }

    /// The furthest state on the way to FOCUSED this session reached.
    pub fn furthest_state(&self) -> SessionState {
        self.lifecycle.furthest()
    }

    /// Frames run (waited, begun and ended).
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// The interaction profiles whose suggested bindings the runtime took.
    pub fn suggested_profiles(&self) -> &[&'static str] {
        self.controls.suggested_profiles()
    }

    /// Poses are in the STAGE space (else LOCAL: the runtime has no STAGE).
    pub fn base_is_stage(&self) -> bool {
        self.base_is_stage
    }

    /// Whether the head-up status is shown.
    pub fn hud_visible(&self) -> bool {
        self.hud_visible
    }

    /// Shows or hides the head-up status.
    pub fn set_hud_visible(&mut self, visible: bool) {
        self.hud_visible = visible;
    }

    /// Whether bare hands are tracked (the runtime offers it).
    pub fn hand_tracking(&self) -> bool {
        self.hands.is_some()
    }

    /// Picks what drives the arms from the next frame on.
    pub fn set_input(&mut self, input: InputChoice) {
        self.input = input;
    }

    /// Takes new bare-hand settings (gestures, filter) from the next frame on.
    pub fn set_hand_config(&mut self, config: HandConfig) {
        if let Some(hands) = &mut self.hands {
            hands.set_config(config);
        }
    }

    /// Asks the runtime to end the session (it goes STOPPING, then EXITING). A session that is
    /// not running has nothing to stop: `Ok(false)`.
    pub fn request_exit(&self) -> Result<bool, XrError> {
        if !self.lifecycle.running() {
            return Ok(false);
        }
        match self.session.request_exit() {
            Ok(()) => Ok(true),
            Err(openxr::sys::Result::ERROR_SESSION_NOT_RUNNING) => Ok(false),
            Err(e) => Err(runtime("xrRequestExitSession")(e)),
        }
    }

    /// Handles the runtime's events, then runs one frame if the session is running (blocking
    /// in `xrWaitFrame` until the runtime wants it).
    pub fn step(&mut self, inputs: &FrameInputs) -> Result<Step, XrError> {
        if let Some(end) = self.poll_events()? {
            return Ok(Step::Ended(end));
        }
        if !self.lifecycle.running() {
            return Ok(Step::NotRunning);
        }
        self.frame(inputs)
            .map(|report| Step::Frame(Box::new(report)))
    }

    fn poll_events(&mut self) -> Result<Option<SessionEnd>, XrError> {
        let instance = self.runtime.instance.clone();
        while let Some(event) = instance
            .poll_event(&mut self.events)
            .map_err(runtime("xrPollEvent"))?
        {
            match event {
                openxr::Event::SessionStateChanged(change) => {
                    let Some(state) = SessionState::from_xr(change.state()) else {
                        tracing::debug!(state = ?change.state(), "unknown session state");
                        continue;
                    };
                    tracing::debug!(?state, "session state");
                    match self.lifecycle.on_state(state) {
                        LifecycleStep::Continue => {}
                        LifecycleStep::Begin => {
                            self.session
                                .begin(VIEW_CONFIGURATION)
                                .map_err(runtime("xrBeginSession"))?;
                            self.lifecycle.began();
                        }
                        LifecycleStep::End => {
                            self.session.end().map_err(runtime("xrEndSession"))?;
                            self.lifecycle.ended();
                        }
                        LifecycleStep::TearDownAndRetry => {
                            return Ok(Some(SessionEnd::LossPending));
                        }
                        LifecycleStep::Exit => return Ok(Some(SessionEnd::Exiting)),
                    }
                }
                openxr::Event::InstanceLossPending(_) => {
                    return Ok(Some(SessionEnd::InstanceLossPending));
                }
                openxr::Event::EventsLost(lost) => {
                    tracing::warn!(lost = lost.lost_event_count(), "OpenXR events lost");
                }
                _ => {}
            }
        }
        Ok(None)
    }

    fn frame(&mut self, inputs: &FrameInputs) -> Result<FrameReport, XrError> {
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

    /// Draws both eyes into their swapchain images: the camera plane, then the status. Returns
    /// the images when asked for, the time spent waiting for them, and the capture stamp and
    /// upload time (Unix seconds) of a first stream's frame uploaded now.
    fn draw_eyes(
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

impl Drop for XrSession {
    fn drop(&mut self) {
        // The swapchains go first and take their images with them: no GPU work may still use
        // them then.
        if let Err(e) = self.gpu.device.poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        }) {
            tracing::warn!("waiting for the GPU before closing the session: {e}");
        }
    }
}
