//! [`GpuContext`]: the Vulkan instance, device, queue and command pool WalkEdit renders with.

use std::cell::Cell;
use std::marker::PhantomData;
use std::sync::{Arc, Mutex};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use gpu_allocator::AllocationSizes;

use super::device::{self, VulkanDevice};
use super::error::RenderError;
use super::instance::VulkanInstance;
use super::validation::{Validation, ValidationCounts};

/// How to set up a [`GpuContext`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GpuOptions {
    /// Use the first fitting device whose name contains this (ignoring case), not the best one.
    pub device: Option<String>,
    /// Whether to load the validation layer.
    pub validation: Validation,
}

impl Default for GpuOptions {
    /// The best device; validation as the build's default ([`Validation::build_default`]).
    fn default() -> Self {
        Self {
            device: None,
            validation: Validation::build_default(),
        }
    }
}

impl GpuOptions {
    /// Options from the environment: `WALKEDIT_DEVICE` (a device-name substring; empty means
    /// unset) and `WALKEDIT_VALIDATION=1` (validation on in release builds too).
    #[must_use]
    pub fn from_env() -> Self {
        Self {
            device: std::env::var("WALKEDIT_DEVICE")
                .ok()
                .filter(|name| !name.trim().is_empty()),
            validation: Validation::from_env(),
        }
    }
}

/// The Vulkan objects WalkEdit renders with: loader entry, instance, optional debug messenger,
/// physical device, logical device, one graphics queue and its family, and a command pool.
///
/// # Safety contract
///
/// This type is the boundary between safe WalkEdit code and raw Vulkan. It guarantees:
///
/// - **Order.** Handles are created parent first (instance, messenger, device, pool) and
///   destroyed in reverse: dropping the context waits for the device to go idle
///   (`vkDeviceWaitIdle`), then destroys the command pool, the device, the messenger and the
///   instance, and only then unloads the library and frees the messenger's counters. A
///   constructor that fails half way destroys what it already made.
/// - **Lifetimes.** Nothing created from the context outlives it: objects made by the render
///   module borrow the context (`&GpuContext`) and are destroyed before they return or when
///   their owner is dropped, which the borrow makes happen before the context goes.
/// - **External synchronisation.** The queue and the command pool need external
///   synchronisation in Vulkan. The context is `Send` (Vulkan objects have no thread affinity)
///   but not `Sync`, so at most one thread uses it at a time; sharing it needs a `Mutex`.
/// - **No leaks of handles.** No `ash` or `vk` type is visible outside `engine::render`.
///
/// The validation layer is loaded in debug builds and when `WALKEDIT_VALIDATION=1`, if it is
/// installed; [`GpuContext::validation_errors`] counts the errors it reported.
pub struct GpuContext {
    // Field order is drop order: the allocator (freeing its memory blocks) before the device,
    // the device (and its pool) before the instance it came from.
    /// Device memory for buffers and images (`gpu-allocator`); shared with the egui renderer.
    allocator: Arc<Mutex<Allocator>>,
    /// The device, its queue and command pool.
    device: VulkanDevice,
    /// The loader, the instance and the debug messenger.
    instance: VulkanInstance,
    /// Whether the instance has surface extensions and the device `VK_KHR_swapchain`.
    presentation: bool,
    /// Makes the context `!Sync` (queue and pool need external synchronisation).
    _not_sync: PhantomData<Cell<()>>,
}

impl GpuContext {
    /// A context set up from the environment ([`GpuOptions::from_env`]).
    pub fn from_env() -> Result<Self, RenderError> {
        Self::new(&GpuOptions::from_env())
    }

    /// A context with the given options.
    pub fn new(options: &GpuOptions) -> Result<Self, RenderError> {
        Self::create(options, None)
    }

    /// A context that can also present to windows of `display` (a winit event loop's or
    /// window's display handle): the instance gets the display's surface extensions
    /// (`ash_window::enumerate_required_extensions`) and the device `VK_KHR_swapchain`. Whether
    /// the chosen queue can present to a particular window is checked when its
    /// [`super::Surface`] is made.
    pub fn with_presentation(
        options: &GpuOptions,
        display: raw_window_handle::RawDisplayHandle,
    ) -> Result<Self, RenderError> {
        Self::create(options, Some(display))
    }

