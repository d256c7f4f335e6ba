//! [`WindowRenderer`]: frames presented to a window through a swapchain, with egui on top.
//!
//! Design. One call, [`WindowRenderer::draw_frame`], does a whole frame, so no caller can
//! acquire an image and forget to present it:
//!
//! 1. If the window's size changed since the swapchain was made, or the last acquire or
//!    present reported the swapchain suboptimal or out of date, a new swapchain is made
//!    (passing the old one as `oldSwapchain`, which is destroyed after waiting for the device:
//!    resizes are rare, and waiting retires every frame that used it). A zero size
//!    (minimised window) skips the frame ([`FrameStatus::Minimised`]), keeping egui's texture
//!    deltas for the next drawn frame.
//! 2. Frame slot `n % 2` (two frames in flight, DESIGN §8): wait for its fence, free the egui
//!    textures its last frame was the last to use, reset its command pool.
//! 3. Acquire an image (signalling the slot's image-available semaphore). Out of date: make a
//!    new swapchain and skip the frame ([`FrameStatus::Recreated`]).
//! 4. Upload egui's new textures (after waiting for both slots' fences when there are any, so
//!    no frame in flight samples a texture being replaced).
//! 5. Record: the colour and depth attachments move to attachment layouts and are cleared
//!    (colour [`super::CLEAR_COLOR`], depth 0, the reversed-depth far plane); the scene hook
//!    (crate-internal, for the scene renderer) records its own rendering into them; egui is
//!    drawn over the colour; the image moves to `PRESENT_SRC_KHR`. Barriers separate the
//!    three rendering instances, so synchronization validation stays quiet.
//! 6. Submit (waiting for image-available at colour output, signalling the image's
//!    render-finished semaphore and the slot's fence), then present.
//!
//! Errors. Vulkan and egui errors other than out-of-date and suboptimal are returned. After
//! one between acquiring and submitting, the acquire's semaphore signal is consumed by an
//! empty submission and the swapchain is replaced on the next frame, so the renderer stays
//! usable.

use std::sync::Arc;

use ash::vk;
use egui::TextureId;

use super::context::GpuContext;
use super::egui_pass::{EguiFrame, EguiPass};
use super::error::{RenderError, VkResultExt};
use super::guard::Owned;
use super::offscreen::CLEAR_COLOR;
use super::pipeline::DEPTH_FORMAT;
use super::resource::whole;
use super::submit::FENCE_TIMEOUT_NS;
use super::surface::{PresentTarget, Surface};
use super::swapchain::{choose_format, Acquired, PresentMode, Swapchain};

/// Frames recorded and submitted before the CPU waits for the oldest (DESIGN §8).
pub const FRAMES_IN_FLIGHT: usize = 2;

/// What [`WindowRenderer::draw_frame`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameStatus {
    /// The frame was drawn and presented.
    Presented,
    /// The window has no area (minimised): nothing was drawn.
    Minimised,
    /// The swapchain was out of date and has been made anew: nothing was drawn; draw again.
    Recreated,
}

/// Where the scene hook records: the frame's command buffer and attachments.
///
/// The attachments are in `COLOR_ATTACHMENT_OPTIMAL` and `DEPTH_ATTACHMENT_OPTIMAL`, cleared,
/// with their clear writes made visible to attachment reads and writes; the hook begins and
/// ends its own rendering instance(s) and leaves both images in those layouts.
#[allow(
    dead_code,
    reason = "read by the scene renderer's hook once it is connected"
)]
pub(crate) struct SceneTarget {
    /// The frame's command buffer, recording, outside any rendering instance.
    pub(crate) cmd: vk::CommandBuffer,
    /// The colour attachment's view.
    pub(crate) color_view: vk::ImageView,
    /// The colour attachment's format (`B8G8R8A8_UNORM` on lavapipe).
    pub(crate) color_format: vk::Format,
    /// The depth attachment's view.
    pub(crate) depth_view: vk::ImageView,
    /// The depth attachment's format.
    pub(crate) depth_format: vk::Format,
    /// The attachments' extent.
    pub(crate) extent: vk::Extent2D,
}

