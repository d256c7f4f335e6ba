//! [`OffscreenRenderer`]: draws a [`WorldDb`] from a [`Camera`] into an offscreen image, two
//! frames in flight, and reads frames back ([`Image`]) when asked.
//!
//! Geometry. The meshes of all classes and every structure piece (already in world
//! coordinates) live in one shared vertex buffer and one shared index buffer, each mesh at
//! its own offsets; a CPU copy is kept so that [`OffscreenRenderer::add_class`] (the
//! knapsack loading a new OBJ class) and [`OffscreenRenderer::replace_geometry`] can build
//! bigger buffers. The old buffers may still be read by frames in flight, so they go into a
//! deletion queue (`frames.rs`), never dropped under the GPU.
//!
//! Frames. Each frame builds its instance data from the database and a [`FrameInput`]
//! (`batches.rs`: the visible set or frustum culling, highlight flags, the selection's display
//! style) into its slot's instance buffer and records the scene pass (`scene.rs`) into colour
//! (`R8G8B8A8_UNORM`) and depth (`D32_SFLOAT`, reversed) targets shared by both slots (the
//! barriers order one frame's writes after the other's). [`OffscreenRenderer::submit_frame`]
//! only submits: it waits for frame `N − 2`, not for the frame it submits.
//! [`OffscreenRenderer::render_frame`] (and [`OffscreenRenderer::render`]) also copy the
//! colour into a read-back buffer, wait for that frame's fence and return the pixels. The
//! frame's overlay lines ([`FrameInput::overlays`]) are copied into the slot's line buffer
//! (`overlay_pipeline.rs`, one buffer per slot, written after the slot's fence) and drawn in
//! the scene pass after the meshes. The same frame rendered twice on the same device is
//! byte-identical.

use std::time::Instant;

use ash::vk;
use glam::Vec3;
use gpu_allocator::MemoryLocation;

use super::batches::{count, frame_batches, MeshTable};
use super::context::GpuContext;
use super::error::RenderError;
use super::frames::{FramesInFlight, FRAMES_IN_FLIGHT};
use super::image::Image;
use super::overlay_pipeline::OverlayRenderer;
use super::pipeline::{MeshPipelines, PushConstants, COLOR_FORMAT, DEPTH_FORMAT, VERTEX_FLOATS};
use super::resource::{
    copy_to_host_barrier, image_barrier, whole, whole_color_copy, HostBuffer, Image2d,
};
use super::scene::{
    record_scene, to_attachment_barriers, AttachmentTarget, FrameTarget, MeshRange, SceneDraws,
};
use crate::database::{ObjectTable, WorldDb};
use crate::geom::Aabb;
use crate::mesh::MeshData;
use crate::view::Camera;
use crate::view::FrameInput;
use crate::view::Frustum;
use crate::view::OverlayLines;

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

/// Whether the fragment shader must encode sRGB itself: the format stores what it is given.
#[must_use]
pub(crate) fn encode_in_shader(format: vk::Format) -> bool {
    !matches!(
        format,
        vk::Format::R8G8B8A8_SRGB | vk::Format::B8G8R8A8_SRGB | vk::Format::A8B8G8R8_SRGB_PACK32
    )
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
            MemoryLocation::GpuToCpu,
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

/// What a frame drew, and what it cost.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Instances drawn (structure pieces count one each).
    pub instances: u32,
    /// Instances and pieces left out by frustum culling (zero with a visible set).
    pub culled: u32,
    /// Instanced draw calls.
    pub draws: u32,
    /// Triangles drawn, over all instances.
    pub triangles: u64,
    /// Host milliseconds spent building and uploading the instance data, recording and
    /// submitting (not waiting for frame `N − 2`).
    pub cpu_ms: f64,
    /// GPU milliseconds of the rendering pass (timestamps), of the newest frame known to be
    /// complete: this frame after a read-back, else an earlier one; `None` on a device
    /// without timestamps on its graphics queue, or before any frame completed.
    pub gpu_ms: Option<f64>,
}

