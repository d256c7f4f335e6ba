//! Commands are parsed once, at input: a bad one is refused with a message naming it (shown as
//! the notice) and changes nothing; a number option takes any value in its range.

mod app_support;

use app_support::{app_on, fly};

use glam::Vec3;
use walkedit::app::App;
use walkedit::input::Event;

fn app() -> App {
    let scene = "storey ground 0 3\nslab 0 0 4 4\nbox crate 0.4 0.4 0.4\ninstance crate crate translate 2 2 0\n";
    app_on(
        "crate.walk",
        scene,
        fly(Vec3::new(1.0, 1.0, 1.6), 45.0, -20.0),
    )
}

#[test]
fn a_number_option_takes_any_value_in_its_range() {
    let mut app = app();
    app.step(&[Event::Command("option.eye_height=1.63".into())]);
    assert_eq!(app.settings().eye_height, Some(1.63));
    app.step(&[Event::Command("option.grouping_steps=100".into())]);
    assert_eq!(app.settings().grouping_steps, 100);
    assert_eq!(app.notice(), None);
}

#[test]
fn a_bad_command_is_refused_naming_it_and_changes_nothing() {
    let mut app = app();
    let before = app.settings().clone();
    app.step(&[Event::Command("option.eye_height=12".into())]);
    let notice = app.notice().expect("the refusal is said").to_owned();
    assert!(
        notice.contains("eye_height") && notice.contains("0.3 to 3"),
        "{notice}"
    );
    assert_eq!(*app.settings(), before);
    app.step(&[Event::Command("selection.ofset=1,0,0".into())]);
    let notice = app.notice().expect("the refusal is said").to_owned();
    assert!(
        notice.contains("unknown command \"selection.ofset=1,0,0\""),
        "{notice}"
    );
    assert!(app.input().commands.is_empty());
}