/// Records the scene into a frame's attachments (see [`SceneTarget`]).
pub(crate) type SceneHook<'a> =
    dyn FnMut(&ash::Device, &SceneTarget) -> Result<(), RenderError> + 'a;

/// The objects of one frame in flight.
struct FrameSlot<'c> {
    /// The pool of the frame's command buffer, reset when the frame is reused.
    pool: Owned<'c, vk::CommandPool>,
    /// The frame's command buffer (freed with the pool).
    cmd: vk::CommandBuffer,
    /// Signalled by acquire when the image may be rendered to.
    image_available: Owned<'c, vk::Semaphore>,
    /// Signalled when the frame's commands complete (created signalled).
    fence: Owned<'c, vk::Fence>,
    /// egui textures to free once this slot's last frame has completed.
    free_after: Vec<TextureId>,
}

impl<'c> FrameSlot<'c> {
    /// A slot with a signalled fence (so the first wait returns at once).
    fn new(ctx: &'c GpuContext) -> Result<Self, RenderError> {
        let device = ctx.device();
        let pool_info = vk::CommandPoolCreateInfo::default()
            .flags(vk::CommandPoolCreateFlags::TRANSIENT)
            .queue_family_index(ctx.queue_family());
        // SAFETY: the device is live and the family is its graphics family.
        let pool =
            unsafe { device.create_command_pool(&pool_info, None) }.vk("vkCreateCommandPool")?;
        // SAFETY: created on this device; destroyed when the slot drops, after the owner
        // waited for the device.
        let pool = unsafe { Owned::new(device, pool) };
        let alloc_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool.handle())
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool belongs to this device and is used by this slot only.
        let cmd = unsafe { device.allocate_command_buffers(&alloc_info) }
            .vk("vkAllocateCommandBuffers")?[0];
        // SAFETY: the device is live; the create info is fully initialised.
        let semaphore =
            unsafe { device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                .vk("vkCreateSemaphore")?;
        // SAFETY: created on this device; destroyed after the owner waited for the device.
        let image_available = unsafe { Owned::new(device, semaphore) };
        let fence_info = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
        // SAFETY: as above.
        let fence = unsafe { device.create_fence(&fence_info, None) }.vk("vkCreateFence")?;
        // SAFETY: as above.
        let fence = unsafe { Owned::new(device, fence) };
        Ok(Self {
            pool,
            cmd,
            image_available,
            fence,
            free_after: Vec::new(),
        })
    }
}

/// Waits for `fences` to signal.
fn wait_for(device: &ash::Device, fences: &[vk::Fence]) -> Result<(), RenderError> {
    // SAFETY: the fences belong to this device; each was created signalled or submitted.
    unsafe { device.wait_for_fences(fences, true, FENCE_TIMEOUT_NS) }.vk("vkWaitForFences")
}

/// Submits a batch that only waits for `slot`'s image-available semaphore (signalling its
/// fence), after a frame failed between acquiring and submitting.
fn release_acquired(ctx: &GpuContext, slot: &FrameSlot<'_>) -> Result<(), RenderError> {
    let device = ctx.device();
    let fence = slot.fence.handle();
    // SAFETY: the fence belongs to this device and no pending submission uses it (waited for
    // before the acquire).
    unsafe { device.reset_fences(&[fence]) }.vk("vkResetFences")?;
    let waits = [vk::SemaphoreSubmitInfo::default()
        .semaphore(slot.image_available.handle())
        .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
    let submits = [vk::SubmitInfo2::default().wait_semaphore_infos(&waits)];
    // SAFETY: the semaphore has a pending signal from this frame's acquire and no other
    // wait; the fence is unsignalled; the queue is externally synchronised.
    unsafe { device.queue_submit2(ctx.queue(), &submits, fence) }.vk("vkQueueSubmit2")
}

/// Presents frames to one window: its surface, swapchain, frames in flight and egui.
///
/// Borrows the context, so it is dropped before it; dropping waits for the device to go idle,
/// then destroys the frames' objects, egui's, the swapchain and last the surface (whose
/// window it keeps alive).
pub struct WindowRenderer<'c> {
    /// The context.
    ctx: &'c GpuContext,
    /// The frames in flight.
    frames: Vec<FrameSlot<'c>>,
    /// The slot the next frame uses.
    current: usize,
    /// egui's renderer.
    egui: EguiPass<'c>,
    /// The swapchain; none while the window is minimised.
    swapchain: Option<Swapchain<'c>>,
    /// The window size the swapchain was made for.
    made_for: [u32; 2],
    /// Whether the swapchain must be replaced (suboptimal or out of date).
    stale: bool,
    /// The present mode asked for.
    present_mode: PresentMode,
    /// Swapchains made after the first.
    recreations: u32,
    /// Frames presented.
    presented: u64,
    /// The window's surface (dropped after the swapchain).
    surface: Surface<'c>,
}

