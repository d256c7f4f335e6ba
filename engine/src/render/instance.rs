//! Loading Vulkan and creating the instance (with validation when asked for and installed).

use std::ffi::CStr;
use std::sync::Arc;

use ash::vk;

use super::device;
use super::error::{RenderError, VkResultExt};
use super::validation::{
    self, DebugMessenger, MessageCounters, Validation, ValidationCounts, VALIDATION_LAYER,
};

/// The Vulkan version WalkEdit needs, of the loader and of the device.
pub(crate) const API_VERSION: u32 = vk::API_VERSION_1_3;

/// `major.minor.patch` of a packed Vulkan version.
#[must_use]
pub(crate) fn version_string(version: u32) -> String {
    format!(
        "{}.{}.{}",
        vk::api_version_major(version),
        vk::api_version_minor(version),
        vk::api_version_patch(version)
    )
}

/// Loads the system's Vulkan loader (`libvulkan.so.1`).
pub(crate) fn load_entry() -> Result<ash::Entry, RenderError> {
    // SAFETY: loading a library runs its initialisers; the Vulkan loader is a system library
    // meant to be loaded this way, and the returned `Entry` keeps it loaded while it is used.
    unsafe { ash::Entry::load() }.map_err(RenderError::LoaderNotFound)
}

/// Whether the Khronos validation layer (`VK_LAYER_KHRONOS_validation`) is installed.
pub fn validation_layer_available() -> Result<bool, RenderError> {
    let entry = load_entry()?;
    has_layer(&entry, VALIDATION_LAYER)
}

/// Whether the loader lists the instance layer `name`.
fn has_layer(entry: &ash::Entry, name: &CStr) -> Result<bool, RenderError> {
    // SAFETY: `entry` holds a loaded Vulkan loader; the call has no other precondition.
    let layers = unsafe { entry.enumerate_instance_layer_properties() }
        .vk("vkEnumerateInstanceLayerProperties")?;
    Ok(layers
        .iter()
        .any(|layer| layer.layer_name_as_c_str() == Ok(name)))
}

/// Whether the instance extension `name` is offered by the loader or by the layer `layer`.
fn has_extension(
    entry: &ash::Entry,
    layer: Option<&CStr>,
    name: &CStr,
) -> Result<bool, RenderError> {
    // SAFETY: `entry` holds a loaded Vulkan loader; `layer` is null or a NUL-terminated name.
    let extensions = unsafe { entry.enumerate_instance_extension_properties(layer) }
        .vk("vkEnumerateInstanceExtensionProperties")?;
    Ok(extensions
        .iter()
        .any(|extension| extension.extension_name_as_c_str() == Ok(name)))
}

/// The loaded Vulkan library, the instance, and its debug messenger when validation is on.
///
/// Dropping it destroys the messenger, then the instance; the counters and the library go
/// after them (fields drop after `Drop::drop`). Every object made from the instance (the
/// device) must be destroyed first, which [`super::GpuContext`]'s field order ensures.
pub(crate) struct VulkanInstance {
    /// The loader's functions; keeps `libvulkan` loaded while the instance lives.
    pub(crate) entry: ash::Entry,
    /// The instance and its functions.
    pub(crate) instance: ash::Instance,
    /// Whether the validation layer is loaded.
    validation: bool,
    /// The messenger, present when validation is on.
    messenger: Option<DebugMessenger>,
    /// What the messenger's callback counts; it holds a pointer to these, so they outlive it.
    counters: Arc<MessageCounters>,
}

impl VulkanInstance {
    /// Loads Vulkan and creates a 1.3 instance, validated when `validation` asks and the layer is
    /// installed.
    pub(crate) fn new(validation: Validation) -> Result<Self, RenderError> {
        Self::with_extensions(validation, &[])
    }

