//! Small RAII guards that destroy device objects when they go out of scope, error paths included.

use ash::vk;

/// A Vulkan object created on a device that the device destroys (or frees) with one call.
pub(crate) trait DeviceChild: Copy {
    /// Destroys (or frees) the object.
    ///
    /// # Safety
    ///
    /// `self` was created on `device`, is not null, is destroyed only once, and no pending GPU
    /// work uses it any more.
    unsafe fn destroy(self, device: &ash::Device);

    /// Whether the handle is null (never a live object).
    fn is_null(self) -> bool;
}

impl DeviceChild for vk::Image {
    fn is_null(self) -> bool {
        self == Self::null()
    }

    unsafe fn destroy(self, device: &ash::Device) {
        debug_assert!(self != Self::null(), "destroying a null image");
        // SAFETY: forwarded from this function's contract.
        unsafe { device.destroy_image(self, None) }
    }
}

impl DeviceChild for vk::Buffer {
    fn is_null(self) -> bool {
        self == Self::null()
    }

    unsafe fn destroy(self, device: &ash::Device) {
        debug_assert!(self != Self::null(), "destroying a null buffer");
        // SAFETY: forwarded from this function's contract.
        unsafe { device.destroy_buffer(self, None) }
    }
}

impl DeviceChild for vk::DeviceMemory {
    fn is_null(self) -> bool {
        self == Self::null()
    }

    unsafe fn destroy(self, device: &ash::Device) {
        debug_assert!(self != Self::null(), "freeing null memory");
        // SAFETY: forwarded from this function's contract; freeing implicitly unmaps.
        unsafe { device.free_memory(self, None) }
    }
}

impl DeviceChild for vk::Fence {
    fn is_null(self) -> bool {
        self == Self::null()
    }

    unsafe fn destroy(self, device: &ash::Device) {
        debug_assert!(self != Self::null(), "destroying a null fence");
        // SAFETY: forwarded from this function's contract (a fence of a completed submission
        // is no longer in use).
        unsafe { device.destroy_fence(self, None) }
    }
}

/// Implements [`DeviceChild`] for a handle type destroyed by one `vkDestroy*` call.
macro_rules! device_child {
    ($ty:ty, $destroy:ident, $what:literal) => {
        impl DeviceChild for $ty {
            fn is_null(self) -> bool {
                self == Self::null()
            }

            unsafe fn destroy(self, device: &ash::Device) {
                debug_assert!(self != Self::null(), concat!("destroying a null ", $what));
                // SAFETY: forwarded from this function's contract.
                unsafe { device.$destroy(self, None) }
            }
        }
    };
}

device_child!(vk::ImageView, destroy_image_view, "image view");
device_child!(vk::ShaderModule, destroy_shader_module, "shader module");
device_child!(
    vk::PipelineLayout,
    destroy_pipeline_layout,
    "pipeline layout"
);
device_child!(vk::Pipeline, destroy_pipeline, "pipeline");
device_child!(vk::Semaphore, destroy_semaphore, "semaphore");
device_child!(vk::CommandPool, destroy_command_pool, "command pool");

/// A command buffer together with the pool it was allocated from.
impl DeviceChild for (vk::CommandPool, vk::CommandBuffer) {
    fn is_null(self) -> bool {
        self.1 == vk::CommandBuffer::null()
    }

    unsafe fn destroy(self, device: &ash::Device) {
        debug_assert!(
            self.1 != vk::CommandBuffer::null(),
            "freeing a null command buffer"
        );
        // SAFETY: forwarded from this function's contract: the buffer came from this pool on
        // this device and is not pending. The pool is externally synchronised because
        // `GpuContext` is not `Sync`.
        unsafe { device.free_command_buffers(self.0, &[self.1]) }
    }
}

/// Owns one [`DeviceChild`] and destroys it on drop.
pub(crate) struct Owned<'d, T: DeviceChild> {
    /// The device the object belongs to (borrowed, so the guard cannot outlive it).
    device: &'d ash::Device,
    /// The object.
    handle: T,
}

impl<'d, T: DeviceChild> Owned<'d, T> {
    /// Takes ownership of `handle`.
    ///
    /// # Safety
    ///
    /// `handle` was created on `device` and is not null, nothing else destroys it, and the
    /// caller ensures that no pending GPU work uses it when the guard is dropped (wait for the
    /// submission's fence, or for the device to go idle, before an error return).
    pub(crate) unsafe fn new(device: &'d ash::Device, handle: T) -> Self {
        debug_assert!(!handle.is_null(), "guarding a null handle");
        Self { device, handle }
    }

    /// The object (still owned by the guard).
    #[must_use]
    pub(crate) fn handle(&self) -> T {
        self.handle
    }
}

impl<T: DeviceChild> Drop for Owned<'_, T> {
    fn drop(&mut self) {
        // SAFETY: `new`'s contract: the handle belongs to `self.device`, is owned only by this
        // guard (so destroyed once, here), and no pending work uses it by now.
        unsafe { self.handle.destroy(self.device) }
    }
}
