//! Choosing the physical device and creating the logical device, its queue and command pool.
//!
//! A device fits when it supports Vulkan 1.3 with `synchronization2` and `dynamicRendering` and
//! has a graphics queue.
//! Among fitting devices a discrete GPU wins, then an integrated one, then a virtual one, then a
//! CPU implementation (lavapipe); ties keep the loader's order. The selector (`WALKEDIT_DEVICE`)
//! instead picks the first fitting device whose name contains it, ignoring case.

use ash::vk;

use super::error::{RenderError, VkResultExt};
use super::instance::{version_string, VulkanInstance, API_VERSION};

/// What WalkEdit needs to know about a physical device to choose one.
#[derive(Clone, Debug)]
pub(crate) struct Probe {
    /// The device handle (owned by the instance).
    pub(crate) physical: vk::PhysicalDevice,
    /// `VkPhysicalDeviceProperties::deviceName`.
    pub(crate) name: String,
    /// Discrete, integrated, virtual, CPU or other.
    pub(crate) device_type: vk::PhysicalDeviceType,
    /// Name, type and Vulkan version, for messages and [`super::describe_devices`].
    pub(crate) description: String,
    /// The first queue family with graphics (and so transfer) support.
    pub(crate) queue_family: Option<u32>,
    /// Why the device does not fit, if it does not.
    pub(crate) problem: Option<String>,
}

/// A human name for a device type.
#[must_use]
pub(crate) fn type_name(device_type: vk::PhysicalDeviceType) -> &'static str {
    match device_type {
        vk::PhysicalDeviceType::DISCRETE_GPU => "discrete GPU",
        vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated GPU",
        vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual GPU",
        vk::PhysicalDeviceType::CPU => "CPU",
        _ => "other",
    }
}

