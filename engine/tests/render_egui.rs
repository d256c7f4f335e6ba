//! egui drawn offscreen through `egui-ash-renderer` on the machine's Vulkan device (lavapipe on
//! CI): a small window with a label and a button at 320×240.
//!
//! Never skips: without a Vulkan driver the tests fail with a message saying how to install
//! one. Validation (on in debug builds where installed) must report no error, also while the
//! renderer and the context are destroyed. The frame is written to the system temp folder
//! (`walkedit-egui-window.png`) for a look.

mod render_support;

use render_support::{check_validation, context};
use std::cell::Cell;

use walkedit_engine::render::{
    render_egui_offscreen, write_png, EguiFrame, GpuContext, Image, OffscreenEgui, RenderError,
};

const W: u32 = 320;
const H: u32 = 240;

/// Behind the UI: a blue that egui's dark theme does not use.
const CLEAR: [u8; 4] = [40, 60, 120, 255];

/// The input of a frame at `time` seconds on a `W`×`H` screen.
fn input(time: f64) -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(W as f32, H as f32),
        )),
        time: Some(time),
        ..Default::default()
    }
}

/// Runs `egui_ctx` for the frame at `time`: one window with a label and a button; returns
/// the output and the window's rectangle in pixels.
fn run(egui_ctx: &egui::Context, time: f64) -> (egui::FullOutput, egui::Rect) {
    let rect = Cell::new(egui::Rect::NOTHING);
    let output = egui_ctx.run_ui(input(time), |ui| {
        let shown = egui::Window::new("WalkEdit")
            .fixed_pos([40.0, 30.0])
            .fixed_size([160.0, 50.0])
            .show(ui.ctx(), |ui| {
                ui.label("Furnish the building");
                let _ = ui.button("Undo");
            });
        if let Some(shown) = shown {
            rect.set(shown.response.rect);
        }
    });
    (output, rect.get())
}

/// Renders the UI's frames at 0, 0.1, ... 0.5 s (egui windows size themselves in the first
/// frame and fade in over about 0.2 s) with one renderer, over `background` or else the
/// clear colour; returns the last frame and the window's rectangle.
fn settled_frame_over(ctx: &GpuContext, background: Option<&Image>) -> (Image, egui::Rect) {
    let egui_ctx = egui::Context::default();
    let mut renderer = OffscreenEgui::new(ctx).unwrap();
    let mut last = None;
    for step in 0..=5 {
        let (output, rect) = run(&egui_ctx, f64::from(step) * 0.1);
        let frame = EguiFrame {
            context: &egui_ctx,
            output,
        };
        let image = match background {
            Some(background) => renderer.render_over(frame, background),
            None => renderer.render(frame, W, H, CLEAR),
        }
        .unwrap();
        last = Some((image, rect));
    }
    last.expect("six frames rendered")
}

/// [`settled_frame_over`] the clear colour.
fn settled_frame(ctx: &GpuContext) -> (Image, egui::Rect) {
    settled_frame_over(ctx, None)
}

#[test]
fn the_ui_is_drawn_over_a_given_image() {
    let ctx = context();
    // A uniform image of the clear colour gives the same frame as clearing.
    let uniform = Image {
        width: W,
        height: H,
        pixels: CLEAR.repeat((W * H) as usize),
    };
    let (cleared, _) = settled_frame(&ctx);
    let (over_uniform, _) = settled_frame_over(&ctx, Some(&uniform));
    assert!(
        cleared == over_uniform,
        "drawing over a uniform image differs from a clear"
    );

    // Over a gradient: the gradient survives outside the window, the window covers it.
    let gradient = Image {
        width: W,
        height: H,
        pixels: (0..H)
            .flat_map(|y| (0..W).flat_map(move |x| [(x % 256) as u8, (y % 256) as u8, 90, 255]))
            .collect(),
    };
    let (image, rect) = settled_frame_over(&ctx, Some(&gradient));
    for (x, y) in [(2, 2), (W - 3, H - 3), (2, H - 3), (W - 3, 2)] {
        assert_eq!(image.pixel(x, y), gradient.pixel(x, y), "pixel ({x}, {y})");
    }
    let centre = rect.center();
    let (cx, cy) = (centre.x as u32, centre.y as u32);
    assert_eq!(
        image.pixel(cx, cy),
        cleared.pixel(cx, cy),
        "the window is opaque"
    );
    assert_ne!(image.pixel(cx, cy), gradient.pixel(cx, cy));

    // A background whose pixels do not match its size is an error, not a panic.
    let bad = Image {
        width: 4,
        height: 4,
        pixels: vec![0; 15],
    };
    let egui_ctx = egui::Context::default();
    let (output, _) = run(&egui_ctx, 0.0);
    let err = OffscreenEgui::new(&ctx)
        .unwrap()
        .render_over(
            EguiFrame {
                context: &egui_ctx,
                output,
            },
            &bad,
        )
        .unwrap_err();
    assert!(err.to_string().contains("15 bytes"), "{err}");
    check_validation(ctx);
}