/// The shared geometry: buffers and the CPU copy they were filled from. The structure pieces
/// have buffers of their own, so structure editing replaces them alone.
struct Geometry<'c> {
    /// The classes' and cars' vertices: position, normal, colour.
    vertices: HostBuffer<'c>,
    /// Their indices, each mesh's relative to its own first vertex.
    indices: HostBuffer<'c>,
    /// The structure pieces' vertices.
    structure_vertices: HostBuffer<'c>,
    /// Their indices.
    structure_indices: HostBuffer<'c>,
    /// The CPU copy of the vertex data.
    vertex_data: Vec<f32>,
    /// The CPU copy of the index data.
    index_data: Vec<u32>,
    /// The mesh of each class.
    classes: Vec<MeshRange>,
    /// The mesh of each structure piece.
    pieces: Vec<MeshRange>,
    /// The world bounds of each structure piece.
    piece_bounds: Vec<Aabb>,
    /// The car mesh of each elevator platform.
    platforms: Vec<MeshRange>,
    /// The local bounds of each car mesh.
    platform_bounds: Vec<Aabb>,
}

impl<'c> Geometry<'c> {
    /// Uploads the classes and structure of `db`.
    fn new(ctx: &'c GpuContext, db: &WorldDb) -> Result<Self, RenderError> {
        let (mut vertex_data, mut index_data) = (Vec::new(), Vec::new());
        let class_meshes: Vec<&MeshData> = db.classes.iter().map(|c| &c.mesh).collect();
        let classes = append_meshes(&mut vertex_data, &mut index_data, &class_meshes)?;
        let car_meshes: Vec<&MeshData> = db.platforms.iter().map(|p| &p.car).collect();
        let platforms = append_meshes(&mut vertex_data, &mut index_data, &car_meshes)?;
        let (vertices, indices) = upload(ctx, &vertex_data, &index_data)?;
        let (structure_vertices, structure_indices, pieces, piece_bounds) =
            upload_structure(ctx, db)?;
        Ok(Self {
            vertices,
            indices,
            structure_vertices,
            structure_indices,
            vertex_data,
            index_data,
            classes,
            pieces,
            piece_bounds,
            platforms,
            platform_bounds: db.platforms.iter().map(|p| p.car.bounds()).collect(),
        })
    }

    /// The meshes as the batches see them.
    fn table(&self) -> MeshTable<'_> {
        MeshTable {
            classes: &self.classes,
            pieces: &self.pieces,
            piece_bounds: &self.piece_bounds,
            platforms: &self.platforms,
            platform_bounds: &self.platform_bounds,
        }
    }
}

/// The structure pieces' buffers, ranges and bounds.
type StructureBuffers<'c> = (HostBuffer<'c>, HostBuffer<'c>, Vec<MeshRange>, Vec<Aabb>);

/// Uploads `db`'s structure pieces into buffers of their own.
fn upload_structure<'c>(
    ctx: &'c GpuContext,
    db: &WorldDb,
) -> Result<StructureBuffers<'c>, RenderError> {
    let (mut vertex_data, mut index_data) = (Vec::new(), Vec::new());
    let piece_meshes: Vec<&MeshData> = db.structure.pieces.iter().map(|p| &p.mesh).collect();
    let mut pieces = append_meshes(&mut vertex_data, &mut index_data, &piece_meshes)?;
    for range in &mut pieces {
        range.structure = true;
    }
    // An empty structure still binds a buffer: one vertex and one index, never drawn.
    if vertex_data.is_empty() {
        vertex_data = vec![0.0; VERTEX_FLOATS];
        index_data = vec![0];
    }
    let (vertices, indices) = upload(ctx, &vertex_data, &index_data)?;
    Ok((vertices, indices, pieces, db.structure.piece_bounds()))
}

