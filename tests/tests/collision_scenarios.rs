//! Collision-checked dragging (`option.collision=on`, the `solid` association) on
//! `tests/scenes/collision-room.walk` and the furnished room: a crate pushed at another stops
//! at contact instead of passing through it; moving the pointer back restores the grab pose;
//! what an object stands on does not stop it sliding.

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
