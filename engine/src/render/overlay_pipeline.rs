//! The overlay line pipeline (`shaders/line.{vert,frag}`) and [`OverlayRenderer`], which
//! uploads an [`OverlayLines`] set and records its draws into a rendering pass that is
//! already begun (after the meshes, so the lines are tested against their depth).
//!
//! Fixed choices: line lists, width 1 (no `wideLines`); alpha blending (`src_alpha`,
//! `1 − src_alpha`); no depth write; viewport and scissor are dynamic state; made for one
//! colour format (`R8G8B8A8_UNORM` offscreen, the swapchain's `B8G8R8A8` in a window) and the
//! `D32_SFLOAT` depth format, for dynamic rendering. Two pipelines share one layout:
//! - **depth tested** (reversed depth: `GREATER_OR_EQUAL`, so a line exactly on a face shows);
//! - **always** (no depth test).
//!
//! The layers of [`OverlayLines`] go into one vertex buffer back to back (world, see-through,
//! screen) and are drawn in three calls: world and see-through lines depth tested at full
//! opacity; the see-through lines again without depth test at [`SEE_THROUGH_ALPHA`] (the
//! hidden parts of the selection box and octahedron show faded; the visible parts only get
//! their own colour blended over themselves); the screen lines without depth test through an
//! identity transform. The push constants are the view-projection and an opacity factor.
//!
//! Buffers: one host-visible vertex buffer per frame slot, grown to the next power of two
//! when a frame has more lines. The caller names the slot (with two frames in flight, the
//! frame's index) and guarantees that no pending GPU work reads that slot's buffer while
//! [`OverlayRenderer::prepare`] writes it (the resource invariant of `resource.rs`, or the
//! slot's fence).

use std::ops::Range;

use ash::vk;
use glam::Mat4;
use gpu_allocator::MemoryLocation;

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::guard::Owned;
use super::pipeline::{create_pipeline, PipelineDesc};
use super::resource::HostBuffer;
use super::shaders;
use crate::view::{LineVertex, OverlayLines, LINE_VERTEX_FLOATS, SEE_THROUGH_ALPHA};

/// Size of [`LinePushConstants`] in bytes.
pub(crate) const LINE_PUSH_CONSTANT_BYTES: u32 = 80;

/// The push constants of the vertex stage, mirroring the `Push` block of `line.vert`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinePushConstants {
    /// World (or NDC) to clip space.
    pub(crate) view_proj: Mat4,
    /// The factor applied to every vertex's alpha.
    pub(crate) opacity: f32,
}

impl LinePushConstants {
    /// The bytes the shader reads: `mat4 view_proj; vec4 params` (opacity in `params.x`).
    #[must_use]
    pub(crate) fn to_bytes(self) -> Vec<u8> {
        let mut floats = Vec::with_capacity(20);
        floats.extend_from_slice(&self.view_proj.to_cols_array());
        floats.extend_from_slice(&[self.opacity, 0.0, 0.0, 0.0]);
        let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
        debug_assert_eq!(bytes.len(), LINE_PUSH_CONSTANT_BYTES as usize);
        bytes
    }
}

/// The two line pipelines (depth tested and always) and their layout, for one colour
/// format. Drops the pipelines, then the layout.
pub(crate) struct LinePipeline<'d> {
    /// Lines tested against the frame's depth (`GREATER_OR_EQUAL`), not writing it.
    depth_tested: Owned<'d, vk::Pipeline>,
    /// Lines drawn over everything.
    always: Owned<'d, vk::Pipeline>,
    /// The shared layout: one vertex-stage push-constant range, no descriptor sets.
    layout: Owned<'d, vk::PipelineLayout>,
}

