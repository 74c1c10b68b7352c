//! One Vulkan 1.2 (or 1.3) device, made by the OpenXR runtime (`XR_KHR_vulkan_enable2`) and handed to
//! wgpu through wgpu-hal's raw constructors, so `embody-render` draws into the runtime's
//! swapchain images on the device the runtime composites from.

use std::ffi::{CStr, c_char};

use ash::vk::{self, Handle as _};

use crate::error::{XrError, runtime};
use crate::runtime::XrRuntime;

/// wgpu-hal 30 calls the timeline semaphore functions of Vulkan 1.2 core; 1.1 panics there.
const VULKAN_MIN: u32 = vk::API_VERSION_1_2;
/// The newest Vulkan wgpu-hal 30 uses. It compiles shaders for the physical device's own
/// version, so the instance asks for as much (up to this) to make that the device's version
/// too: a 1.2 instance on a 1.3 device (lavapipe) gets SPIR-V 1.6, invalid under 1.2.
const VULKAN_MAX: u32 = vk::API_VERSION_1_3;

/// The shared device, and the raw handles the OpenXR session is created with.
pub(crate) struct SharedVulkan {
    pub(crate) adapter: wgpu::Adapter,
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    pub(crate) binding: openxr::vulkan::SessionCreateInfo,
}

fn vk_error(call: &'static str) -> impl Fn(vk::Result) -> XrError {
    move |e| XrError::Vulkan {
        call,
        reason: e.to_string(),
    }
}

fn wgpu_error(call: &'static str) -> impl Fn(String) -> XrError {
    move |reason| XrError::Wgpu { call, reason }
}

impl SharedVulkan {
    /// Creates the instance and device through the runtime and wraps them for wgpu.
    pub(crate) fn new(xr: &XrRuntime) -> Result<Self, XrError> {
        let requirements = xr
            .instance
            .graphics_requirements::<openxr::Vulkan>(xr.system)
            .map_err(runtime("xrGetVulkanGraphicsRequirements2KHR"))?;
        if requirements.min_api_version_supported > openxr::Version::new(1, 3, 0) {
            return Err(XrError::Vulkan {
                call: "xrGetVulkanGraphicsRequirements2KHR",
                reason: format!(
                    "the runtime needs Vulkan {} or newer, Embody uses 1.2 or 1.3",
                    requirements.min_api_version_supported
                ),
            });
        }
        let runtime_takes_1_3 =
            requirements.max_api_version_supported >= openxr::Version::new(1, 3, 0);
        // SAFETY: loads the system's Vulkan loader (libvulkan.so.1), which provides the entry
        // points with the specification's signatures.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| XrError::Vulkan {
            call: "loading libvulkan.so.1",
            reason: e.to_string(),
        })?;
        // SAFETY: a plain query on a loaded entry.
        let version = unsafe { entry.try_enumerate_instance_version() }
            .map_err(vk_error("vkEnumerateInstanceVersion"))?
            .unwrap_or(vk::API_VERSION_1_0);
        if version < VULKAN_MIN {
            return Err(XrError::Vulkan {
                call: "vkEnumerateInstanceVersion",
                reason: format!(
                    "the Vulkan loader is {}.{}, Embody needs 1.2",
                    vk::api_version_major(version),
                    vk::api_version_minor(version)
                ),
            });
        }
        let api = if version >= VULKAN_MAX && runtime_takes_1_3 {
            VULKAN_MAX
        } else {
            VULKAN_MIN
        };
        let flags = wgpu::InstanceFlags::empty().with_env();
        let extensions = wgpu_hal::vulkan::Instance::desired_extensions(&entry, api, flags)
            .map_err(|e| XrError::Vulkan {
                call: "vkEnumerateInstanceExtensionProperties",
                reason: e.to_string(),
            })?;
        let raw_instance = create_instance(xr, &entry, api, &extensions)?;
        // SAFETY: `raw_instance` was just created from `entry`'s vkGetInstanceProcAddr.
        let ash_instance = unsafe { ash::Instance::load(entry.static_fn(), raw_instance) };
        // SAFETY: the instance was created from `entry` with `api`, `extensions` (a superset of
        // wgpu-hal's desired extensions, being them) and `flags`. Without a drop callback
        // wgpu-hal owns it and destroys it after the last wgpu object made from it.
        let hal_instance = unsafe {
            wgpu_hal::vulkan::Instance::from_raw(
                entry.clone(),
                ash_instance.clone(),
                api,
                0,
                None,
                extensions,
                flags,
                wgpu::MemoryBudgetThresholds::default(),
                false,
                None,
            )
        }
        .map_err(|e| XrError::Vulkan {
            call: "wgpu-hal Instance::from_raw",
            reason: e.to_string(),
        })?;
        // SAFETY: the instance came from `xrCreateVulkanInstanceKHR` on this system.
        let physical_raw = unsafe {
            xr.instance
                .vulkan_graphics_device(xr.system, raw_instance.as_raw() as _)
        }
        .map_err(runtime("xrGetVulkanGraphicsDevice2KHR"))?;
        let physical = vk::PhysicalDevice::from_raw(physical_raw as u64);
        let exposed = hal_instance
            .expose_adapter(physical)
            .ok_or_else(|| XrError::Vulkan {
                call: "wgpu-hal expose_adapter",
                reason: "the runtime's physical device does not meet wgpu's needs".to_owned(),
            })?;
        // SAFETY: `physical` belongs to `ash_instance`.
        let families =
            unsafe { ash_instance.get_physical_device_queue_family_properties(physical) };
        let family = families
            .iter()
            .position(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS))
            .ok_or_else(|| XrError::Vulkan {
                call: "vkGetPhysicalDeviceQueueFamilyProperties",
                reason: "no graphics queue".to_owned(),
            })? as u32;
        let features = wgpu::Features::empty();
        let limits = exposed.capabilities.limits.clone();
        let device_extensions = exposed.adapter.required_device_extensions(features);
        let mut device_features = exposed
            .adapter
            .physical_device_features(&device_extensions, features);
        let raw_device = create_device(
            xr,
            &entry,
            physical,
            family,
            &device_extensions,
            &mut device_features,
        )?;
        // SAFETY: `raw_device` was just created on `physical` of `ash_instance`.
        let ash_device = unsafe { ash::Device::load(ash_instance.fp_v1_0(), raw_device) };
        // SAFETY: the device was made from this adapter's physical device with
        // `device_extensions` (wgpu-hal's required ones) and `device_features` (its own
        // features for them), one queue of `family`. wgpu-hal owns it from here.
        let open = unsafe {
            exposed.adapter.device_from_raw(
                ash_device,
                None,
                &device_extensions,
                features,
                &limits,
                &wgpu::MemoryHints::Performance,
                family,
                0,
            )
        }
        .map_err(|e| XrError::Vulkan {
            call: "wgpu-hal device_from_raw",
            reason: e.to_string(),
        })?;
        // SAFETY: a valid wgpu-hal Vulkan instance, given to wgpu to own.
        let instance = unsafe { wgpu::Instance::from_hal::<wgpu_hal::api::Vulkan>(hal_instance) };
        // SAFETY: the adapter was exposed by the instance just given to wgpu.
        let adapter = unsafe { instance.create_adapter_from_hal(exposed) };
        // SAFETY: the device was opened on that adapter with `features`.
        let (device, queue) = unsafe {
            adapter.create_device_from_hal(
                open,
                &wgpu::DeviceDescriptor {
                    label: Some("xr"),
                    required_features: features,
                    required_limits: limits,
                    ..Default::default()
                },
            )
        }
        .map_err(|e| wgpu_error("create_device_from_hal")(e.to_string()))?;
        Ok(Self {
            adapter,
            device,
            queue,
            binding: openxr::vulkan::SessionCreateInfo {
                instance: raw_instance.as_raw() as _,
                physical_device: physical_raw,
                device: raw_device.as_raw() as _,
                queue_family_index: family,
                queue_index: 0,
            },
        })
    }

    /// "name (driver, backend)" of the adapter.
    pub(crate) fn adapter_summary(&self) -> String {
        let info = self.adapter.get_info();
        format!(
            "{} ({} {}, {:?})",
            info.name, info.driver, info.driver_info, info.backend
        )
    }
}

