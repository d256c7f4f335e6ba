//! Helpers shared by the render tests: the context, the `room` preset, validation checks and
//! frames saved for a look.
#![allow(dead_code)]

use walkedit_engine::database::{load_generated, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{validation_layer_available, write_png, GpuContext, Image};

/// A context from the environment; without a driver the test fails saying how to install one.
pub fn context() -> GpuContext {
    GpuContext::from_env().unwrap_or_else(|err| panic!("cannot set up Vulkan: {err}"))
}

/// The `room` preset, seed 1.
pub fn room() -> Loaded {
    load_generated(&generate(Preset::Room, 1), &mut Silent)
        .expect("the room preset loads")
        .0
}

/// The index of the room's whiteboard.
pub fn whiteboard(db: &Loaded) -> usize {
    db.instances
        .iter()
        .position(|i| i.name.ends_with("whiteboard1"))
        .expect("the room has a whiteboard")
}

/// No validation error so far, no device memory left allocated, and no validation error while
/// `ctx` is destroyed (leaked objects). In debug builds with the layer installed, validation
/// must be on and counting.
pub fn check_validation(ctx: GpuContext) {
    if cfg!(debug_assertions) && validation_layer_available().expect("listing layers") {
        assert!(
            ctx.validation_enabled(),
            "VK_LAYER_KHRONOS_validation is installed but not enabled in a debug build"
        );
        assert!(
            ctx.validation_messages_counted(),
            "the validation layer runs but no debug messenger counts its messages"
        );
    }
    assert_eq!(
        ctx.validation_errors(),
        0,
        "validation errors (printed above as [vulkan ERROR ...])"
    );
    assert_eq!(ctx.live_allocations(), 0, "device memory leaked");
    let counts = ctx.validation_counts();
    drop(ctx);
    assert_eq!(
        counts.errors(),
        0,
        "validation errors while destroying the context (printed above as [vulkan ERROR ...])"
    );
}

/// Writes `image` to `walkedit-<name>.png` in the system temp folder, for a look.
pub fn save(name: &str, image: &Image) {
    let path = std::env::temp_dir().join(format!("walkedit-{name}.png"));
    write_png(&path, image).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}
