//! A release is an event of its frame: `relocate` and `associate` step it, `group` publishes
//! the late members, `commit` closes the chunk, and `undo` — after `commit` — can undo the
//! drag in the very frame it is released.

mod app_support;

use app_support::{app_on, fly, walled_room, SHIFT};

use glam::Vec3;
use walkedit::app::App;
use walkedit::input::{Button, Event};

/// The walled room holds a table and a book lying on it.
const REST: &str = "\
box table 1.2 0.8 0.75
box book 0.3 0.2 0.04
behave table on-horizontal pseudo-gravity
behave book on-horizontal pseudo-gravity
instance table table translate 3 2 0
instance book book translate 3 2 0.75
";

/// The table's top beside the book.
const TABLE_TOP: Vec3 = Vec3::new(2.6, 2.0, 0.75);

fn app() -> App {
    app_on(
        "table.walk",
        &walled_room(REST),
        fly(Vec3::new(3.0, 0.3, 1.8), 90.0, -35.0),
    )
}

fn at(app: &App, name: &str) -> Vec3 {
    let row = app.object_row(name).expect(name);
    let i = app.object_record(row).expect(name);
    i.placement.translation.into()
}

/// Presses on the table, moves 0.4 m east and releases with `with_release` in the release
/// frame.
fn drag_table(app: &mut App, with_release: &[Event]) {
    app.step(&[
        Event::PointerWorld(TABLE_TOP),
        Event::Down(Button::Left, SHIFT),
    ]);
    app.step(&[Event::PointerWorld(TABLE_TOP + Vec3::new(0.4, 0.0, 0.0))]);
    let mut release = vec![Event::Up(Button::Left, SHIFT)];
    release.extend_from_slice(with_release);
    app.step(&release);
    app.step(&[]);
}

#[test]
fn a_released_drag_commits_the_table_and_the_book_on_it_as_one_chunk() {
    let mut app = app();
    let (table, book) = (at(&app, "table"), at(&app, "book"));
    drag_table(&mut app, &[]);
    let moved = at(&app, "table") - table;
    assert!(moved.x > 0.3, "the table followed the pointer: {moved}");
    assert!(
        (at(&app, "book") - book - moved).length() < 1e-4,
        "the book rode on the table"
    );
    assert_eq!(app.edit_log().done.len(), 1, "one gesture, one chunk");
    assert!(
        !app.drag().is_active(),
        "the release ended the manipulation"
    );
}

#[test]
fn an_undo_in_the_frame_of_the_release_undoes_that_drag() {
    let mut app = app();
    let (table, book) = (at(&app, "table"), at(&app, "book"));
    drag_table(&mut app, &[Event::Command("undo".into())]);
    assert_eq!(at(&app, "table"), table, "the drag was undone");
    assert_eq!(at(&app, "book"), book, "and the book with it");
    assert_eq!(app.edit_log().done.len(), 0);
    assert_eq!(app.edit_log().undone.len(), 1, "the drag can be redone");
}