    /// Like [`Self::new`], also enabling the instance extensions `required` (e.g. the surface
    /// extensions of a window system, from `ash_window::enumerate_required_extensions`); a
    /// missing one is an error naming it.
    pub(crate) fn with_extensions(
        validation: Validation,
        required: &[&CStr],
    ) -> Result<Self, RenderError> {
        let entry = load_entry()?;

        // SAFETY: `entry` holds a loaded Vulkan loader; the call has no other precondition.
        let loader_version = unsafe { entry.try_enumerate_instance_version() }
            .vk("vkEnumerateInstanceVersion")?
            .unwrap_or(vk::API_VERSION_1_0);
        if loader_version < API_VERSION {
            return Err(RenderError::NoSuitableDevice {
                reason: format!(
                    "the Vulkan loader supports version {} only; WalkEdit needs 1.3",
                    version_string(loader_version)
                ),
                available: Vec::new(),
            });
        }

        let wanted = validation == Validation::IfAvailable;
        let layer_installed = wanted && has_layer(&entry, VALIDATION_LAYER)?;
        if wanted && !layer_installed {
            eprintln!(
                "walkedit: Vulkan validation asked for but {} is not installed \
                 (`apt-get install vulkan-validationlayers`); running without it",
                VALIDATION_LAYER.to_string_lossy()
            );
        }
        let debug_utils = layer_installed
            && (has_extension(&entry, None, ash::ext::debug_utils::NAME)?
                || has_extension(&entry, Some(VALIDATION_LAYER), ash::ext::debug_utils::NAME)?);
        let validation_features = layer_installed
            && has_extension(
                &entry,
                Some(VALIDATION_LAYER),
                ash::ext::validation_features::NAME,
            )?;

        let layers = if layer_installed {
            vec![VALIDATION_LAYER.as_ptr()]
        } else {
            Vec::new()
        };
        let mut extensions = Vec::new();
        if debug_utils {
            extensions.push(ash::ext::debug_utils::NAME.as_ptr());
        }
        if validation_features {
            extensions.push(ash::ext::validation_features::NAME.as_ptr());
        }
        for &name in required {
            if !has_extension(&entry, None, name)? {
                return Err(RenderError::MissingExtension {
                    name: name.to_string_lossy().into_owned(),
                });
            }
            extensions.push(name.as_ptr());
        }

        let counters = Arc::new(MessageCounters::default());
        let app_info = vk::ApplicationInfo::default()
            .application_name(c"WalkEdit")
            .application_version(vk::make_api_version(0, 0, 1, 0))
            .engine_name(c"walkedit-engine")
            .engine_version(vk::make_api_version(0, 0, 1, 0))
            .api_version(API_VERSION);
        // Synchronization validation checks the barriers of every submission (hazards between
        // the clear, the copy and the host read in the smoke test, later the frame graph).
        let enabled_features = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features_info =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);
        let mut messenger_info = validation::messenger_info(&counters);
        let mut create_info = vk::InstanceCreateInfo::default()
            .application_info(&app_info)
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions);
        if debug_utils {
            // Reports from vkCreateInstance and vkDestroyInstance themselves.
            create_info = create_info.push_next(&mut messenger_info);
        }
        if validation_features {
            create_info = create_info.push_next(&mut features_info);
        }

        // SAFETY: `create_info` and everything it points to (names, app info, the chained
        // structs) are alive for the call; the layer and extensions were listed as available
        // above. The messenger chained in points to `counters`, which `Self` keeps alive until
        // after `vkDestroyInstance`.
        let instance = match unsafe { entry.create_instance(&create_info, None) } {
            Ok(instance) => instance,
            Err(vk::Result::ERROR_INCOMPATIBLE_DRIVER) => return Err(RenderError::NoDriver),
            Err(result) => {
                return Err(RenderError::Vk {
                    call: "vkCreateInstance",
                    result,
                })
            }
        };

        let mut this = Self {
            entry,
            instance,
            validation: layer_installed,
            messenger: None,
            counters,
        };
        if debug_utils {
            // On failure `this` is dropped, which destroys the instance.
            this.messenger = Some(DebugMessenger::new(
                &this.entry,
                &this.instance,
                &this.counters,
            )?);
        }
        Ok(this)
    }

    /// Whether the validation layer is loaded.
    pub(crate) fn validation_enabled(&self) -> bool {
        self.validation
    }

    /// Whether a debug messenger counts the messages (the layer offered `VK_EXT_debug_utils`).
    pub(crate) fn messages_counted(&self) -> bool {
        self.messenger.is_some()
    }

    /// The message counts of the debug messenger.
    pub(crate) fn counters(&self) -> &MessageCounters {
        &self.counters
    }

    /// A handle on the message counts that outlives the instance.
    pub(crate) fn counts(&self) -> ValidationCounts {
        ValidationCounts(Arc::clone(&self.counters))
    }

    /// The physical devices; none at all means no driver is installed.
    pub(crate) fn physical_devices(&self) -> Result<Vec<vk::PhysicalDevice>, RenderError> {
        // SAFETY: `self.instance` is a live instance.
        let devices = match unsafe { self.instance.enumerate_physical_devices() } {
            Ok(devices) => devices,
            Err(vk::Result::ERROR_INITIALIZATION_FAILED) => return Err(RenderError::NoDriver),
            Err(result) => {
                return Err(RenderError::Vk {
                    call: "vkEnumeratePhysicalDevices",
                    result,
                })
            }
        };
        if devices.is_empty() {
            return Err(RenderError::NoDriver);
        }
        Ok(devices)
    }
}

impl Drop for VulkanInstance {
    fn drop(&mut self) {
        if let Some(mut messenger) = self.messenger.take() {
            messenger.destroy();
        }
        // SAFETY: every child object (the device, the messenger) has been destroyed: the
        // messenger just above, the device by its owner before this instance (field order of
        // `GpuContext`). The instance is destroyed once, here.
        unsafe { self.instance.destroy_instance(None) };
    }
}

/// Names and types of the Vulkan devices, in the loader's order, e.g.
/// `llvmpipe (LLVM 15.0.6, 256 bits) (CPU, Vulkan 1.3.230)`.
pub fn describe_devices() -> Result<Vec<String>, RenderError> {
    let instance = VulkanInstance::new(Validation::Off)?;
    Ok(instance
        .physical_devices()?
        .into_iter()
        .map(|physical| device::probe(&instance.instance, physical).description)
        .collect())
}
