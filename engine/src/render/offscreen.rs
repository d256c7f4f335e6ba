//! [`OffscreenRenderer`]: draws a [`WorldDb`] from a [`Camera`] into an offscreen image and
//! reads it back ([`Image`]).
//!
//! Geometry is uploaded once, when the renderer is made: the meshes of all classes, then every
//! structure piece (already in world coordinates), into one shared vertex buffer and one
//! shared index buffer, each mesh at its own offsets. Every frame rebuilds the instance buffer
//! from the database's instances, grouped by class in database order (model matrix, normal
//! matrix, tint; structure pieces get the identity), leaving out what lies outside the view
//! frustum ([`Frustum`], by `Instance::bounds`; a stopgap until the visibility system hands in
//! the visible set; [`OffscreenRenderer::set_frustum_culling`]), and records one instanced indexed draw
//! per mesh that has instances, with dynamic rendering into colour (`R8G8B8A8_UNORM`) and
//! depth (`D32_SFLOAT`, reversed) targets, then the frame's overlay lines, if any
//! ([`OffscreenRenderer::render_with_overlays`], drawn by `overlay_pipeline.rs`). The colour
//! image is then copied to a host buffer.
//! One frame is in flight at a time: [`OffscreenRenderer::render`] waits for its fence, so the
//! host may change every buffer between frames. The same frame rendered twice on the same
//! device is byte-identical.

use std::ops::Range;

use ash::vk;
use glam::{Affine3A, Mat3, Vec3};

use super::camera::Camera;
use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::frustum::Frustum;
use super::image::Image;
use super::overlay::OverlayLines;
use super::overlay_pipeline::OverlayRenderer;
use super::pipeline::{
    MeshPipeline, PushConstants, COLOR_FORMAT, DEPTH_FORMAT, INSTANCE_FLOATS, VERTEX_FLOATS,
};
use super::resource::{copy_to_host_barrier, whole, whole_color_copy, HostBuffer, Image2d};
use super::submit::submit_and_wait;
use crate::database::WorldDb;
use crate::geom::Aabb;
use crate::mesh::MeshData;

/// The colour of pixels where nothing is drawn (RGBA8, as stored in the image).
pub const CLEAR_COLOR: [u8; 4] = [150, 170, 195, 255];

/// The unit direction towards the key light: from above, slightly off the axes, so walls
/// facing ±X and ±Y get four different shades.
#[must_use]
pub fn key_light_direction() -> Vec3 {
    Vec3::new(0.35, 0.55, 0.76).normalize()
}

/// Strength of the key light.
const KEY_LIGHT: f32 = 0.65;

/// Strength of the ambient light.
const AMBIENT_LIGHT: f32 = 0.35;

/// Where one mesh lies in the shared vertex and index buffers.
#[derive(Clone, Copy, Debug)]
struct MeshRange {
    /// Its first index in the index buffer.
    first_index: u32,
    /// Its number of indices.
    index_count: u32,
    /// Its first vertex in the vertex buffer (added to each of its indices).
    vertex_offset: i32,
}

/// The colour and depth targets of one size, and the buffer the colour is read back into.
struct Target<'c> {
    /// The colour attachment (also the copy source).
    color: Image2d<'c>,
    /// The depth attachment.
    depth: Image2d<'c>,
    /// Host memory the colour is copied into.
    readback: HostBuffer<'c>,
    /// Width in pixels.
    width: u32,
    /// Height in pixels.
    height: u32,
}

impl<'c> Target<'c> {
    /// Targets of `width`×`height` (already checked against the device's limits).
    fn new(ctx: &'c GpuContext, width: u32, height: u32) -> Result<Self, RenderError> {
        let color = Image2d::new(
            ctx,
            width,
            height,
            COLOR_FORMAT,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            vk::ImageAspectFlags::COLOR,
            "the colour target",
        )?;
        let depth = Image2d::new(
            ctx,
            width,
            height,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            vk::ImageAspectFlags::DEPTH,
            "the depth target",
        )?;
        let readback = HostBuffer::new(
            ctx,
            u64::from(width) * u64::from(height) * 4,
            vk::BufferUsageFlags::TRANSFER_DST,
            vk::MemoryPropertyFlags::HOST_CACHED,
            "the readback buffer",
        )?;
        Ok(Self {
            color,
            depth,
            readback,
            width,
            height,
        })
    }
}

