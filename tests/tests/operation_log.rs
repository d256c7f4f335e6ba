//! The operation log's property (thesis §3.3): random sequences of moves, copies, deletes,
//! cuts, pastes, renames, loads into the knapsack, undos and redos on
//! `tests/scenes/furnished-room.walk` — undoing everything restores the original state exactly
//! (the state hash of `state_now`), and redoing everything then reaches the state the sequence
//! ended in.

use glam::Vec3;
use proptest::prelude::*;
use walkedit::app::App;
use walkedit::input::{Button, Event, Mods};
use walkedit::replay::{state_hash_now, state_now};
use walkedit_tests::scenario::{replay, scene, session};

/// One step of a sequence.
#[derive(Clone, Debug)]
enum Step {
    Offset(i8, i8, i8),
    Rotate(char, i16),
    Copy,
    Delete,
    Cut,
    Paste,
    PasteCopy,
    Rename(u8),
    Load,
    Undo,
    Redo,
}

impl Step {
    fn command(&self) -> String {
        match self {
            Self::Offset(x, y, z) => format!(
                "selection.offset={},{},{}",
                f32::from(*x) * 0.25,
                f32::from(*y) * 0.25,
                f32::from(*z) * 0.125
            ),
            Self::Rotate(axis, degrees) => format!("selection.rotate={axis},{degrees}"),
            Self::Copy => "knapsack.copy".into(),
            Self::Delete => "delete".into(),
            Self::Cut => "knapsack.cut".into(),
            Self::Paste => "knapsack.paste".into(),
            Self::PasteCopy => "knapsack.paste_copy".into(),
            Self::Rename(n) => format!("knapsack.rename=thing{n}"),
            Self::Load => "knapsack.load=models/table.obj".into(),
            Self::Undo => "undo".into(),
            Self::Redo => "redo".into(),
        }
    }
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        4 => (-4i8..=4, -4i8..=4, -2i8..=2).prop_map(|(x, y, z)| Step::Offset(x, y, z)),
        2 => (prop_oneof![Just('x'), Just('y'), Just('z')], -180i16..=180)
            .prop_map(|(a, d)| Step::Rotate(a, d)),
        2 => Just(Step::Copy),
        1 => Just(Step::Delete),
        1 => Just(Step::Cut),
        2 => Just(Step::Paste),
        1 => Just(Step::PasteCopy),
        1 => (0u8..4).prop_map(Step::Rename),
        1 => Just(Step::Load),
        3 => Just(Step::Undo),
        2 => Just(Step::Redo),
    ]
}

/// The room with the table selected and the pointer on the free floor beside it.
fn start() -> App {
    let shift = Mods {
        shift: true,
        ..Mods::NONE
    };
    let mut app = replay(
        scene("furnished-room.walk"),
        &session(Vec3::new(2.0, 0.6, 1.6), 90.0, -25.0, &[]),
    );
    app.step(&[
        Event::PointerWorld(Vec3::new(1.7, 3.0, 0.75)),
        Event::Down(Button::Left, shift),
        Event::Up(Button::Left, shift),
    ]);
    app.step(&[Event::PointerWorld(Vec3::new(3.2, 2.2, 0.0))]);
    app
}

fn command(app: &mut App, name: &str) {
    app.step(&[Event::Command(name.to_owned())]);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn undoing_everything_restores_the_start_and_redoing_everything_the_end(
        steps in prop::collection::vec(step(), 1..24)
    ) {
        let mut app = start();
        prop_assert_eq!(app.selected_rows(), vec![0]);
        let original = state_hash_now(&app);
        let original_doc = state_now(&app);
        for s in &steps {
            command(&mut app, &s.command());
        }
        let end = state_hash_now(&app);
        let end_doc = state_now(&app);
        let chunks = app.edit_log().done.len();
        for _ in 0..chunks {
            command(&mut app, "undo");
        }
        prop_assert!(app.edit_log().done.is_empty());
        let undone = state_now(&app);
        prop_assert_eq!(&undone.objects, &original_doc.objects);
        prop_assert_eq!(&undone.selection, &original_doc.selection);
        prop_assert_eq!(state_hash_now(&app), original);
        prop_assert!(app.knapsack().items.is_empty());
        for _ in 0..chunks {
            command(&mut app, "redo");
        }
        let redone = state_now(&app);
        prop_assert_eq!(&redone.objects, &end_doc.objects);
        prop_assert_eq!(state_hash_now(&app), end);
    }
}

#[test]
fn a_new_operation_drops_the_redo_list_unless_redo_is_insert() {
    for (mode, kept) in [("drop", 0), ("insert", 1)] {
        let mut app = start();
        command(&mut app, &format!("option.redo={mode}"));
        command(&mut app, "selection.offset=1,0,0");
        command(&mut app, "undo");
        command(&mut app, "selection.offset=0,1,0");
        assert_eq!(app.edit_log().undone.len(), kept, "option.redo={mode}");
        assert_eq!(app.edit_log().done.len(), 1);
    }
}

#[test]
fn one_undo_takes_back_one_gesture_of_several_nodes() {
    let mut app = start();
    let before = state_hash_now(&app);
    command(&mut app, "knapsack.copy");
    // Each copy (of the table and what the grouping found on it) is a copy node and a delete
    // (stow) node, all closed by one chunk mark.
    let copies = app.objects().len() - 6;
    assert!(copies >= 1);
    let log = app.edit_log();
    assert_eq!(log.done.len(), 1);
    assert_eq!(log.nodes(), 2 * copies);
    command(&mut app, "undo");
    assert_eq!(state_hash_now(&app), before);
    assert_eq!(app.notice(), None);
    command(&mut app, "undo");
    assert_eq!(app.notice(), Some("nothing to undo"));
}