/// New vertex and index buffers holding `vertex_data` and `index_data`.
fn upload<'c>(
    ctx: &'c GpuContext,
    vertex_data: &[f32],
    index_data: &[u32],
) -> Result<(HostBuffer<'c>, HostBuffer<'c>), RenderError> {
    let filled = |bytes: Vec<u8>, usage, name| -> Result<HostBuffer<'c>, RenderError> {
        let mut buffer = HostBuffer::new(
            ctx,
            bytes.len() as u64,
            usage,
            MemoryLocation::CpuToGpu,
            name,
        )?;
        buffer.write(&bytes)?;
        Ok(buffer)
    };
    let vertices = filled(
        vertex_data.iter().flat_map(|f| f.to_le_bytes()).collect(),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        "the vertex buffer",
    )?;
    let indices = filled(
        index_data.iter().flat_map(|i| i.to_le_bytes()).collect(),
        vk::BufferUsageFlags::INDEX_BUFFER,
        "the index buffer",
    )?;
    Ok((vertices, indices))
}

/// Renders a world offscreen with two frames in flight; keeps the uploaded geometry, the
/// targets and the frame slots across frames. Borrows the context, so it is dropped (after
/// waiting for its frames) before the context.
pub struct OffscreenRenderer<'c> {
    /// The context everything here was created on.
    ctx: &'c GpuContext,
    /// The two frame slots (command buffers, fences, instance buffers, deletion queues).
    frames: FramesInFlight<'c>,
    /// The targets of the last frame's size.
    target: Option<Target<'c>>,
    /// The shared vertex and index buffers.
    geometry: Geometry<'c>,
    /// Whether instances outside the view frustum are left out (without a visible set).
    frustum_culling: bool,
    /// What the last frame drew.
    stats: FrameStats,
    /// The mesh pipelines, one set per colour format asked for.
    pipelines: Vec<MeshPipelines<'c>>,
    /// The [`WorldDb::structure_epoch`] of the structure meshes uploaded.
    structure_epoch: u64,
    /// The overlay line pipelines and per-slot buffers, one per colour format, made with the
    /// first frame of that format that has overlays.
    overlays: Vec<(vk::Format, OverlayRenderer<'c>)>,
}

impl std::fmt::Debug for OffscreenRenderer<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OffscreenRenderer")
            .field("classes", &self.geometry.classes.len())
            .field("pieces", &self.geometry.pieces.len())
            .field("frames", &self.frames.submitted())
            .finish_non_exhaustive()
    }
}

impl Drop for OffscreenRenderer<'_> {
    fn drop(&mut self) {
        // Every frame must be complete before the buffers, targets and pipelines go.
        if let Err(e) = self.frames.wait_all() {
            eprintln!("walkedit: waiting for the last frames failed: {e}");
            // SAFETY: the device is live; waiting has no other precondition.
            let _ = unsafe { self.ctx.device().device_wait_idle() };
        }
    }
}

/// Where a submitted frame's colour goes after the pass.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Readback {
    /// Stays in the colour target.
    No,
    /// Copied into the read-back buffer.
    Yes,
}

impl<'c> OffscreenRenderer<'c> {
    /// Creates the pipelines and frame slots and uploads the meshes of `db`'s classes and
    /// structure.
    pub fn new(ctx: &'c GpuContext, db: &WorldDb) -> Result<Self, RenderError> {
        let geometry = Geometry::new(ctx, db)?;
        let pipelines = vec![MeshPipelines::new(ctx, COLOR_FORMAT)?];
        let frames = FramesInFlight::new(ctx)?;
        Ok(Self {
            ctx,
            frames,
            target: None,
            geometry,
            frustum_culling: true,
            stats: FrameStats::default(),
            pipelines,
            overlays: Vec::new(),
            structure_epoch: db.structure_epoch,
        })
    }

    /// Turns frustum culling on (the default) or off. Either way the frame is the same; off
    /// draws every instance (when no visible set is given).
    pub fn set_frustum_culling(&mut self, on: bool) {
        self.frustum_culling = on;
    }

    /// What the last frame drew.
    #[must_use]
    pub fn last_frame_stats(&self) -> FrameStats {
        self.stats
    }

    /// Frames submitted so far.
    #[must_use]
    pub fn frames_submitted(&self) -> u64 {
        self.frames.submitted()
    }

    /// Resources waiting in the frames' deletion queues for the frames that may use them.
    #[must_use]
    pub fn pending_deletions(&self) -> usize {
        self.frames.pending_deletions()
    }

