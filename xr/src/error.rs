//! The crate's error type: each variant names one cause in one line, so the app can say why it
//! stays in desktop mode.

/// What can go wrong in `embody-xr`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum XrError {
    /// The OpenXR loader library could not be loaded.
    #[error("no OpenXR loader ({reason}); install libopenxr-loader1")]
    NoLoader {
        /// The dynamic loader's message.
        reason: String,
    },
    /// The loader found no runtime (no active runtime manifest, or the runtime failed to load).
    #[error("no OpenXR runtime ({reason}); install one or set XR_RUNTIME_JSON")]
    NoRuntime {
        /// What the loader answered.
        reason: String,
    },
    /// The runtime has no head-mounted display to offer.
    #[error("no headset: {runtime} offers no head-mounted display ({reason})")]
    NoHeadset {
        /// The runtime's name.
        runtime: String,
        /// What `xrGetSystem` answered.
        reason: String,
    },
    /// The runtime lacks an extension Embody needs.
    #[error("{runtime} lacks the OpenXR extension {extension}")]
    MissingExtension {
        /// The runtime's name.
        runtime: String,
        /// The extension's name.
        extension: &'static str,
    },
    /// A runtime call failed.
    #[error("the OpenXR runtime refused {call}: {result}")]
    Runtime {
        /// The OpenXR function.
        call: &'static str,
        /// The `XrResult` it returned.
        result: String,
    },
    /// The OpenXR instance was lost: the runtime went away or restarted.
    #[error("the OpenXR instance was lost (the runtime went away)")]
    InstanceLost,
    /// The session is being lost: the runtime asked for it to be torn down.
    #[error("the OpenXR session is being lost (the headset went away)")]
    SessionLost,
    /// Vulkan, or the runtime's Vulkan requirements, could not be met.
    #[error("Vulkan: {call}: {reason}")]
    Vulkan {
        /// The step that failed.
        call: &'static str,
        /// Why.
        reason: String,
    },
    /// wgpu refused the Vulkan device or a swapchain image.
    #[error("wgpu: {call}: {reason}")]
    Wgpu {
        /// The step that failed.
        call: &'static str,
        /// Why.
        reason: String,
    },
    /// The runtime offers no swapchain format the camera plane can draw into.
    #[error("the runtime offers no 8-bit RGBA/BGRA swapchain format (it offers {offered:?})")]
    NoSwapchainFormat {
        /// The Vulkan formats offered.
        offered: Vec<i64>,
    },
    /// Reading a swapchain image back failed.
    #[error("swapchain readback: {reason}")]
    Readback {
        /// Why.
        reason: String,
    },
    /// The headset thread could not be started or died.
    #[error("the XR thread {name}: {reason}")]
    Thread {
        /// The thread's name.
        name: &'static str,
        /// Why.
        reason: String,
    },
}

impl XrError {
    /// Whether a new instance and session may succeed later (the runtime or the headset comes
    /// back), as opposed to a machine that lacks what a session needs.
    pub fn is_transient(&self) -> bool {
        matches!(
            self,
            Self::InstanceLost
                | Self::SessionLost
                | Self::NoRuntime { .. }
                | Self::NoHeadset { .. }
                | Self::Runtime { .. }
        )
    }
}

/// Maps a failed OpenXR call to an error, recognising loss.
pub(crate) fn runtime(call: &'static str) -> impl Fn(openxr::sys::Result) -> XrError {
    move |result| match result {
        openxr::sys::Result::ERROR_INSTANCE_LOST => XrError::InstanceLost,
        openxr::sys::Result::ERROR_SESSION_LOST => XrError::SessionLost,
        openxr::sys::Result::ERROR_RUNTIME_UNAVAILABLE => XrError::NoRuntime {
            reason: format!("{call}: {result}"),
        },
        _ => XrError::Runtime {
            call,
            result: result.to_string(),
        },
    }
}
