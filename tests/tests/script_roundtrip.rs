//! Edit scripts (thesis §3.3, `docs/script-format.md`): the log written as a script after a
//! session of moves, a copy pasted from the knapsack, a deletion and a cut and paste, and
//! redone onto a fresh load of the scene — here and in a copy of the scene in another folder —
//! gives the same objects; a script naming an object that is not there is refused whole.

use std::path::{Path, PathBuf};

use glam::Vec3;
use walkedit::app::App;
use walkedit::session::state::{ObjectState, StateDoc};
use walkedit_engine::database::load_path;
use walkedit_engine::progress::Silent;
use walkedit_tests::scenario::{
    command, down, drag, frame, pointer, replay, scene, session, state, up,
};

const ROOM: &str = "furnished-room.walk";
const EYE: Vec3 = Vec3::new(2.0, 0.6, 1.6);

/// A session that moves, copies, pastes, deletes and renames.
fn edits() -> Vec<String> {
    let mut frames = drag(
        "left",
        &["shift"],
        Vec3::new(2.0, 3.0, 0.85),
        &[Vec3::new(2.0, 2.5, 0.85), Vec3::new(2.0, 2.2, 0.85)],
    );
    frames.push(frame(&[
        pointer(Vec3::new(2.0, 2.0, 0.1)),
        down("left", &["shift"]),
        up("left"),
    ]));
    frames.push(frame(&[command("knapsack.copy")]));
    frames.push(frame(&[command("knapsack.rename=cup_copy")]));
    frames.push(frame(&[
        pointer(Vec3::new(3.0, 1.5, 0.0)),
        command("knapsack.paste"),
    ]));
    frames.push(frame(&[command("selection.offset=0.25,0,0")]));
    frames.push(frame(&[
        pointer(Vec3::new(2.2, 3.0, 0.75)),
        down("left", &["shift"]),
        up("left"),
    ]));
    frames.push(frame(&[command("delete")]));
    frames
}

/// What a script carries of an object: its name, position, rotation, scale and whether it is
/// deleted.
type Carried = (String, [f32; 3], [f32; 4], [f32; 3], bool);

/// What a script carries of every object.
fn carried(s: &StateDoc) -> Vec<Carried> {
    s.objects
        .iter()
        .map(|o: &ObjectState| {
            (
                o.name.clone(),
                o.position.to_array(),
                o.rotation.to_array(),
                o.scale.to_vec3().to_array(),
                o.stowed,
            )
        })
        .collect()
}

fn fresh(path: &Path) -> App {
    let db = load_path(path, &mut Silent).expect("the scene loads").0;
    App::builder(
        db,
        (960, 540),
        walkedit::input::CameraPose {
            eye: EYE,
            yaw_deg: 90.0,
            pitch_deg: -25.0,
            fov_y_deg: 60.0,
            mode: walkedit::input::CameraMode::Fly,
        },
    )
    .bundled_plugins()
    .build()
    .expect("the app builds")
}

fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

#[test]
fn a_written_script_redone_onto_a_fresh_load_gives_the_same_objects() {
    let edited = replay(scene(ROOM), &session(EYE, 90.0, -25.0, &edits()));
    let script = edited.script();
    assert!(script.chunks() >= 5, "{}", script.to_text());
    let text = script.to_text();
    let after = state(&edited);
    assert!(
        after.objects.iter().any(|o| o.name == "cup_copy"),
        "the copy was renamed"
    );
    assert!(
        after.objects.iter().any(|o| o.stowed),
        "something was deleted"
    );

    let mut again = fresh(&scenes_dir().join(ROOM));
    let chunks = again
        .redo_script(&text, "edits.script")
        .expect("the script redoes");
    assert_eq!(chunks, script.chunks());
    assert_eq!(carried(&state(&again)), carried(&after));
    // Written again from the redone log, the script is the same text.
    assert_eq!(again.script().to_text(), text);
    // Undo takes it back a gesture at a time, to the scene as loaded.
    let loaded = state(&fresh(&scenes_dir().join(ROOM)));
    for _ in 0..chunks {
        again.step(&[walkedit::input::Event::Command("undo".into())]);
    }
    assert_eq!(carried(&state(&again)), carried(&loaded));
}

#[test]
fn a_script_applies_to_a_copy_of_the_scene_elsewhere() {
    let text = replay(scene(ROOM), &session(EYE, 90.0, -25.0, &edits()))
        .script()
        .to_text();
    let dir = std::env::temp_dir().join(format!("walkedit-script-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("models")).unwrap();
    for file in [ROOM, "models/table.obj", "models/table.mtl"] {
        std::fs::copy(scenes_dir().join(file), dir.join(file)).unwrap();
    }
    let mut there = fresh(&dir.join(ROOM));
    there
        .redo_script(&text, "edits.script")
        .expect("the script redoes elsewhere");
    let mut here = fresh(&scenes_dir().join(ROOM));
    here.redo_script(&text, "edits.script").unwrap();
    assert_eq!(carried(&state(&there)), carried(&state(&here)));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_script_naming_a_missing_object_is_refused_whole_with_its_line() {
    let mut app = fresh(&scenes_dir().join(ROOM));
    let before = carried(&state(&app));
    let text = "walkedit-script 1\nmove cup1 1 0 0 3 0 1 0 3 0 0 1 0\nchunk\ndelete sofa9\nchunk\n";
    let e = app.redo_script(text, "bad.script").unwrap_err().to_string();
    assert_eq!(
        e,
        "bad.script:4:1: no object called `sofa9` in the world to delete"
    );
    assert_eq!(carried(&state(&app)), before, "nothing was redone");
    assert!(app.edit_log().done.is_empty());
}