    /// Whether [`super::SelectionDisplay::Wireframe`] draws lines on this device (else the
    /// selection is drawn solid).
    #[must_use]
    pub fn wireframe_supported(&self) -> bool {
        self.ctx.wireframe_supported()
    }

    /// Whether frames are timed on the GPU ([`FrameStats::gpu_ms`]).
    #[must_use]
    pub fn gpu_timed(&self) -> bool {
        self.frames.timed()
    }

    /// Adds the mesh of a new class (the next class index, returned): the shared buffers are
    /// rebuilt bigger, the old ones retired until the frames in flight are done with them.
    pub fn add_class(&mut self, mesh: &MeshData) -> Result<usize, RenderError> {
        let (mut vertex_data, mut index_data) = (
            self.geometry.vertex_data.clone(),
            self.geometry.index_data.clone(),
        );
        let range = append_meshes(&mut vertex_data, &mut index_data, &[mesh])?;
        let (vertices, indices) = upload(self.ctx, &vertex_data, &index_data)?;
        let old_vertices = std::mem::replace(&mut self.geometry.vertices, vertices);
        let old_indices = std::mem::replace(&mut self.geometry.indices, indices);
        self.frames.retire((old_vertices, old_indices));
        self.geometry.vertex_data = vertex_data;
        self.geometry.index_data = index_data;
        self.geometry.classes.extend(range);
        Ok(self.geometry.classes.len() - 1)
    }

    /// Adds the meshes of `db`'s classes this renderer does not have yet (classes added at run
    /// time, as `knapsack.load` does); returns how many were added.
    pub fn learn_classes(&mut self, db: &WorldDb) -> Result<usize, RenderError> {
        let known = self.geometry.classes.len();
        for class in db.classes.iter().skip(known) {
            self.add_class(&class.mesh)?;
        }
        Ok(db.classes.len().saturating_sub(known))
    }

    /// Replaces all geometry by `db`'s classes and structure (after structure editing); the
    /// old buffers are retired until the frames in flight are done with them.
    pub fn replace_geometry(&mut self, db: &WorldDb) -> Result<(), RenderError> {
        let geometry = Geometry::new(self.ctx, db)?;
        let old = std::mem::replace(&mut self.geometry, geometry);
        self.frames.retire(old);
        Ok(())
    }

    /// Takes `db`'s structure meshes when they changed since they were uploaded (structure
    /// editing bumped [`WorldDb::structure_epoch`]): the geometry is replaced, the old buffers
    /// retired to the deletion queues, so no frame in flight is stalled. Returns whether it did.
    pub fn sync_structure(&mut self, db: &WorldDb) -> Result<bool, RenderError> {
        if self.structure_epoch == db.structure_epoch {
            return Ok(false);
        }
        let (vertices, indices, pieces, bounds) = upload_structure(self.ctx, db)?;
        let old_vertices = std::mem::replace(&mut self.geometry.structure_vertices, vertices);
        let old_indices = std::mem::replace(&mut self.geometry.structure_indices, indices);
        self.frames.retire((old_vertices, old_indices));
        self.geometry.pieces = pieces;
        self.geometry.piece_bounds = bounds;
        self.structure_epoch = db.structure_epoch;
        Ok(true)
    }