impl<'d> LinePipeline<'d> {
    /// Creates the layout and both pipelines for `color_format` and `D32_SFLOAT` depth.
    pub(crate) fn new(ctx: &'d GpuContext, color_format: vk::Format) -> Result<Self, RenderError> {
        let device = ctx.device();
        let ranges = [vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::VERTEX,
            offset: 0,
            size: LINE_PUSH_CONSTANT_BYTES,
        }];
        let layout_info = vk::PipelineLayoutCreateInfo::default().push_constant_ranges(&ranges);
        // SAFETY: the device is live; 80 bytes of push constants are within the 128 that
        // `maxPushConstantsSize` guarantees.
        let layout = unsafe { device.create_pipeline_layout(&layout_info, None) }
            .vk("vkCreatePipelineLayout")?;
        // SAFETY: created on this device just above; the pipelines using it are destroyed
        // first (field order) and no pending work uses it when dropped (module invariant).
        let layout = unsafe { Owned::new(device, layout) };
        let depth_tested = create(ctx, layout.handle(), color_format, true)?;
        let always = create(ctx, layout.handle(), color_format, false)?;
        Ok(Self {
            depth_tested,
            always,
            layout,
        })
    }

    /// The depth-tested pipeline.
    #[must_use]
    pub(crate) fn depth_tested(&self) -> vk::Pipeline {
        self.depth_tested.handle()
    }

    /// The pipeline without depth test.
    #[must_use]
    pub(crate) fn always(&self) -> vk::Pipeline {
        self.always.handle()
    }

    /// The shared layout.
    #[must_use]
    pub(crate) fn layout(&self) -> vk::PipelineLayout {
        self.layout.handle()
    }
}

/// One line pipeline on `layout`, depth tested or not.
fn create<'d>(
    ctx: &'d GpuContext,
    layout: vk::PipelineLayout,
    color_format: vk::Format,
    depth_test: bool,
) -> Result<Owned<'d, vk::Pipeline>, RenderError> {
    let float = 4u32;
    let bindings = [vk::VertexInputBindingDescription {
        binding: 0,
        stride: LINE_VERTEX_FLOATS as u32 * float,
        input_rate: vk::VertexInputRate::VERTEX,
    }];
    let attributes = [
        vk::VertexInputAttributeDescription {
            location: 0,
            binding: 0,
            format: vk::Format::R32G32B32_SFLOAT,
            offset: 0,
        },
        vk::VertexInputAttributeDescription {
            location: 1,
            binding: 0,
            format: vk::Format::R32G32B32A32_SFLOAT,
            offset: 3 * float,
        },
    ];
    create_pipeline(
        ctx,
        layout,
        &PipelineDesc {
            vert: shaders::LINE_VERT,
            frag: shaders::LINE_FRAG,
            bindings: &bindings,
            attributes: &attributes,
            topology: vk::PrimitiveTopology::LINE_LIST,
            wireframe: false,
            depth_compare: depth_test.then_some(vk::CompareOp::GREATER_OR_EQUAL),
            depth_write: false,
            blend: true,
            color_format,
        },
    )
}

/// The vertex ranges of one prepared frame in its slot's buffer.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
struct Prepared {
    /// World lines.
    world: Range<u32>,
    /// See-through lines.
    see_through: Range<u32>,
    /// Screen (NDC) lines.
    screen: Range<u32>,
}

/// One frame slot: its vertex buffer (made on first use) and what was last prepared in it.
#[derive(Default)]
struct Slot<'c> {
    /// The vertices of the slot's frame.
    buffer: Option<HostBuffer<'c>>,
    /// Their ranges.
    prepared: Prepared,
}

/// Draws [`OverlayLines`] into a begun rendering pass: the line pipelines of one colour
/// format and a vertex buffer per frame slot. Borrows the context, so it is dropped (and its
/// objects destroyed) before the context.
pub(crate) struct OverlayRenderer<'c> {
    /// The context everything here was created on.
    ctx: &'c GpuContext,
    /// Both line pipelines.
    pipeline: LinePipeline<'c>,
    /// One per frame in flight.
    slots: Vec<Slot<'c>>,
}

impl std::fmt::Debug for OverlayRenderer<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OverlayRenderer")
            .field("slots", &self.slots.len())
            .finish_non_exhaustive()
    }
}