#[test]
fn a_window_with_a_label_and_a_button_is_drawn_and_deterministic() {
    let ctx = context();
    let (image, rect) = settled_frame(&ctx);
    let path = std::env::temp_dir().join("walkedit-egui-window.png");
    write_png(&path, &image).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!((image.width, image.height), (W, H));
    assert!(
        rect.width() > 60.0 && rect.height() > 30.0,
        "the window's rectangle {rect:?} is too small"
    );
    assert!(
        (rect.min.x - 40.0).abs() < 1.0
            && (rect.min.y - 30.0).abs() < 1.0
            && rect.max.x < W as f32 - 20.0
            && rect.max.y < H as f32 - 20.0,
        "the window's rectangle {rect:?} is not where it was put"
    );

    // Inside the window (off its rounded corners and shadow): no clear colour, and several
    // colours (fill, frame, text, the button).
    let inner = rect.shrink(4.0);
    let mut inside = Vec::new();
    for y in inner.min.y.ceil() as u32..inner.max.y.floor() as u32 {
        for x in inner.min.x.ceil() as u32..inner.max.x.floor() as u32 {
            inside.push(image.pixel(x, y));
        }
    }
    assert!(inside.len() > 1000, "{} pixels inside", inside.len());
    let cleared = inside.iter().filter(|&&p| p == CLEAR).count();
    assert_eq!(
        cleared, 0,
        "{cleared} pixels inside the window show the clear colour"
    );
    let mut colours = inside.clone();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 4,
        "only {} colours in the window",
        colours.len()
    );

    // Far from the window (beyond its shadow): the clear colour, exactly.
    for (x, y) in [(2, 2), (W - 3, H - 3), (2, H - 3), (W - 3, 2)] {
        assert_eq!(image.pixel(x, y), CLEAR, "pixel ({x}, {y})");
    }

    // The same frames with a fresh egui context and renderer: byte-identical.
    let (again, again_rect) = settled_frame(&ctx);
    assert_eq!(rect, again_rect);
    assert!(image == again, "the same UI frame rendered twice differs");
    check_validation(ctx);
}

#[test]
fn one_shot_rendering_and_bad_sizes() {
    let ctx = context();
    let egui_ctx = egui::Context::default();
    let (output, _) = run(&egui_ctx, 0.0);
    let image = render_egui_offscreen(
        &ctx,
        EguiFrame {
            context: &egui_ctx,
            output,
        },
        64,
        48,
        CLEAR,
    )
    .unwrap();
    assert_eq!(image.pixels.len(), 64 * 48 * 4);

    let mut renderer = OffscreenEgui::new(&ctx).unwrap();
    let (output, _) = run(&egui_ctx, 0.1);
    let err = renderer
        .render(
            EguiFrame {
                context: &egui_ctx,
                output,
            },
            0,
            10,
            CLEAR,
        )
        .unwrap_err();
    assert!(
        matches!(err, RenderError::ImageSize { width: 0, .. }),
        "{err}"
    );
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn new_glyphs_update_the_font_atlas_without_disturbing_old_ones() {
    let ctx = context();
    let egui_ctx = egui::Context::default();
    let mut renderer = OffscreenEgui::new(&ctx).unwrap();
    let first_label = Cell::new(egui::Rect::NOTHING);
    let frame = |time: f64, more: bool| {
        egui_ctx.run_ui(input(time), |ui| {
            egui::Window::new("WalkEdit")
                .fixed_pos([40.0, 30.0])
                .fixed_size([200.0, 90.0])
                .show(ui.ctx(), |ui| {
                    first_label.set(ui.label("Furnish the building").rect);
                    if more {
                        // Glyphs outside the ones egui loads up front.
                        ui.label("Grüße: € Ω π ∑ ß");
                    }
                });
        })
    };
    let mut before = None;
    for step in 0..=5 {
        let output = frame(f64::from(step) * 0.1, false);
        let frame = EguiFrame {
            context: &egui_ctx,
            output,
        };
        before = Some(renderer.render(frame, W, H, CLEAR).unwrap());
    }
    let before = before.expect("rendered");
    let output = frame(0.6, true);
    let partial = output
        .textures_delta
        .set
        .values()
        .flatten()
        .any(|delta| delta.pos.is_some());
    assert!(
        partial,
        "the new glyphs came as a whole texture, not a patch"
    );
    let after = renderer
        .render(
            EguiFrame {
                context: &egui_ctx,
                output,
            },
            W,
            H,
            CLEAR,
        )
        .unwrap();
    write_png(
        &std::env::temp_dir().join("walkedit-egui-glyphs.png"),
        &after,
    )
    .unwrap();
    let label = first_label.get();
    assert!(label.width() > 50.0, "{label:?}");
    let mut differing = 0;
    for y in label.min.y as u32..label.max.y.ceil() as u32 {
        for x in label.min.x as u32..label.max.x.ceil() as u32 {
            if before.pixel(x, y) != after.pixel(x, y) {
                differing += 1;
            }
        }
    }
    assert_eq!(
        differing, 0,
        "the first label changed when glyphs were added"
    );
    assert!(before != after, "the new label is not drawn");
    drop(renderer);
    check_validation(ctx);
}