fn c_names(names: &[&'static CStr]) -> Vec<*const c_char> {
    names.iter().map(|n| n.as_ptr()).collect()
}

/// `xrCreateVulkanInstanceKHR`: the runtime adds what it needs to wgpu's extensions.
fn create_instance(
    xr: &XrRuntime,
    entry: &ash::Entry,
    api: u32,
    extensions: &[&'static CStr],
) -> Result<vk::Instance, XrError> {
    let app = vk::ApplicationInfo::default()
        .application_name(c"embody")
        .engine_name(c"embody")
        .api_version(api);
    let names = c_names(extensions);
    let info = vk::InstanceCreateInfo::default()
        .application_info(&app)
        .enabled_extension_names(&names);
    // SAFETY: `info` and what it points to live across the call; the loader's
    // vkGetInstanceProcAddr has the signature OpenXR's typedef names (it is only reinterpreted
    // from ash's function pointer type to openxr-sys's).
    let created = unsafe {
        xr.instance.create_vulkan_instance(
            xr.system,
            std::mem::transmute::<
                vk::PFN_vkGetInstanceProcAddr,
                openxr::sys::platform::VkGetInstanceProcAddr,
            >(entry.static_fn().get_instance_proc_addr),
            (&raw const info).cast(),
        )
    }
    .map_err(runtime("xrCreateVulkanInstanceKHR"))?
    .map_err(|code| {
        vk_error("vkCreateInstance (through the runtime)")(vk::Result::from_raw(code))
    })?;
    Ok(vk::Instance::from_raw(created as u64))
}

/// `xrCreateVulkanDeviceKHR`: one graphics queue, wgpu-hal's extensions and features.
fn create_device(
    xr: &XrRuntime,
    entry: &ash::Entry,
    physical: vk::PhysicalDevice,
    family: u32,
    extensions: &[&'static CStr],
    features: &mut wgpu_hal::vulkan::PhysicalDeviceFeatures,
) -> Result<vk::Device, XrError> {
    let priorities = [1.0];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(family)
        .queue_priorities(&priorities)];
    let names = c_names(extensions);
    let info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&names);
    let info = features.add_to_device_create(info);
    // SAFETY: as in `create_instance`; `physical` is the device the runtime chose.
    let created = unsafe {
        xr.instance.create_vulkan_device(
            xr.system,
            std::mem::transmute::<
                vk::PFN_vkGetInstanceProcAddr,
                openxr::sys::platform::VkGetInstanceProcAddr,
            >(entry.static_fn().get_instance_proc_addr),
            physical.as_raw() as _,
            (&raw const info).cast(),
        )
    }
    .map_err(runtime("xrCreateVulkanDeviceKHR"))?
    .map_err(|code| vk_error("vkCreateDevice (through the runtime)")(vk::Result::from_raw(code)))?;
    Ok(vk::Device::from_raw(created as u64))
}
