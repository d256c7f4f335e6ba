//! [`EguiPass`]: egui drawn through `egui-ash-renderer`, into the window or an offscreen image.
//!
//! Design. `egui-ash-renderer` records egui's triangles into a command buffer inside a dynamic
//! rendering instance that the caller began; it keeps a vertex and index buffer per frame in
//! flight (allocated from the context's `gpu-allocator`) and egui's textures (the font atlas,
//! images). This wrapper adds what the renderer leaves to its user:
//!
//! - **Texture deltas.** egui hands out new and changed textures (`textures_delta.set`, to
//!   apply before painting) and textures to free (`textures_delta.free`, after painting).
//!   [`EguiPass::queue_textures`] gathers them, also across frames that are skipped (a
//!   minimised window), so no delta is lost. [`EguiPass::upload_textures`] applies the pending
//!   sets in texture-id order (deterministic, not hash-map order); uploading waits for the
//!   queue to go idle, and the caller guarantees that no frame still in flight samples a
//!   texture being replaced (the window waits for its frames' fences first, offscreen frames
//!   are never in flight between calls). It returns the ids to free, which the caller hands to
//!   [`EguiPass::free_textures`] once the frame that last drew with them has completed.
//!   A patch (new glyphs in the font atlas) is applied to a kept copy of the texture, which is
//!   uploaded whole: `egui-ash-renderer` writes patches after a transition from `UNDEFINED`,
//!   which allows a driver to discard the rest of the texture.
//! - **Frames in flight.** The renderer cycles its per-frame buffers on every non-empty draw,
//!   so at most one [`EguiPass::draw`] per frame: the buffers a draw overwrites were last used
//!   [`super::window::FRAMES_IN_FLIGHT`] draws ago, by a frame whose fence has signalled.
//! - **Colour.** With a `*_UNORM` target egui's shader encodes sRGB itself, as the scene's
//!   `mesh.frag` does; with a `*_SRGB` target it writes linear colour.
//!
//! [`OffscreenEgui`] renders egui into an `R8G8B8A8_UNORM` image, over a clear colour or over
//! a given image (a scene frame), and reads it back (golden frames of the UI, headless
//! screenshots); [`render_egui_offscreen`] does one frame.

use std::collections::BTreeMap;

use ash::vk;
use egui::epaint::textures::TexturesDelta;
use egui::epaint::ImageDelta;
use egui::{ColorImage, TextureId, TextureOptions};
use egui_ash_renderer::allocator::GpuAllocator;
use egui_ash_renderer::{DynamicRendering, Options, RenderMode, Renderer};
use gpu_allocator::MemoryLocation;

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::image::Image;
use super::resource::{
    copy_to_host_barrier, image_barrier, whole, whole_color_copy, HostBuffer, Image2d,
};
use super::submit::submit_and_wait;

/// The number of frames the egui renderer keeps buffers for (the window's frames in flight).
const IN_FLIGHT: usize = 2;

/// The format of [`OffscreenEgui`]'s image.
const OFFSCREEN_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The clear colour behind egui offscreen (RGBA8): a dark grey, unlike egui's window fill.
pub const EGUI_CLEAR_COLOR: [u8; 4] = [32, 32, 32, 255];

/// Maps an error of `egui-ash-renderer` onto [`RenderError`].
fn egui_error(err: egui_ash_renderer::RendererError) -> RenderError {
    match err {
        egui_ash_renderer::RendererError::Vulkan(result) => RenderError::Vk {
            call: "egui-ash-renderer",
            result,
        },
        other => RenderError::Egui(other.to_string()),
    }
}