impl std::fmt::Debug for WindowRenderer<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WindowRenderer")
            .field("extent", &self.extent())
            .field("recreations", &self.recreations)
            .field("presented", &self.presented)
            .finish_non_exhaustive()
    }
}

impl<'c> WindowRenderer<'c> {
    /// A renderer for `window`, whose inner size is `size` pixels (zero when minimised).
    ///
    /// The context must come from [`GpuContext::with_presentation`] with the window's display.
    /// egui's textures live in the renderer: the `egui::Context` whose frames it draws must
    /// send its textures to it from its first frame on (use a fresh context per renderer).
    pub fn new(
        ctx: &'c GpuContext,
        window: Arc<dyn PresentTarget>,
        size: [u32; 2],
        present_mode: PresentMode,
    ) -> Result<Self, RenderError> {
        let surface = Surface::new(ctx, window)?;
        let swapchain = Swapchain::new(ctx, &surface, size, present_mode, None)?;
        let color_format = match &swapchain {
            Some(swapchain) => swapchain.format(),
            None => choose_format(&surface.formats()?).format,
        };
        let egui = EguiPass::new(ctx, color_format, None)?;
        let frames = (0..FRAMES_IN_FLIGHT)
            .map(|_| FrameSlot::new(ctx))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            ctx,
            frames,
            current: 0,
            egui,
            swapchain,
            made_for: size,
            stale: false,
            present_mode,
            recreations: 0,
            presented: 0,
            surface,
        })
    }

    /// The swapchain's extent in pixels; `None` while minimised.
    #[must_use]
    pub fn extent(&self) -> Option<[u32; 2]> {
        self.swapchain
            .as_ref()
            .map(|s| [s.extent().width, s.extent().height])
    }

    /// Whether the swapchain's images are sRGB-encoding (`*_SRGB`) rather than `*_UNORM`
    /// (the shaders then encode sRGB themselves); false on lavapipe.
    #[must_use]
    pub fn srgb_format(&self) -> Option<bool> {
        self.swapchain
            .as_ref()
            .map(|s| super::egui_pass::is_srgb(s.format()))
    }

    /// The present mode in use (MAILBOX only where asked for and offered).
    #[must_use]
    pub fn present_mode(&self) -> Option<PresentMode> {
        self.swapchain.as_ref().map(|s| {
            if s.present_mode() == vk::PresentModeKHR::MAILBOX {
                PresentMode::Mailbox
            } else {
                PresentMode::Fifo
            }
        })
    }

    /// How many times the swapchain was made anew (resizes, out-of-date, restore).
    #[must_use]
    pub fn recreations(&self) -> u32 {
        self.recreations
    }

    /// Frames presented so far.
    #[must_use]
    pub fn frames_presented(&self) -> u64 {
        self.presented
    }

    /// Draws and presents one frame for a window of `size` pixels: the clear colour and
    /// `ui` (egui) over it. See the module docs for the steps.
    pub fn draw_frame(
        &mut self,
        size: [u32; 2],
        ui: Option<EguiFrame<'_>>,
    ) -> Result<FrameStatus, RenderError> {
        self.draw_frame_with(size, None, ui)
    }

    /// [`Self::draw_frame`] with the scene recorded by `scene` between the clear and egui.
    pub(crate) fn draw_frame_with(
        &mut self,
        size: [u32; 2],
        scene: Option<&mut SceneHook<'_>>,
        ui: Option<EguiFrame<'_>>,
    ) -> Result<FrameStatus, RenderError> {
        let ui = ui.map(|EguiFrame { context, output }| {
            self.egui.queue_textures(output.textures_delta);
            (context, output.shapes, output.pixels_per_point)
        });
        if size[0] == 0 || size[1] == 0 {
            return Ok(FrameStatus::Minimised);
        }
        if self.stale || self.swapchain.is_none() || self.made_for != size {
            self.recreate(size)?;
        }
        let Some(swapchain) = self.swapchain.as_ref() else {
            return Ok(FrameStatus::Minimised);
        };
        let ctx = self.ctx;
        let device = ctx.device();
        let slot = &mut self.frames[self.current];
        wait_for(device, &[slot.fence.handle()])?;
        let done = std::mem::take(&mut slot.free_after);
        self.egui.free_textures(&done)?;
        let slot = &self.frames[self.current];
        let (index, suboptimal) = match swapchain.acquire(slot.image_available.handle())? {
            Acquired::Image { index, suboptimal } => (index, suboptimal),
            Acquired::OutOfDate => {
                self.recreate(size)?;
                return Ok(FrameStatus::Recreated);
            }
        };
        let (image, view, render_finished) = swapchain.image(index);
        let (depth_image, depth_view) = swapchain.depth();
        let target = SceneTarget {
            cmd: slot.cmd,
            color_view: view,
            color_format: swapchain.format(),
            depth_view,
            depth_format: DEPTH_FORMAT,
            extent: swapchain.extent(),
        };
        let frames = &self.frames;
        let egui = &mut self.egui;
        let recorded = (|| {
            if egui.has_uploads() {
                let fences: Vec<vk::Fence> = frames.iter().map(|f| f.fence.handle()).collect();
                wait_for(device, &fences)?;
            }
            let frees = egui.upload_textures()?;
            // SAFETY: the slot's fence has signalled, so no command buffer of its pool is
            // pending; the pool is used by this slot only.
            unsafe {
                device.reset_command_pool(slot.pool.handle(), vk::CommandPoolResetFlags::empty())
            }
            .vk("vkResetCommandPool")?;
            record_frame(device, &target, image, depth_image, scene, |cmd| match ui {
                Some((context, shapes, pixels_per_point)) => {
                    egui.draw(cmd, target.extent, context, shapes, pixels_per_point)
                }
                None => Ok(()),
            })?;
            Ok(frees)
        })();
        let frees = match recorded {
            Ok(frees) => frees,
            Err(err) => {
                // The acquired image cannot be drawn: consume the acquire's semaphore signal
                // so the slot can be used again, and replace the swapchain (the image is
                // never presented).
                self.stale = true;
                release_acquired(ctx, slot)?;
                return Err(err);
            }
        };
        let fence = slot.fence.handle();
        // SAFETY: the fence belongs to this device and is not in use by a pending submission
        // (waited above).
        unsafe { device.reset_fences(&[fence]) }.vk("vkResetFences")?;
        let waits = [vk::SemaphoreSubmitInfo::default()
            .semaphore(slot.image_available.handle())
            .stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)];
        let signals = [vk::SemaphoreSubmitInfo::default()
            .semaphore(render_finished)
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let commands = [vk::CommandBufferSubmitInfo::default().command_buffer(slot.cmd)];
        let submits = [vk::SubmitInfo2::default()
            .wait_semaphore_infos(&waits)
            .command_buffer_infos(&commands)
            .signal_semaphore_infos(&signals)];
        // SAFETY: the command buffer is fully recorded and not pending; the image-available
        // semaphore has a pending signal from this frame's acquire; the image's
        // render-finished semaphore is unsignalled (its last present has waited on it, since
        // the image was acquired again); the fence is unsignalled; the queue is externally
        // synchronised (`GpuContext` is not `Sync`); everything the commands use lives in
        // `self` until the fence signals or the device is idle.
        unsafe { device.queue_submit2(ctx.queue(), &submits, fence) }.vk("vkQueueSubmit2")?;
        self.frames[self.current].free_after = frees;
        self.current = (self.current + 1) % FRAMES_IN_FLIGHT;
        let replace = swapchain.present(ctx.queue(), index)?;
        self.stale = suboptimal || replace;
        self.presented += 1;
        Ok(FrameStatus::Presented)
    }

    /// Makes a new swapchain for `size` (none if its extent is zero), after waiting for the
    /// device so the old one and every frame that used it are retired.
    fn recreate(&mut self, size: [u32; 2]) -> Result<(), RenderError> {
        let device = self.ctx.device();
        // SAFETY: the device is live; waiting has no other precondition.
        unsafe { device.device_wait_idle() }.vk("vkDeviceWaitIdle")?;
        for slot in &mut self.frames {
            let done = std::mem::take(&mut slot.free_after);
            self.egui.free_textures(&done)?;
        }
        let had_one = self.swapchain.is_some();
        let new = Swapchain::new(
            self.ctx,
            &self.surface,
            size,
            self.present_mode,
            self.swapchain.as_ref(),
        )?;
        // The device is idle: the old swapchain's images and semaphores are unused.
        self.swapchain = None;
        if let Some(new) = &new {
            self.egui.set_color_format(new.format())?;
            if had_one || self.presented > 0 {
                self.recreations += 1;
            }
        }
        self.swapchain = new;
        self.made_for = size;
        self.stale = false;
        Ok(())
    }
}

