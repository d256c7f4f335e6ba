//! [`Swapchain`]: the images a [`Surface`] shows, their views, a depth image of the same
//! extent and one render-finished semaphore per image; the choices made when creating it.
//!
//! Choices. The colour format is `B8G8R8A8_UNORM` (else `R8G8B8A8_UNORM`, else the surface's
//! first format) in the sRGB non-linear colour space: the scene shader (`shaders/mesh.frag`)
//! encodes sRGB itself, exactly as for the `R8G8B8A8_UNORM` offscreen target, so window and
//! offscreen frames get the same bytes; egui's shader encodes too on a UNORM target. Present
//! mode FIFO (always supported), MAILBOX when asked for and offered. Image count
//! `minImageCount + 1` (within `maxImageCount`). The extent is the surface's current extent,
//! or the window's size clamped to the surface's limits where the surface leaves it to the
//! swapchain; a zero extent (a minimised window) makes no swapchain at all.
//!
//! Semaphores. The semaphore that presenting waits on belongs to the image, not to the frame
//! in flight: an image is acquired again only after its previous presentation has taken the
//! semaphore, while a per-frame semaphore could still be waited on by a pending present
//! (the validation layer reports that reuse).

use ash::vk;

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::guard::Owned;
use super::pipeline::DEPTH_FORMAT;
use super::resource::Image2d;
use super::surface::Surface;

/// How a window shows finished frames.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PresentMode {
    /// Wait for the display's refresh (no tearing, no dropped frames); always available.
    #[default]
    Fifo,
    /// Replace the queued frame with the newest (low latency, no tearing), where offered;
    /// FIFO otherwise.
    Mailbox,
}

/// The surface format to use among `formats` (see the module docs).
pub(crate) fn choose_format(formats: &[vk::SurfaceFormatKHR]) -> vk::SurfaceFormatKHR {
    let preferred = vk::SurfaceFormatKHR {
        format: vk::Format::B8G8R8A8_UNORM,
        color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR,
    };
    // A lone UNDEFINED entry means any format may be used.
    if formats.is_empty() || (formats.len() == 1 && formats[0].format == vk::Format::UNDEFINED) {
        return preferred;
    }
    [vk::Format::B8G8R8A8_UNORM, vk::Format::R8G8B8A8_UNORM]
        .iter()
        .find_map(|&format| {
            formats
                .iter()
                .copied()
                .find(|f| f.format == format && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR)
        })
        .unwrap_or(formats[0])
}

/// The present mode to use for `wanted` among `available`.
#[must_use]
pub(crate) fn choose_present_mode(
    available: &[vk::PresentModeKHR],
    wanted: PresentMode,
) -> vk::PresentModeKHR {
    match wanted {
        PresentMode::Mailbox if available.contains(&vk::PresentModeKHR::MAILBOX) => {
            vk::PresentModeKHR::MAILBOX
        }
        _ => vk::PresentModeKHR::FIFO,
    }
}

/// The swapchain extent for a window of `size` pixels; `None` when it is zero (minimised).
#[must_use]
pub(crate) fn choose_extent(
    capabilities: &vk::SurfaceCapabilitiesKHR,
    size: [u32; 2],
) -> Option<vk::Extent2D> {
    let current = capabilities.current_extent;
    let extent = if current.width == u32::MAX && current.height == u32::MAX {
        let (min, max) = (capabilities.min_image_extent, capabilities.max_image_extent);
        vk::Extent2D {
            width: size[0].clamp(min.width, max.width.max(min.width)),
            height: size[1].clamp(min.height, max.height.max(min.height)),
        }
    } else {
        current
    };
    (extent.width > 0 && extent.height > 0 && size[0] > 0 && size[1] > 0).then_some(extent)
}

/// The number of swapchain images to ask for: one more than the minimum, within the maximum
/// (0 means no maximum).
#[must_use]
pub(crate) fn image_count(capabilities: &vk::SurfaceCapabilitiesKHR) -> u32 {
    let wanted = capabilities.min_image_count + 1;
    if capabilities.max_image_count == 0 {
        wanted
    } else {
        wanted.min(capabilities.max_image_count)
    }
}

