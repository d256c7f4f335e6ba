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
//! This first piece is the smoke test [`clear_and_read_back`]: clear an image on the GPU and
//! read its pixels back.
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

mod context;
mod device;
mod error;
mod guard;
mod instance;
mod memory;
mod smoke;
mod validation;

pub use context::{GpuContext, GpuOptions};
pub use error::{RenderError, INSTALL_HINT};
pub use instance::{describe_devices, validation_layer_available};
pub use smoke::clear_and_read_back;
pub use validation::{Validation, ValidationCounts};