/// What the last frame drew.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Instances drawn (structure pieces count one each).
    pub instances: u32,
    /// Instances left out by frustum culling.
    pub culled: u32,
    /// Instanced draw calls.
    pub draws: u32,
    /// Triangles drawn, over all instances.
    pub triangles: u64,
}

/// Renders a world offscreen; keeps the uploaded geometry, the targets and the instance
/// buffer across frames. Borrows the context, so it is dropped (and its objects destroyed)
/// before the context.
pub struct OffscreenRenderer<'c> {
    /// The context everything here was created on.
    ctx: &'c GpuContext,
    /// The targets of the last frame's size.
    target: Option<Target<'c>>,
    /// Per-instance data of the last frame (grown on demand).
    instances: Option<HostBuffer<'c>>,
    /// All vertices: position, normal, colour.
    vertices: HostBuffer<'c>,
    /// All indices, each mesh's relative to its own first vertex.
    indices: HostBuffer<'c>,
    /// The classes' meshes (one per class, in order), then the structure pieces'.
    meshes: Vec<MeshRange>,
    /// The number of classes of the world the geometry came from.
    class_count: usize,
    /// The world bounds of each structure piece.
    piece_bounds: Vec<Aabb>,
    /// Whether instances outside the view frustum are left out.
    frustum_culling: bool,
    /// What the last frame drew.
    stats: FrameStats,
    /// The lit-mesh pipeline.
    pipeline: MeshPipeline<'c>,
    /// The overlay line pipelines and buffer, made with the first frame that has overlays.
    overlay: Option<OverlayRenderer<'c>>,
}

impl std::fmt::Debug for OffscreenRenderer<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OffscreenRenderer")
            .field("meshes", &self.meshes.len())
            .field("classes", &self.class_count)
            .finish_non_exhaustive()
    }
}

impl<'c> OffscreenRenderer<'c> {
    /// Creates the pipeline and uploads the meshes of `db`'s classes and structure.
    pub fn new(ctx: &'c GpuContext, db: &WorldDb) -> Result<Self, RenderError> {
        let meshes: Vec<&MeshData> = db
            .classes
            .iter()
            .map(|class| &class.mesh)
            .chain(db.structure.pieces.iter().map(|piece| &piece.mesh))
            .collect();
        let (vertex_floats, index_data, ranges) = pack_meshes(&meshes)?;
        let device = ctx.device();
        let vertex_bytes = floats_to_bytes(&vertex_floats);
        let index_bytes: Vec<u8> = index_data.iter().flat_map(|i| i.to_le_bytes()).collect();
        let vertices = HostBuffer::new(
            ctx,
            vertex_bytes.len() as u64,
            vk::BufferUsageFlags::VERTEX_BUFFER,
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
            "the vertex buffer",
        )?;
        vertices.write(device, &vertex_bytes)?;
        let indices = HostBuffer::new(
            ctx,
            index_bytes.len() as u64,
            vk::BufferUsageFlags::INDEX_BUFFER,
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
            "the index buffer",
        )?;
        indices.write(device, &index_bytes)?;
        let pipeline = MeshPipeline::new(ctx)?;
        Ok(Self {
            ctx,
            target: None,
            instances: None,
            vertices,
            indices,
            meshes: ranges,
            class_count: db.classes.len(),
            piece_bounds: db
                .structure
                .pieces
                .iter()
                .map(|p| p.mesh.bounds())
                .collect(),
            frustum_culling: true,
            stats: FrameStats::default(),
            pipeline,
            overlay: None,
        })
    }

    /// Turns frustum culling on (the default) or off. Either way the frame is the same; off
    /// draws every instance.
    pub fn set_frustum_culling(&mut self, on: bool) {
        self.frustum_culling = on;
    }

    /// What the last frame drew.
    #[must_use]
    pub fn last_frame_stats(&self) -> FrameStats {
        self.stats
    }