/// What acquiring an image gave.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Acquired {
    /// Image `index` will be ready when the semaphore signals; `suboptimal` asks for a new
    /// swapchain after presenting it.
    Image {
        /// Its index in the swapchain.
        index: u32,
        /// Whether the swapchain no longer matches the surface exactly.
        suboptimal: bool,
    },
    /// The swapchain no longer matches the surface: nothing was acquired, make a new one.
    OutOfDate,
}

/// A swapchain with its image views, render-finished semaphores and depth image.
///
/// Drops the views and semaphores, then the swapchain (its images go with it), then the
/// depth image. Borrows the context; must be dropped before its [`Surface`], and only once no
/// submitted work uses its images or semaphores (the owner waits for the device first).
pub(crate) struct Swapchain<'c> {
    /// The `VK_KHR_swapchain` functions.
    loader: ash::khr::swapchain::Device,
    /// The swapchain.
    handle: vk::SwapchainKHR,
    /// The images' format.
    format: vk::Format,
    /// The images' extent.
    extent: vk::Extent2D,
    /// The present mode in use.
    present_mode: vk::PresentModeKHR,
    /// Whether the images can be copied from (`TRANSFER_SRC` usage).
    copyable: bool,
    /// The images (owned by the swapchain).
    images: Vec<vk::Image>,
    /// A view of each image.
    views: Vec<Owned<'c, vk::ImageView>>,
    /// For each image, the semaphore its rendering signals and its presentation waits on.
    render_finished: Vec<Owned<'c, vk::Semaphore>>,
    /// The depth attachment shared by all images (frames in flight order their use of it with
    /// barriers on the one queue).
    depth: Image2d<'c>,
}