/// egui's renderer for one colour format, with the texture deltas not applied yet.
///
/// Borrows the context, so it is dropped (its pipeline, buffers and textures destroyed)
/// before the context. Dropping it while a frame that drew with it is in flight is the
/// owner's error: [`super::WindowRenderer`] waits for the device first.
pub(crate) struct EguiPass<'c> {
    /// The context the renderer's objects were made on.
    ctx: &'c GpuContext,
    /// `egui-ash-renderer`'s renderer, allocating from the context's allocator.
    renderer: Renderer<GpuAllocator>,
    /// The colour format the pipeline was made for.
    color_format: vk::Format,
    /// The depth format the pipeline was made for (none: egui draws without depth).
    depth_format: Option<vk::Format>,
    /// Texture sets and frees received but not applied yet.
    pending: TexturesDelta,
    /// A copy of each managed texture as last uploaded, in id order (see
    /// [`Self::upload_textures`]).
    images: BTreeMap<TextureId, (ColorImage, TextureOptions)>,
}

impl<'c> EguiPass<'c> {
    /// A pass drawing into `color_format` attachments (and a `depth_format` one, when given:
    /// the rendering instance must then have such a depth attachment; egui does not test it).
    pub(crate) fn new(
        ctx: &'c GpuContext,
        color_format: vk::Format,
        depth_format: Option<vk::Format>,
    ) -> Result<Self, RenderError> {
        let renderer = Renderer::with_gpu_allocator(
            ctx.allocator().clone(),
            ctx.device().clone(),
            render_mode(color_format, depth_format),
            options(color_format),
        )
        .map_err(egui_error)?;
        Ok(Self {
            ctx,
            renderer,
            color_format,
            depth_format,
            pending: TexturesDelta::default(),
            images: BTreeMap::new(),
        })
    }

    /// Makes the pipeline draw into `color_format` (after a swapchain changed its format).
    ///
    /// The caller guarantees that no frame in flight uses the old pipeline.
    pub(crate) fn set_color_format(&mut self, color_format: vk::Format) -> Result<(), RenderError> {
        if color_format == self.color_format {
            return Ok(());
        }
        self.renderer
            .set_render_mode(render_mode(color_format, self.depth_format))
            .map_err(egui_error)?;
        self.color_format = color_format;
        Ok(())
    }

    /// Adds a frame's texture deltas to those not applied yet.
    pub(crate) fn queue_textures(&mut self, delta: TexturesDelta) {
        self.pending.append(delta);
    }

    /// Whether pending deltas would upload textures (the caller must then make sure no frame
    /// in flight samples them before calling [`Self::upload_textures`]).
    #[must_use]
    pub(crate) fn has_uploads(&self) -> bool {
        !self.pending.set.is_empty()
    }

    /// Applies the pending texture sets, in texture-id order; returns the ids egui asked to
    /// free, to pass to [`Self::free_textures`] once the frame drawn next has completed.
    ///
    /// The caller guarantees that no GPU work in flight samples the textures being set.
    ///
    /// A patch (egui's new glyphs in the font atlas) is applied to the kept copy of the
    /// texture and the whole texture uploaded again: `egui-ash-renderer` writes patches after
    /// a transition from `UNDEFINED`, which lets a driver discard the rest of the texture
    /// (lavapipe keeps it; GPUs with compressed images need not).
    pub(crate) fn upload_textures(&mut self) -> Result<Vec<TextureId>, RenderError> {
        let mut sets: Vec<_> = self.pending.set.drain().collect();
        sets.sort_unstable_by_key(|(id, _)| *id);
        let mut frees: Vec<TextureId> = self.pending.free.drain().collect();
        frees.sort_unstable();
        for (id, deltas) in sets {
            for delta in &deltas {
                let egui::ImageData::Color(patch) = &delta.image;
                match delta.pos {
                    None => {
                        self.images.insert(id, ((**patch).clone(), delta.options));
                    }
                    Some(pos) => {
                        let (image, options) = self.images.get_mut(&id).ok_or_else(|| {
                            RenderError::Egui(format!("a patch for the unknown texture {id:?}"))
                        })?;
                        blit(image, patch, pos)?;
                        *options = delta.options;
                    }
                }
            }
            let (image, options) = self.images.get(&id).expect("inserted or patched above");
            let whole = ImageDelta::full(image.clone(), *options);
            self.renderer
                .set_texture(self.ctx.queue(), self.ctx.command_pool(), id, &whole)
                .map_err(egui_error)?;
        }
        Ok(frees)
    }