    /// Renders `db` (the world this renderer was made for, its instances as they are now)
    /// from `camera` into a `width`×`height` image and reads it back.
    pub fn render(
        &mut self,
        db: &WorldDb,
        camera: &Camera,
        width: u32,
        height: u32,
    ) -> Result<Image, RenderError> {
        self.render_frame(db, camera, width, height, None)
    }

    /// Like [`OffscreenRenderer::render`], with `overlays` drawn over the meshes (see
    /// [`OverlayLines`] for the layers and how each is depth tested).
    pub fn render_with_overlays(
        &mut self,
        db: &WorldDb,
        camera: &Camera,
        width: u32,
        height: u32,
        overlays: &OverlayLines,
    ) -> Result<Image, RenderError> {
        self.render_frame(db, camera, width, height, Some(overlays))
    }

    /// One frame, with overlay lines when given.
    fn render_frame(
        &mut self,
        db: &WorldDb,
        camera: &Camera,
        width: u32,
        height: u32,
        overlays: Option<&OverlayLines>,
    ) -> Result<Image, RenderError> {
        let ctx = self.ctx;
        let max = ctx.limits().max_image_dimension2_d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::ImageSize { width, height, max });
        }
        if db.classes.len() != self.class_count
            || db.structure.pieces.len() + self.class_count != self.meshes.len()
        {
            return Err(RenderError::Geometry(format!(
                "the renderer was made for {} classes and {} structure pieces, the world has {} and {}",
                self.class_count,
                self.meshes.len() - self.class_count,
                db.classes.len(),
                db.structure.pieces.len()
            )));
        }
        let view_proj = camera.view_projection(width as f32 / height as f32);
        let frustum = self
            .frustum_culling
            .then(|| Frustum::from_view_projection(&view_proj));
        let FrameInstances {
            floats,
            batches,
            culled,
        } = instance_data(db, &self.piece_bounds, frustum.as_ref())?;
        let instance_bytes = floats_to_bytes(&floats);
        let needed = instance_bytes.len() as u64;
        if self.instances.as_ref().is_none_or(|b| b.size() < needed) {
            // Dropping the old buffer is safe: no frame is in flight between calls.
            self.instances = None;
            self.instances = Some(HostBuffer::new(
                ctx,
                needed.next_power_of_two(),
                vk::BufferUsageFlags::VERTEX_BUFFER,
                vk::MemoryPropertyFlags::DEVICE_LOCAL,
                "the instance buffer",
            )?);
        }
        let instances = self.instances.as_ref().expect("made just above");
        instances.write(ctx.device(), &instance_bytes)?;

        if self
            .target
            .as_ref()
            .is_none_or(|t| (t.width, t.height) != (width, height))
        {
            self.target = None;
            self.target = Some(Target::new(ctx, width, height)?);
        }
        let target = self.target.as_ref().expect("made just above");
        let push = PushConstants {
            view_proj,
            eye: camera.eye,
            light_dir: key_light_direction(),
            key: KEY_LIGHT,
            ambient: AMBIENT_LIGHT,
        };
        let draws: Vec<(MeshRange, Range<u32>)> = self
            .meshes
            .iter()
            .zip(batches)
            .filter(|(mesh, batch)| mesh.index_count > 0 && !batch.is_empty())
            .map(|(mesh, batch)| (*mesh, batch))
            .collect();
        self.stats = FrameStats {
            instances: draws.iter().map(|(_, b)| b.len() as u32).sum(),
            culled,
            draws: draws.len() as u32,
            triangles: draws
                .iter()
                .map(|(m, b)| u64::from(m.index_count / 3) * b.len() as u64)
                .sum(),
        };
        if overlays.is_some() && self.overlay.is_none() {
            self.overlay = Some(OverlayRenderer::new(ctx, COLOR_FORMAT, 1)?);
        }
        let overlay = match (overlays, self.overlay.as_mut()) {
            (Some(lines), Some(renderer)) => {
                renderer.prepare(0, lines)?;
                Some(&*renderer)
            }
            _ => None,
        };
        let frame = Frame {
            target,
            pipeline: &self.pipeline,
            overlay,
            vertices: self.vertices.handle(),
            indices: self.indices.handle(),
            instances: instances.handle(),
            push,
            draws: &draws,
        };
        // SAFETY: everything the frame's commands use (target, pipeline, buffers) is owned by
        // `self` or borrowed by `frame` and outlives the call.
        unsafe { submit_and_wait(ctx, |cmd| record(ctx.device(), cmd, &frame)) }?;
        let pixels = target
            .readback
            .read(ctx.device(), width as usize * height as usize * 4)?;
        Ok(Image {
            width,
            height,
            pixels,
        })
    }
}