impl<'c> OverlayRenderer<'c> {
    /// The line pipelines for `color_format` (and `D32_SFLOAT` depth) with `slots` frame
    /// slots (at least one).
    pub(crate) fn new(
        ctx: &'c GpuContext,
        color_format: vk::Format,
        slots: usize,
    ) -> Result<Self, RenderError> {
        let pipeline = LinePipeline::new(ctx, color_format)?;
        Ok(Self {
            ctx,
            pipeline,
            slots: (0..slots.max(1)).map(|_| Slot::default()).collect(),
        })
    }

    /// Uploads `lines` into frame slot `slot` (growing its buffer when needed) for the next
    /// [`OverlayRenderer::record`] of that slot. No pending GPU work may read the slot's
    /// buffer now (see the module docs).
    pub(crate) fn prepare(&mut self, slot: usize, lines: &OverlayLines) -> Result<(), RenderError> {
        let slots = self.slots.len();
        let entry = self.slots.get_mut(slot).ok_or_else(|| {
            RenderError::Geometry(format!("overlay slot {slot} of {slots} slots"))
        })?;
        let count = lines.vertex_count();
        if u32::try_from(count).is_err() {
            return Err(RenderError::Geometry(format!("{count} overlay vertices")));
        }
        let mut floats = Vec::with_capacity(count * LINE_VERTEX_FLOATS);
        let range = |floats: &mut Vec<f32>, vertices: &[LineVertex]| {
            let start = (floats.len() / LINE_VERTEX_FLOATS) as u32;
            for v in vertices {
                floats.extend_from_slice(&v.position.to_array());
                floats.extend_from_slice(&v.color);
            }
            start..start + vertices.len() as u32
        };
        let prepared = Prepared {
            world: range(&mut floats, &lines.world.vertices),
            see_through: range(&mut floats, &lines.see_through.vertices),
            screen: range(&mut floats, &lines.screen.vertices),
        };
        let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
        let needed = bytes.len() as u64;
        if needed > 0 && entry.buffer.as_ref().is_none_or(|b| b.size() < needed) {
            // Dropping the old buffer is safe: the caller guarantees the slot is idle.
            entry.buffer = None;
            entry.buffer = Some(HostBuffer::new(
                self.ctx,
                needed.next_power_of_two(),
                vk::BufferUsageFlags::VERTEX_BUFFER,
                MemoryLocation::CpuToGpu,
                "the overlay vertex buffer",
            )?);
        }
        if let Some(buffer) = &mut entry.buffer {
            buffer.write(&bytes)?;
        }
        entry.prepared = prepared;
        Ok(())
    }