    /// Frees the textures `ids` (from [`Self::upload_textures`]).
    ///
    /// The caller guarantees that the frames that drew with them have completed.
    pub(crate) fn free_textures(&mut self, ids: &[TextureId]) -> Result<(), RenderError> {
        for &id in ids {
            self.images.remove(&id);
            self.renderer.free_texture(id).map_err(egui_error)?;
        }
        Ok(())
    }

    /// Tessellates `shapes` and records their drawing into `cmd`, inside a rendering instance
    /// of `extent` whose colour attachment has this pass's format. At most one call per frame
    /// (see the module docs).
    pub(crate) fn draw(
        &mut self,
        cmd: vk::CommandBuffer,
        extent: vk::Extent2D,
        egui_ctx: &egui::Context,
        shapes: Vec<egui::epaint::ClippedShape>,
        pixels_per_point: f32,
    ) -> Result<(), RenderError> {
        let primitives = egui_ctx.tessellate(shapes, pixels_per_point);
        self.renderer
            .cmd_draw(cmd, extent, pixels_per_point, &primitives)
            .map_err(egui_error)
    }
}

/// Copies `patch` into `image` with its top left corner at `pos`.
fn blit(image: &mut ColorImage, patch: &ColorImage, pos: [usize; 2]) -> Result<(), RenderError> {
    let [width, height] = image.size;
    let [patch_width, patch_height] = patch.size;
    if pos[0] + patch_width > width
        || pos[1] + patch_height > height
        || patch.pixels.len() != patch_width * patch_height
        || image.pixels.len() != width * height
    {
        return Err(RenderError::Egui(format!(
            "a {patch_width}x{patch_height} texture patch at {pos:?} does not fit a \
             {width}x{height} texture"
        )));
    }
    for row in 0..patch_height {
        let from = row * patch_width;
        let to = (pos[1] + row) * width + pos[0];
        image.pixels[to..to + patch_width].copy_from_slice(&patch.pixels[from..from + patch_width]);
    }
    Ok(())
}

impl Drop for EguiPass<'_> {
    fn drop(&mut self) {
        // Unapplied deltas are moot once the renderer goes (and egui asserts on dropping them).
        self.pending.clear();
    }
}

/// The dynamic-rendering formats of egui's pipeline.
fn render_mode(color_format: vk::Format, depth_format: Option<vk::Format>) -> RenderMode {
    RenderMode::DynamicRendering(DynamicRendering {
        color_attachment_format: color_format,
        depth_attachment_format: depth_format,
        stencil_attachment_format: None,
    })
}

/// The renderer's options for a target of `color_format`.
fn options(color_format: vk::Format) -> Options {
    Options {
        in_flight_frames: IN_FLIGHT,
        enable_depth_test: false,
        enable_depth_write: false,
        srgb_framebuffer: is_srgb(color_format),
    }
}

/// Whether `format` stores sRGB-encoded colour (the hardware encodes on write).
#[must_use]
pub(crate) fn is_srgb(format: vk::Format) -> bool {
    matches!(
        format,
        vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB | vk::Format::A8B8G8R8_SRGB_PACK32
    )
}

/// One egui frame to draw: the context that ran it and what it produced.
pub struct EguiFrame<'a> {
    /// The context that ran the frame (tessellation uses its fonts).
    pub context: &'a egui::Context,
    /// The frame's output: shapes, texture deltas, pixels per point.
    pub output: egui::FullOutput,
}

impl std::fmt::Debug for EguiFrame<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EguiFrame")
            .field("shapes", &self.output.shapes.len())
            .field("pixels_per_point", &self.output.pixels_per_point)
            .finish_non_exhaustive()
    }
}

/// The colour image egui is drawn into offscreen, and the buffer it is read back into.
struct EguiTarget<'c> {
    /// The `R8G8B8A8_UNORM` colour attachment (also the copy source).
    color: Image2d<'c>,
    /// Host memory the colour is copied into.
    readback: HostBuffer<'c>,
    /// The image's extent.
    extent: vk::Extent2D,
}

