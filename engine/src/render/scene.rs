//! Recording the scene into a colour + depth attachment, wherever the colour goes.
//!
//! [`record_scene`] records one dynamic-rendering pass — clear, the opaque meshes, then the
//! selection in its display style (transparent or wireframe), then the extra passes of the
//! caller (overlay lines, egui) — into an [`AttachmentTarget`]: any colour view of the format
//! the pipelines were made for, and a depth view. The offscreen renderer passes its own image
//! (and copies it out afterwards); the swapchain window passes the acquired image's view. The
//! caller puts the attachments into `COLOR_ATTACHMENT_OPTIMAL` and `DEPTH_ATTACHMENT_OPTIMAL`
//! before (the contents are cleared, so from `UNDEFINED`) and moves the colour on afterwards
//! (to a copy source or to `PRESENT_SRC_KHR`).

use std::ops::Range;

use ash::vk;

use super::offscreen::CLEAR_COLOR;
use super::pipeline::{MeshPipelines, MeshStyle, PushConstants};
use super::resource::image_barrier;

/// The attachments of one frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AttachmentTarget {
    /// The colour view (`COLOR_ATTACHMENT_OPTIMAL`).
    pub(crate) color_view: vk::ImageView,
    /// Its format: the pipelines must have been made for it.
    pub(crate) color_format: vk::Format,
    /// The depth view (`D32_SFLOAT`, `DEPTH_ATTACHMENT_OPTIMAL`).
    pub(crate) depth_view: vk::ImageView,
    /// The size of both.
    pub(crate) extent: vk::Extent2D,
}

/// Where a frame goes and what the caller records around the scene pass
/// (`OffscreenRenderer::submit_to_target`).
pub(crate) struct FrameTarget<'a> {
    /// The attachments of the pass.
    pub(crate) attachments: AttachmentTarget,
    /// Records before the pass: the barriers into the attachment layouts.
    pub(crate) before: &'a dyn Fn(vk::CommandBuffer),
    /// Records after the pass: a copy out, or the barrier to `PRESENT_SRC_KHR`.
    pub(crate) after: &'a dyn Fn(vk::CommandBuffer),
    /// Records inside the pass after the meshes: overlay lines, egui.
    pub(crate) extra: &'a mut dyn FnMut(vk::CommandBuffer),
    /// Semaphores the submission waits for (the swapchain image's acquisition).
    pub(crate) wait: &'a [vk::SemaphoreSubmitInfo<'a>],
    /// Semaphores the submission signals (rendering finished, for the present).
    pub(crate) signal: &'a [vk::SemaphoreSubmitInfo<'a>],
}

/// Where one mesh lies in the shared vertex and index buffers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct MeshRange {
    /// Its first index in the index buffer.
    pub(crate) first_index: u32,
    /// Its number of indices.
    pub(crate) index_count: u32,
    /// Its first vertex in the vertex buffer (added to each of its indices).
    pub(crate) vertex_offset: i32,
    /// Whether it lies in the structure's buffers (which structure editing replaces alone)
    /// rather than the classes'.
    pub(crate) structure: bool,
}

/// One instanced indexed draw: a mesh and its range of instances in the instance buffer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Draw {
    /// The mesh.
    pub(crate) mesh: MeshRange,
    /// Its instances.
    pub(crate) instances: Range<u32>,
}

/// What [`record_scene`] draws.
pub(crate) struct SceneDraws<'a> {
    /// The pipelines (of the target's colour format).
    pub(crate) pipelines: &'a MeshPipelines<'a>,
    /// The shared vertex buffer of the classes and cars.
    pub(crate) vertices: vk::Buffer,
    /// Their shared index buffer.
    pub(crate) indices: vk::Buffer,
    /// The vertex buffer of the structure pieces.
    pub(crate) structure_vertices: vk::Buffer,
    /// Their index buffer.
    pub(crate) structure_indices: vk::Buffer,
    /// This frame's instance buffer.
    pub(crate) instances: vk::Buffer,
    /// Camera and light.
    pub(crate) push: PushConstants,
    /// The passes in order: a style and its draws (a style the pipelines lack is skipped).
    pub(crate) passes: &'a [(MeshStyle, Vec<Draw>)],
}

