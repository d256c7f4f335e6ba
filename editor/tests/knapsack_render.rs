//! The knapsack on screen: a cut object leaves the frame, and an OBJ file loaded into the
//! knapsack and pasted is drawn — the renderer learns the new class's mesh first
//! (`OffscreenRenderer::learn_classes`). Needs a Vulkan driver (lavapipe on CI); without one it
//! fails saying how to install one. Validation must stay clean.

use glam::Vec3;
use walkedit::app::{App, Selection};
use walkedit::input::{CameraMode, CameraPose, Event};
use walkedit_engine::database::load_text;
use walkedit_engine::render::{GpuContext, Image, OffscreenRenderer};

const SCENE: &str = "storey ground 0 3\nslab 0 0 10 10\nbox crate 0.6 0.6 0.6\n\
                     behave crate on-horizontal pseudo-gravity\n\
                     instance crate1 crate translate 5 5 0\n";

/// A unit pyramid standing on its square base, origin at the base's centre.
const PYRAMID: &str = "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\nv 0 0 1\n\
                       f 1 3 2\nf 1 4 3\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";

fn changed(a: &Image, b: &Image) -> usize {
    a.pixels
        .chunks_exact(4)
        .zip(b.pixels.chunks_exact(4))
        .filter(|(p, q)| p != q)
        .count()
}

#[test]
fn a_cut_object_leaves_the_frame_and_a_loaded_obj_is_drawn_where_it_is_pasted() {
    let ctx = GpuContext::from_env().unwrap_or_else(|err| {
        panic!(
            "cannot set up Vulkan: {err} (install a driver, e.g. mesa-vulkan-drivers for lavapipe)"
        )
    });
    let dir = std::env::temp_dir().join(format!("walkedit-knapsack-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("pyramid.obj"), PYRAMID).unwrap();
    let db = load_text(&dir.join("scene.walk"), SCENE).expect("the scene loads");
    let pose = CameraPose {
        eye: Vec3::new(5.0, 1.0, 1.6),
        yaw_deg: 90.0,
        pitch_deg: -20.0,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    };
    let (w, h) = (320, 180);
    let mut app = App::builder(db, (w, h), pose).build().unwrap();
    app.step(&[]);
    let mut renderer = OffscreenRenderer::new(&ctx, app.db()).expect("a renderer");
    let draw = |app: &App, renderer: &mut OffscreenRenderer| {
        renderer.learn_classes(app.db()).expect("the new classes");
        renderer
            .render_frame(
                app.db(),
                &app.objects(),
                &app.camera(),
                w,
                h,
                &app.frame_input(),
            )
            .expect("a frame")
    };
    let plain = draw(&app, &mut renderer);
    let crate1 = app.objects().entity(0).expect("an object");
    app.world_mut()
        .resource_mut::<Selection>()
        .select_only(crate1, Vec3::new(5.0, 5.0, 0.6));
    app.step(&[Event::Command("knapsack.cut".into())]);
    let cut = draw(&app, &mut renderer);
    assert!(changed(&plain, &cut) > 100, "the crate left the frame");
    app.step(&[Event::Command("knapsack.delete".into())]);
    app.step(&[Event::Command(format!(
        "knapsack.load={}",
        dir.join("pyramid.obj").display()
    ))]);
    assert_eq!(app.notice(), None);
    assert_eq!(app.db().classes.len(), 2);
    app.step(&[Event::PointerWorld(Vec3::new(5.0, 4.0, 0.0))]);
    app.step(&[Event::Command("knapsack.paste".into())]);
    assert_eq!(app.notice(), None);
    let pasted = draw(&app, &mut renderer);
    assert!(
        changed(&cut, &pasted) > 100,
        "the pasted pyramid is drawn: {} pixels changed",
        changed(&cut, &pasted)
    );
    assert_eq!(renderer.learn_classes(app.db()).unwrap(), 0, "learnt once");
    drop(renderer);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(ctx.validation_errors(), 0, "validation errors");
}
