//! The `collide` system in the app: a drag with collision checking on links the moving group
//! to the objects of its cells and queries them warm; with it off nothing is linked.
mod app_support;

use app_support::{app_on, fly, SHIFT};

use glam::Vec3;

use walkedit::app::App;
use walkedit::input::{Button, Event};
use walkedit_systems::collide::{Collide, CollideStats};

/// Two rooms joined by a door: the table and a crate in the west room, a crate in the
/// east room.
const SCENE: &str = "\
storey ground 0 3
wall 0 0 8 0
wall 8 0 8 4
wall 8 4 0 4
wall 0 4 0 0
wall 4 0 4 4
door 4 1 4 2
slab 0 0 8 4
box table 1.2 0.8 0.75
box crate 0.4 0.4 0.4
instance table table translate 2 2 0
instance west crate translate 1 3.2 0
instance east crate translate 6 2 0
";

fn app() -> App {
    app_on(
        "two-rooms.walk",
        SCENE,
        fly(Vec3::new(0.5, 2.0, 1.8), 0.0, -30.0),
    )
}

fn collide(app: &App) -> &Collide {
    app.world().resource::<Collide>()
}

fn index(app: &App, name: &str) -> usize {
    app.db()
        .instances
        .iter()
        .position(|i| i.name == name)
        .unwrap_or_else(|| panic!("no object {name}"))
}

/// Shift-down on the table top (a drag begins), `moves` pointer steps east, then idle frames.
fn grab_table(app: &mut App, moves: &[Vec3]) {
    let top = Vec3::new(1.8, 2.0, 0.75);
    app.step(&[Event::PointerWorld(top), Event::Down(Button::Left, SHIFT)]);
    for &m in moves {
        app.step(&[Event::PointerWorld(m)]);
    }
}

#[test]
fn with_collision_on_a_drag_links_the_table_to_its_room_and_queries_warm() {
    let mut app = app();
    let (table, west, east) = (
        index(&app, "table"),
        index(&app, "west"),
        index(&app, "east"),
    );
    app.step(&[Event::Command("option.collision=on".into())]);
    app.step(&[]);
    assert!(
        collide(&app).links().is_empty(),
        "nothing selected, no links"
    );
    assert_eq!(collide(&app).last().queries, 0);

    grab_table(&mut app, &[]);
    assert_eq!(app.selection().objects, [table]);
    assert_eq!(collide(&app).links().links_of(table), [west]);
    assert!(
        !collide(&app).links().is_linked(table, east),
        "the other room"
    );
    let cold = collide(&app).last();
    assert_eq!(cold.queries, 1);

    let path: Vec<Vec3> = (1..=3)
        .map(|i| Vec3::new(1.8 + 0.01 * i as f32, 2.0, 0.75))
        .collect();
    for &p in &path {
        app.step(&[Event::PointerWorld(p)]);
        let frame = collide(&app).last();
        assert_eq!(frame.queries, 1, "the table moved");
        assert!(
            frame.iterations < cold.iterations.max(2),
            "{frame:?} vs {cold:?}"
        );
    }
    let d = collide(&app)
        .links()
        .distance(table, west)
        .expect("queried");
    assert!(d > 0.0 && d < 1.0, "{d}");

    // Release: the table stays selected and linked; held still, nothing is asked.
    app.step(&[Event::Up(Button::Left, SHIFT)]);
    app.step(&[]);
    app.step(&[]);
    assert_eq!(app.selection().objects, [table]);
    assert_eq!(collide(&app).links().links_of(table), [west]);
    assert_eq!(
        collide(&app).last().queries,
        0,
        "{:?}",
        collide(&app).last()
    );

    // Shift-click on nothing: the selection clears and so do the links.
    app.step(&[
        Event::PointerWorld(Vec3::new(3.0, 3.5, 2.99)),
        Event::Down(Button::Left, SHIFT),
        Event::Up(Button::Left, SHIFT),
    ]);
    app.step(&[]);
    assert!(app.selection().objects.is_empty());
    assert!(collide(&app).links().is_empty());
}

#[test]
fn with_collision_off_nothing_is_linked() {
    let mut app = app();
    let table = index(&app, "table");
    grab_table(&mut app, &[Vec3::new(1.9, 2.0, 0.75)]);
    assert_eq!(app.selection().objects, [table]);
    assert!(collide(&app).links().is_empty());
    assert_eq!(collide(&app).last(), CollideStats::default());
}