/// Renders egui frames offscreen into an `R8G8B8A8_UNORM` image and reads them back.
///
/// Keeps egui's textures between frames, so a sequence of frames of one `egui::Context`
/// (where the font atlas arrives in the first frame's deltas only) renders correctly. Every
/// frame is submitted and waited for, so nothing is in flight between calls.
pub struct OffscreenEgui<'c> {
    /// The context.
    ctx: &'c GpuContext,
    /// The target of the last frame's size.
    target: Option<EguiTarget<'c>>,
    /// egui's renderer.
    pass: EguiPass<'c>,
}

impl std::fmt::Debug for OffscreenEgui<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OffscreenEgui")
            .field("extent", &self.target.as_ref().map(|t| t.extent))
            .finish_non_exhaustive()
    }
}

impl<'c> OffscreenEgui<'c> {
    /// Creates egui's pipeline for the offscreen format.
    pub fn new(ctx: &'c GpuContext) -> Result<Self, RenderError> {
        Ok(Self {
            ctx,
            target: None,
            pass: EguiPass::new(ctx, OFFSCREEN_FORMAT, None)?,
        })
    }

    /// Draws `frame` over `clear` (RGBA8) into a `width`×`height` image and reads it back.
    pub fn render(
        &mut self,
        frame: EguiFrame<'_>,
        width: u32,
        height: u32,
        clear: [u8; 4],
    ) -> Result<Image, RenderError> {
        self.render_on(frame, width, height, Background::Clear(clear))
    }

    /// Draws `frame` over a copy of `background` (e.g. a scene frame from
    /// [`super::OffscreenRenderer`]) and reads the result back: a screenshot with the UI.
    pub fn render_over(
        &mut self,
        frame: EguiFrame<'_>,
        background: &Image,
    ) -> Result<Image, RenderError> {
        let expected = background.width as usize * background.height as usize * 4;
        if background.pixels.len() != expected {
            // Deltas must not be lost even though nothing is drawn.
            self.pass.queue_textures(frame.output.textures_delta);
            return Err(RenderError::Egui(format!(
                "the background image is {}x{} but has {} bytes, not {expected}",
                background.width,
                background.height,
                background.pixels.len()
            )));
        }
        self.render_on(
            frame,
            background.width,
            background.height,
            Background::Image(&background.pixels),
        )
    }

    /// Draws `frame` over `background` into a `width`×`height` image and reads it back.
    fn render_on(
        &mut self,
        frame: EguiFrame<'_>,
        width: u32,
        height: u32,
        background: Background<'_>,
    ) -> Result<Image, RenderError> {
        let EguiFrame { context, output } = frame;
        let egui::FullOutput {
            textures_delta,
            shapes,
            pixels_per_point,
            ..
        } = output;
        self.pass.queue_textures(textures_delta);
        let ctx = self.ctx;
        let max = ctx.limits().max_image_dimension2_d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::ImageSize { width, height, max });
        }
        let extent = vk::Extent2D { width, height };
        if self.target.as_ref().is_none_or(|t| t.extent != extent) {
            self.target = None;
            self.target = Some(EguiTarget {
                color: Image2d::new(
                    ctx,
                    width,
                    height,
                    OFFSCREEN_FORMAT,
                    vk::ImageUsageFlags::COLOR_ATTACHMENT
                        | vk::ImageUsageFlags::TRANSFER_SRC
                        | vk::ImageUsageFlags::TRANSFER_DST,
                    vk::ImageAspectFlags::COLOR,
                    "the egui colour target",
                )?,
                readback: HostBuffer::new(
                    ctx,
                    u64::from(width) * u64::from(height) * 4,
                    vk::BufferUsageFlags::TRANSFER_DST | vk::BufferUsageFlags::TRANSFER_SRC,
                    MemoryLocation::GpuToCpu,
                    "the egui readback buffer",
                )?,
                extent,
            });
        }
        if let (Background::Image(pixels), Some(target)) = (&background, self.target.as_mut()) {
            // No frame is in flight between calls: the buffer is free for the host.
            target.readback.write(pixels)?;
        }
        let target = self.target.as_ref().expect("made just above");
        let device = ctx.device();
        // No frame is in flight between calls: uploads and frees are safe now.
        let frees = self.pass.upload_textures()?;
        let pass = &mut self.pass;
        // SAFETY: the target, its readback buffer and the egui renderer's pipeline, buffers
        // and textures are owned by `self` and outlive the call.
        unsafe {
            submit_and_wait(ctx, |cmd| {
                record_offscreen(device, cmd, target, background, |cmd| {
                    pass.draw(cmd, extent, context, shapes, pixels_per_point)
                })
            })
        }?;
        self.pass.free_textures(&frees)?;
        let pixels = target.readback.read(width as usize * height as usize * 4)?;
        Ok(Image {
            width,
            height,
            pixels,
        })
    }
}