impl<'c> Swapchain<'c> {
    /// A swapchain on `surface` for a window of `size` pixels, replacing `old` (which the
    /// caller destroys afterwards, once no work uses it); `None` when the extent is zero.
    pub(crate) fn new(
        ctx: &'c GpuContext,
        surface: &Surface<'c>,
        size: [u32; 2],
        wanted: PresentMode,
        old: Option<&Swapchain<'c>>,
    ) -> Result<Option<Self>, RenderError> {
        let capabilities = surface.capabilities()?;
        let Some(extent) = choose_extent(&capabilities, size) else {
            return Ok(None);
        };
        let format = choose_format(&surface.formats()?);
        let present_mode = choose_present_mode(&surface.present_modes()?, wanted);
        let composite = [
            vk::CompositeAlphaFlagsKHR::OPAQUE,
            vk::CompositeAlphaFlagsKHR::INHERIT,
            vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED,
            vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED,
        ]
        .into_iter()
        .find(|&flag| capabilities.supported_composite_alpha.contains(flag))
        .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE);
        // Copying out (a frame capture) where the surface allows it.
        let copyable = capabilities
            .supported_usage_flags
            .contains(vk::ImageUsageFlags::TRANSFER_SRC);
        let usage = if copyable {
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC
        } else {
            vk::ImageUsageFlags::COLOR_ATTACHMENT
        };
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface.handle())
            .min_image_count(image_count(&capabilities))
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(capabilities.current_transform)
            .composite_alpha(composite)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old.map_or(vk::SwapchainKHR::null(), |o| o.handle));
        let depth = Image2d::new(
            ctx,
            extent.width,
            extent.height,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            vk::ImageAspectFlags::DEPTH,
            "the window's depth image",
        )?;
        let loader = ash::khr::swapchain::Device::new(ctx.instance(), ctx.device());
        let device = ctx.device();
        // SAFETY: the device was made with VK_KHR_swapchain (`with_presentation`, checked by
        // `Surface::new`) and its graphics queue can present to the surface; the extent, image
        // count, format, present mode, transform and composite alpha come from the surface's
        // reported capabilities; `old` (if any) is a live swapchain of the same surface that
        // is retired by this call.
        let handle = unsafe { loader.create_swapchain(&info, None) }.vk("vkCreateSwapchainKHR")?;
        let mut this = Self {
            loader,
            handle,
            format: format.format,
            extent,
            present_mode,
            copyable,
            images: Vec::new(),
            views: Vec::new(),
            render_finished: Vec::new(),
            depth,
        };
        // From here on, an error drops `this`, which destroys what was made so far.
        // SAFETY: the swapchain is live.
        this.images =
            unsafe { this.loader.get_swapchain_images(handle) }.vk("vkGetSwapchainImagesKHR")?;
        for &image in &this.images {
            let view_info = vk::ImageViewCreateInfo::default()
                .image(image)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(this.format)
                .subresource_range(super::resource::whole(vk::ImageAspectFlags::COLOR));
            // SAFETY: the image belongs to the live swapchain and the view matches its format
            // and only subresource.
            let view =
                unsafe { device.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
            // SAFETY: created on this device just above; destroyed before the swapchain, when
            // no work uses it (type contract).
            this.views.push(unsafe { Owned::new(device, view) });
            // SAFETY: the device is live; the create info is fully initialised.
            let semaphore =
                unsafe { device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                    .vk("vkCreateSemaphore")?;
            // SAFETY: created on this device just above; destroyed when no work uses it.
            this.render_finished
                .push(unsafe { Owned::new(device, semaphore) });
        }
        Ok(Some(this))
    }

    /// The images' extent.
    pub(crate) fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// The images' format.
    #[must_use]
    pub(crate) fn format(&self) -> vk::Format {
        self.format
    }

    /// The present mode in use.
    #[must_use]
    pub(crate) fn present_mode(&self) -> vk::PresentModeKHR {
        self.present_mode
    }

    /// Whether the images can be copied from (a frame capture).
    #[must_use]
    pub(crate) fn copyable(&self) -> bool {
        self.copyable
    }

    /// Image `index`, its view and the semaphore its rendering signals.
    #[must_use]
    pub(crate) fn image(&self, index: u32) -> (vk::Image, vk::ImageView, vk::Semaphore) {
        let i = index as usize;
        (
            self.images[i],
            self.views[i].handle(),
            self.render_finished[i].handle(),
        )
    }

    /// The depth image and its view.
    #[must_use]
    pub(crate) fn depth(&self) -> (vk::Image, vk::ImageView) {
        (self.depth.image(), self.depth.view())
    }

    /// Acquires the next image; `signal` is signalled when it is ready to be rendered to.
    pub(crate) fn acquire(&self, signal: vk::Semaphore) -> Result<Acquired, RenderError> {
        // SAFETY: the swapchain is live and not retired (the owner replaces it on
        // out-of-date); `signal` is unsignalled with no pending signal (its previous wait was
        // in a submission whose fence the owner waited for); the timeout is finite.
        let result = unsafe {
            self.loader.acquire_next_image(
                self.handle,
                super::submit::FENCE_TIMEOUT_NS,
                signal,
                vk::Fence::null(),
            )
        };
        match result {
            Ok((index, suboptimal)) => Ok(Acquired::Image { index, suboptimal }),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquired::OutOfDate),
            Err(result) => Err(RenderError::Vk {
                call: "vkAcquireNextImageKHR",
                result,
            }),
        }
    }

    /// Presents image `index` on `queue` once its render-finished semaphore signals; true
    /// when the swapchain should be replaced (suboptimal or out of date).
    pub(crate) fn present(&self, queue: vk::Queue, index: u32) -> Result<bool, RenderError> {
        let waits = [self.render_finished[index as usize].handle()];
        let swapchains = [self.handle];
        let indices = [index];
        let info = vk::PresentInfoKHR::default()
            .wait_semaphores(&waits)
            .swapchains(&swapchains)
            .image_indices(&indices);
        // SAFETY: the image was acquired and rendered by a submission that signals its
        // semaphore; the queue can present to the surface (checked by `Surface::new`) and is
        // externally synchronised (`GpuContext` is not `Sync`).
        match unsafe { self.loader.queue_present(queue, &info) } {
            Ok(suboptimal) => Ok(suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(true),
            Err(result) => Err(RenderError::Vk {
                call: "vkQueuePresentKHR",
                result,
            }),
        }
    }
}

