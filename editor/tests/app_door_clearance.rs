//! The `door-clearance` system of the bundled plug-in in the app: dragging a desk into a
//! doorway warns about it, dragging it out (or undoing the move) clears the warning, and the
//! state lists what is current.
mod app_support;

use app_support::{fly, scene, SHIFT};

use glam::Vec3;

use walkedit::app::App;
use walkedit::input::{Button, Event};
use walkedit::replay::state_now;

/// Two rooms joined by a door (x = 4, y 1..2) and a desk in the west room.
const SCENE: &str = "\
storey ground 0 3
wall 0 0 8 0
wall 8 0 8 4
wall 8 4 0 4
wall 0 4 0 0
wall 4 0 4 4
door 4 1 4 2
slab 0 0 8 4
box desk 1.2 0.6 0.75
instance desk desk translate 2 2.8 0
";

/// Where the pointer grabs the desk top.
const GRAB: Vec3 = Vec3::new(2.0, 2.8, 0.75);
/// Where it takes the grab point to put the desk in front of the door (x 2.6..3.8, y 1.2..1.8:
/// within 0.9 m of the wall's west face at x = 3.9).
const DOORWAY: Vec3 = Vec3::new(3.2, 1.5, 0.75);

const IN_THE_WAY: &str = "stands in the clear way of door ground.door0";

fn app() -> App {
    App::builder(
        scene("two-rooms.walk", SCENE),
        (640, 480),
        fly(Vec3::new(0.5, 2.0, 1.8), 0.0, -30.0),
    )
    .bundled_plugins()
    .build()
    .expect("the app builds with the bundled plug-ins")
}

fn warnings(app: &App) -> Vec<(String, String)> {
    app.warnings()
        .all()
        .iter()
        .map(|w| (w.object.clone(), w.message.clone()))
        .collect()
}

fn desk_in_the_way() -> Vec<(String, String)> {
    vec![("desk".to_owned(), IN_THE_WAY.to_owned())]
}

/// Shift-down on the desk top, the pointer through `path`, then up.
fn drag(app: &mut App, path: &[Vec3]) {
    app.step(&[Event::PointerWorld(GRAB), Event::Down(Button::Left, SHIFT)]);
    for &p in path {
        app.step(&[Event::PointerWorld(p)]);
    }
    app.step(&[Event::Up(Button::Left, SHIFT)]);
}

fn desk_position(app: &App) -> Vec3 {
    app.object_record(0)
        .expect("an object")
        .placement
        .translation
        .into()
}

#[test]
fn a_desk_dragged_into_the_doorway_is_warned_about_until_it_is_dragged_out() {
    let mut app = app();
    app.step(&[]);
    assert!(
        warnings(&app).is_empty(),
        "the desk starts clear of the door"
    );

    app.step(&[Event::PointerWorld(GRAB), Event::Down(Button::Left, SHIFT)]);
    app.step(&[Event::PointerWorld(DOORWAY)]);
    let at = desk_position(&app);
    assert!(
        (at.x - 3.2).abs() < 1e-3 && (at.y - 1.5).abs() < 1e-3,
        "{at}"
    );
    assert_eq!(warnings(&app), desk_in_the_way(), "while dragging");
    app.step(&[]);
    assert_eq!(warnings(&app), desk_in_the_way(), "held still");

    app.step(&[Event::PointerWorld(GRAB)]);
    assert!(warnings(&app).is_empty(), "back where it was");
    app.step(&[Event::PointerWorld(DOORWAY)]);
    app.step(&[Event::Up(Button::Left, SHIFT)]);
    assert_eq!(warnings(&app), desk_in_the_way(), "released in the doorway");

    let state = state_now(&app);
    assert_eq!(state.warnings.len(), 1);
    assert_eq!(state.warnings[0].object, "desk");
    assert_eq!(state.warnings[0].message, IN_THE_WAY);
    assert!(
        state.to_json().contains(&format!(
            "\"warnings\": [\n    {{ \"object\": \"desk\", \"message\": \"{IN_THE_WAY}\" }}\n  ]"
        )),
        "{}",
        state.to_json()
    );

    // Out again, by a second drag from the new place.
    let grab = DOORWAY;
    app.step(&[Event::PointerWorld(grab), Event::Down(Button::Left, SHIFT)]);
    app.step(&[Event::PointerWorld(Vec3::new(2.0, 3.0, 0.75))]);
    app.step(&[Event::Up(Button::Left, SHIFT)]);
    assert!(warnings(&app).is_empty(), "{:?}", warnings(&app));
    assert!(state_now(&app).warnings.is_empty());
}

#[test]
fn undo_and_redo_take_the_warning_with_the_move() {
    let mut app = app();
    drag(&mut app, &[DOORWAY]);
    assert_eq!(warnings(&app), desk_in_the_way());
    app.step(&[Event::Command("undo".into())]);
    assert!(warnings(&app).is_empty(), "undone");
    assert!((desk_position(&app) - Vec3::new(2.0, 2.8, 0.0)).length() < 1e-4);
    app.step(&[Event::Command("redo".into())]);
    assert_eq!(warnings(&app), desk_in_the_way(), "redone");
}

#[test]
fn a_stowed_desk_is_not_in_the_way() {
    let mut app = app();
    drag(&mut app, &[DOORWAY]);
    assert_eq!(warnings(&app), desk_in_the_way());
    app.step(&[Event::Command("delete".into())]);
    assert!(app.stowed().is_stowed(0), "the selected desk is deleted");
    assert!(warnings(&app).is_empty());
}

#[test]
fn the_check_runs_right_after_sync_spatial_marked_with_its_plugin() {
    let app = app();
    let systems: Vec<_> = app.schedule().systems().collect();
    let at = systems
        .iter()
        .position(|s| s.name() == "door_clearance")
        .expect("the plug-in's system is in the schedule");
    assert_eq!(systems[at - 1].name(), "sync_spatial");
    assert_eq!(systems[at].origin(), Some("offset-from-wall"));
}

#[test]
fn the_check_recomputes_only_when_something_moved() {
    use walkedit::app::Warnings;
    use walkedit_plugin_offset_from_wall::door_clearance::CHECK;
    let mut app = app();
    app.step(&[]);
    // A stale entry planted under the check's name survives frames in which nothing moves...
    app.world_mut()
        .resource_mut::<Warnings>()
        .replace(CHECK, vec![("ghost".into(), "planted".into())]);
    app.step(&[]);
    app.step(&[Event::PointerWorld(GRAB)]);
    assert_eq!(warnings(&app), [("ghost".to_owned(), "planted".to_owned())]);
    // ...and goes as soon as something moves.
    drag(&mut app, &[DOORWAY]);
    assert_eq!(warnings(&app), desk_in_the_way());
}