    /// The context the renderer draws with.
    #[must_use]
    pub(crate) fn context(&self) -> &'c GpuContext {
        self.ctx
    }

    /// The frames in flight (a window waits for the frame that used its semaphore).
    pub(crate) fn frames_mut(&mut self) -> &mut FramesInFlight<'c> {
        &mut self.frames
    }

    /// Waits for every frame in flight and empties the deletion queues.
    pub fn wait_idle(&mut self) -> Result<(), RenderError> {
        self.frames.wait_all()
    }

    /// Renders `db` (the world this renderer was made for, its instances as they are now)
    /// from `camera` into a `width`×`height` image and reads it back; nothing selected.
    pub fn render(
        &mut self,
        db: &WorldDb,
        objects: &dyn ObjectTable,
        camera: &Camera,
        width: u32,
        height: u32,
    ) -> Result<Image, RenderError> {
        self.render_frame(db, objects, camera, width, height, &FrameInput::default())
    }

    /// Renders a frame with `input` (visible set, selection, hover, selection display),
    /// waits for it and reads it back.
    pub fn render_frame(
        &mut self,
        db: &WorldDb,
        objects: &dyn ObjectTable,
        camera: &Camera,
        width: u32,
        height: u32,
        input: &FrameInput<'_>,
    ) -> Result<Image, RenderError> {
        self.render_frame_with(db, objects, camera, width, height, input, &mut |_| {})
    }

    /// Renders a frame with `overlays` drawn over the meshes (see [`OverlayLines`] for the
    /// layers and how each is depth tested), nothing selected, and reads it back.
    pub fn render_with_overlays(
        &mut self,
        db: &WorldDb,
        objects: &dyn ObjectTable,
        camera: &Camera,
        width: u32,
        height: u32,
        overlays: &OverlayLines,
    ) -> Result<Image, RenderError> {
        let input = FrameInput {
            overlays: Some(overlays),
            ..FrameInput::default()
        };
        self.render_frame(db, objects, camera, width, height, &input)
    }

    /// [`Self::render_frame`] with `extra` recording more commands inside the scene pass
    /// after the meshes (overlay lines, egui: pipelines made for [`COLOR_FORMAT`] and
    /// [`DEPTH_FORMAT`]; everything they use must outlive the call, which waits).
    // The world is two inputs since objects left the database (`ObjectTable`); the rest
    // are the frame's own. A struct for one call site each would only rename them.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn render_frame_with(
        &mut self,
        db: &WorldDb,
        objects: &dyn ObjectTable,
        camera: &Camera,
        width: u32,
        height: u32,
        input: &FrameInput<'_>,
        extra: &mut dyn FnMut(vk::CommandBuffer),
    ) -> Result<Image, RenderError> {
        let frame = self.submit(
            db,
            objects,
            camera,
            (width, height),
            input,
            Readback::Yes,
            extra,
        )?;
        self.frames.wait_for(frame)?;
        self.stats.gpu_ms = self.gpu_ms();
        let target = self.target.as_ref().expect("made by the frame");
        let pixels = target.readback.read(width as usize * height as usize * 4)?;
        Ok(Image {
            width,
            height,
            pixels,
        })
    }

    /// Submits a frame with `input` without waiting for it (the benchmark's and the
    /// window's path): waits only for the frame two before it. Returns the frame's number.
    pub fn submit_frame(
        &mut self,
        db: &WorldDb,
        objects: &dyn ObjectTable,
        camera: &Camera,
        width: u32,
        height: u32,
        input: &FrameInput<'_>,
    ) -> Result<u64, RenderError> {
        self.submit(
            db,
            objects,
            camera,
            (width, height),
            input,
            Readback::No,
            &mut |_| {},
        )
    }

    /// The GPU time of the newest complete frame, in milliseconds.
    fn gpu_ms(&self) -> Option<f64> {
        self.frames
            .last_gpu_time()
            .map(|t| t.as_secs_f64() * 1000.0)
    }

    /// Checks the size and the world against the renderer's geometry.
    fn check(&self, db: &WorldDb, width: u32, height: u32) -> Result<(), RenderError> {
        let max = self.ctx.limits().max_image_dimension2_d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::ImageSize { width, height, max });
        }
        let (classes, pieces) = (self.geometry.classes.len(), self.geometry.pieces.len());
        if db.classes.len() != classes || db.structure.pieces.len() != pieces {
            return Err(RenderError::Geometry(format!(
                "the renderer has {classes} classes and {pieces} structure pieces, the world has {} and {}",
                db.classes.len(),
                db.structure.pieces.len()
            )));
        }
        let cars = self.geometry.platforms.len();
        if db.platforms.len() != cars {
            return Err(RenderError::Geometry(format!(
                "the renderer has {cars} elevator cars, the world has {}",
                db.platforms.len()
            )));
        }
        Ok(())
    }

    /// Builds, records and submits one frame into the offscreen targets; `extra` records
    /// inside the scene pass after the meshes.
    // The world is two inputs since objects left the database (`ObjectTable`); the rest
    // are the frame's own. A struct for one call site each would only rename them.
    #[allow(clippy::too_many_arguments)]
    fn submit(
        &mut self,
        db: &WorldDb,
        objects: &dyn ObjectTable,
        camera: &Camera,
        (width, height): (u32, u32),
        input: &FrameInput<'_>,
        readback: Readback,
        extra: &mut dyn FnMut(vk::CommandBuffer),
    ) -> Result<u64, RenderError> {
        self.check(db, width, height)?;
        let ctx = self.ctx;
        if self
            .target
            .as_ref()
            .is_none_or(|t| (t.width, t.height) != (width, height))
        {
            let target = Target::new(ctx, width, height)?;
            if let Some(old) = self.target.replace(target) {
                self.frames.retire(old);
            }
        }
        let target = self.target.as_ref().expect("made just above");
        let (color, depth, readback_buffer) = (
            target.color.image(),
            target.depth.image(),
            target.readback.handle(),
        );
        let attachments = AttachmentTarget {
            color_view: target.color.view(),
            color_format: COLOR_FORMAT,
            depth_view: target.depth.view(),
            extent: vk::Extent2D { width, height },
        };
        let device = ctx.device();
        let before = |cmd| {
            let to_attachments = to_attachment_barriers(color, depth);
            // SAFETY: `cmd` records outside a pass; the barriers name live images of this
            // renderer, whole.
            unsafe {
                device.cmd_pipeline_barrier2(
                    cmd,
                    &vk::DependencyInfo::default().image_memory_barriers(&to_attachments),
                );
            }
        };
        let after = |cmd| {
            if readback == Readback::Yes {
                // SAFETY: `cmd` records outside a pass, after the scene pass drew into the
                // colour target; the copy region lies inside the image and the buffer.
                unsafe { record_copy(device, cmd, color, readback_buffer, width, height) };
            }
        };
        let target = FrameTarget {
            attachments,
            before: &before,
            after: &after,
            extra,
            wait: &[],
            signal: &[],
        };
        // SAFETY: the closures record valid commands on this renderer's live targets, which
        // outlive the frame (owned by the renderer, which waits on drop, or retired into a
        // deletion queue when replaced); no semaphores.
        unsafe { self.submit_to_target(db, objects, camera, input, target) }
    }

    /// Builds the frame's instances into the next frame slot, records `target.before`, the
    /// scene pass into `target.attachments` (with `target.extra` inside it) and
    /// `target.after`, and submits with `target`'s semaphores. The swapchain window calls
    /// this with the acquired image; the offscreen frames with their own targets. Pipelines
    /// for a new colour format are made on first use. Returns the frame's number.
    ///
    /// # Safety
    ///
    /// `before` puts the attachments' images into the layouts `record_scene` needs; the
    /// closures record valid commands outside (`before`, `after`) or inside (`extra`) the
    /// pass; the views, images and semaphores stay alive until the frame completes (wait for
    /// it, or retire them with the frames); `db` is the world the geometry came from.
    pub(crate) unsafe fn submit_to_target(
        &mut self,
        db: &WorldDb,
        objects: &dyn ObjectTable,
        camera: &Camera,
        input: &FrameInput<'_>,
        target: FrameTarget<'_>,
    ) -> Result<u64, RenderError> {
        let vk::Extent2D { width, height } = target.attachments.extent;
        self.check(db, width, height)?;
        let started = Instant::now();
        let ctx = self.ctx;
        let format = target.attachments.color_format;
        let pipelines = match self
            .pipelines
            .iter()
            .position(|p| p.color_format() == format)
        {
            Some(index) => index,
            None => {
                self.pipelines.push(MeshPipelines::new(ctx, format)?);
                self.pipelines.len() - 1
            }
        };
        let view_proj = camera.view_projection(width as f32 / height as f32);
        let frustum = self
            .frustum_culling
            .then(|| Frustum::from_view_projection(&view_proj));
        let batches = frame_batches(
            db,
            objects,
            self.geometry.table(),
            input,
            frustum.as_ref(),
            ctx.wireframe_supported(),
        )?;
        let push = PushConstants {
            view_proj,
            eye: camera.eye,
            light_dir: key_light_direction(),
            key: KEY_LIGHT,
            ambient: AMBIENT_LIGHT,
            encode_srgb: encode_in_shader(format),
        };
        let (vertices, indices, structure_vertices, structure_indices) = (
            self.geometry.vertices.handle(),
            self.geometry.indices.handle(),
            self.geometry.structure_vertices.handle(),
            self.geometry.structure_indices.handle(),
        );
        let overlay = match input.overlays {
            Some(lines) if !lines.is_empty() => Some((
                lines,
                match self.overlays.iter().position(|(f, _)| *f == format) {
                    Some(index) => index,
                    None => {
                        let made = OverlayRenderer::new(ctx, format, FRAMES_IN_FLIGHT)?;
                        self.overlays.push((format, made));
                        self.overlays.len() - 1
                    }
                },
            )),
            _ => None,
        };
        let pipelines = &self.pipelines[pipelines];
        let device = ctx.device();

        let waiting = Instant::now();
        // Frame N uses slot N mod 2 (`FramesInFlight::begin`).
        let slot_index = (self.frames.submitted() % FRAMES_IN_FLIGHT as u64) as usize;
        let (slot, cmd) = self.frames.begin()?;
        // Waiting for frame N − 2 is GPU time, not the frame's CPU cost.
        let waited = waiting.elapsed();
        let bytes = batches.bytes();
        let needed = bytes.len() as u64;
        if slot.instances.as_ref().is_none_or(|b| b.size() < needed) {
            // The slot's previous frame is complete (`begin` waited): the old buffer is idle.
            slot.instances = None;
            let made = HostBuffer::new(
                ctx,
                needed.next_power_of_two(),
                vk::BufferUsageFlags::VERTEX_BUFFER,
                MemoryLocation::CpuToGpu,
                "the instance buffer",
            );
            slot.instances = Some(made?);
        }
        let instances = slot.instances.as_mut().expect("made just above");
        instances.write(&bytes)?;
        let scene = SceneDraws {
            pipelines,
            vertices,
            indices,
            structure_vertices,
            structure_indices,
            instances: instances.handle(),
            push,
            passes: &batches.passes,
        };
        // The slot's previous frame is complete (`begin` waited): its line buffer is idle.
        let overlay = match overlay {
            Some((lines, index)) => {
                let renderer = &mut self.overlays[index].1;
                renderer.prepare(slot_index, lines)?;
                Some(&*renderer)
            }
            None => None,
        };
        let extent = target.attachments.extent;
        let outer_extra = target.extra;
        let mut extra = |cmd| {
            if let Some(renderer) = overlay {
                renderer.record(device, cmd, slot_index, &view_proj, extent);
            }
            outer_extra(cmd);
        };
        (target.before)(cmd);
        // SAFETY: `before` put the views' images into the attachment layouts (this function's
        // contract); the pipelines were made for the target's format; the draws lie inside
        // the buffers (`append_meshes`, `frame_batches`, the instance buffer sized to the
        // data); the shared buffers and pipelines outlive the frame (owned by the renderer,
        // which waits on drop, or retired into a deletion queue when replaced).
        // The overlay lines were prepared in this slot's buffer, for this format's pipelines.
        unsafe { record_scene(device, cmd, &target.attachments, &scene, &mut extra) };
        (target.after)(cmd);
        // SAFETY: see the records above; the slot owns the instance buffer until it is
        // reused, after its fence; the semaphores are the caller's (this function's contract).
        let frame = unsafe { self.frames.submit(target.wait, target.signal) }?;
        let (instances_drawn, triangles) = batches
            .passes
            .iter()
            .map(|(_, draws)| count(draws))
            .fold((0, 0), |(i, t), (a, b)| (i + a, t + b));
        self.stats = FrameStats {
            instances: instances_drawn,
            culled: batches.culled,
            draws: batches.passes.iter().map(|(_, d)| d.len() as u32).sum(),
            triangles,
            cpu_ms: started.elapsed().saturating_sub(waited).as_secs_f64() * 1000.0,
            gpu_ms: self.gpu_ms(),
        };
        Ok(frame)
    }
}