/// The preference order of device types: lower is better.
#[must_use]
fn type_rank(device_type: vk::PhysicalDeviceType) -> u8 {
    match device_type {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// Reads what [`choose`] needs from `physical`.
pub(crate) fn probe(instance: &ash::Instance, physical: vk::PhysicalDevice) -> Probe {
    // SAFETY: `physical` was enumerated from the live `instance`.
    let properties = unsafe { instance.get_physical_device_properties(physical) };
    let name = properties.device_name_as_c_str().map_or_else(
        |_| "(unnamed device)".to_owned(),
        |name| name.to_string_lossy().into_owned(),
    );
    let description = format!(
        "{name} ({}, Vulkan {})",
        type_name(properties.device_type),
        version_string(properties.api_version)
    );

    // SAFETY: as above.
    let families = unsafe { instance.get_physical_device_queue_family_properties(physical) };
    let queue_family = families
        .iter()
        .position(|family| {
            family.queue_count > 0 && family.queue_flags.contains(vk::QueueFlags::GRAPHICS)
        })
        .and_then(|index| u32::try_from(index).ok());

    let problem = if properties.api_version < API_VERSION {
        Some(format!(
            "supports Vulkan {} only (1.3 needed)",
            version_string(properties.api_version)
        ))
    } else if queue_family.is_none() {
        Some("has no graphics queue".to_owned())
    } else {
        let mut features13 = vk::PhysicalDeviceVulkan13Features::default();
        let mut features = vk::PhysicalDeviceFeatures2::default().push_next(&mut features13);
        // SAFETY: `physical` is a live device of a 1.3 instance and supports 1.3 (checked
        // above), so `VkPhysicalDeviceVulkan13Features` is a valid struct to chain.
        unsafe { instance.get_physical_device_features2(physical, &mut features) };
        if features13.synchronization2 == vk::FALSE {
            Some("lacks synchronization2".to_owned())
        } else if features13.dynamic_rendering == vk::FALSE {
            Some("lacks dynamic rendering".to_owned())
        } else {
            None
        }
    };

    Probe {
        physical,
        name,
        device_type: properties.device_type,
        description,
        queue_family,
        problem,
    }
}

/// The index in `probes` of the device to use; `selector` is the `WALKEDIT_DEVICE` substring.
pub(crate) fn choose(probes: &[Probe], selector: Option<&str>) -> Result<usize, RenderError> {
    let available = || probes.iter().map(|p| p.description.clone()).collect();
    let problems = |of: &mut dyn Iterator<Item = &Probe>| {
        of.map(|p| format!("{} {}", p.name, p.problem.as_deref().unwrap_or("fits")))
            .collect::<Vec<_>>()
            .join("; ")
    };

    if let Some(selector) = selector {
        let needle = selector.to_lowercase();
        let matching = || {
            probes
                .iter()
                .enumerate()
                .filter(|(_, p)| p.name.to_lowercase().contains(&needle))
        };
        if let Some((index, _)) = matching().find(|(_, p)| p.problem.is_none()) {
            return Ok(index);
        }
        let reason = if matching().next().is_none() {
            format!("no device name contains {selector:?} (WALKEDIT_DEVICE)")
        } else {
            format!(
                "the devices matching {selector:?} (WALKEDIT_DEVICE) do not fit: {}",
                problems(&mut matching().map(|(_, p)| p))
            )
        };
        return Err(RenderError::NoSuitableDevice {
            reason,
            available: available(),
        });
    }

    probes
        .iter()
        .enumerate()
        .filter(|(_, p)| p.problem.is_none())
        .min_by_key(|(index, p)| (type_rank(p.device_type), *index))
        .map(|(index, _)| index)
        .ok_or_else(|| RenderError::NoSuitableDevice {
            reason: format!(
                "none supports Vulkan 1.3 with synchronization2 and a graphics queue: {}",
                problems(&mut probes.iter())
            ),
            available: available(),
        })
}

/// Whether `physical` offers the device extension `name`.
fn has_device_extension(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    name: &std::ffi::CStr,
) -> Result<bool, RenderError> {
    // SAFETY: `physical` was enumerated from the live `instance`.
    let extensions = unsafe { instance.enumerate_device_extension_properties(physical) }
        .vk("vkEnumerateDeviceExtensionProperties")?;
    Ok(extensions
        .iter()
        .any(|extension| extension.extension_name_as_c_str() == Ok(name)))
}

/// The logical device with one graphics queue and a command pool on its family.
///
/// Dropping it waits for the device to go idle, then destroys the pool and the device. It must
/// be dropped before the [`VulkanInstance`] it was created from.
pub(crate) struct VulkanDevice {
    /// The chosen physical device.
    pub(crate) physical: vk::PhysicalDevice,
    /// The name of the chosen physical device.
    pub(crate) name: String,
    /// Its type.
    pub(crate) device_type: vk::PhysicalDeviceType,
    /// Its properties (limits included).
    pub(crate) properties: vk::PhysicalDeviceProperties,
    /// Whether `fillModeNonSolid` is enabled (wireframe pipelines); enabled when offered.
    pub(crate) fill_mode_non_solid: bool,
    /// The logical device and its functions.
    pub(crate) device: ash::Device,
    /// The queue family of [`Self::queue`].
    pub(crate) queue_family: u32,
    /// Queue 0 of the graphics family.
    pub(crate) queue: vk::Queue,
    /// A pool for short-lived command buffers on `queue_family`.
    pub(crate) command_pool: vk::CommandPool,
}

impl VulkanDevice {
    /// Chooses a physical device of `instance` (see [`choose`]) and creates the logical device.
    pub(crate) fn new(
        instance: &VulkanInstance,
        selector: Option<&str>,
    ) -> Result<Self, RenderError> {
        Self::with_swapchain(instance, selector, false)
    }

    /// Like [`Self::new`]; with `swapchain`, only devices offering `VK_KHR_swapchain` fit and
    /// the extension is enabled (for presenting to a window).
    pub(crate) fn with_swapchain(
        instance: &VulkanInstance,
        selector: Option<&str>,
        swapchain: bool,
    ) -> Result<Self, RenderError> {
        let mut probes: Vec<Probe> = instance
            .physical_devices()?
            .into_iter()
            .map(|physical| probe(&instance.instance, physical))
            .collect();
        if swapchain {
            for probe in probes.iter_mut().filter(|p| p.problem.is_none()) {
                if !has_device_extension(
                    &instance.instance,
                    probe.physical,
                    ash::khr::swapchain::NAME,
                )? {
                    probe.problem = Some("lacks VK_KHR_swapchain".to_owned());
                }
            }
        }
        let chosen = &probes[choose(&probes, selector)?];
        let physical = chosen.physical;
        let queue_family = chosen
            .queue_family
            .expect("a device that fits has a graphics queue");

        let priorities = [1.0_f32];
        let queue_infos = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(queue_family)
            .queue_priorities(&priorities)];
        let mut features13 = vk::PhysicalDeviceVulkan13Features::default()
            .synchronization2(true)
            .dynamic_rendering(true);
        let extensions = if swapchain {
            vec![ash::khr::swapchain::NAME.as_ptr()]
        } else {
            Vec::new()
        };
        // SAFETY: `physical` belongs to the live instance.
        let offered = unsafe { instance.instance.get_physical_device_features(physical) };
        let fill_mode_non_solid = offered.fill_mode_non_solid == vk::TRUE;
        let features =
            vk::PhysicalDeviceFeatures::default().fill_mode_non_solid(fill_mode_non_solid);
        let create_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_infos)
            .enabled_extension_names(&extensions)
            .enabled_features(&features)
            .push_next(&mut features13);
        // SAFETY: `physical` belongs to the live instance; the queue family exists and the
        // enabled features (synchronization2, dynamic rendering) were reported as supported by
        // `probe`, fillModeNonSolid only when the device offers it, and the swapchain extension
        // (when asked for) by `has_device_extension`.
        let device = unsafe {
            instance
                .instance
                .create_device(physical, &create_info, None)
        }
        .vk("vkCreateDevice")?;
        // SAFETY: `physical` belongs to the live instance.
        let properties = unsafe { instance.instance.get_physical_device_properties(physical) };
        // SAFETY: the device was created with one queue in `queue_family`, so index 0 exists.
        let queue = unsafe { device.get_device_queue(queue_family, 0) };

        let mut this = Self {
            physical,
            name: chosen.name.clone(),
            device_type: chosen.device_type,
            properties,
            fill_mode_non_solid,
            device,
            queue_family,
            queue,
            command_pool: vk::CommandPool::null(),
        };
        let pool_info = vk::CommandPoolCreateInfo::default()
            .flags(vk::CommandPoolCreateFlags::TRANSIENT)
            .queue_family_index(queue_family);
        // SAFETY: the device is live and `queue_family` is one of its queue families. On error
        // `this` is dropped, which destroys the device.
        this.command_pool = unsafe { this.device.create_command_pool(&pool_info, None) }
            .vk("vkCreateCommandPool")?;
        Ok(this)
    }
}

