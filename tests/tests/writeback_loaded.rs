//! Writeback of objects loaded into the knapsack from a file (thesis §3.4.2, §3.6): their
//! class is declared in the root file before them, so the saved scene reloads with them.

use std::path::PathBuf;

use glam::Vec3;
use walkedit::app::App;
use walkedit::input::{CameraMode, CameraPose, Event};
use walkedit::save::Saver;
use walkedit_engine::database::load_path;
use walkedit_engine::progress::Silent;
use walkedit_systems::objects::placed_instances;

#[test]
fn a_pasted_obj_loaded_into_the_knapsack_is_saved_with_its_class_and_reloads() {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let dir = std::env::temp_dir().join(format!("walkedit-wb-loaded-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("models")).unwrap();
    for file in [
        "furnished-room.walk",
        "models/table.obj",
        "models/table.mtl",
    ] {
        std::fs::copy(scenes.join(file), dir.join(file)).unwrap();
    }
    let scene = dir.join("furnished-room.walk");
    let db = load_path(&scene, &mut Silent).unwrap().0;
    let before = db.instances.len();
    let pose = CameraPose {
        eye: Vec3::new(4.5, 0.5, 1.6),
        yaw_deg: 90.0,
        pitch_deg: -40.0,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    };
    let mut app = App::builder(db, (320, 180), pose).build().unwrap();
    let spot =
        walkedit::app::world_to_pixel(&app.camera(), app.viewport(), Vec3::new(4.5, 2.0, 0.0))
            .unwrap();
    app.step(&[Event::Command("knapsack.load=models/table.obj".into())]);
    app.step(&[
        Event::Pointer(spot),
        Event::Command("knapsack.paste".into()),
    ]);
    assert_eq!(app.notice(), None);
    let pasted = app.objects().len() - 1;
    let name = app.object_record(pasted).expect("an object").name.clone();
    let placement = app.object_record(pasted).expect("an object").placement;
    let mut saver = Saver::default();
    saver
        .options
        .new_classes
        .clone_from(&app.loaded_classes().0);
    let line = saver
        .save(app.db(), &placed_instances(app.world()))
        .expect("the save is written");
    assert!(line.contains("1 added") || line.contains("added"), "{line}");
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(
        text.contains("mesh table_"),
        "the class is declared: {text}"
    );
    assert!(
        text.contains("\"models/table.obj\""),
        "relative to the scene: {text}"
    );
    let reloaded = load_path(&scene, &mut Silent)
        .expect("the saved scene reloads")
        .0;
    assert_eq!(reloaded.instances.len(), before + 1);
    let again = reloaded
        .instances
        .iter()
        .find(|i| i.name == name)
        .expect("the pasted table");
    assert!(again.placement.abs_diff_eq(placement, 1e-5));
    std::fs::remove_dir_all(&dir).unwrap();
}
