//! The OpenXR loader, instance and head-mounted system: what the runtime is and offers.

use crate::error::{XrError, runtime};

/// What the runtime says about itself and its headset.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct RuntimeInfo {
    /// The runtime's name, e.g. "Monado(XRT) by Collabora et al '...'".
    pub name: String,
    /// Its version, `major.minor.patch`.
    pub version: String,
    /// The headset's name, e.g. "Monado: Simulated HMD".
    pub system_name: String,
    /// The headset tracks orientation.
    pub orientation_tracking: bool,
    /// The headset tracks position.
    pub position_tracking: bool,
    /// The runtime offers bare-hand tracking (`XR_EXT_hand_tracking`) and this system supports
    /// it.
    pub hand_tracking: bool,
}

/// An OpenXR instance with its head-mounted system.
pub(crate) struct XrRuntime {
    pub(crate) instance: openxr::Instance,
    pub(crate) system: openxr::SystemId,
    pub(crate) info: RuntimeInfo,
}

/// Loads the OpenXR loader (`libopenxr_loader.so.1`) from the library search path.
pub(crate) fn load_entry() -> Result<openxr::Entry, XrError> {
    // SAFETY: the library loaded is the Khronos loader (or one a user installed in its place),
    // which provides the OpenXR entry points with the specification's signatures.
    unsafe { openxr::Entry::load(&()) }.map_err(|e| XrError::NoLoader {
        reason: e.to_string(),
    })
}

impl XrRuntime {
    /// Creates an instance with `XR_KHR_vulkan_enable2` (and the time conversion extension when
    /// offered) and finds its head-mounted system.
    pub(crate) fn open(entry: &openxr::Entry, app_name: &str) -> Result<Self, XrError> {
        let available = entry
            .enumerate_extensions()
            .map_err(|e| XrError::NoRuntime {
                reason: format!("xrEnumerateInstanceExtensionProperties: {e}"),
            })?;
        let mut wanted = openxr::ExtensionSet::default();
        wanted.khr_vulkan_enable2 = true;
        wanted.khr_convert_timespec_time = available.khr_convert_timespec_time;
        wanted.ext_hand_tracking = available.ext_hand_tracking;
        let app = openxr::ApplicationInfo {
            application_name: app_name,
            application_version: 1,
            engine_name: "embody",
            engine_version: 1,
            api_version: openxr::Version::new(1, 0, 0),
        };
        // Checked after creation too, but a missing extension is a clearer error than the
        // XR_ERROR_EXTENSION_NOT_PRESENT the runtime would give.
        let missing_vulkan = !available.khr_vulkan_enable2;
        let instance = match entry.create_instance(&app, &wanted, &[], &()) {
            Ok(instance) => instance,
            Err(openxr::sys::Result::ERROR_EXTENSION_NOT_PRESENT) if missing_vulkan => {
                return Err(XrError::MissingExtension {
                    runtime: "the OpenXR runtime".to_owned(),
                    extension: "XR_KHR_vulkan_enable2",
                });
            }
            Err(e) => return Err(runtime_unavailable(e)),
        };
        let properties = instance
            .properties()
            .map_err(runtime("xrGetInstanceProperties"))?;
        let v = properties.runtime_version;
        let name = properties.runtime_name;
        let system = instance
            .system(openxr::FormFactor::HEAD_MOUNTED_DISPLAY)
            .map_err(|e| match e {
                openxr::sys::Result::ERROR_FORM_FACTOR_UNAVAILABLE
                | openxr::sys::Result::ERROR_FORM_FACTOR_UNSUPPORTED => XrError::NoHeadset {
                    runtime: name.clone(),
                    reason: e.to_string(),
                },
                other => runtime("xrGetSystem")(other),
            })?;
        let system_properties = instance
            .system_properties(system)
            .map_err(runtime("xrGetSystemProperties"))?;
        let hand_tracking = available.ext_hand_tracking
            && instance
                .supports_hand_tracking(system)
                .map_err(runtime("xrGetSystemProperties"))?;
        Ok(Self {
            instance,
            system,
            info: RuntimeInfo {
                name,
                version: format!("{}.{}.{}", v.major(), v.minor(), v.patch()),
                system_name: system_properties.system_name,
                orientation_tracking: system_properties.tracking_properties.orientation_tracking,
                position_tracking: system_properties.tracking_properties.position_tracking,
                hand_tracking,
            },
        })
    }
}

/// `xrCreateInstance` failed: no runtime behind the loader, or one that refuses.
fn runtime_unavailable(e: openxr::sys::Result) -> XrError {
    match e {
        openxr::sys::Result::ERROR_RUNTIME_UNAVAILABLE
        | openxr::sys::Result::ERROR_RUNTIME_FAILURE
        | openxr::sys::Result::ERROR_INSTANCE_LOST => XrError::NoRuntime {
            reason: format!("xrCreateInstance: {e}"),
        },
        other => runtime("xrCreateInstance")(other),
    }
}
