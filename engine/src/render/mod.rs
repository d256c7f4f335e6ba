//! The Vulkan wrapper: the only module of WalkEdit that touches `ash` (DESIGN §1, §8).
//!
//! Design. [`GpuContext`] owns every long-lived Vulkan object (loader, instance, debug
//! messenger, device, graphics queue, command pool) and states, once, the safety contract the
//! rest of the module builds on. Short-lived objects are held by small RAII guards borrowed from
//! the context, so they are destroyed on every path, errors included. Every failing
//! `vk::Result` becomes a [`RenderError`] naming the Vulkan call. WalkEdit targets Vulkan 1.3
//! (synchronization2 barriers and submits; dynamic rendering once pipelines arrive).
//!
//! Devices. A discrete GPU is preferred, then an integrated one, then a CPU implementation
//! (Mesa lavapipe, what tests and machines without a GPU run on). `WALKEDIT_DEVICE=<substring>`
//! picks a device by name instead. Validation (`VK_LAYER_KHRONOS_validation`, with
//! synchronization validation) is on in debug builds and with `WALKEDIT_VALIDATION=1`, when the
//! layer is installed; the errors it reports are counted ([`GpuContext::validation_errors`]).
//!
//! Memory. Every buffer and image is placed by `gpu-allocator` (the context's allocator,
//! shared with egui); host-visible memory stays mapped, so uploads are plain copies.
//!
//! Drawing. [`OffscreenRenderer`] draws a world database from a [`Camera`] with lit-mesh
//! pipelines (dynamic rendering; shaders compiled from `shaders/` by naga at build time),
//! made per colour format. Classes and structure live in shared vertex and index buffers;
//! each frame draws the visible set (a [`FrameInput`] from the visibility system, or frustum
//! culling without one) instanced per class, with per-instance highlight flags
//! ([`InstanceFlags`]: hovered objects drawn lighter) and the selection shown solid,
//! transparent, as wireframe or only as its box ([`SelectionDisplay`], thesis §2.3.3). Two
//! frames are in flight: each slot owns its command buffer, fence, timestamp queries,
//! instance buffer and a deletion queue, so replacing geometry ([`OffscreenRenderer::add_class`])
//! or deleting objects that an in-flight frame still draws is safe (thesis §3.5).
//! [`OffscreenRenderer::submit_frame`] only submits; [`OffscreenRenderer::render_frame`]
//! waits for its frame and reads it back as an [`Image`], which [`write_png`] stores;
//! [`render_offscreen`] does one frame. The scene pass records into any colour + depth
//! attachment with a hook for extra passes inside it (overlay lines, egui), so a swapchain
//! window records the same pass into its images. [`FrameStats`] gives what a frame drew
//! and its CPU and GPU milliseconds. The smoke test [`clear_and_read_back`] clears an image
//! and reads it back, without shaders.
//!
//! Overlays. [`crate::view::OverlayLines`] collects the lines drawn over a frame (hover and selection
//! boxes, the selection-point octahedron, hint lines, the portal debug view) on the CPU;
//! [`overlays_for`] builds the editor's standard set. A line pipeline draws them after the
//! meshes, in the same pass ([`OffscreenRenderer::render_with_overlays`]).
//!
//! ```no_run
//! use glam::Vec3;
//! use walkedit_engine::database::load_generated;
//! use walkedit_engine::generate::{generate, Preset};
//! use walkedit_engine::progress::Silent;
//! use walkedit_engine::render::{write_png, GpuContext, OffscreenRenderer};
//! use walkedit_engine::view::Camera;
//!
//! let (db, _) = load_generated(&generate(Preset::Room, 1), &mut Silent).unwrap();
//! let ctx = GpuContext::from_env()?;
//! let mut renderer = OffscreenRenderer::new(&ctx, &db)?;
//! let camera = Camera::new(Vec3::new(1.0, 1.0, 1.6), 30.0, -10.0);
//! let frame = renderer.render(&db, &db.instances, &camera, 1280, 720)?;
//! write_png("/tmp/room.png".as_ref(), &frame).unwrap();
//! # Ok::<(), walkedit_engine::render::RenderError>(())
//! ```
//!
//! Windows. [`GpuContext::with_presentation`] makes a context that can also present to the
//! windows of a display (surface extensions, `VK_KHR_swapchain`); [`WindowRenderer`] owns a
//! window's [`Surface`], its swapchain (recreated on resize, out-of-date and suboptimal; a
//! minimised window skips frames) and its semaphores, and presents the scene renderer's
//! frames ([`WindowRenderer::draw_scene`]: meshes, overlay lines and egui ([`EguiFrame`]) in
//! one pass into the acquired image, with the scene renderer's frames in flight).
//! [`OffscreenEgui`] draws egui frames into an offscreen image instead.
//!
//! ```no_run
//! use walkedit_engine::render::{clear_and_read_back, GpuContext};
//!
//! let ctx = GpuContext::from_env()?;
//! let pixels = clear_and_read_back(&ctx, 4, 4, [1.0, 0.0, 0.0, 1.0])?;
//! assert_eq!(&pixels[..4], &[255, 0, 0, 255]);
//! # Ok::<(), walkedit_engine::render::RenderError>(())
//! ```
//!
//! The context is `Send` but not `Sync` (its queue and command pool need external
//! synchronisation):
//!
//! ```compile_fail
//! fn shared<T: Sync>() {}
//! shared::<walkedit_engine::render::GpuContext>();
//! ```

mod batches;
mod context;
mod deletion;
mod device;
mod egui_pass;
mod error;
mod frames;
mod guard;
mod image;
mod instance;
mod offscreen;
mod overlay_pipeline;
mod pipeline;
mod resource;
mod scene;
mod shaders;
mod smoke;
mod submit;
mod surface;
mod swapchain;
mod validation;
mod window;

pub use context::{GpuContext, GpuOptions};
pub use egui_pass::{render_egui_offscreen, EguiFrame, OffscreenEgui, EGUI_CLEAR_COLOR};
pub use error::{RenderError, INSTALL_HINT};
pub use image::{read_png, write_png, Image};
pub use instance::{describe_devices, validation_layer_available};
pub use offscreen::{
    key_light_direction, render_offscreen, FrameStats, OffscreenRenderer, CLEAR_COLOR,
};
pub use pipeline::InstanceFlags;
pub use smoke::clear_and_read_back;
pub use surface::{PresentTarget, Surface};
pub use swapchain::PresentMode;
pub use validation::{Validation, ValidationCounts};
pub use window::{FrameStatus, WindowRenderer, FRAMES_IN_FLIGHT};
