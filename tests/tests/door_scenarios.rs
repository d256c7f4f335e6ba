//! Door leaves (thesis §5.3) replayed on `tests/scenes/doors-room.walk`: a corridor and an
//! office whose door has a closed leaf. The avatar is stopped by the closed door and walks
//! through the open one; `door.toggle` opens and closes it as one gesture; a shift-drag on the
//! leaf swings it about its hinge; the state lists it with `open_deg`.

use glam::{Quat, Vec3};
use walkedit::app::{App, WALK_RADIUS};
use walkedit::input::{CameraMode, CameraPose, Event};
use walkedit::session::state::StateDoc;
use walkedit_tests::scenario::{command, drag, frame, replay, scene, session, state};

const ROOM: &str = "doors-room.walk";

/// The leaf's open angle in `s`.
fn open_deg(s: &StateDoc) -> f32 {
    s.structure
        .iter()
        .find(|p| p.name == "ground.door0")
        .and_then(|p| p.open_deg)
        .expect("the door has a leaf in the state")
}

/// A walking avatar in the corridor at (3, 3) facing the door (east).
fn walker() -> App {
    App::builder(
        scene(ROOM),
        (320, 180),
        CameraPose {
            eye: Vec3::new(3.0, 3.0, 1.6),
            yaw_deg: 0.0,
            pitch_deg: 0.0,
            fov_y_deg: 60.0,
            mode: CameraMode::Walk,
        },
    )
    .build()
    .expect("the app builds")
}

/// Walks east at 2 m/s for `frames` frames.
fn walk_east(app: &mut App, frames: usize) {
    for _ in 0..frames {
        app.step(&[Event::Walk {
            forward: 2.0,
            strafe: 0.0,
            turn_deg: 0.0,
            pitch_deg: 0.0,
        }]);
    }
}

#[test]
fn the_avatar_is_stopped_by_the_closed_door_and_walks_through_the_open_one() {
    let mut app = walker();
    walk_east(&mut app, 96); // 3 m of intent
    let eye = app.pose().eye;
    // The closed leaf's corridor face is at x = 5.06 (in the opening, on the office side).
    assert!(
        eye.x < 5.06 - WALK_RADIUS + 1e-3,
        "stopped at the door: {eye}"
    );
    assert!(eye.x > 4.5, "walked up to it: {eye}");
    app.step(&[Event::Command("door.toggle".into())]);
    assert_eq!(app.notice(), None);
    let s = walkedit::replay::state_now(&app);
    assert!((open_deg(&s) - 90.0).abs() < 1e-3, "{}", open_deg(&s));
    walk_east(&mut app, 64);
    let eye = app.pose().eye;
    assert!(eye.x > 6.0, "through the open door into the office: {eye}");
}

#[test]
fn door_toggle_opens_and_closes_the_door_in_front_and_undo_takes_it_back() {
    let eye = Vec3::new(3.5, 3.0, 1.6);
    let toggle = frame(&[command("door.toggle")]);
    let s = state(&replay(scene(ROOM), &session(eye, 0.0, 0.0, &[])));
    assert_eq!(open_deg(&s), 0.0, "closed at load");
    let s = state(&replay(
        scene(ROOM),
        &session(eye, 0.0, 0.0, std::slice::from_ref(&toggle)),
    ));
    assert!((open_deg(&s) - 90.0).abs() < 1e-3);
    let s = state(&replay(
        scene(ROOM),
        &session(eye, 0.0, 0.0, &[toggle.clone(), toggle.clone()]),
    ));
    assert!(open_deg(&s).abs() < 1e-3, "closed again");
    let s = state(&replay(
        scene(ROOM),
        &session(eye, 0.0, 0.0, &[toggle.clone(), frame(&[command("undo")])]),
    ));
    assert!(open_deg(&s).abs() < 1e-3, "undone");
    // Facing away from the door, there is none in front.
    let app = replay(scene(ROOM), &session(eye, 180.0, 0.0, &[toggle]));
    assert!(
        app.notice().is_some_and(|n| n.contains("no door")),
        "{:?}",
        app.notice()
    );
    // The leaf is structure, not an object of the state.
    assert!(s.objects.iter().all(|o| o.name != "ground.door0"));
}

#[test]
fn a_shift_drag_on_the_leaf_swings_it_about_its_hinge() {
    // The hinge: the south end of the opening on the office face of the wall, (5.1, 2.5); the
    // leaf turns clockwise seen from above (south end fixed, north end into the office).
    let pivot = Vec3::new(5.1, 2.5, 1.0);
    let grab = Vec3::new(5.06, 3.3, 1.0);
    let turned = |deg: f32| pivot + Quat::from_rotation_z(-deg.to_radians()) * (grab - pivot);
    let through: Vec<Vec3> = (1..=6).map(|i| turned(i as f32 * 10.0)).collect();
    let eye = Vec3::new(3.0, 3.0, 1.5);
    let s = state(&replay(
        scene(ROOM),
        &session(eye, 0.0, -10.0, &drag("left", &["shift"], grab, &through)),
    ));
    assert!((open_deg(&s) - 60.0).abs() < 0.5, "{}", open_deg(&s));
    // Swinging it the other way holds it closed.
    let back: Vec<Vec3> = (1..=4).map(|i| turned(-(i as f32) * 10.0)).collect();
    let s = state(&replay(
        scene(ROOM),
        &session(eye, 0.0, -10.0, &drag("left", &["shift"], grab, &back)),
    ));
    assert!(open_deg(&s).abs() < 1e-3, "{}", open_deg(&s));
}

#[test]
fn a_door_opened_in_the_session_is_written_back_with_its_angle() {
    use walkedit::save::Saver;
    use walkedit_engine::database::load_path;
    use walkedit_engine::progress::Silent;
    let scenes = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let dir = std::env::temp_dir().join(format!("walkedit-wb-doors-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(scenes.join(ROOM), dir.join(ROOM)).unwrap();
    let path = dir.join(ROOM);
    let db = load_path(&path, &mut Silent).unwrap().0;
    let toggle = frame(&[command("door.toggle")]);
    let app = replay(db, &session(Vec3::new(3.5, 3.0, 1.6), 0.0, 0.0, &[toggle]));
    let line = Saver::default()
        .save_world(app.world())
        .expect("the save is written");
    assert!(line.contains("1 statement(s) replaced"), "{line}");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.lines()
            .any(|l| l == "door 5 2.5 5 3.5 head=2.1 leaf=start swing=right open=90"),
        "{text}"
    );
    assert!(
        !text.contains("instance ground.door0"),
        "a leaf is no instance: {text}"
    );
    let reloaded = load_path(&path, &mut Silent)
        .expect("the saved scene reloads")
        .0;
    let leaf = &reloaded.door_leaves[0];
    let open = leaf.value_at(reloaded.instances[leaf.row].placement);
    assert!((open - 90.0).abs() < 1e-3, "{open}");
    // Saving again with nothing changed writes nothing.
    let app = replay(reloaded, &session(Vec3::new(3.5, 3.0, 1.6), 0.0, 0.0, &[]));
    let line = Saver::default().save_world(app.world()).expect("saved");
    assert!(line.contains("nothing to write"), "{line}");
    std::fs::remove_dir_all(&dir).unwrap();
}