/// Records the copy of the colour target into the read-back buffer and the barriers around
/// it (to the copy, and from the copy to host reads after the fence).
///
/// # Safety
///
/// `cmd` records outside a pass; `color` is the renderer's colour target of
/// `width`×`height` in `COLOR_ATTACHMENT_OPTIMAL` after the scene pass, `buffer` its read-back
/// buffer of `width * height * 4` bytes.
unsafe fn record_copy(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    color: vk::Image,
    buffer: vk::Buffer,
    width: u32,
    height: u32,
) {
    type S = vk::PipelineStageFlags2;
    type A = vk::AccessFlags2;
    let to_copy = [image_barrier(
        color,
        whole(vk::ImageAspectFlags::COLOR),
        (S::COLOR_ATTACHMENT_OUTPUT, A::COLOR_ATTACHMENT_WRITE),
        (S::COPY, A::TRANSFER_READ),
        (
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        ),
    )];
    // The previous read-back's copy wrote the buffer too (read by the host since).
    let buffer_before = [vk::BufferMemoryBarrier2::default()
        .src_stage_mask(S::COPY)
        .src_access_mask(A::TRANSFER_WRITE)
        .dst_stage_mask(S::COPY)
        .dst_access_mask(A::TRANSFER_WRITE)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(buffer)
        .offset(0)
        .size(vk::WHOLE_SIZE)];
    let to_host = [copy_to_host_barrier(buffer)];
    let region = whole_color_copy(width, height);
    // SAFETY: this function's contract; the layouts follow the barriers.
    unsafe {
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default()
                .image_memory_barriers(&to_copy)
                .buffer_memory_barriers(&buffer_before),
        );
        device.cmd_copy_image_to_buffer(
            cmd,
            color,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            buffer,
            &[region],
        );
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().buffer_memory_barriers(&to_host),
        );
    }
}