    /// Records the draws of what [`OverlayRenderer::prepare`] last put into `slot`, seen
    /// through `view_proj`, into `cmd`: a primary command buffer of this renderer's device,
    /// recording, inside a rendering pass begun with this renderer's colour format and a
    /// `D32_SFLOAT` depth attachment of `extent`. Sets the viewport and scissor to `extent`
    /// and leaves the line pipeline bound. Nothing is recorded for an empty set or an
    /// unknown slot.
    pub(crate) fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        slot: usize,
        view_proj: &Mat4,
        extent: vk::Extent2D,
    ) {
        debug_assert_eq!(
            device.handle(),
            self.ctx.device().handle(),
            "recording on another device"
        );
        let Some(Slot {
            buffer: Some(buffer),
            prepared,
        }) = self.slots.get(slot)
        else {
            return;
        };
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: extent.width as f32,
            height: extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        let scissor = vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent,
        };
        let draws = [
            (
                self.pipeline.depth_tested(),
                *view_proj,
                1.0,
                prepared.world.start..prepared.see_through.end,
            ),
            (
                self.pipeline.always(),
                *view_proj,
                SEE_THROUGH_ALPHA,
                prepared.see_through.clone(),
            ),
            (
                self.pipeline.always(),
                Mat4::IDENTITY,
                1.0,
                prepared.screen.clone(),
            ),
        ];
        // SAFETY: by this function's contract `cmd` is recording inside a rendering pass
        // whose attachment formats match the pipelines (made for this colour format and
        // D32_SFLOAT), on the device the pipelines and the buffer were created on. The
        // buffer is live (owned by `self`) with vertex-buffer usage and holds every vertex of
        // the ranges (`prepare` wrote them all). Viewport and scissor, the pipelines' dynamic
        // state, are set before drawing; the push constants are the layout's 80 vertex-stage
        // bytes; line width 1.0 is static.
        unsafe {
            device.cmd_set_viewport(cmd, 0, &[viewport]);
            device.cmd_set_scissor(cmd, 0, &[scissor]);
            device.cmd_bind_vertex_buffers(cmd, 0, &[buffer.handle()], &[0]);
            for (pipeline, matrix, opacity, range) in draws {
                if range.is_empty() {
                    continue;
                }
                let push = LinePushConstants {
                    view_proj: matrix,
                    opacity,
                }
                .to_bytes();
                device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline);
                device.cmd_push_constants(
                    cmd,
                    self.pipeline.layout(),
                    vk::ShaderStageFlags::VERTEX,
                    0,
                    &push,
                );
                device.cmd_draw(cmd, range.end - range.start, 1, range.start, 0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::pipeline::COLOR_FORMAT;
    use glam::Vec3;

    fn context() -> GpuContext {
        GpuContext::from_env().unwrap_or_else(|err| panic!("cannot set up Vulkan: {err}"))
    }

    #[test]
    fn pipelines_are_made_for_offscreen_and_swapchain_formats() {
        let ctx = context();
        for format in [COLOR_FORMAT, vk::Format::B8G8R8A8_UNORM] {
            let pipeline = LinePipeline::new(&ctx, format).unwrap();
            assert_ne!(pipeline.depth_tested(), pipeline.always());
        }
        assert_eq!(ctx.validation_errors(), 0);
    }

    #[test]
    fn prepare_lays_the_layers_out_back_to_back_and_grows_the_buffer() {
        let ctx = context();
        let mut overlay = OverlayRenderer::new(&ctx, COLOR_FORMAT, 2).unwrap();
        let mut lines = OverlayLines::new();
        lines.push_line(Vec3::ZERO, Vec3::X, [1.0; 4]);
        lines.see_through.push_octahedron(Vec3::ZERO, 1.0, [1.0; 4]);
        lines.push_screen_rect(glam::Vec2::ZERO, glam::Vec2::ONE, [1.0; 4]);
        overlay.prepare(1, &lines).unwrap();
        assert_eq!(
            overlay.slots[1].prepared,
            Prepared {
                world: 0..2,
                see_through: 2..26,
                screen: 26..34
            }
        );
        assert!(overlay.slots[0].buffer.is_none(), "slot 0 untouched");
        let small = overlay.slots[1].buffer.as_ref().unwrap().size();
        for i in 0..200 {
            lines.push_line(Vec3::ZERO, Vec3::splat(i as f32), [1.0; 4]);
        }
        overlay.prepare(1, &lines).unwrap();
        let grown = overlay.slots[1].buffer.as_ref().unwrap().size();
        assert!(grown > small && grown >= (lines.vertex_count() * 28) as u64);
        let err = overlay.prepare(2, &lines).unwrap_err();
        assert!(matches!(err, RenderError::Geometry(_)), "{err}");
        drop(overlay);
        assert_eq!(ctx.validation_errors(), 0);
    }

    #[test]
    fn push_constants_have_the_shader_layout() {
        let bytes = LinePushConstants {
            view_proj: Mat4::from_cols_array(&std::array::from_fn(|i| i as f32)),
            opacity: 0.35,
        }
        .to_bytes();
        assert_eq!(bytes.len(), 80);
        let float = |i: usize| f32::from_le_bytes(bytes[i * 4..i * 4 + 4].try_into().unwrap());
        assert_eq!(float(5), 5.0, "column-major matrix");
        assert_eq!(float(16), 0.35, "opacity");
    }
}