/// Renders one frame of `db` from `camera`: [`OffscreenRenderer::new`] then
/// [`OffscreenRenderer::render`]. Keep a renderer instead to draw many frames.
pub fn render_offscreen(
    ctx: &GpuContext,
    db: &WorldDb,
    camera: &Camera,
    width: u32,
    height: u32,
) -> Result<Image, RenderError> {
    OffscreenRenderer::new(ctx, db)?.render(db, camera, width, height)
}

/// The bytes of `floats`, little-endian (the GPU's byte order on every supported host).
fn floats_to_bytes(floats: &[f32]) -> Vec<u8> {
    floats.iter().flat_map(|f| f.to_le_bytes()).collect()
}

/// Interleaved vertices, indices and each mesh's range in them.
type Packed = (Vec<f32>, Vec<u32>, Vec<MeshRange>);

/// Packs `meshes` into one vertex and one index array.
fn pack_meshes(meshes: &[&MeshData]) -> Result<Packed, RenderError> {
    let vertex_count: usize = meshes.iter().map(|m| m.positions.len()).sum();
    let index_count: usize = meshes.iter().map(|m| m.indices.len()).sum();
    let too_large = || {
        RenderError::Geometry(format!(
            "{vertex_count} vertices and {index_count} indices exceed 32-bit offsets"
        ))
    };
    if i32::try_from(vertex_count).is_err() || u32::try_from(index_count).is_err() {
        return Err(too_large());
    }
    let mut vertices = Vec::with_capacity(vertex_count * VERTEX_FLOATS);
    let mut indices = Vec::with_capacity(index_count);
    let mut ranges = Vec::with_capacity(meshes.len());
    for (number, mesh) in meshes.iter().enumerate() {
        let n = mesh.positions.len();
        if mesh.normals.len() != n || mesh.colors.len() != n {
            return Err(RenderError::Geometry(format!(
                "mesh {number} has {n} positions, {} normals and {} colours",
                mesh.normals.len(),
                mesh.colors.len()
            )));
        }
        if let Some(bad) = mesh.indices.iter().find(|&&i| i as usize >= n) {
            return Err(RenderError::Geometry(format!(
                "mesh {number} has index {bad} but only {n} vertices"
            )));
        }
        ranges.push(MeshRange {
            first_index: indices.len() as u32,
            index_count: mesh.indices.len() as u32,
            vertex_offset: (vertices.len() / VERTEX_FLOATS) as i32,
        });
        for ((p, normal), c) in mesh.positions.iter().zip(&mesh.normals).zip(&mesh.colors) {
            vertices.extend_from_slice(&p.to_array());
            vertices.extend_from_slice(&normal.to_array());
            vertices.extend_from_slice(c);
        }
        indices.extend_from_slice(&mesh.indices);
    }
    Ok((vertices, indices, ranges))
}

/// Appends an instance's model matrix, normal matrix and tint to `out`.
fn push_instance(out: &mut Vec<f32>, placement: &Affine3A, tint: [f32; 4]) {
    let linear = Mat3::from(placement.matrix3);
    let normal = if linear.determinant().abs() > f32::MIN_POSITIVE {
        linear.inverse().transpose()
    } else {
        linear
    };
    out.extend_from_slice(&glam::Mat4::from(*placement).to_cols_array());
    for column in [normal.x_axis, normal.y_axis, normal.z_axis] {
        out.extend_from_slice(&column.extend(0.0).to_array());
    }
    out.extend_from_slice(&tint);
}

/// The instances of one frame.
struct FrameInstances {
    /// Their data, [`INSTANCE_FLOATS`] each.
    floats: Vec<f32>,
    /// For each mesh (classes, then structure pieces) the range of its instances.
    batches: Vec<Range<u32>>,
    /// How many the frustum left out.
    culled: u32,
}