impl Drop for VulkanDevice {
    fn drop(&mut self) {
        // SAFETY: the device is live. Waiting makes every submitted command buffer complete, so
        // nothing still uses the objects destroyed below. A failure (device lost) still allows
        // destruction, so it is only reported.
        if let Err(result) = unsafe { self.device.device_wait_idle() } {
            eprintln!("walkedit: vkDeviceWaitIdle failed while closing the device: {result}");
        }
        // SAFETY: the pool (possibly null, which Vulkan accepts) was created on this device and
        // none of its command buffers is pending (the device is idle); then the device has no
        // children left (the smoke test destroys its own objects before returning).
        unsafe {
            self.device.destroy_command_pool(self.command_pool, None);
            self.device.destroy_device(None);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn probe(name: &str, device_type: vk::PhysicalDeviceType, problem: Option<&str>) -> Probe {
        Probe {
            physical: vk::PhysicalDevice::null(),
            name: name.to_owned(),
            device_type,
            description: format!("{name} ({})", type_name(device_type)),
            queue_family: Some(0),
            problem: problem.map(str::to_owned),
        }
    }

    fn machine() -> Vec<Probe> {
        vec![
            probe(
                "llvmpipe (LLVM 15.0.6, 256 bits)",
                vk::PhysicalDeviceType::CPU,
                None,
            ),
            probe(
                "Intel(R) UHD Graphics 630",
                vk::PhysicalDeviceType::INTEGRATED_GPU,
                None,
            ),
            probe(
                "NVIDIA GeForce RTX 3060",
                vk::PhysicalDeviceType::DISCRETE_GPU,
                None,
            ),
            probe(
                "Old Radeon",
                vk::PhysicalDeviceType::DISCRETE_GPU,
                Some("supports Vulkan 1.2.0 only (1.3 needed)"),
            ),
        ]
    }

    #[test]
    fn prefers_discrete_then_integrated_then_cpu() {
        let mut probes = machine();
        assert_eq!(choose(&probes, None).unwrap(), 2);
        probes.remove(2);
        assert_eq!(choose(&probes, None).unwrap(), 1);
        probes.remove(1);
        assert_eq!(choose(&probes, None).unwrap(), 0);
    }

    #[test]
    fn selector_matches_a_substring_ignoring_case() {
        let probes = machine();
        assert_eq!(choose(&probes, Some("LLVMPIPE")).unwrap(), 0);
        assert_eq!(choose(&probes, Some("uhd")).unwrap(), 1);
    }

    #[test]
    fn unknown_selector_lists_the_devices() {
        let err = choose(&machine(), Some("no-such-device")).unwrap_err();
        let text = err.to_string();
        assert!(
            matches!(err, RenderError::NoSuitableDevice { .. }),
            "{text}"
        );
        assert!(text.contains("no-such-device"), "{text}");
        assert!(
            text.contains("llvmpipe (LLVM 15.0.6, 256 bits) (CPU)"),
            "{text}"
        );
        assert!(
            text.contains("NVIDIA GeForce RTX 3060 (discrete GPU)"),
            "{text}"
        );
    }

    #[test]
    fn a_selected_device_that_does_not_fit_says_why() {
        let text = choose(&machine(), Some("radeon")).unwrap_err().to_string();
        assert!(
            text.contains("Old Radeon supports Vulkan 1.2.0 only"),
            "{text}"
        );
    }

    #[test]
    fn no_fitting_device_is_an_error() {
        let probes = vec![probe(
            "Old",
            vk::PhysicalDeviceType::CPU,
            Some("lacks synchronization2"),
        )];
        let text = choose(&probes, None).unwrap_err().to_string();
        assert!(text.contains("Old lacks synchronization2"), "{text}");
    }
}