    /// A context with the given options, able to present to `display` when given.
    fn create(
        options: &GpuOptions,
        display: Option<raw_window_handle::RawDisplayHandle>,
    ) -> Result<Self, RenderError> {
        let surface_extensions: Vec<&std::ffi::CStr> = match display {
            None => Vec::new(),
            Some(display) => ash_window::enumerate_required_extensions(display)
                .map_err(|result| {
                    RenderError::Presentation(format!(
                        "no Vulkan surface support for this window system ({result})"
                    ))
                })?
                .iter()
                // SAFETY: `ash_window` returns pointers to `ash`'s static NUL-terminated
                // extension names.
                .map(|&name| unsafe { std::ffi::CStr::from_ptr(name) })
                .collect(),
        };
        let instance = VulkanInstance::with_extensions(options.validation, &surface_extensions)?;
        // On error `instance` is dropped, destroying the messenger and the instance.
        let device = if display.is_some() {
            VulkanDevice::with_swapchain(&instance, options.device.as_deref(), true)?
        } else {
            VulkanDevice::new(&instance, options.device.as_deref())?
        };
        // On error `device` then `instance` are dropped.
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.instance.clone(),
            device: device.device.clone(),
            physical_device: device.physical,
            debug_settings: gpu_allocator::AllocatorDebugSettings::default(),
            buffer_device_address: false,
            allocation_sizes: AllocationSizes::default(),
        })
        .map_err(|source| RenderError::Allocation {
            resource: "the allocator",
            source,
        })?;
        Ok(Self {
            allocator: Arc::new(Mutex::new(allocator)),
            device,
            instance,
            presentation: display.is_some(),
            _not_sync: PhantomData,
        })
    }

    /// The name of the device in use, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    #[must_use]
    pub fn device_name(&self) -> &str {
        &self.device.name
    }

    /// The type of the device in use: `discrete GPU`, `integrated GPU`, `virtual GPU`, `CPU`
    /// or `other`.
    #[must_use]
    pub fn device_type(&self) -> &'static str {
        device::type_name(self.device.device_type)
    }

    /// Whether the Khronos validation layer is loaded.
    #[must_use]
    pub fn validation_enabled(&self) -> bool {
        self.instance.validation_enabled()
    }

    /// Whether validation messages are counted (the layer is loaded and offered
    /// `VK_EXT_debug_utils`); when false the counts below stay zero.
    #[must_use]
    pub fn validation_messages_counted(&self) -> bool {
        self.instance.messages_counted()
    }

    /// Validation errors reported so far.
    #[must_use]
    pub fn validation_errors(&self) -> u32 {
        self.instance.counters().errors()
    }

    /// Validation warnings reported so far.
    #[must_use]
    pub fn validation_warnings(&self) -> u32 {
        self.instance.counters().warnings()
    }

    /// The message counts as a handle that outlives the context: read it after dropping the
    /// context to include what its destruction reported (leaked objects).
    #[must_use]
    pub fn validation_counts(&self) -> ValidationCounts {
        self.instance.counts()
    }

    /// Whether the context was made to present to windows ([`Self::with_presentation`]).
    #[must_use]
    pub fn presentation(&self) -> bool {
        self.presentation
    }

    /// The loader's entry points.
    pub(crate) fn entry(&self) -> &ash::Entry {
        &self.instance.entry
    }

    /// The queue family of [`Self::queue`].
    pub(crate) fn queue_family(&self) -> u32 {
        self.device.queue_family
    }

    /// The logical device.
    pub(crate) fn device(&self) -> &ash::Device {
        &self.device.device
    }

    /// The physical device in use.
    pub(crate) fn physical_device(&self) -> vk::PhysicalDevice {
        self.device.physical
    }

    /// The Vulkan instance.
    pub(crate) fn instance(&self) -> &ash::Instance {
        &self.instance.instance
    }

    /// The device-memory allocator (every buffer and image of the renderer, and egui's).
    pub(crate) fn allocator(&self) -> &Arc<Mutex<Allocator>> {
        &self.allocator
    }

    /// The graphics queue.
    pub(crate) fn queue(&self) -> vk::Queue {
        self.device.queue
    }

    /// The command pool for short-lived command buffers on the graphics queue's family.
    pub(crate) fn command_pool(&self) -> vk::CommandPool {
        self.device.command_pool
    }

    /// Allocations of the allocator not yet freed (zero once every buffer and image of the
    /// renderer is gone: a test reads it to find leaks).
    #[must_use]
    pub fn live_allocations(&self) -> usize {
        self.allocator
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .generate_report()
            .allocations
            .len()
    }

    /// Whether the device draws polygons as lines (`fillModeNonSolid`, enabled when offered).
    pub(crate) fn wireframe_supported(&self) -> bool {
        self.device.fill_mode_non_solid
    }

    /// The device's limits.
    pub(crate) fn limits(&self) -> &vk::PhysicalDeviceLimits {
        &self.device.properties.limits
    }
}

impl std::fmt::Debug for GpuContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuContext")
            .field("device", &self.device_name())
            .field("device_type", &self.device_type())
            .field("queue_family", &self.device.queue_family)
            .field("validation", &self.validation_enabled())
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Compile-time check of the threading contract: `Send`, not `Sync`.
    #[test]
    fn context_is_send() {
        fn send<T: Send>() {}
        send::<GpuContext>();
    }
}
