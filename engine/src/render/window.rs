//! [`WindowRenderer`]: the scene, overlay lines and egui presented to a window through a
//! swapchain.
//!
//! Design. One call, [`WindowRenderer::draw_scene`], does a whole frame, so no caller can
//! acquire an image and forget to present it. The frame is the scene renderer's: the window
//! hands [`OffscreenRenderer`] the acquired image as the target of its scene pass
//! (`OffscreenRenderer::submit_to_target`), so the scene renderer's frames in flight (command
//! buffer, fence, instance buffer, overlay line buffer and deletion queue per slot) are the
//! only ones, and deleting an object between frames is safe (DESIGN §8, thesis §3.5). What
//! the window keeps per frame slot is only what the swapchain adds: an image-available
//! semaphore, the frame that last waited on it (named by its ring and number) and the egui
//! textures to free once that frame has completed.
//!
//! 1. If the window's size changed since the swapchain was made, or the last acquire or
//!    present reported the swapchain suboptimal or out of date, a new swapchain is made
//!    (passing the old one as `oldSwapchain`, which is destroyed after waiting for the device:
//!    resizes are rare, and waiting retires every frame that used it). A zero size
//!    (minimised window) skips the frame ([`FrameStatus::Minimised`]), keeping egui's texture
//!    deltas for the next drawn frame.
//! 2. Window slot `n % 2`: wait for the frame that last used its semaphore (normally frame
//!    `N − 2` of the scene renderer, which the scene renderer waits for anyway), free the egui
//!    textures that frame was the last to use.
//! 3. Acquire an image (signalling the slot's image-available semaphore). Out of date: make a
//!    new swapchain and skip the frame ([`FrameStatus::Recreated`]).
//! 4. Upload egui's new textures (after waiting for both slots' frames when there are any, so
//!    no frame in flight samples a texture being replaced).
//! 5. The scene renderer records and submits: barriers of the swapchain image and the depth
//!    image into attachment layouts, the scene pass (clear, meshes, the frame's overlay lines,
//!    then egui inside the same pass), the barrier to `PRESENT_SRC_KHR` (after a copy into a
//!    host buffer when a capture was asked for, [`WindowRenderer::capture_next_frame`]); the
//!    submission waits for image-available at colour output and signals the image's
//!    render-finished semaphore.
//! 6. Present.
//!
//! [`WindowRenderer::draw_frame`] (egui over the clear colour, no world) records the same
//! frame without meshes into the window's own small ring of frames in flight; a slot's
//! frame may thus come from either ring, and a frame of a ring not at hand (another scene
//! renderer) is waited for with the whole device.
//!
//! Errors. Vulkan errors other than out-of-date and suboptimal are returned. After one
//! between acquiring and submitting, the acquire's semaphore signal is consumed by an empty
//! submission (waited for) and the swapchain is replaced on the next frame, so the renderer
//! stays usable. An egui error (a texture the renderer never received) leaves the rest of
//! the UI undrawn: the frame is still submitted and presented, then the error is returned.

use std::sync::Arc;

use ash::vk;
use egui::TextureId;
use gpu_allocator::MemoryLocation;

use super::context::GpuContext;
use super::egui_pass::{EguiFrame, EguiPass};
use super::error::{RenderError, VkResultExt};
use super::frames::FramesInFlight;
use super::guard::Owned;
use super::image::Image;
use super::offscreen::OffscreenRenderer;
use super::pipeline::DEPTH_FORMAT;
use super::resource::{copy_to_host_barrier, image_barrier, whole, whole_color_copy, HostBuffer};
use super::scene::{begin_cleared_pass, to_attachment_barriers, AttachmentTarget, FrameTarget};
use super::surface::{PresentTarget, Surface};
use super::swapchain::{choose_format, Acquired, PresentMode, Swapchain};
use crate::database::{ObjectTable, WorldDb};
use crate::view::Camera;
use crate::view::FrameInput;

/// Frames recorded and submitted before the CPU waits for the oldest (DESIGN §8).
pub const FRAMES_IN_FLIGHT: usize = 2;

const _: () = assert!(FRAMES_IN_FLIGHT == super::frames::FRAMES_IN_FLIGHT);

