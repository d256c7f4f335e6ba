//! [`Surface`]: the Vulkan surface of a window (`VkSurfaceKHR`), and what it supports.

use std::sync::Arc;

use ash::vk;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};

/// A window the renderer can present to: its raw window and display handles, shareable
/// across threads (a winit `Window` is one).
pub trait PresentTarget: HasWindowHandle + HasDisplayHandle + Send + Sync {}

impl<T: HasWindowHandle + HasDisplayHandle + Send + Sync + ?Sized> PresentTarget for T {}

/// The Vulkan surface of one window.
///
/// # Safety contract
///
/// - **Not beyond the window.** The surface keeps an `Arc` of the window it was made from,
///   so the native window (and its display connection, which the window keeps open) lives at
///   least as long as the surface, as `vkCreate*SurfaceKHR` requires.
/// - **Not beyond the instance.** It borrows the [`GpuContext`], so it is destroyed
///   (`vkDestroySurfaceKHR`) before the instance.
/// - **Swapchains first.** Every swapchain made on the surface must be destroyed before it;
///   [`super::WindowRenderer`] owns both and drops its swapchain first.
pub struct Surface<'c> {
    /// The context the surface was made on.
    ctx: &'c GpuContext,
    /// The `VK_KHR_surface` functions.
    loader: ash::khr::surface::Instance,
    /// The surface.
    handle: vk::SurfaceKHR,
    /// Keeps the window alive while the surface exists.
    _window: Arc<dyn PresentTarget + 'static>,
}

impl std::fmt::Debug for Surface<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Surface")
            .field("handle", &self.handle)
            .finish_non_exhaustive()
    }
}

impl<'c> Surface<'c> {
    /// The surface of `window`; checks that the context's graphics queue can present to it.
    ///
    /// The context must come from [`GpuContext::with_presentation`] with the window's
    /// display.
    pub fn new(ctx: &'c GpuContext, window: Arc<dyn PresentTarget>) -> Result<Self, RenderError> {
        if !ctx.presentation() {
            return Err(RenderError::Presentation(
                "the GPU context was made without presentation support \
                 (use GpuContext::with_presentation)"
                    .to_owned(),
            ));
        }
        let display = window
            .display_handle()
            .map_err(|e| RenderError::Presentation(format!("no display handle: {e}")))?
            .as_raw();
        let window_handle = window
            .window_handle()
            .map_err(|e| RenderError::Presentation(format!("no window handle: {e}")))?
            .as_raw();
        // SAFETY: the instance is live and was created with the surface extensions of this
        // display (`with_presentation`); the handles are those of a live window and its
        // display, kept alive by the `Arc` stored in `Self` for as long as the surface.
        let handle = unsafe {
            ash_window::create_surface(ctx.entry(), ctx.instance(), display, window_handle, None)
        }
        .vk("vkCreateSurfaceKHR")?;
        let this = Self {
            ctx,
            loader: ash::khr::surface::Instance::new(ctx.entry(), ctx.instance()),
            handle,
            _window: window,
        };
        // SAFETY: the physical device and the surface belong to the context's instance, and the
        // queue family index is one of the device's.
        let supported = unsafe {
            this.loader.get_physical_device_surface_support(
                ctx.physical_device(),
                ctx.queue_family(),
                handle,
            )
        }
        .vk("vkGetPhysicalDeviceSurfaceSupportKHR")?;
        if !supported {
            // `this` is dropped, destroying the surface.
            return Err(RenderError::Presentation(format!(
                "the graphics queue (family {}) of {} cannot present to this window",
                ctx.queue_family(),
                ctx.device_name()
            )));
        }
        Ok(this)
    }

    /// The surface handle.
    #[must_use]
    pub(crate) fn handle(&self) -> vk::SurfaceKHR {
        self.handle
    }

    /// The surface's current capabilities (extent limits, image counts, transforms).
    pub(crate) fn capabilities(&self) -> Result<vk::SurfaceCapabilitiesKHR, RenderError> {
        // SAFETY: the physical device and the surface belong to the context's instance.
        unsafe {
            self.loader
                .get_physical_device_surface_capabilities(self.ctx.physical_device(), self.handle)
        }
        .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")
    }

    /// The formats swapchains on the surface may use.
    pub(crate) fn formats(&self) -> Result<Vec<vk::SurfaceFormatKHR>, RenderError> {
        // SAFETY: as in `capabilities`.
        unsafe {
            self.loader
                .get_physical_device_surface_formats(self.ctx.physical_device(), self.handle)
        }
        .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")
    }

    /// The present modes the surface supports.
    pub(crate) fn present_modes(&self) -> Result<Vec<vk::PresentModeKHR>, RenderError> {
        // SAFETY: as in `capabilities`.
        unsafe {
            self.loader
                .get_physical_device_surface_present_modes(self.ctx.physical_device(), self.handle)
        }
        .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")
    }
}

impl Drop for Surface<'_> {
    fn drop(&mut self) {
        // SAFETY: the surface was made on this instance and is destroyed once, here; its
        // swapchains are gone (type contract); the window is still alive (`_window` drops
        // after this).
        unsafe { self.loader.destroy_surface(self.handle, None) };
    }
}
