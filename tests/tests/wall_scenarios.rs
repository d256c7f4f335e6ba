//! On-wall, on-surface, in-corner and stop-at-wall scenarios on `tests/scenes/walls-room.walk`,
//! replayed as sessions (thesis §3.2.2–3.2.6), each named after the thesis figure it
//! reproduces.

use glam::Vec3;
use walkedit_tests::scenario::{assert_near, drag, object, replay, scene, session, state};

const ROOM: &str = "walls-room.walk";

#[test]
fn fig14_a_bookcase_dragged_along_the_wall_stays_flush_against_it_and_on_the_floor() {
    let grab = Vec3::new(5.0, 0.675, 0.9); // the middle of its front
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(4.5, 0.8, 0.9), Vec3::new(4.0, 0.9, 0.9)],
    );
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(5.0, 4.0, 1.6), -90.0, -20.0, &frames),
    );
    let s = state(&app);
    let bookcase = object(&s, "bookcase1");
    // Its back (0.175 m behind its origin) on the south wall's face at y = 0.1.
    assert_near(
        "flush and on the floor",
        bookcase.position,
        Vec3::new(4.0, 0.275, 0.0),
        1e-3,
    );
    assert_eq!(bookcase.rests_on, ["ground.wall0", "ground.slab0"]);
}

#[test]
fn fig11_a_turned_bookcase_turns_its_back_flush_to_the_wall() {
    let grab = Vec3::new(2.5, 0.78, 0.9);
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(2.6, 0.8, 0.9), Vec3::new(2.7, 0.8, 0.9)],
    );
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(2.5, 4.0, 1.6), -90.0, -20.0, &frames),
    );
    let s = state(&app);
    let bookcase = object(&s, "bookcase2");
    let back = bookcase.rotation * Vec3::NEG_Y;
    assert!(
        (back - Vec3::NEG_Y).length() < 1e-4,
        "its back faces the wall: {back}"
    );
    assert!(
        (bookcase.position.y - 0.275).abs() < 1e-3,
        "flush: {}",
        bookcase.position
    );
    assert!(
        bookcase.position.z.abs() < 1e-4,
        "on the floor: {}",
        bookcase.position
    );
}

#[test]
fn fig9_a_picture_slid_along_the_wall_stays_flush_and_turns_round_the_corner() {
    let grab = Vec3::new(6.5, 5.85, 1.7); // the middle of its front
    let eye = Vec3::new(4.0, 2.5, 1.6);
    // Along the north wall: the same distance out, unturned. The selection point stays on the
    // cursor ray, on the manifold 5 cm in front of the wall (where the picture's front is).
    let along = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(6.8, 5.85, 1.75), Vec3::new(7.0, 5.85, 1.8)],
    );
    let s = state(&replay(scene(ROOM), &session(eye, 45.0, 0.0, &along)));
    let picture = object(&s, "picture1");
    assert_near(
        "along the wall",
        picture.position,
        Vec3::new(7.0, 5.875, 1.6),
        1e-3,
    );
    let back = picture.rotation * Vec3::NEG_Y;
    assert!(
        (back - Vec3::Y).length() < 1e-4,
        "still facing the room: back {back}"
    );
    // Round the inside corner onto the east wall (its face at x = 7.9): it turns to face −X.
    let round = drag(
        "left",
        &["shift"],
        grab,
        &[
            Vec3::new(7.5, 5.9, 1.7),
            Vec3::new(7.9, 5.2, 1.7),
            Vec3::new(7.9, 4.5, 1.7),
        ],
    );
    let s = state(&replay(scene(ROOM), &session(eye, 45.0, 0.0, &round)));
    let picture = object(&s, "picture1");
    let back = picture.rotation * Vec3::NEG_Y;
    assert!(
        (back - Vec3::X).length() < 1e-3,
        "its back turned to the east wall: {back}"
    );
    assert!(
        (picture.position.x - 7.875).abs() < 1e-3,
        "flush on the east wall: {}",
        picture.position
    );
    assert!(
        picture.rests_on.iter().any(|w| w == "ground.wall1"),
        "{:?}",
        picture.rests_on
    );
}

#[test]
fn in_corner_a_cabinet_pushed_into_the_corner_touches_both_walls() {
    let grab = Vec3::new(1.2, 4.8, 1.0); // its top
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(0.9, 5.2, 1.0), Vec3::new(0.7, 5.4, 1.0)],
    );
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(3.0, 2.5, 2.2), 135.0, -30.0, &frames),
    );
    let s = state(&app);
    let cabinet = object(&s, "cabinet1");
    // The north-west corner's faces: x = 0.1 and y = 5.9; the cabinet is 0.5 m square.
    assert_near(
        "in the corner",
        cabinet.position,
        Vec3::new(0.35, 5.65, 0.0),
        1e-3,
    );
    assert_eq!(
        cabinet.rests_on.len(),
        3,
        "two walls and the floor: {:?}",
        cabinet.rests_on
    );
}

#[test]
fn stop_at_wall_a_desk_pushed_at_a_wall_stops_in_front_of_it() {
    let grab = Vec3::new(4.0, 3.0, 0.75); // its top
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(4.0, 4.5, 0.75), Vec3::new(4.0, 6.5, 0.75)],
    );
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(4.0, 1.0, 1.6), 90.0, -20.0, &frames),
    );
    let s = state(&app);
    let desk = object(&s, "desk1");
    let far_side = desk.position.y + 0.35;
    assert!(
        far_side <= 5.9 + 1e-3,
        "the desk's far side {far_side} is past the wall at 5.9"
    );
    assert!(far_side > 5.5, "it went up to the wall: {far_side}");
    assert!(desk.position.z.abs() < 1e-4);
}

#[test]
fn the_bundled_offset_from_wall_plug_in_keeps_a_desk_half_a_metre_out_from_the_wall() {
    use walkedit_tests::scenario::{command, down, frame, pointer, up};
    let grab = Vec3::new(4.0, 3.0, 0.75); // the desk's top
    let mut frames = vec![
        frame(&[pointer(grab), down("left", &["shift"]), up("left")]),
        frame(&[command("behavior.add=offset-from-wall")]),
    ];
    frames.extend(drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(4.0, 4.5, 0.75), Vec3::new(4.0, 5.3, 0.75)],
    ));
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(4.0, 1.0, 1.6), 90.0, -20.0, &frames),
    );
    assert_eq!(app.notice(), None);
    let s = state(&app);
    let desk = object(&s, "desk1");
    // The north wall's face is at y = 5.9; the desk reaches 0.35 m from its origin.
    assert!(
        (5.9 - (desk.position.y + 0.35) - 0.5).abs() < 1e-3,
        "0.5 m out: {}",
        desk.position
    );
    assert!(
        desk.rests_on.iter().any(|r| r == "ground.wall2"),
        "{:?}",
        desk.rests_on
    );
}
