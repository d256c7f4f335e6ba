//! Golden frames of the small presets on the machine's Vulkan device (lavapipe in CI): each
//! view is compared with its blessed image in `tests/golden/` (bit-exact on the device it was
//! blessed on, within a small tolerance elsewhere; see `walkedit_tests::golden`). Re-bless with
//! `WALKEDIT_BLESS=1 cargo xtask test` after an intended change, and look at the new images.
//!
//! Besides the plain views: the editor's overlays (hover and selection boxes, the selection
//! point's octahedron, hint lines), the four displays of the selection, the portal debug view,
//! and an egui window over a frame. Each frame is rendered twice and must be byte-identical.
//!
//! Never skips: without a Vulkan driver the tests fail saying how to install one. Validation
//! must stay clean.

use glam::Vec3;
use walkedit_engine::database::{load_generated, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{EguiFrame, GpuContext, Image, OffscreenEgui, OffscreenRenderer};
use walkedit_engine::view::{
    overlays_for, push_visibility_debug, Camera, FrameInput, OverlayLines, OverlayOptions,
    SelectionDisplay,
};
use walkedit_engine::visibility::{Visibility, VisibleSet};
use walkedit_tests::golden::{assert_golden, Outcome};

/// The size of every golden frame.
const SIZE: (u32, u32) = (320, 240);

fn context() -> GpuContext {
    GpuContext::from_env().unwrap_or_else(|err| panic!("cannot set up Vulkan: {err}"))
}

fn world(preset: Preset) -> Loaded {
    load_generated(&generate(preset, 1), &mut Silent)
        .expect("the preset loads")
        .0
}

/// Renders `db` from `camera` with `input` twice (they must be identical) and returns it.
fn frame(
    renderer: &mut OffscreenRenderer<'_>,
    db: &Loaded,
    camera: &Camera,
    input: &FrameInput<'_>,
    name: &str,
) -> Image {
    let frame = renderer
        .render_frame(db, &db.instances, camera, SIZE.0, SIZE.1, input)
        .expect("frame");
    let again = renderer
        .render_frame(db, &db.instances, camera, SIZE.0, SIZE.1, input)
        .expect("frame");
    assert!(
        frame == again,
        "{name}: the same frame rendered twice differs"
    );
    frame
}

/// Compares `image` with golden `name`; says how it matched when not exactly.
fn check(ctx: &GpuContext, name: &str, image: &Image) {
    let outcome = assert_golden(name, ctx.device_name(), image);
    if outcome != Outcome::Exact {
        eprintln!("{name}: {outcome:?} on {}", ctx.device_name());
    }
}

/// Renders `preset` (seed 1) from `eye`, `yaw`, `pitch` and compares it with golden `name`.
fn golden(name: &str, preset: Preset, eye: Vec3, yaw: f32, pitch: f32) {
    golden_of(name, &world(preset), eye, yaw, pitch);
}

/// Renders `db` from `eye`, `yaw`, `pitch` and compares it with golden `name`.
fn golden_of(name: &str, db: &Loaded, eye: Vec3, yaw: f32, pitch: f32) {
    let ctx = context();
    let mut renderer = OffscreenRenderer::new(&ctx, db).expect("renderer");
    let image = frame(
        &mut renderer,
        db,
        &Camera::new(eye, yaw, pitch),
        &FrameInput::default(),
        name,
    );
    check(&ctx, name, &image);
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

/// `db` with part `part` (a row) at `value` on its joint: placed at its parent's placement
/// times the joint's motion, its bounds with it.
fn set_part(db: &mut Loaded, part: &str, value: f32) {
    let row = db.row(part).unwrap_or_else(|| panic!("no part {part}"));
    let of = db.instances[row].part.expect("a part");
    let owner_class = &db.classes[db.instances[of.owner].class];
    let joint = owner_class.parts[of.index].joint;
    let placement = db.instances[of.parent].placement * joint.motion(value);
    let bounds = db.classes[db.instances[row].class]
        .bounds
        .transformed(&placement);
    db.instances[row].placement = placement;
    db.instances[row].bounds = bounds;
}

#[test]
fn an_opened_cabinet() {
    // The articulated room's cabinet, its drawer 0.3 m out (with the cup in it) and its door
    // turned 70° open, seen from the north-east and above.
    let mut db = walkedit_tests::scenario::scene("articulated-room.walk");
    set_part(&mut db, "cab:door", 70.0);
    golden_of("cabinet-open", &db, Vec3::new(3.3, 2.4, 1.7), -130.0, -32.0);
}

#[test]
fn a_half_open_door_between_corridor_and_office() {
    // The doors room with its leaf 45° open, seen from the corridor: the office shows through
    // the part of the doorway the leaf leaves free.
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/doors-room.walk");
    let text = std::fs::read_to_string(&path)
        .expect("the doors room")
        .replace("open=0", "open=45");
    let db = walkedit_engine::database::load_text(&path, &text).expect("the doors room loads");
    golden_of("door-half-open", &db, Vec3::new(2.2, 4.2, 1.6), -20.0, -8.0);
}

/// The office's desk corner, seen from the middle of the room.
fn desk_view() -> Camera {
    Camera::new(Vec3::new(3.0, 2.0, 1.7), 136.0, -22.0)
}

/// The index of the instance called `name`.
fn instance(db: &Loaded, name: &str) -> u32 {
    db.instances
        .iter()
        .position(|i| i.name == name)
        .unwrap_or_else(|| panic!("no instance {name}")) as u32
}

#[test]
fn room_selection_overlays_and_the_four_selection_displays() {
    let ctx = context();
    let db = world(Preset::Room);
    let mut renderer = OffscreenRenderer::new(&ctx, &db).expect("renderer");
    let camera = desk_view();
    let chair = instance(&db, "ground_office_chair1");
    let desk = instance(&db, "ground_office_desk1");
    let seat = db.instances[chair as usize].bounds.center() + Vec3::Z * 0.05;
    let mut options = OverlayOptions::new(camera.eye, camera.fov_y_deg, SIZE.1);
    options.hint_lines = true;
    let lines = overlays_for(
        &db,
        &db.instances,
        Some(desk as usize),
        &[chair as usize],
        Some(seat),
        &options,
    );
    let selected = [chair];
    for (name, display) in [
        ("room-selection", SelectionDisplay::Solid),
        ("room-selection-transparent", SelectionDisplay::Transparent),
        ("room-selection-wireframe", SelectionDisplay::Wireframe),
        ("room-selection-box", SelectionDisplay::Box),
    ] {
        let input = FrameInput {
            selected: &selected,
            hovered: Some(desk),
            focal: Some(chair),
            selection_display: display,
            overlays: Some(&lines),
            ..FrameInput::default()
        };
        let image = frame(&mut renderer, &db, &camera, &input, name);
        check(&ctx, name, &image);
    }
    drop(renderer);
    assert_eq!(
        ctx.validation_errors(),
        0,
        "validation errors (printed above)"
    );
}

#[test]
fn storeys_portal_debug_view() {
    let ctx = context();
    let db = world(Preset::Storeys);
    let mut renderer = OffscreenRenderer::new(&ctx, &db).expect("renderer");
    let camera = Camera::new(Vec3::new(0.6, 0.6, 1.7), 30.0, -10.0);
    let mut set = VisibleSet::new();
    let aspect = SIZE.0 as f32 / SIZE.1 as f32;
    let stats = Visibility::new(&db, &db.instances).compute(&db, &camera, aspect, &mut set);
    assert!(stats.portals_passed > 0, "{stats:?}");
    let mut lines = OverlayLines::new();
    push_visibility_debug(&mut lines, &db, &set, stats.eye_cell);
    let input = FrameInput {
        visible_instances: Some(&set.instances),
        visible_pieces: Some(&set.pieces),
        overlays: Some(&lines),
        ..FrameInput::default()
    };
    let image = frame(&mut renderer, &db, &camera, &input, "storeys-portals");
    check(&ctx, "storeys-portals", &image);
    drop(renderer);
    assert_eq!(
        ctx.validation_errors(),
        0,
        "validation errors (printed above)"
    );
}

#[test]
fn egui_window_over_the_room() {
    let ctx = context();
    let db = world(Preset::Room);
    let mut renderer = OffscreenRenderer::new(&ctx, &db).expect("renderer");
    let scene = frame(
        &mut renderer,
        &db,
        &desk_view(),
        &FrameInput::default(),
        "room-egui",
    );
    let egui_ctx = egui::Context::default();
    let mut ui = OffscreenEgui::new(&ctx).expect("egui renderer");
    let mut last = None;
    // egui windows size themselves in the first frame and fade in over about 0.2 s.
    for step in 0..6 {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(SIZE.0 as f32, SIZE.1 as f32),
            )),
            time: Some(f64::from(step) * 0.1),
            ..Default::default()
        };
        let output = egui_ctx.run_ui(input, |ui| {
            egui::Window::new("Selection")
                .fixed_pos([12.0, 12.0])
                .fixed_size([150.0, 40.0])
                .show(ui.ctx(), |ui| {
                    ui.label("ground_office_chair1");
                    let _ = ui.button("Undo");
                });
        });
        let drawn = ui
            .render_over(
                EguiFrame {
                    context: &egui_ctx,
                    output,
                },
                &scene,
            )
            .expect("egui frame");
        last = Some(drawn);
    }
    let image = last.expect("frames drawn");
    assert!(image != scene, "the window drew nothing");
    check(&ctx, "room-egui", &image);
    drop(ui);
    drop(renderer);
    assert_eq!(
        ctx.validation_errors(),
        0,
        "validation errors (printed above)"
    );
}
