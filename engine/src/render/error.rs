//! The one error type of the renderer, and the mapping of every `vk::Result` onto it.
//!
//! A Vulkan call that fails is reported with the name of the call (`vkCreateInstance`), so a
//! message from a user's machine says which step went wrong. The [`VkResultExt::vk`] helper does
//! the mapping at every call site: `unsafe { device.create_fence(&info, None) }.vk("vkCreateFence")?`.

use ash::vk;

/// How to install a Vulkan driver on the machines WalkEdit is developed and tested on.
pub const INSTALL_HINT: &str =
    "install a Vulkan driver and loader, e.g. `apt-get install mesa-vulkan-drivers libvulkan1`";

/// What can go wrong while talking to Vulkan.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The Vulkan loader library (`libvulkan.so.1`) could not be loaded.
    #[error("the Vulkan loader could not be loaded ({0}); {hint}", hint = INSTALL_HINT)]
    LoaderNotFound(#[source] ash::LoadingError),

    /// The loader works but no driver offers a Vulkan device.
    #[error("no Vulkan driver found: the loader lists no device; {hint}", hint = INSTALL_HINT)]
    NoDriver,

    /// No Vulkan device fits (or none matches the `WALKEDIT_DEVICE` selector).
    #[error("no suitable Vulkan device: {reason}; available devices: {}", list_devices(.available))]
    NoSuitableDevice {
        /// Why no device was chosen.
        reason: String,
        /// Every device the loader listed, as [`super::describe_devices`] describes it.
        available: Vec<String>,
    },

    /// A Vulkan call returned an error code.
    #[error("{call} failed: {result}")]
    Vk {
        /// The Vulkan entry point that failed, e.g. `vkCreateInstance`.
        call: &'static str,
        /// The code it returned.
        result: vk::Result,
    },

    /// An image size outside what the device (or the operation) supports.
    #[error("image size {width}x{height} is outside 1..={max} per side")]
    ImageSize {
        /// The requested width in pixels.
        width: u32,
        /// The requested height in pixels.
        height: u32,
        /// The largest side the device supports (`maxImageDimension2D`).
        max: u32,
    },

    /// The world cannot be drawn as given (too large for 32-bit indices, an instance of a
    /// class the renderer does not have, ...).
    #[error("cannot draw the world: {0}")]
    Geometry(String),

    /// A Vulkan extension the window needs (surface or swapchain) is not offered.
    #[error("the Vulkan extension {name} is not available; presenting to a window needs it")]
    MissingExtension {
        /// The extension's name, e.g. `VK_KHR_xlib_surface`.
        name: String,
    },

    /// The window system cannot be used with Vulkan (unsupported platform, a window whose
    /// handle is gone, or a device queue that cannot present to it).
    #[error("cannot present to the window: {0}")]
    Presentation(String),

    /// egui's renderer (`egui-ash-renderer`) failed.
    #[error("the egui renderer failed: {0}")]
    Egui(String),

    /// `gpu-allocator` could not make or place an allocation.
    #[error("memory allocation for {resource} failed: {source}")]
    Allocation {
        /// What the memory was for.
        resource: &'static str,
        /// The allocator's error.
        #[source]
        source: gpu_allocator::AllocationError,
    },

    /// Host-visible memory came without a host mapping, so it cannot be written or read.
    #[error("host-visible memory is not mapped")]
    NotMapped,
}

/// The device list of an error message: comma separated, or "(none)".
fn list_devices(available: &[String]) -> String {
    if available.is_empty() {
        "(none)".to_owned()
    } else {
        available.join(", ")
    }
}

/// Maps a raw Vulkan result onto [`RenderError::Vk`], naming the call.
pub(crate) trait VkResultExt<T> {
    /// The value on success, else [`RenderError::Vk`] naming `call`.
    fn vk(self, call: &'static str) -> Result<T, RenderError>;
}

impl<T> VkResultExt<T> for Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T, RenderError> {
        self.map_err(|result| RenderError::Vk { call, result })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vk_errors_name_the_call() {
        let err = Err::<(), _>(vk::Result::ERROR_OUT_OF_DEVICE_MEMORY)
            .vk("vkAllocateMemory")
            .unwrap_err();
        assert!(matches!(
            err,
            RenderError::Vk {
                call: "vkAllocateMemory",
                result: vk::Result::ERROR_OUT_OF_DEVICE_MEMORY
            }
        ));
        let text = err.to_string();
        assert!(text.starts_with("vkAllocateMemory failed: "), "{text}");
    }

    #[test]
    fn no_driver_says_how_to_install_one() {
        let text = RenderError::NoDriver.to_string();
        assert!(
            text.contains("apt-get install mesa-vulkan-drivers libvulkan1"),
            "{text}"
        );
    }

    #[test]
    fn no_suitable_device_lists_the_devices() {
        let err = RenderError::NoSuitableDevice {
            reason: "no device name contains \"x\"".to_owned(),
            available: vec!["a (CPU)".to_owned(), "b (discrete GPU)".to_owned()],
        };
        assert!(err
            .to_string()
            .ends_with("available devices: a (CPU), b (discrete GPU)"));
        let none = RenderError::NoSuitableDevice {
            reason: "r".to_owned(),
            available: Vec::new(),
        };
        assert!(none.to_string().ends_with("available devices: (none)"));
    }
}