/// Renders one frame of `db` from `camera`: [`OffscreenRenderer::new`] then
/// [`OffscreenRenderer::render`]. Keep a renderer instead to draw many frames.
pub fn render_offscreen(
    ctx: &GpuContext,
    db: &WorldDb,
    objects: &dyn ObjectTable,
    camera: &Camera,
    width: u32,
    height: u32,
) -> Result<Image, RenderError> {
    OffscreenRenderer::new(ctx, db)?.render(db, objects, camera, width, height)
}

/// Appends `meshes` to the interleaved vertex and index arrays; returns each mesh's range.
/// On error (a malformed mesh, or 32-bit offsets exceeded) the arrays are unchanged.
fn append_meshes(
    vertices: &mut Vec<f32>,
    indices: &mut Vec<u32>,
    meshes: &[&MeshData],
) -> Result<Vec<MeshRange>, RenderError> {
    let vertex_count: usize =
        vertices.len() / VERTEX_FLOATS + meshes.iter().map(|m| m.positions.len()).sum::<usize>();
    let index_count: usize = indices.len() + meshes.iter().map(|m| m.indices.len()).sum::<usize>();
    if i32::try_from(vertex_count).is_err() || u32::try_from(index_count).is_err() {
        return Err(RenderError::Geometry(format!(
            "{vertex_count} vertices and {index_count} indices exceed 32-bit offsets"
        )));
    }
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
    }
    vertices.reserve(vertex_count * VERTEX_FLOATS - vertices.len());
    indices.reserve(index_count - indices.len());
    let mut ranges = Vec::with_capacity(meshes.len());
    for mesh in meshes {
        ranges.push(MeshRange {
            first_index: indices.len() as u32,
            index_count: mesh.indices.len() as u32,
            vertex_offset: (vertices.len() / VERTEX_FLOATS) as i32,
            structure: false,
        });
        for ((p, normal), c) in mesh.positions.iter().zip(&mesh.normals).zip(&mesh.colors) {
            vertices.extend_from_slice(&p.to_array());
            vertices.extend_from_slice(&normal.to_array());
            vertices.extend_from_slice(c);
        }
        indices.extend_from_slice(&mesh.indices);
    }
    Ok(ranges)
}
