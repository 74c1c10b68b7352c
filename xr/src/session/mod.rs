//! One OpenXR session on the shared Vulkan device: its lifecycle, and one frame at a time
//! (wait, begin, locate, input, draw into the swapchains, end with a projection layer).

use std::time::Instant;

use embody_render::CameraPlaneRenderer;

use crate::convert::XrClock;
use crate::error::{XrError, runtime};
use crate::frame::{FrameInputs, Step};
use crate::hands::{HandConfig, HandTracking, InputChoice};
use crate::hud::HudRenderer;
use crate::input::Controls;
use crate::lifecycle::{Lifecycle, SessionState};
use crate::runtime::{RuntimeInfo, XrRuntime, load_entry};
use crate::swapchain::{EyeSwapchain, choose_format};
use crate::vulkan::SharedVulkan;

mod draw;
mod events;
mod frame_step;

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
}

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