impl Drop for WindowRenderer<'_> {
    fn drop(&mut self) {
        // SAFETY: the device is live. Waiting completes every submitted frame, so nothing uses
        // the objects destroyed next; a failure (device lost) still allows destruction.
        if let Err(result) = unsafe { self.ctx.device().device_wait_idle() } {
            eprintln!("walkedit: vkDeviceWaitIdle failed while closing a window: {result}");
        }
        for slot in &mut self.frames {
            let done = std::mem::take(&mut slot.free_after);
            if let Err(err) = self.egui.free_textures(&done) {
                eprintln!("walkedit: freeing egui textures failed: {err}");
            }
        }
        // Fields drop next: frames, egui, the swapchain, then the surface.
    }
}

/// Records a window frame into `target.cmd` (see the module docs, step 5).
fn record_frame(
    device: &ash::Device,
    target: &SceneTarget,
    image: vk::Image,
    depth_image: vk::Image,
    scene: Option<&mut SceneHook<'_>>,
    draw_ui: impl FnOnce(vk::CommandBuffer) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    type S = vk::PipelineStageFlags2;
    type A = vk::AccessFlags2;
    type L = vk::ImageLayout;
    let cmd = target.cmd;
    let color_range = whole(vk::ImageAspectFlags::COLOR);
    let depth_range = whole(vk::ImageAspectFlags::DEPTH);
    let depth_stages = S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS;
    let depth_access = A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE;
    let color_access = A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE;
    let barrier = |image, range, src_stage, src_access, dst_stage, dst_access, old, new| {
        vk::ImageMemoryBarrier2::default()
            .src_stage_mask(src_stage)
            .src_access_mask(src_access)
            .dst_stage_mask(dst_stage)
            .dst_access_mask(dst_access)
            .old_layout(old)
            .new_layout(new)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(image)
            .subresource_range(range)
    };
    // The colour image comes from acquire (its semaphore is waited on at colour output, the
    // first scope here); the depth image was last written by the previous frame on this queue.
    let to_attachments = [
        barrier(
            image,
            color_range,
            S::COLOR_ATTACHMENT_OUTPUT,
            A::NONE,
            S::COLOR_ATTACHMENT_OUTPUT,
            color_access,
            L::UNDEFINED,
            L::COLOR_ATTACHMENT_OPTIMAL,
        ),
        barrier(
            depth_image,
            depth_range,
            depth_stages,
            A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            depth_stages,
            depth_access,
            L::UNDEFINED,
            L::DEPTH_ATTACHMENT_OPTIMAL,
        ),
    ];
    // Between rendering instances: earlier attachment writes before later reads and writes.
    let between = [
        barrier(
            image,
            color_range,
            S::COLOR_ATTACHMENT_OUTPUT,
            A::COLOR_ATTACHMENT_WRITE,
            S::COLOR_ATTACHMENT_OUTPUT,
            color_access,
            L::COLOR_ATTACHMENT_OPTIMAL,
            L::COLOR_ATTACHMENT_OPTIMAL,
        ),
        barrier(
            depth_image,
            depth_range,
            depth_stages,
            A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            depth_stages,
            depth_access,
            L::DEPTH_ATTACHMENT_OPTIMAL,
            L::DEPTH_ATTACHMENT_OPTIMAL,
        ),
    ];
    let to_present = [barrier(
        image,
        color_range,
        S::COLOR_ATTACHMENT_OUTPUT,
        A::COLOR_ATTACHMENT_WRITE,
        S::NONE,
        A::NONE,
        L::COLOR_ATTACHMENT_OPTIMAL,
        L::PRESENT_SRC_KHR,
    )];
    let area = vk::Rect2D {
        offset: vk::Offset2D::default(),
        extent: target.extent,
    };
    let clear_color = [vk::RenderingAttachmentInfo::default()
        .image_view(target.color_view)
        .image_layout(L::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::STORE)
        .clear_value(vk::ClearValue {
            color: vk::ClearColorValue {
                float32: CLEAR_COLOR.map(|c| f32::from(c) / 255.0),
            },
        })];
    let clear_depth = vk::RenderingAttachmentInfo::default()
        .image_view(target.depth_view)
        .image_layout(L::DEPTH_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::STORE)
        .clear_value(vk::ClearValue {
            // Reversed depth: 0 is infinitely far.
            depth_stencil: vk::ClearDepthStencilValue {
                depth: 0.0,
                stencil: 0,
            },
        });
    let clearing = vk::RenderingInfo::default()
        .render_area(area)
        .layer_count(1)
        .color_attachments(&clear_color)
        .depth_attachment(&clear_depth);
    let load_color = [vk::RenderingAttachmentInfo::default()
        .image_view(target.color_view)
        .image_layout(L::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::LOAD)
        .store_op(vk::AttachmentStoreOp::STORE)];
    let ui_pass = vk::RenderingInfo::default()
        .render_area(area)
        .layer_count(1)
        .color_attachments(&load_color);
    let begin =
        vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    // SAFETY: `cmd` is in the initial state (its pool was reset) and its pool is used by one
    // frame slot only; the swapchain image and depth image are live, made with attachment
    // usage, their views cover them, and the layouts follow the barriers.
    unsafe {
        device
            .begin_command_buffer(cmd, &begin)
            .vk("vkBeginCommandBuffer")?;
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_attachments),
        );
        device.cmd_begin_rendering(cmd, &clearing);
        device.cmd_end_rendering(cmd);
    }
    if let Some(scene) = scene {
        // SAFETY: as above; outside any rendering instance.
        unsafe {
            device.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default().image_memory_barriers(&between),
            );
        }
        scene(device, target)?;
    }
    // SAFETY: as above; the hook left the images in attachment layouts, outside a rendering
    // instance (its contract).
    unsafe {
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&between[..1]),
        );
        device.cmd_begin_rendering(cmd, &ui_pass);
    }
    // egui sets its own pipeline (made for this colour format, no depth), viewport, scissors.
    let drawn = draw_ui(cmd);
    // SAFETY: ends the rendering instance begun above, also after a failed draw.
    unsafe { device.cmd_end_rendering(cmd) };
    drawn?;
    // SAFETY: as above.
    unsafe {
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_present),
        );
        device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
    }
    Ok(())
}