/// What egui is drawn over offscreen.
#[derive(Clone, Copy)]
enum Background<'a> {
    /// A uniform RGBA8 colour.
    Clear([u8; 4]),
    /// RGBA8 pixels of the target's size, already written into the readback buffer.
    Image(&'a [u8]),
}

/// Renders one egui frame offscreen: [`OffscreenEgui::new`] then [`OffscreenEgui::render`].
/// `frame` must carry every texture its shapes use (the first frame of a context does).
pub fn render_egui_offscreen(
    ctx: &GpuContext,
    frame: EguiFrame<'_>,
    width: u32,
    height: u32,
    clear: [u8; 4],
) -> Result<Image, RenderError> {
    OffscreenEgui::new(ctx)?.render(frame, width, height, clear)
}

/// Records the offscreen egui frame: the background (a clear, or a copy from the readback
/// buffer), a rendering instance in which `draw` records egui, then the copy into the
/// readback buffer.
fn record_offscreen(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    target: &EguiTarget<'_>,
    background: Background<'_>,
    draw: impl FnOnce(vk::CommandBuffer) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    type S = vk::PipelineStageFlags2;
    type A = vk::AccessFlags2;
    type L = vk::ImageLayout;
    let range = whole(vk::ImageAspectFlags::COLOR);
    let barrier = |src_stage, src_access, dst_stage, dst_access, old, new| {
        image_barrier(
            target.color.image(),
            range,
            (src_stage, src_access),
            (dst_stage, dst_access),
            (old, new),
        )
    };
    // The previous frame's copy read the image; its contents are discarded (UNDEFINED).
    let to_attachment = [barrier(
        S::COPY,
        A::NONE,
        S::COLOR_ATTACHMENT_OUTPUT,
        A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
        L::UNDEFINED,
        L::COLOR_ATTACHMENT_OPTIMAL,
    )];
    // With a background image: first a copy into the image, then to attachment layout; the
    // buffer's read by that copy must precede the final copy's write to it.
    let buffer_read = [vk::BufferMemoryBarrier2::default()
        .src_stage_mask(S::COPY)
        .src_access_mask(A::NONE)
        .dst_stage_mask(S::COPY)
        .dst_access_mask(A::TRANSFER_WRITE)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(target.readback.handle())
        .offset(0)
        .size(vk::WHOLE_SIZE)];
    let to_upload = [barrier(
        S::COPY,
        A::NONE,
        S::COPY,
        A::TRANSFER_WRITE,
        L::UNDEFINED,
        L::TRANSFER_DST_OPTIMAL,
    )];
    let uploaded = [barrier(
        S::COPY,
        A::TRANSFER_WRITE,
        S::COLOR_ATTACHMENT_OUTPUT,
        A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
        L::TRANSFER_DST_OPTIMAL,
        L::COLOR_ATTACHMENT_OPTIMAL,
    )];
    let to_copy = [barrier(
        S::COLOR_ATTACHMENT_OUTPUT,
        A::COLOR_ATTACHMENT_WRITE,
        S::COPY,
        A::TRANSFER_READ,
        L::COLOR_ATTACHMENT_OPTIMAL,
        L::TRANSFER_SRC_OPTIMAL,
    )];
    let to_host = [copy_to_host_barrier(target.readback.handle())];
    let (load_op, clear) = match background {
        Background::Clear(clear) => (vk::AttachmentLoadOp::CLEAR, clear),
        Background::Image(_) => (vk::AttachmentLoadOp::LOAD, [0; 4]),
    };
    let attachments = [vk::RenderingAttachmentInfo::default()
        .image_view(target.color.view())
        .image_layout(L::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(load_op)
        .store_op(vk::AttachmentStoreOp::STORE)
        .clear_value(vk::ClearValue {
            color: vk::ClearColorValue {
                float32: clear.map(|c| f32::from(c) / 255.0),
            },
        })];
    let extent = target.extent;
    let rendering = vk::RenderingInfo::default()
        .render_area(vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent,
        })
        .layer_count(1)
        .color_attachments(&attachments);
    let begin =
        vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    // SAFETY: `cmd` is freshly allocated (initial state) from the context's pool, which is
    // externally synchronised (`GpuContext` is not `Sync`); the image was made with colour
    // attachment and transfer source and destination usage, its view covers it, and the
    // layouts follow the barriers; the buffer has transfer source and destination usage;
    // the copy regions are the whole image and fit the buffer (4 bytes a pixel).
    unsafe {
        device
            .begin_command_buffer(cmd, &begin)
            .vk("vkBeginCommandBuffer")?;
        if let Background::Image(_) = background {
            device.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default().image_memory_barriers(&to_upload),
            );
            device.cmd_copy_buffer_to_image(
                cmd,
                target.readback.handle(),
                target.color.image(),
                L::TRANSFER_DST_OPTIMAL,
                &[whole_color_copy(extent.width, extent.height)],
            );
            device.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default()
                    .image_memory_barriers(&uploaded)
                    .buffer_memory_barriers(&buffer_read),
            );
        } else {
            device.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default().image_memory_barriers(&to_attachment),
            );
        }
        device.cmd_begin_rendering(cmd, &rendering);
    }
    // egui's renderer sets its own pipeline, viewport, scissors and buffers; its pipeline was
    // made for this colour format and no depth attachment.
    let drawn = draw(cmd);
    // SAFETY: as above; the rendering instance begun above is ended once, also after a failed
    // draw, so the command buffer is left in a consistent state before it is discarded.
    unsafe {
        device.cmd_end_rendering(cmd);
    }
    drawn?;
    // SAFETY: as above.
    unsafe {
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_copy),
        );
        device.cmd_copy_image_to_buffer(
            cmd,
            target.color.image(),
            L::TRANSFER_SRC_OPTIMAL,
            target.readback.handle(),
            &[whole_color_copy(extent.width, extent.height)],
        );
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().buffer_memory_barriers(&to_host),
        );
        device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::Color32;

    fn image(width: usize, height: usize, colour: Color32) -> ColorImage {
        ColorImage::new([width, height], vec![colour; width * height])
    }

    #[test]
    fn a_patch_lands_at_its_position_and_nowhere_else() {
        let mut atlas = image(4, 3, Color32::BLACK);
        blit(&mut atlas, &image(2, 2, Color32::WHITE), [1, 1]).unwrap();
        let white: Vec<usize> = (0..12)
            .filter(|&i| atlas.pixels[i] == Color32::WHITE)
            .collect();
        assert_eq!(white, vec![5, 6, 9, 10]);
    }

    #[test]
    fn a_patch_outside_the_texture_is_an_error() {
        let mut atlas = image(4, 3, Color32::BLACK);
        let err = blit(&mut atlas, &image(2, 2, Color32::WHITE), [3, 0]).unwrap_err();
        assert!(err.to_string().contains("does not fit"), "{err}");
        assert!(atlas.pixels.iter().all(|&p| p == Color32::BLACK));
    }
}
