//! `simulate` in the full `hall` building (issue 10): a desk standing against its wall, with
//! its chair tucked under it (the chair overlaps the desk's convex pieces, which fill the knee
//! hole), lifted 40 cm, moved and tipped by 10°, settles back level onto the floor; standing
//! where it was generated, it is balanced and stays.

use glam::Vec3;
use walkedit::app::App;
use walkedit_engine::database::load_generated;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_tests::scenario::{command, down, frame, object, pointer, replay, session, state, up};

const DESK: &str = "ground_s00_desk1";

/// `hall` after alt-clicking the desk's top where nothing stands on it, then `then`.
fn desk_then(then: &[&str]) -> App {
    let (db, _) = load_generated(&generate(Preset::Hall, 1), &mut Silent).expect("hall loads");
    let mut frames = vec![
        frame(&[pointer(Vec3::new(0.25, 0.4, 0.75)), down("left", &["alt"])]),
        frame(&[up("left")]),
    ];
    frames.extend(then.iter().map(|c| frame(&[command(c)])));
    replay(
        db,
        &session(Vec3::new(2.57, 1.03, 1.6), 180.0, -20.0, &frames),
    )
}

#[test]
fn a_lifted_and_tipped_desk_settles_back_level_onto_the_floor() {
    let tipped = state(&desk_then(&[
        "selection.offset=0.2,0,0.4",
        "selection.rotate=y,10",
    ]));
    let before = object(&tipped, DESK);
    assert!((before.rotation * Vec3::Z).z < 0.99, "tipped: {before:?}");
    let app = desk_then(&[
        "selection.offset=0.2,0,0.4",
        "selection.rotate=y,10",
        "simulate",
    ]);
    let after = state(&app);
    let desk = object(&after, DESK);
    let up_axis = desk.rotation * Vec3::Z;
    assert!(up_axis.z > 0.99995, "level: {up_axis}");
    assert!(
        desk.position.z >= 0.0 && desk.position.z < 4e-3,
        "on the floor: {}",
        desk.position
    );
    assert_eq!(desk.rests_on, ["ground.slab0"]);
    let notice = app.notice().unwrap_or_default();
    assert!(notice.contains(&format!("{DESK} settled")), "{notice}");
}

#[test]
fn a_desk_standing_where_it_was_generated_stays() {
    let before = state(&desk_then(&[]));
    let app = desk_then(&["simulate"]);
    let after = state(&app);
    let (a, b) = (object(&before, DESK), object(&after, DESK));
    assert!(
        a.position.distance(b.position) < 2e-3,
        "{} → {}",
        a.position,
        b.position
    );
    assert!(a.rotation.angle_between(b.rotation) < 1e-3);
    let notice = app.notice().unwrap_or_default();
    assert!(notice.contains(&format!("{DESK} settled")), "{notice}");
}
