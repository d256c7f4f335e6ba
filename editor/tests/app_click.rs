//! A shift-click without motion commits nothing: the press frame does not run the chain, so a
//! book lying over a table's edge stays where it is; a drag that does move it still drops it.

mod app_support;

use app_support::{app_on, fly, walled_room, SHIFT};

use glam::Vec3;
use walkedit::app::App;
use walkedit::input::{Button, Event};

/// The walled room holds a table and a book lying half over the table's east edge.
const REST: &str = "\
box table 1.2 0.8 0.75
box book 0.3 0.2 0.04
behave book on-horizontal pseudo-gravity
instance table table translate 3 2 0
instance book book translate 3.7 2 0.75
";

/// The book's top, beyond the table's edge.
const BOOK_TOP: Vec3 = Vec3::new(3.75, 2.0, 0.79);

fn app() -> App {
    app_on(
        "book.walk",
        &walled_room(REST),
        fly(Vec3::new(3.75, 0.5, 1.6), 90.0, -30.0),
    )
}

fn book(app: &App) -> Vec3 {
    let book = app.object_row("book").expect("the book");
    let book = app.object_record(book).expect("the book");
    book.placement.translation.into()
}

#[test]
fn a_shift_click_on_a_book_over_an_edge_moves_nothing_and_commits_nothing() {
    for held in [0, 1, 10] {
        let mut app = app();
        let start = book(&app);
        app.step(&[
            Event::PointerWorld(BOOK_TOP),
            Event::Down(Button::Left, SHIFT),
        ]);
        for _ in 0..held {
            app.step(&[]);
        }
        assert_eq!(book(&app), start, "held {held} frames: nothing stepped");
        app.step(&[Event::Up(Button::Left, SHIFT)]);
        app.step(&[]);
        assert_eq!(book(&app), start, "released after {held} frames");
        assert_eq!(app.edit_log().nodes(), 0, "a click commits nothing");
        assert_eq!(
            app.selection().objects.len(),
            1,
            "the click selected the book"
        );
    }
}

#[test]
fn a_drag_of_the_same_book_runs_the_chain_and_drops_it() {
    let mut app = app();
    let start = book(&app);
    app.step(&[
        Event::PointerWorld(BOOK_TOP),
        Event::Down(Button::Left, SHIFT),
    ]);
    app.step(&[Event::PointerWorld(BOOK_TOP + Vec3::new(0.05, 0.0, 0.0))]);
    app.step(&[Event::Up(Button::Left, SHIFT)]);
    app.step(&[]);
    let end = book(&app);
    assert!(
        end.z < start.z - 0.5,
        "moved over the edge, the book falls to the floor: {start} → {end}"
    );
    assert!(app.edit_log().nodes() > 0, "the drag is one undoable chunk");
}