/// The instance data of a frame; for each mesh (classes, then the structure pieces with
/// `piece_bounds`) the range of its instances in it; and how many instances `frustum` culled.
fn instance_data(
    db: &WorldDb,
    piece_bounds: &[Aabb],
    frustum: Option<&Frustum>,
) -> Result<FrameInstances, RenderError> {
    let classes = db.classes.len();
    let visible = |bounds: &Aabb| frustum.is_none_or(|f| f.intersects(bounds));
    let mut by_class: Vec<Vec<usize>> = vec![Vec::new(); classes];
    let mut culled = 0u32;
    for (index, instance) in db.instances.iter().enumerate() {
        let list = by_class.get_mut(instance.class).ok_or_else(|| {
            RenderError::Geometry(format!(
                "instance {:?} is of class {} but the world has {classes} classes",
                instance.name, instance.class
            ))
        })?;
        if visible(&instance.bounds) {
            list.push(index);
        } else {
            culled += 1;
        }
    }
    let total = db.instances.len() + piece_bounds.len();
    if u32::try_from(total).is_err() {
        return Err(RenderError::Geometry(format!("{total} instances")));
    }
    let mut floats = Vec::with_capacity(total * INSTANCE_FLOATS);
    let mut batches = Vec::with_capacity(classes + piece_bounds.len());
    let white = [1.0; 4];
    for list in &by_class {
        let first = (floats.len() / INSTANCE_FLOATS) as u32;
        for &index in list {
            push_instance(&mut floats, &db.instances[index].placement, white);
        }
        batches.push(first..first + list.len() as u32);
    }
    for bounds in piece_bounds {
        let first = (floats.len() / INSTANCE_FLOATS) as u32;
        if visible(bounds) {
            push_instance(&mut floats, &Affine3A::IDENTITY, white);
            batches.push(first..first + 1);
        } else {
            culled += 1;
            batches.push(first..first);
        }
    }
    Ok(FrameInstances {
        floats,
        batches,
        culled,
    })
}

/// What one frame draws and where.
struct Frame<'a, 'c> {
    /// The targets and readback buffer.
    target: &'a Target<'c>,
    /// The mesh pipeline.
    pipeline: &'a MeshPipeline<'c>,
    /// The overlay lines of this frame, prepared in slot 0.
    overlay: Option<&'a OverlayRenderer<'c>>,
    /// The shared vertex buffer.
    vertices: vk::Buffer,
    /// The shared index buffer.
    indices: vk::Buffer,
    /// This frame's instance buffer.
    instances: vk::Buffer,
    /// Camera and light.
    push: PushConstants,
    /// One instanced draw per mesh: its range and its instances.
    draws: &'a [(MeshRange, Range<u32>)],
}

