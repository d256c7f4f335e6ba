//! Collision-checked dragging (`option.collision=on`, the `solid` association) on
//! `tests/scenes/collision-room.walk` and the furnished room: a crate pushed at another stops
//! at contact instead of passing through it; moving the pointer back restores the grab pose;
//! what an object stands on does not stop it sliding; a crate leaning on a block is not pushed
//! into it but slides along it; a wall stops a crate; the whole group is checked (a rod
//! standing on a crate stops it under a shelf the crate alone would pass); a crate goes through
//! a door but not through the wall beside it.

use glam::Vec3;
use walkedit_systems::associations::DEPTH;
use walkedit_tests::scenario::{
    assert_near, command, drag, frame, object, replay, scene, session, state,
};

const CRATES: &str = "collision-room.walk";
const EYE: Vec3 = Vec3::new(3.0, 0.8, 2.0);

/// crateA dragged by its top through `path`, collision checking `on` or off.
fn push(on: bool, path: &[Vec3]) -> Vec<String> {
    let mut frames = vec![frame(&[command(if on {
        "option.collision=on"
    } else {
        "option.collision=off"
    })])];
    frames.extend(drag("left", &["shift"], Vec3::new(2.0, 3.0, 0.6), path));
    frames
}

#[test]
fn a_crate_pushed_at_another_stops_at_contact_with_collision_on() {
    let path = [Vec3::new(3.0, 3.0, 0.6), Vec3::new(5.0, 3.0, 0.6)];
    let free = state(&replay(
        scene(CRATES),
        &session(EYE, 90.0, -30.0, &push(false, &path)),
    ));
    assert_near(
        "unchecked it passes through",
        object(&free, "crateA").position,
        Vec3::new(5.0, 3.0, 0.0),
        1e-4,
    );
    let checked = state(&replay(
        scene(CRATES),
        &session(EYE, 90.0, -30.0, &push(true, &path)),
    ));
    let a = object(&checked, "crateA").position;
    // crateB's west face is at x = 3.7; crateA is 0.6 wide: it stops at 3.4, touching, at most
    // the allowed depth in.
    assert!(
        a.x <= 3.4 + 2.0 * DEPTH && a.x > 3.399,
        "stopped at contact: {a}"
    );
    assert!((a.y - 3.0).abs() < 1e-4 && a.z.abs() < 1e-4, "{a}");
    assert_eq!(object(&checked, "crateA").rests_on, ["ground.slab0"]);
    assert_eq!(
        object(&checked, "crateB").position,
        Vec3::new(4.0, 3.0, 0.0)
    );
}

#[test]
fn moving_the_pointer_back_from_contact_restores_the_grab_pose() {
    let grab = Vec3::new(2.0, 3.0, 0.6);
    let path = [Vec3::new(5.0, 3.0, 0.6), Vec3::new(3.0, 3.0, 0.6), grab];
    let s = state(&replay(
        scene(CRATES),
        &session(EYE, 90.0, -30.0, &push(true, &path)),
    ));
    assert_eq!(object(&s, "crateA").position, Vec3::new(2.0, 3.0, 0.0));
}

#[test]
fn what_an_object_stands_on_does_not_stop_it_sliding() {
    let cup_top = Vec3::new(2.0, 3.0, 0.85);
    let mut frames = vec![frame(&[command("option.collision=on")])];
    frames.extend(drag(
        "left",
        &["shift"],
        cup_top,
        &[Vec3::new(2.2, 2.9, 0.85), Vec3::new(2.4, 2.8, 0.85)],
    ));
    let eye = Vec3::new(2.0, 0.6, 1.6);
    let s = state(&replay(
        scene("furnished-room.walk"),
        &session(eye, 90.0, -25.0, &frames),
    ));
    assert_near(
        "slid along the table top",
        object(&s, "cup1").position,
        Vec3::new(2.4, 2.8, 0.75),
        1e-4,
    );
}

/// The state after dragging the object under `grab` through `path` with collision checking on.
fn checked_drag(grab: Vec3, path: &[Vec3]) -> walkedit::session::state::StateDoc {
    let mut frames = vec![frame(&[command("option.collision=on")])];
    frames.extend(drag("left", &["shift"], grab, path));
    state(&replay(scene(CRATES), &session(EYE, 90.0, -30.0, &frames)))
}

