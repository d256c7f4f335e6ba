//! The app's frame packet draws: an offscreen frame of the `room` with the chair shift-clicked
//! shows its selection overlays, and nothing else changes the picture. Needs a Vulkan driver
//! (lavapipe on CI); without one it fails saying how to install one. Validation must stay clean.

mod app_support;

use app_support::{app_in_room, centre, click_at, object, SHIFT, VIEWPORT};
use walkedit::input::Event;
use walkedit_engine::render::{
    validation_layer_available, write_png, GpuContext, OffscreenRenderer,
};

#[test]
fn the_packet_of_a_selection_draws_validation_clean() {
    let ctx = GpuContext::from_env().unwrap_or_else(|err| panic!("cannot set up Vulkan: {err}"));
    if cfg!(debug_assertions) && validation_layer_available().expect("listing layers") {
        assert!(
            ctx.validation_enabled(),
            "validation is installed but not on"
        );
    }
    let mut app = app_in_room();
    let (w, h) = VIEWPORT;
    app.step(&[]);
    assert!(!app.frame_input().visible_instances.unwrap().is_empty());
    let mut renderer = OffscreenRenderer::new(&ctx, app.db()).expect("a renderer");
    let plain = renderer
        .render_frame(
            app.db(),
            &app.objects(),
            &app.camera(),
            w,
            h,
            &app.frame_input(),
        )
        .expect("the plain frame");
    let again = renderer
        .render_frame(
            app.db(),
            &app.objects(),
            &app.camera(),
            w,
            h,
            &app.frame_input(),
        )
        .expect("the plain frame again");
    assert_eq!(
        plain.pixels, again.pixels,
        "the same packet, the same frame"
    );
    let chair = object(&app, "chair1");
    app.step(&click_at(centre(&app, chair), SHIFT));
    app.step(&[Event::Command("view.selection_transparent".into())]);
    assert_eq!(app.frame_input().selected, &[chair as u32]);
    let selected = renderer
        .render_frame(
            app.db(),
            &app.objects(),
            &app.camera(),
            w,
            h,
            &app.frame_input(),
        )
        .expect("the frame with the selection");
    let changed = plain
        .pixels
        .chunks_exact(4)
        .zip(selected.pixels.chunks_exact(4))
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        changed > 100,
        "the selection shows: {changed} pixels changed"
    );
    // Black lines (the selection box and octahedron) appear where there were none.
    let black = |p: &[u8]| p[0] < 16 && p[1] < 16 && p[2] < 16;
    let new_black = plain
        .pixels
        .chunks_exact(4)
        .zip(selected.pixels.chunks_exact(4))
        .filter(|(a, b)| !black(a) && black(b))
        .count();
    assert!(new_black > 10, "{new_black} new black pixels");
    let path = std::env::temp_dir().join("walkedit-app-selection.png");
    write_png(&path, &selected).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    drop(renderer);
    assert_eq!(
        ctx.validation_errors(),
        0,
        "validation errors (printed above)"
    );
    assert_eq!(ctx.live_allocations(), 0, "device memory leaked");
}
