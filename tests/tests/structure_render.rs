//! Edited structure on screen (thesis §5.1): the renderer takes the rebuilt walls
//! (`OffscreenRenderer::sync_structure`, through its deletion queues) while frames are in
//! flight, and the frame after a wall drag is the frame of the saved scene reloaded, pixel for
//! pixel. Needs a Vulkan driver (lavapipe on CI); without one it fails saying how to install
//! one. Validation must stay clean.

use glam::Vec3;
use walkedit::app::App;
use walkedit::input::{Button, CameraMode, CameraPose, Event, Mods};
use walkedit_engine::database::load_path;
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{GpuContext, Image, OffscreenRenderer};

const ROOM: &str = "structure-room.walk";
const SIZE: (u32, u32) = (320, 180);

fn differing(a: &Image, b: &Image) -> usize {
    a.pixels
        .chunks_exact(4)
        .zip(b.pixels.chunks_exact(4))
        .filter(|(p, q)| p != q)
        .count()
}

fn pose() -> CameraPose {
    CameraPose {
        eye: Vec3::new(6.0, 1.0, 1.6),
        yaw_deg: 20.0,
        pitch_deg: -5.0,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    }
}

fn draw(app: &App, renderer: &mut OffscreenRenderer) -> Image {
    renderer
        .sync_structure(app.db())
        .expect("the structure's meshes");
    // What the frame packet names, not the selection box or overlays: the scene alone.
    let mut input = app.frame_input();
    input.overlays = None;
    input.selected = &[];
    input.hovered = None;
    input.focal = None;
    renderer
        .render_frame(
            app.db(),
            &app.objects(),
            &app.camera(),
            SIZE.0,
            SIZE.1,
            &input,
        )
        .expect("a frame")
}

#[test]
fn a_dragged_wall_is_drawn_where_it_went_as_the_saved_scene_draws_it() {
    let ctx = GpuContext::from_env().unwrap_or_else(|err| {
        panic!(
            "cannot set up Vulkan: {err} (install a driver, e.g. mesa-vulkan-drivers for lavapipe)"
        )
    });
    let scenes = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let dir =
        std::env::temp_dir().join(format!("walkedit-structure-render-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(ROOM);
    std::fs::copy(scenes.join(ROOM), &file).unwrap();
    let load = || load_path(&file, &mut Silent).expect("the scene loads").0;
    let mut app = App::builder(load(), SIZE, pose()).build().unwrap();
    app.step(&[]);
    let mut renderer = OffscreenRenderer::new(&ctx, app.db()).expect("a renderer");
    let before = draw(&app, &mut renderer);
    // Shift-drag the east wall 1 m out, a frame drawn after every step (two in flight).
    let grab = Vec3::new(9.9, 1.5, 1.5);
    let shift = Mods {
        shift: true,
        ..Mods::NONE
    };
    app.step(&[Event::PointerWorld(grab), Event::Down(Button::Left, shift)]);
    for i in 1..=10 {
        app.step(&[Event::PointerWorld(grab + Vec3::X * (i as f32 * 0.1))]);
        renderer
            .sync_structure(app.db())
            .expect("the structure's meshes");
        let input = app.frame_input();
        renderer
            .submit_frame(
                app.db(),
                &app.objects(),
                &app.camera(),
                SIZE.0,
                SIZE.1,
                &input,
            )
            .expect("a frame in flight");
    }
    app.step(&[Event::Up(Button::Left, Mods::NONE)]);
    assert_eq!(app.notice(), None);
    let dragged = draw(&app, &mut renderer);
    assert!(
        differing(&before, &dragged) > 500,
        "the wall moved on screen: {} pixels",
        differing(&before, &dragged)
    );
    // The same view of the scene saved and loaded again.
    walkedit::save::Saver::default()
        .save_world(app.world())
        .expect("the save is written");
    let mut again = App::builder(load(), SIZE, pose()).build().unwrap();
    again.step(&[]);
    let mut fresh = OffscreenRenderer::new(&ctx, again.db()).expect("a renderer");
    let reloaded = draw(&again, &mut fresh);
    assert_eq!(
        differing(&dragged, &reloaded),
        0,
        "the edited frame is the reloaded scene's"
    );
    drop(renderer);
    drop(fresh);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(ctx.validation_errors(), 0, "validation errors");
}