/// Records the frame: layout transitions, the rendering pass with its draws, the copy of the
/// colour image into the readback buffer.
fn record(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    frame: &Frame<'_, '_>,
) -> Result<(), RenderError> {
    type S = vk::PipelineStageFlags2;
    type A = vk::AccessFlags2;
    type L = vk::ImageLayout;
    let target = frame.target;
    let (width, height) = (target.width, target.height);
    let color_range = whole(vk::ImageAspectFlags::COLOR);
    let depth_range = whole(vk::ImageAspectFlags::DEPTH);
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
    // The previous frame's copy read the colour image and its tests wrote depth: both are
    // discarded (UNDEFINED), but the writes must not overtake those accesses.
    let to_attachments = [
        barrier(
            target.color.image(),
            color_range,
            S::COPY,
            A::NONE,
            S::COLOR_ATTACHMENT_OUTPUT,
            A::COLOR_ATTACHMENT_WRITE,
            L::UNDEFINED,
            L::COLOR_ATTACHMENT_OPTIMAL,
        ),
        barrier(
            target.depth.image(),
            depth_range,
            S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
            A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
            A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            L::UNDEFINED,
            L::DEPTH_ATTACHMENT_OPTIMAL,
        ),
    ];
    let to_copy = [barrier(
        target.color.image(),
        color_range,
        S::COLOR_ATTACHMENT_OUTPUT,
        A::COLOR_ATTACHMENT_WRITE,
        S::COPY,
        A::TRANSFER_READ,
        L::COLOR_ATTACHMENT_OPTIMAL,
        L::TRANSFER_SRC_OPTIMAL,
    )];
    let to_host = [copy_to_host_barrier(target.readback.handle())];

    let clear = CLEAR_COLOR.map(|c| f32::from(c) / 255.0);
    let color_attachments = [vk::RenderingAttachmentInfo::default()
        .image_view(target.color.view())
        .image_layout(L::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::STORE)
        .clear_value(vk::ClearValue {
            color: vk::ClearColorValue { float32: clear },
        })];
    let depth_attachment = vk::RenderingAttachmentInfo::default()
        .image_view(target.depth.view())
        .image_layout(L::DEPTH_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::DONT_CARE)
        .clear_value(vk::ClearValue {
            // Reversed depth: 0 is infinitely far.
            depth_stencil: vk::ClearDepthStencilValue {
                depth: 0.0,
                stencil: 0,
            },
        });
    let area = vk::Rect2D {
        offset: vk::Offset2D::default(),
        extent: vk::Extent2D { width, height },
    };
    let rendering = vk::RenderingInfo::default()
        .render_area(area)
        .layer_count(1)
        .color_attachments(&color_attachments)
        .depth_attachment(&depth_attachment);
    let viewport = vk::Viewport {
        x: 0.0,
        y: 0.0,
        width: width as f32,
        height: height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    let region = whole_color_copy(width, height);
    let push = frame.push.to_bytes();
    let begin =
        vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    // SAFETY: `cmd` was freshly allocated from a pool of this device (initial state; the pool
    // is externally synchronised because `GpuContext` is not `Sync`). Every image, view and
    // buffer is live, bound to memory and created with the usage its command needs
    // (colour/depth attachment and transfer source; vertex, index and transfer destination
    // buffers); the layouts follow the barriers; the pipeline was made for these attachment
    // formats with dynamic viewport and scissor, both set before drawing; the push constants
    // are the layout's 112 bytes for both stages; each draw's index range and vertex offset
    // lie inside the shared buffers (`pack_meshes`) and its instance range inside the
    // instance buffer (`instance_data`); the copy region lies inside image and buffer. The
    // overlay's lines are recorded inside the pass, whose formats its pipelines were made for
    // (`COLOR_FORMAT`, `DEPTH_FORMAT`).
    unsafe {
        device
            .begin_command_buffer(cmd, &begin)
            .vk("vkBeginCommandBuffer")?;
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_attachments),
        );
        device.cmd_begin_rendering(cmd, &rendering);
        device.cmd_bind_pipeline(
            cmd,
            vk::PipelineBindPoint::GRAPHICS,
            frame.pipeline.handle(),
        );
        device.cmd_set_viewport(cmd, 0, &[viewport]);
        device.cmd_set_scissor(cmd, 0, &[area]);
        device.cmd_push_constants(
            cmd,
            frame.pipeline.layout(),
            vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
            0,
            &push,
        );
        if !frame.draws.is_empty() {
            device.cmd_bind_vertex_buffers(cmd, 0, &[frame.vertices, frame.instances], &[0, 0]);
            device.cmd_bind_index_buffer(cmd, frame.indices, 0, vk::IndexType::UINT32);
            for (mesh, instances) in frame.draws {
                device.cmd_draw_indexed(
                    cmd,
                    mesh.index_count,
                    instances.end - instances.start,
                    mesh.first_index,
                    mesh.vertex_offset,
                    instances.start,
                );
            }
        }
        if let Some(overlay) = frame.overlay {
            overlay.record(device, cmd, 0, &frame.push.view_proj, area.extent);
        }
        device.cmd_end_rendering(cmd);
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_copy),
        );
        device.cmd_copy_image_to_buffer(
            cmd,
            target.color.image(),
            L::TRANSFER_SRC_OPTIMAL,
            target.readback.handle(),
            &[region],
        );
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().buffer_memory_barriers(&to_host),
        );
        device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
    }
    Ok(())
}
