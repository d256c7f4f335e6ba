//! Golden frames of the small presets on the machine's Vulkan device (lavapipe in CI): each
//! view is compared with its blessed image in `tests/golden/` (bit-exact on the device it was
//! blessed on, within a small tolerance elsewhere; see `walkedit_tests::golden`). Re-bless with
//! `WALKEDIT_BLESS=1 cargo xtask test` after an intended change, and look at the new images.
//!
//! Never skips: without a Vulkan driver the tests fail saying how to install one. Validation
//! must stay clean.

use glam::Vec3;
use walkedit_engine::database::load_generated;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{Camera, GpuContext, OffscreenRenderer};
use walkedit_tests::golden::{assert_golden, Outcome};

/// The size of every golden frame.
const SIZE: (u32, u32) = (320, 240);

/// Renders `preset` (seed 1) from `eye`, `yaw`, `pitch` and compares it with golden `name`.
fn golden(name: &str, preset: Preset, eye: Vec3, yaw: f32, pitch: f32) {
    let ctx = GpuContext::from_env().unwrap_or_else(|err| panic!("cannot set up Vulkan: {err}"));
    let (db, _) = load_generated(&generate(preset, 1), &mut Silent).expect("the preset loads");
    let mut renderer = OffscreenRenderer::new(&ctx, &db).expect("renderer");
    let camera = Camera::new(eye, yaw, pitch);
    let frame = renderer
        .render(&db, &camera, SIZE.0, SIZE.1)
        .expect("frame");
    let again = renderer
        .render(&db, &camera, SIZE.0, SIZE.1)
        .expect("frame");
    assert!(
        frame == again,
        "{name}: the same frame rendered twice differs"
    );
    let outcome = assert_golden(name, ctx.device_name(), &frame);
    if outcome != Outcome::Exact {
        eprintln!("{name}: {outcome:?} on {}", ctx.device_name());
    }
    drop(renderer);
    assert_eq!(
        ctx.validation_errors(),
        0,
        "validation errors (printed above)"
    );
}

#[test]
fn room_from_the_far_corner() {
    golden("room", Preset::Room, Vec3::new(3.3, 4.5, 1.7), 235.0, -18.0);
}

#[test]
fn corner_pictures_by_the_inner_corner() {
    golden(
        "corner",
        Preset::Corner,
        Vec3::new(5.5, 0.5, 1.7),
        135.0,
        -12.0,
    );
}

#[test]
fn stack_of_blocks_on_the_table() {
    golden(
        "stack",
        Preset::Stack,
        Vec3::new(4.5, 4.5, 1.6),
        225.0,
        -25.0,
    );
}

#[test]
fn storeys_stairs_from_the_ground_floor() {
    golden(
        "storeys",
        Preset::Storeys,
        Vec3::new(0.6, 0.6, 1.7),
        30.0,
        -10.0,
    );
}

#[test]
fn ramp_and_boxes() {
    golden("ramp", Preset::Ramp, Vec3::new(0.5, 0.5, 1.8), 45.0, -20.0);
}