impl Drop for Swapchain<'_> {
    fn drop(&mut self) {
        // The views of the swapchain's images go before the swapchain.
        self.views.clear();
        self.render_finished.clear();
        // SAFETY: the swapchain was made by this loader's device and is destroyed once, here;
        // no submitted work uses its images any more (type contract) and their views are gone.
        unsafe { self.loader.destroy_swapchain(self.handle, None) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn format(format: vk::Format) -> vk::SurfaceFormatKHR {
        vk::SurfaceFormatKHR {
            format,
            color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR,
        }
    }

    #[test]
    fn unorm_formats_win_over_srgb_ones() {
        let lavapipe = [
            format(vk::Format::B8G8R8A8_SRGB),
            format(vk::Format::B8G8R8A8_UNORM),
        ];
        assert_eq!(choose_format(&lavapipe).format, vk::Format::B8G8R8A8_UNORM);
        let rgba = [
            format(vk::Format::R8G8B8A8_SRGB),
            format(vk::Format::R8G8B8A8_UNORM),
        ];
        assert_eq!(choose_format(&rgba).format, vk::Format::R8G8B8A8_UNORM);
        let only_srgb = [format(vk::Format::B8G8R8A8_SRGB)];
        assert_eq!(choose_format(&only_srgb).format, vk::Format::B8G8R8A8_SRGB);
        let any = [format(vk::Format::UNDEFINED)];
        assert_eq!(choose_format(&any).format, vk::Format::B8G8R8A8_UNORM);
    }

    #[test]
    fn mailbox_only_when_asked_and_offered() {
        let both = [vk::PresentModeKHR::FIFO, vk::PresentModeKHR::MAILBOX];
        let fifo = [vk::PresentModeKHR::FIFO];
        assert_eq!(
            choose_present_mode(&both, PresentMode::Fifo),
            vk::PresentModeKHR::FIFO
        );
        assert_eq!(
            choose_present_mode(&both, PresentMode::Mailbox),
            vk::PresentModeKHR::MAILBOX
        );
        assert_eq!(
            choose_present_mode(&fifo, PresentMode::Mailbox),
            vk::PresentModeKHR::FIFO
        );
    }

    fn caps(current: [u32; 2], min_count: u32, max_count: u32) -> vk::SurfaceCapabilitiesKHR {
        vk::SurfaceCapabilitiesKHR {
            min_image_count: min_count,
            max_image_count: max_count,
            current_extent: vk::Extent2D {
                width: current[0],
                height: current[1],
            },
            min_image_extent: vk::Extent2D {
                width: 1,
                height: 1,
            },
            max_image_extent: vk::Extent2D {
                width: 4096,
                height: 4096,
            },
            ..Default::default()
        }
    }

    #[test]
    fn extent_follows_the_surface_or_the_window_and_zero_means_minimised() {
        let fixed = caps([640, 480], 2, 0);
        assert_eq!(
            choose_extent(&fixed, [100, 100]),
            Some(vk::Extent2D {
                width: 640,
                height: 480
            })
        );
        let free = caps([u32::MAX, u32::MAX], 2, 0);
        assert_eq!(
            choose_extent(&free, [9000, 300]),
            Some(vk::Extent2D {
                width: 4096,
                height: 300
            })
        );
        assert_eq!(choose_extent(&free, [0, 300]), None);
        assert_eq!(choose_extent(&caps([0, 0], 2, 0), [0, 0]), None);
    }

    #[test]
    fn one_image_more_than_the_minimum_within_the_maximum() {
        assert_eq!(image_count(&caps([1, 1], 2, 0)), 3);
        assert_eq!(image_count(&caps([1, 1], 2, 8)), 3);
        assert_eq!(image_count(&caps([1, 1], 3, 3)), 3);
    }
}