/// What [`WindowRenderer::draw_scene`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameStatus {
    /// The frame was drawn and presented.
    Presented,
    /// The window has no area (minimised): nothing was drawn.
    Minimised,
    /// The swapchain was out of date and has been made anew: nothing was drawn; draw again.
    Recreated,
}

/// A submitted frame: the id of the ring of frames in flight that submitted it and its
/// number there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct FrameId {
    /// [`FramesInFlight::id`] of its ring.
    ring: u64,
    /// Its frame number in that ring.
    number: u64,
}

/// What the window keeps per frame slot: the swapchain's share of a frame in flight.
struct WindowSlot<'c> {
    /// Signalled by acquire when the image may be rendered to.
    image_available: Owned<'c, vk::Semaphore>,
    /// The frame that last waited on the semaphore, until it is known to be complete.
    used_by: Option<FrameId>,
    /// egui textures to free once that frame has completed.
    free_after: Vec<TextureId>,
}

impl<'c> WindowSlot<'c> {
    /// A slot with a new, unsignalled semaphore.
    fn new(ctx: &'c GpuContext) -> Result<Self, RenderError> {
        let device = ctx.device();
        // SAFETY: the device is live; the create info is fully initialised.
        let semaphore =
            unsafe { device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                .vk("vkCreateSemaphore")?;
        // SAFETY: created on this device; destroyed when the slot drops, after the owner
        // waited for the device.
        let image_available = unsafe { Owned::new(device, semaphore) };
        Ok(Self {
            image_available,
            used_by: None,
            free_after: Vec::new(),
        })
    }
}

/// Waits until the frame that last used `slot` has completed — in `own` or `scene` when it
/// is theirs, else by waiting for the device — then frees the egui textures it was the last
/// to use.
fn settle(
    ctx: &GpuContext,
    slot: &mut WindowSlot<'_>,
    egui: &mut EguiPass<'_>,
    own: &mut FramesInFlight<'_>,
    scene: Option<&mut FramesInFlight<'_>>,
) -> Result<(), RenderError> {
    if let Some(frame) = slot.used_by {
        if frame.ring == own.id() {
            own.wait_for(frame.number)?;
        } else if let Some(scene) = scene.filter(|s| s.id() == frame.ring) {
            scene.wait_for(frame.number)?;
        } else {
            // SAFETY: the device is live; waiting has no other precondition.
            unsafe { ctx.device().device_wait_idle() }.vk("vkDeviceWaitIdle")?;
        }
        slot.used_by = None;
    }
    let done = std::mem::take(&mut slot.free_after);
    egui.free_textures(&done)
}

/// Submits a batch that only waits for `semaphore` and waits for the queue, after a frame
/// failed between acquiring and submitting: the semaphore is then unsignalled and unused.
fn release_acquired(ctx: &GpuContext, semaphore: vk::Semaphore) -> Result<(), RenderError> {
    let device = ctx.device();
    let waits = [vk::SemaphoreSubmitInfo::default()
        .semaphore(semaphore)
        .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
    let submits = [vk::SubmitInfo2::default().wait_semaphore_infos(&waits)];
    // SAFETY: the semaphore has a pending signal from this frame's acquire and no other
    // wait; the queue is externally synchronised (`GpuContext` is not `Sync`).
    unsafe { device.queue_submit2(ctx.queue(), &submits, vk::Fence::null()) }
        .vk("vkQueueSubmit2")?;
    // SAFETY: as above.
    unsafe { device.queue_wait_idle(ctx.queue()) }.vk("vkQueueWaitIdle")
}

/// The scene a frame draws: the renderer (on the window's context) and its inputs.
struct SceneCall<'r, 'c> {
    /// The scene renderer, whose frame the window's frame is.
    renderer: &'r mut OffscreenRenderer<'c>,
    /// The world it was made for.
    db: &'r WorldDb,
    /// The objects it draws.
    objects: &'r dyn ObjectTable,
    /// The eye.
    camera: &'r Camera,
    /// Visible set, selection, hover, display style and overlay lines.
    input: &'r FrameInput<'r>,
}

/// What a recorded and submitted frame leaves to do.
struct Submitted<'c> {
    /// The frame.
    frame: FrameId,
    /// The buffer the image was copied into, when captured.
    capture: Option<HostBuffer<'c>>,
    /// An error of egui's drawing (the frame was submitted without the rest of the UI).
    ui_error: Option<RenderError>,
}

/// Presents frames to one window: its surface, swapchain, semaphores and egui; the frames
/// in flight are the scene renderer's.
///
/// Borrows the context, so it is dropped before it; dropping waits for the device to go idle,
/// then destroys the semaphores, the ring of clear-only frames, egui's objects, the swapchain
/// and last the surface (whose window it keeps alive).
pub struct WindowRenderer<'c> {
    /// The context.
    ctx: &'c GpuContext,
    /// The swapchain's share of each frame in flight (slot `n % 2` for window frame `n`).
    slots: [WindowSlot<'c>; FRAMES_IN_FLIGHT],
    /// The frames in flight of [`Self::draw_frame`] (no world).
    frames: FramesInFlight<'c>,
    /// The slot the next frame uses.
    current: usize,
    /// Whether the next presented frame is copied into [`Self::captured`].
    capture_requested: bool,
    /// The last captured frame, RGBA8.
    captured: Option<Image>,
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
        // egui draws inside the scene pass, which has a depth attachment (egui ignores it).
        let egui = EguiPass::new(ctx, color_format, Some(DEPTH_FORMAT))?;
        let slots = [WindowSlot::new(ctx)?, WindowSlot::new(ctx)?];
        let frames = FramesInFlight::new(ctx)?;
        Ok(Self {
            ctx,
            slots,
            frames,
            current: 0,
            capture_requested: false,
            captured: None,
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
    /// `ui` (egui) over it, no world. See the module docs for the steps.
    pub fn draw_frame(
        &mut self,
        size: [u32; 2],
        ui: Option<EguiFrame<'_>>,
    ) -> Result<FrameStatus, RenderError> {
        self.draw(None, size, ui)
    }

    /// Draws and presents one frame for a window of `size` pixels: `db` from `camera` with
    /// `input` (visible set, selection, hover, display style, overlay lines) drawn by
    /// `scene`, and `ui` (egui) over it. The frame is `scene`'s next frame (its frames in
    /// flight, instance buffers and deletion queues); `scene` must be made on this window's
    /// context. See the module docs for the steps.
    // The world is two inputs since objects left the database (`ObjectTable`); the rest
    // are the frame's own. A struct for one call site each would only rename them.
    #[allow(clippy::too_many_arguments)]
    pub fn draw_scene(
        &mut self,
        scene: &mut OffscreenRenderer<'c>,
        db: &WorldDb,
        objects: &dyn ObjectTable,
        camera: &Camera,
        input: &FrameInput<'_>,
        size: [u32; 2],
        ui: Option<EguiFrame<'_>>,
    ) -> Result<FrameStatus, RenderError> {
        if !std::ptr::eq(scene.context(), self.ctx) {
            return Err(RenderError::Presentation(
                "the scene renderer was made on another context than the window's".to_owned(),
            ));
        }
        let call = SceneCall {
            renderer: scene,
            db,
            objects,
            camera,
            input,
        };
        self.draw(Some(call), size, ui)
    }

    /// Copies the next presented frame into host memory (for tests and bug reports; the
    /// frame waits for the GPU). Nothing is captured where the surface does not allow
    /// copying its images or their format is not 8-bit RGBA or BGRA.
    pub fn capture_next_frame(&mut self) {
        self.capture_requested = true;
    }

    /// The frame captured after [`Self::capture_next_frame`], as RGBA8 (taken out).
    pub fn take_capture(&mut self) -> Option<Image> {
        self.captured.take()
    }

    /// The frame of [`Self::draw_frame`] and [`Self::draw_scene`].
    fn draw(
        &mut self,
        mut scene: Option<SceneCall<'_, 'c>>,
        size: [u32; 2],
        ui: Option<EguiFrame<'_>>,
    ) -> Result<FrameStatus, RenderError> {
        let mut ui = ui.map(|EguiFrame { context, output }| {
            self.egui.queue_textures(output.textures_delta);
            (context, output.shapes, output.pixels_per_point)
        });
        if size[0] == 0 || size[1] == 0 {
            return Ok(FrameStatus::Minimised);
        }
        if self.stale || self.swapchain.is_none() || self.made_for != size {
            self.recreate(size)?;
        }
        let ctx = self.ctx;
        let slot_index = self.current;
        settle(
            ctx,
            &mut self.slots[slot_index],
            &mut self.egui,
            &mut self.frames,
            scene.as_mut().map(|c| c.renderer.frames_mut()),
        )?;
        let Some(swapchain) = self.swapchain.as_ref() else {
            return Ok(FrameStatus::Minimised);
        };
        let semaphore = self.slots[slot_index].image_available.handle();
        let (index, suboptimal) = match swapchain.acquire(semaphore)? {
            Acquired::Image { index, suboptimal } => (index, suboptimal),
            Acquired::OutOfDate => {
                self.recreate(size)?;
                return Ok(FrameStatus::Recreated);
            }
        };
        let (image, view, render_finished) = swapchain.image(index);
        let (depth_image, depth_view) = swapchain.depth();
        let extent = swapchain.extent();
        let format = swapchain.format();
        let capture = self.capture_requested && swapchain.copyable() && capturable(format);
        let slots = &mut self.slots;
        let egui = &mut self.egui;
        let frames = &mut self.frames;
        let recorded = (|| -> Result<Submitted<'c>, RenderError> {
            if egui.has_uploads() {
                for slot in slots.iter_mut() {
                    let ring = scene.as_mut().map(|c| c.renderer.frames_mut());
                    settle(ctx, slot, egui, frames, ring)?;
                }
            }
            // Kept by the slot at once, so a failure below still frees them (after the
            // release of the acquired image waited for the queue).
            let frees = egui.upload_textures()?;
            slots[slot_index].free_after.extend(frees);
            let capture = match capture {
                true => Some(HostBuffer::new(
                    ctx,
                    u64::from(extent.width) * u64::from(extent.height) * 4,
                    vk::BufferUsageFlags::TRANSFER_DST,
                    MemoryLocation::GpuToCpu,
                    "the window capture",
                )?),
                false => None,
            };
            let copy_to = capture.as_ref().map(HostBuffer::handle);
            let device = ctx.device();
            let before = |cmd| {
                let barriers = to_attachment_barriers(image, depth_image);
                // SAFETY: `cmd` records outside a pass; the barriers name the acquired
                // swapchain image (its acquisition is waited for at colour output, the
                // barrier's first scope) and the swapchain's depth image, both live and whole.
                unsafe {
                    device.cmd_pipeline_barrier2(
                        cmd,
                        &vk::DependencyInfo::default().image_memory_barriers(&barriers),
                    );
                }
            };
            let after = |cmd| {
                // SAFETY: `cmd` records outside a pass, after the scene pass left the image in
                // `COLOR_ATTACHMENT_OPTIMAL`; the buffer holds `extent`'s pixels.
                unsafe { record_to_present(device, cmd, image, copy_to, extent) };
            };
            let mut ui_error = None;
            let mut draw_ui = |cmd| {
                if let Some((context, shapes, pixels_per_point)) = ui.take() {
                    if let Err(err) = egui.draw(cmd, extent, context, shapes, pixels_per_point) {
                        ui_error = Some(err);
                    }
                }
            };
            let waits = [vk::SemaphoreSubmitInfo::default()
                .semaphore(semaphore)
                .stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)];
            let signals = [vk::SemaphoreSubmitInfo::default()
                .semaphore(render_finished)
                .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
            let attachments = AttachmentTarget {
                color_view: view,
                color_format: format,
                depth_view,
                extent,
            };
            let frame = match scene.as_mut() {
                Some(call) => {
                    let target = FrameTarget {
                        attachments,
                        before: &before,
                        after: &after,
                        extra: &mut draw_ui,
                        wait: &waits,
                        signal: &signals,
                    };
                    // SAFETY: `before` puts the swapchain image and the depth image into the
                    // attachment layouts; the closures record valid commands outside or (egui)
                    // inside the pass; the image, views and semaphores belong to the
                    // swapchain, which is destroyed only after waiting for the device
                    // (`recreate`, drop); the capture buffer lives until the frame is waited
                    // for below (or is retired into the ring); the image-available semaphore
                    // has a pending signal from this acquire, and the image's render-finished
                    // semaphore is unsignalled (its last present waited on it).
                    let number = unsafe {
                        call.renderer.submit_to_target(
                            call.db,
                            call.objects,
                            call.camera,
                            call.input,
                            target,
                        )
                    }?;
                    FrameId {
                        ring: call.renderer.frames_mut().id(),
                        number,
                    }
                }
                None => {
                    let (_, cmd) = frames.begin()?;
                    before(cmd);
                    // SAFETY: `before` put the attachments into their layouts; `draw_ui`
                    // records egui (made for this format with a depth attachment) inside
                    // the pass and leaves it open.
                    unsafe { record_clear(device, cmd, &attachments, &mut draw_ui) };
                    after(cmd);
                    // SAFETY: as for the scene's frame above; the commands use only the
                    // swapchain's objects, egui's (freed after the frame completes) and the
                    // capture buffer.
                    let number = unsafe { frames.submit(&waits, &signals) }?;
                    FrameId {
                        ring: frames.id(),
                        number,
                    }
                }
            };
            Ok(Submitted {
                frame,
                capture,
                ui_error,
            })
        })();
        let submitted = match recorded {
            Ok(submitted) => submitted,
            Err(err) => {
                // The acquired image cannot be drawn: consume the acquire's semaphore signal
                // so the slot can be used again, and replace the swapchain (the image is
                // never presented).
                self.stale = true;
                release_acquired(ctx, semaphore)?;
                return Err(err);
            }
        };
        self.slots[slot_index].used_by = Some(submitted.frame);
        self.current = (slot_index + 1) % FRAMES_IN_FLIGHT;
        let captured = match submitted.capture {
            Some(buffer) => {
                self.capture_requested = false;
                let ring = match scene.as_mut() {
                    Some(call) => call.renderer.frames_mut(),
                    None => &mut self.frames,
                };
                match ring.wait_for(submitted.frame.number) {
                    Ok(()) => Some(read_capture(&buffer, extent, format)),
                    Err(err) => {
                        ring.retire(buffer);
                        return Err(err);
                    }
                }
            }
            None => None,
        };
        let swapchain = self.swapchain.as_ref().expect("acquired from above");
        let replace = swapchain.present(ctx.queue(), index)?;
        self.stale = suboptimal || replace;
        self.presented += 1;
        if let Some(captured) = captured {
            self.captured = Some(captured?);
        }
        match submitted.ui_error {
            Some(err) => Err(err),
            None => Ok(FrameStatus::Presented),
        }
    }

    /// Makes a new swapchain for `size` (none if its extent is zero), after waiting for the
    /// device so the old one and every frame that used it are retired.
    fn recreate(&mut self, size: [u32; 2]) -> Result<(), RenderError> {
        let device = self.ctx.device();
        // SAFETY: the device is live; waiting has no other precondition.
        unsafe { device.device_wait_idle() }.vk("vkDeviceWaitIdle")?;
        for slot in &mut self.slots {
            // The device is idle: every frame that used the slot has completed.
            slot.used_by = None;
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
        for slot in &mut self.slots {
            let done = std::mem::take(&mut slot.free_after);
            if let Err(err) = self.egui.free_textures(&done) {
                eprintln!("walkedit: freeing egui textures failed: {err}");
            }
        }
        // Fields drop next: semaphores, the clear-only frames, egui, the swapchain, then the
        // surface.
    }
}

/// Whether a capture of `format` images can be returned as RGBA8 (8-bit RGBA or BGRA).
#[must_use]
fn capturable(format: vk::Format) -> bool {
    matches!(
        format,
        vk::Format::B8G8R8A8_UNORM
            | vk::Format::B8G8R8A8_SRGB
            | vk::Format::R8G8B8A8_UNORM
            | vk::Format::R8G8B8A8_SRGB
    )
}

/// Reads a completed frame's capture as RGBA8.
fn read_capture(
    buffer: &HostBuffer<'_>,
    extent: vk::Extent2D,
    format: vk::Format,
) -> Result<Image, RenderError> {
    let (width, height) = (extent.width, extent.height);
    let mut pixels = buffer.read(width as usize * height as usize * 4)?;
    if matches!(
        format,
        vk::Format::B8G8R8A8_UNORM | vk::Format::B8G8R8A8_SRGB
    ) {
        for pixel in pixels.chunks_exact_mut(4) {
            pixel.swap(0, 2);
        }
    }
    Ok(Image {
        width,
        height,
        pixels,
    })
}

/// Records the scene pass of a frame without a world: the clear (colour `CLEAR_COLOR`,
/// depth 0, the reversed-depth far plane) and `extra` (egui) inside it.
///
/// # Safety
///
/// `cmd` records outside a pass; the views are live, of images in the attachment layouts, of
/// `target.extent`; `extra` records valid commands inside the pass and leaves it open.
unsafe fn record_clear(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    target: &AttachmentTarget,
    extra: &mut dyn FnMut(vk::CommandBuffer),
) {
    // SAFETY: this function's contract.
    unsafe { begin_cleared_pass(device, cmd, target) };
    extra(cmd);
    // SAFETY: the pass begun above is still open (`extra`'s contract).
    unsafe { device.cmd_end_rendering(cmd) };
}

/// Records the move of a swapchain image from `COLOR_ATTACHMENT_OPTIMAL` (after the scene
/// pass) to `PRESENT_SRC_KHR`; with `copy_to`, copies it into that buffer first and makes
/// the copy visible to host reads after the frame's fence.
///
/// # Safety
///
/// `cmd` records outside a pass; `image` is a live swapchain image of `extent` in
/// `COLOR_ATTACHMENT_OPTIMAL` (with `TRANSFER_SRC` usage when copied); `copy_to` holds
/// `extent`'s pixels at 4 bytes each.
unsafe fn record_to_present(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    copy_to: Option<vk::Buffer>,
    extent: vk::Extent2D,
) {
    type S = vk::PipelineStageFlags2;
    type A = vk::AccessFlags2;
    type L = vk::ImageLayout;
    let barrier = |src_stage, src_access, dst_stage, dst_access, old, new| {
        image_barrier(
            image,
            whole(vk::ImageAspectFlags::COLOR),
            (src_stage, src_access),
            (dst_stage, dst_access),
            (old, new),
        )
    };
    let Some(buffer) = copy_to else {
        let to_present = [barrier(
            S::COLOR_ATTACHMENT_OUTPUT,
            A::COLOR_ATTACHMENT_WRITE,
            S::NONE,
            A::NONE,
            L::COLOR_ATTACHMENT_OPTIMAL,
            L::PRESENT_SRC_KHR,
        )];
        // SAFETY: this function's contract; the layout follows the scene pass.
        unsafe {
            device.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default().image_memory_barriers(&to_present),
            );
        }
        return;
    };
    let to_copy = [barrier(
        S::COLOR_ATTACHMENT_OUTPUT,
        A::COLOR_ATTACHMENT_WRITE,
        S::COPY,
        A::TRANSFER_READ,
        L::COLOR_ATTACHMENT_OPTIMAL,
        L::TRANSFER_SRC_OPTIMAL,
    )];
    let to_present = [barrier(
        S::COPY,
        A::NONE,
        S::NONE,
        A::NONE,
        L::TRANSFER_SRC_OPTIMAL,
        L::PRESENT_SRC_KHR,
    )];
    let to_host = [copy_to_host_barrier(buffer)];
    let region = whole_color_copy(extent.width, extent.height);
    // SAFETY: this function's contract; the layouts follow the barriers; the buffer is new,
    // written by this copy only.
    unsafe {
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_copy),
        );
        device.cmd_copy_image_to_buffer(cmd, image, L::TRANSFER_SRC_OPTIMAL, buffer, &[region]);
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default()
                .image_memory_barriers(&to_present)
                .buffer_memory_barriers(&to_host),
        );
    }
}