#[test]
fn a_crate_leaning_on_a_block_is_not_pushed_into_it_but_slides_along_it() {
    let grab = Vec3::new(2.0, 1.2, 0.6);
    let into = checked_drag(grab, &[Vec3::new(2.2, 1.2, 0.6), Vec3::new(2.5, 1.3, 0.6)]);
    let c = object(&into, "crateC").position;
    assert!(
        (c - Vec3::new(2.0, 1.2, 0.0)).length() <= 2.0 * DEPTH,
        "pushed into the block it leans on: {c}"
    );
    assert_eq!(object(&into, "blockD").position, Vec3::new(2.6, 1.2, 0.0));
    // Along the face it touches (its normal is x): free.
    let along = checked_drag(grab, &[Vec3::new(2.0, 1.0, 0.6), Vec3::new(2.0, 0.7, 0.6)]);
    assert_near(
        "slid along the block",
        object(&along, "crateC").position,
        Vec3::new(2.0, 0.7, 0.0),
        1e-4,
    );
    // Away from it: free.
    let away = checked_drag(grab, &[Vec3::new(1.5, 1.4, 0.6)]);
    assert_near(
        "pulled away from the block",
        object(&away, "crateC").position,
        Vec3::new(1.5, 1.4, 0.0),
        1e-4,
    );
}

#[test]
fn a_wall_stops_a_crate_without_stop_at_wall() {
    // The west wall is 0.2 thick on x = 0: its room face is at x = 0.1.
    let s = checked_drag(
        Vec3::new(2.0, 3.0, 0.6),
        &[Vec3::new(1.0, 3.0, 0.6), Vec3::new(0.2, 3.0, 0.6)],
    );
    let a = object(&s, "crateA").position;
    assert!(
        a.x >= 0.4 - 2.0 * DEPTH && a.x < 0.401 && (a.y - 3.0).abs() < 1e-4,
        "stopped at the wall: {a}"
    );
}

#[test]
fn the_whole_group_is_checked() {
    // crateB alone passes under the shelf (its top is at 0.6, the shelf's bottom at 1.0); the
    // rod standing on it reaches 1.4 and meets the shelf's south face (y = 4.3) when the crate
    // has moved 1.2 m.
    let grab = Vec3::new(3.8, 3.2, 0.6);
    let path: Vec<Vec3> = [3.3, 3.6, 4.0, 4.4, 4.7, 4.7, 4.7]
        .iter()
        .map(|&y| Vec3::new(3.8, y, 0.6))
        .collect();
    let s = checked_drag(grab, &path);
    let b = object(&s, "crateB").position;
    let r = object(&s, "rodB").position;
    assert!(
        (b.y - 4.2).abs() <= 2.0 * DEPTH + 1e-5 && (b.x - 4.0).abs() < 1e-4,
        "the group stopped when the rod met the shelf: crate {b}, rod {r}"
    );
    assert_near("the rod rode along", r, b + Vec3::new(0.0, 0.0, 0.6), 1e-4);
    assert_eq!(object(&s, "shelf").position, Vec3::new(4.0, 4.6, 1.0));
}

#[test]
fn a_crate_goes_through_a_door_but_not_through_the_wall_beside_it() {
    let through: Vec<Vec3> = [5.6, 6.0, 6.4, 6.8]
        .iter()
        .map(|&y| Vec3::new(3.0, y, 0.6))
        .collect();
    let s = checked_drag(Vec3::new(3.0, 5.2, 0.6), &through);
    assert_near(
        "through the door",
        object(&s, "crateE").position,
        Vec3::new(3.0, 6.8, 0.0),
        1e-4,
    );
    let into: Vec<Vec3> = [5.6, 6.0, 6.4, 6.8]
        .iter()
        .map(|&y| Vec3::new(1.2, y, 0.6))
        .collect();
    let s = checked_drag(Vec3::new(1.2, 5.2, 0.6), &into);
    // The north wall's room face is at y = 5.9: the crate stops with its face there.
    let f = object(&s, "crateF").position;
    assert!(
        (f.y - 5.6).abs() <= 2.0 * DEPTH + 1e-5 && (f.x - 1.2).abs() < 1e-4,
        "stopped at the wall: {f}"
    );
}
