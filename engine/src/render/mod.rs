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
//! Drawing. [`OffscreenRenderer`] draws a world database from a [`Camera`] into an offscreen
//! colour + depth target with one lit-mesh pipeline (dynamic rendering; shaders compiled from
//! `shaders/` by naga at build time) and reads the frame back as an [`Image`], which
//! [`write_png`] stores; [`render_offscreen`] does one frame. Classes and structure are
//! uploaded once into shared buffers; each frame draws every class instanced. The smoke test
//! [`clear_and_read_back`] clears an image and reads it back, without shaders.
//!
//! ```no_run
//! use glam::Vec3;
//! use walkedit_engine::database::load_generated;
//! use walkedit_engine::generate::{generate, Preset};
//! use walkedit_engine::progress::Silent;
//! use walkedit_engine::render::{write_png, Camera, GpuContext, OffscreenRenderer};
//!
//! let (db, _) = load_generated(&generate(Preset::Room, 1), &mut Silent).unwrap();
//! let ctx = GpuContext::from_env()?;
//! let mut renderer = OffscreenRenderer::new(&ctx, &db)?;
//! let camera = Camera::new(Vec3::new(1.0, 1.0, 1.6), 30.0, -10.0);
//! let frame = renderer.render(&db, &camera, 1280, 720)?;
//! write_png("/tmp/room.png".as_ref(), &frame).unwrap();
//! # Ok::<(), walkedit_engine::render::RenderError>(())
//! ```
//!
//! Still to come (DESIGN §8): two frames in flight with per-frame deletion queues, overlay
//! lines, egui, a swapchain window, and drawing only the portal-visible set.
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
mod camera;
mod context;
mod deletion;
mod device;
mod error;
mod frames;
mod frustum;
mod guard;
mod image;
mod instance;
mod offscreen;
mod pipeline;
mod resource;
mod scene;
mod shaders;
mod smoke;
mod submit;
mod validation;

pub use batches::{FrameInput, SelectionDisplay, TRANSPARENT_ALPHA};
pub use camera::{Camera, NEAR_PLANE};
pub use context::{GpuContext, GpuOptions};
pub use error::{RenderError, INSTALL_HINT};
pub use frustum::Frustum;
pub use image::{write_png, Image};
pub use instance::{describe_devices, validation_layer_available};
pub use offscreen::{
    key_light_direction, render_offscreen, FrameStats, OffscreenRenderer, CLEAR_COLOR,
};
pub use pipeline::InstanceFlags;
pub use smoke::clear_and_read_back;
pub use validation::{Validation, ValidationCounts};