/// Records the scene pass into `cmd` (recording, outside a rendering pass): see the module
/// docs. `extra` records more commands inside the same pass after the meshes; it may bind
/// its own pipelines and must leave the pass open.
///
/// # Safety
///
/// `cmd` is in the recording state; the views are live, of images in the layouts named in
/// the module docs, of `target.extent`; `scene.pipelines` were made for
/// `target.color_format`; every draw lies inside the buffers (vertex, index, instance);
/// everything outlives the command buffer's execution.
pub(crate) unsafe fn record_scene(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    target: &AttachmentTarget,
    scene: &SceneDraws<'_>,
    extra: &mut dyn FnMut(vk::CommandBuffer),
) {
    debug_assert_eq!(
        scene.pipelines.color_format(),
        target.color_format,
        "pipelines of another colour format"
    );
    let area = vk::Rect2D {
        offset: vk::Offset2D::default(),
        extent: target.extent,
    };
    let viewport = vk::Viewport {
        x: 0.0,
        y: 0.0,
        width: target.extent.width as f32,
        height: target.extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    let push = scene.push.to_bytes();
    // SAFETY: this function's contract: the buffer records, the views and their layouts are
    // as the pass needs, the pipelines match the colour format and have dynamic viewport and
    // scissor (set before drawing); the push constants are the layout's 112 bytes for both
    // stages and are pushed after each pipeline bind; the draws lie inside the buffers.
    unsafe {
        begin_cleared_pass(device, cmd, target);
        device.cmd_set_viewport(cmd, 0, &[viewport]);
        device.cmd_set_scissor(cmd, 0, &[area]);
        for (style, draws) in scene.passes {
            let Some(pipeline) = scene.pipelines.handle(*style) else {
                continue;
            };
            if draws.is_empty() {
                continue;
            }
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline);
            device.cmd_push_constants(
                cmd,
                scene.pipelines.layout(),
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                0,
                &push,
            );
            let mut bound = None;
            for draw in draws {
                // Each draw's mesh is in the classes' buffers or the structure's.
                if bound != Some(draw.mesh.structure) {
                    let (vertices, indices) = if draw.mesh.structure {
                        (scene.structure_vertices, scene.structure_indices)
                    } else {
                        (scene.vertices, scene.indices)
                    };
                    device.cmd_bind_vertex_buffers(cmd, 0, &[vertices, scene.instances], &[0, 0]);
                    device.cmd_bind_index_buffer(cmd, indices, 0, vk::IndexType::UINT32);
                    bound = Some(draw.mesh.structure);
                }
                device.cmd_draw_indexed(
                    cmd,
                    draw.mesh.index_count,
                    draw.instances.end - draw.instances.start,
                    draw.mesh.first_index,
                    draw.mesh.vertex_offset,
                    draw.instances.start,
                );
            }
        }
    }
    extra(cmd);
    // SAFETY: the pass begun above is still open (`extra`'s contract).
    unsafe { device.cmd_end_rendering(cmd) };
}

/// Begins the rendering pass of a frame on `target`: colour cleared to [`CLEAR_COLOR`] and
/// stored, depth cleared to 0 (the reversed-depth far plane) and not stored.
///
/// # Safety
///
/// `cmd` records outside a pass; the views are live, of images in the attachment layouts,
/// of `target.extent`. The caller ends the pass.
pub(crate) unsafe fn begin_cleared_pass(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    target: &AttachmentTarget,
) {
    let clear = CLEAR_COLOR.map(|c| f32::from(c) / 255.0);
    let color_attachments = [vk::RenderingAttachmentInfo::default()
        .image_view(target.color_view)
        .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::STORE)
        .clear_value(vk::ClearValue {
            color: vk::ClearColorValue { float32: clear },
        })];
    let depth_attachment = vk::RenderingAttachmentInfo::default()
        .image_view(target.depth_view)
        .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::DONT_CARE)
        .clear_value(vk::ClearValue {
            depth_stencil: vk::ClearDepthStencilValue {
                depth: 0.0,
                stencil: 0,
            },
        });
    let rendering = vk::RenderingInfo::default()
        .render_area(vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent: target.extent,
        })
        .layer_count(1)
        .color_attachments(&color_attachments)
        .depth_attachment(&depth_attachment);
    // SAFETY: this function's contract.
    unsafe { device.cmd_begin_rendering(cmd, &rendering) };
}

/// Barriers that put a colour image and a depth image (both single-level 2D) into the
/// attachment layouts from `UNDEFINED` (their contents are cleared), after the previous
/// frame's colour writes, its copy out of the colour image and its depth tests.
pub(crate) fn to_attachment_barriers(
    color: vk::Image,
    depth: vk::Image,
) -> [vk::ImageMemoryBarrier2<'static>; 2] {
    type S = vk::PipelineStageFlags2;
    type A = vk::AccessFlags2;
    let barrier = |image, aspect, src_stage, src_access, dst_stage, dst_access, new| {
        image_barrier(
            image,
            super::resource::whole(aspect),
            (src_stage, src_access),
            (dst_stage, dst_access),
            (vk::ImageLayout::UNDEFINED, new),
        )
    };
    let tests = S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS;
    [
        barrier(
            color,
            vk::ImageAspectFlags::COLOR,
            S::COLOR_ATTACHMENT_OUTPUT | S::COPY,
            A::COLOR_ATTACHMENT_WRITE,
            S::COLOR_ATTACHMENT_OUTPUT,
            A::COLOR_ATTACHMENT_WRITE | A::COLOR_ATTACHMENT_READ,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        ),
        barrier(
            depth,
            vk::ImageAspectFlags::DEPTH,
            tests,
            A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            tests,
            A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
        ),
    ]
}
