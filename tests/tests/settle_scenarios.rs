//! Pseudo-static simulation in the editor (issue 10; thesis §4.2.1, §4.2.5–4.2.6, fig. 22) on
//! `tests/scenes/settle-room.walk`, by session replays:
//! - `simulate` on a table with two legs in the air: it falls back onto all four;
//! - `simulate` on a book hanging over a table's edge: it tips off onto the floor;
//! - `simulate` on a crate above a ramp: it falls onto the slope, slides down and comes to
//!   rest on the floor past the ramp's foot;
//! - a desk dragged with `option.simulation=on` towards the north wall turns flush against it
//!   and, pulled on into the north-west corner, ends flush against both walls (fig. 22);
//! - `simulate` is one undoable gesture.

use glam::{Quat, Vec3};
use walkedit::session::state::StateDoc;
use walkedit_tests::scenario::{
    command, down, frame, object, pointer, replay, scene, session, state, up,
};

const ROOM: &str = "settle-room.walk";
const EYE: Vec3 = Vec3::new(4.0, 0.4, 2.4);

/// Alt-click on the world point `p`: selects the object there without grabbing it (a
/// shift-press would start a drag, whose chain's gravity could already move it).
fn select_at(p: Vec3) -> Vec<String> {
    vec![
        frame(&[pointer(p), down("left", &["alt"])]),
        frame(&[up("left")]),
    ]
}

/// [`select_at`] `p`, then `simulate`.
fn simulate_at(p: Vec3) -> Vec<String> {
    let mut frames = select_at(p);
    frames.push(frame(&[command("simulate")]));
    frames
}

/// The state after selecting at `p` (nothing moves) and after simulating, from `eye`.
fn before_and_after(yaw: f32, pitch: f32, p: Vec3) -> (StateDoc, StateDoc) {
    let selected = state(&replay(
        scene(ROOM),
        &session(EYE, yaw, pitch, &select_at(p)),
    ));
    let simulated = state(&replay(
        scene(ROOM),
        &session(EYE, yaw, pitch, &simulate_at(p)),
    ));
    (selected, simulated)
}

/// The up axis of a rotation.
fn up_of(q: Quat) -> Vec3 {
    q * Vec3::Z
}

#[test]
fn a_table_with_two_legs_in_the_air_falls_onto_all_four() {
    let (before, after) = before_and_after(110.0, -30.0, Vec3::new(2.3, 1.5, 0.77));
    let tilted = object(&before, "table1");
    assert!(
        up_of(tilted.rotation).z < 0.995,
        "tipped when selected: {tilted:?}"
    );
    let table = object(&after, "table1");
    let up = up_of(table.rotation);
    assert!(up.z > 0.99995, "level on its four legs: {up}");
    assert!(
        table.position.z >= 0.0 && table.position.z < 4e-3,
        "on the floor: {}",
        table.position
    );
    assert_eq!(table.rests_on, ["ground.slab0"]);
}

#[test]
fn a_book_over_the_edge_of_a_table_falls_off_onto_the_floor() {
    // Picked over the table top, so its selection point is over the table.
    let (before, after) = before_and_after(80.0, -30.0, Vec3::new(5.58, 1.5, 0.79));
    assert_eq!(object(&before, "book1").position, Vec3::new(5.7, 1.5, 0.75));
    let book = object(&after, "book1");
    assert!(
        book.position.z < 0.3,
        "fell to the floor: {}",
        book.position
    );
    assert!(book.position.x > 5.6, "beside the table: {}", book.position);
    assert_eq!(book.rests_on, ["ground.slab0"]);
}

#[test]
fn a_crate_dropped_onto_a_ramp_slides_down_onto_the_floor() {
    let (before, after) = before_and_after(70.0, -20.0, Vec3::new(6.5, 3.2, 1.5));
    assert_eq!(object(&before, "crate1").position, Vec3::new(6.5, 3.2, 1.2));
    let crate_ = object(&after, "crate1");
    let up = up_of(crate_.rotation);
    assert!(up.abs().max_element() > 0.9998, "resting on a face: {up}");
    let corners = (0..8).map(|k| {
        let local = Vec3::new(
            if k & 1 == 0 { -0.15 } else { 0.15 },
            if k & 2 == 0 { -0.15 } else { 0.15 },
            if k & 4 == 0 { 0.0 } else { 0.3 },
        );
        crate_.position + crate_.rotation * local
    });
    let (low, near) = corners.fold((f32::INFINITY, f32::INFINITY), |(z, y), c| {
        (z.min(c.z), y.min(c.y))
    });
    assert!(
        (0.0..4e-3).contains(&low),
        "on the floor: {}",
        crate_.position
    );
    assert!(
        near > 4.5 - 0.05,
        "past the ramp's foot: {}",
        crate_.position
    );
    assert_eq!(crate_.rests_on, ["ground.slab0"]);
}

#[test]
fn simulate_is_one_undoable_gesture() {
    let mut frames = simulate_at(Vec3::new(5.58, 1.5, 0.79));
    frames.push(frame(&[command("undo")]));
    let s = state(&replay(scene(ROOM), &session(EYE, 80.0, -30.0, &frames)));
    let book = object(&s, "book1");
    assert_eq!(book.position, Vec3::new(5.7, 1.5, 0.75));
}

#[test]
fn fig22_a_desk_pulled_into_the_corner_ends_flush_against_both_walls() {
    // Grabbed by the middle of its top, pulled at the north wall, then into the north-west
    // corner, holding still at each target while the simulation runs.
    let pull = |simulation: &str| {
        let grab = Vec3::new(2.5, 4.9, 0.75);
        let mut frames = vec![
            frame(&[command(&format!("option.simulation={simulation}"))]),
            frame(&[pointer(grab), down("left", &["shift"])]),
        ];
        let wall = Vec3::new(2.5, 6.6, 0.75);
        let corner = Vec3::new(-0.5, 6.6, 0.75);
        frames.extend((0..40).map(|_| frame(&[pointer(wall)])));
        frames.extend((0..80).map(|_| frame(&[pointer(corner)])));
        frames.push(frame(&[up("left")]));
        state(&replay(scene(ROOM), &session(EYE, 100.0, -15.0, &frames)))
    };
    // Without the simulation the desk keeps its turn and goes where the pointer says.
    let plain = pull("off");
    let turned = object(&plain, "desk1").rotation * Vec3::X;
    assert!(turned.y > 0.25, "still turned 15°: {turned}");
    let s = pull("on");
    let desk = object(&s, "desk1");
    let along = desk.rotation * Vec3::X;
    assert!(along.y.abs() < 5e-3, "flush with the north wall: {along}");
    // 1.4 × 0.7: flush against x = 0.1 and y = 5.9 puts its centre at (0.8, 5.55).
    let p = desk.position;
    assert!(
        (p.x - 0.8).abs() < 5e-3 && (p.y - 5.55).abs() < 5e-3,
        "in the corner: {p}"
    );
    assert!(p.z.abs() < 4e-3, "on the floor: {p}");
}
