//! Pseudo-gravity and anti-gravity scenarios on `tests/scenes/furnished-room.walk`, replayed as
//! sessions (thesis §3.2.3, §3.2.6), each named after the thesis figure it reproduces.

use glam::Vec3;
use walkedit_tests::scenario::{
    assert_near, command, down, drag, frame, object, pointer, replay, scene, session, state, up,
};

const ROOM: &str = "furnished-room.walk";

/// Looking north at the table from its south side, above it.
const TABLE_EYE: Vec3 = Vec3::new(2.0, 0.6, 1.6);

#[test]
fn fig19_a_cup_dragged_off_the_table_falls_to_the_floor() {
    let grab = Vec3::new(2.0, 3.0, 0.85); // the cup's top
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(2.0, 2.75, 0.85), Vec3::new(2.0, 2.3, 0.85)],
    );
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let s = state(&app);
    let cup = object(&s, "cup1");
    assert_near(
        "the cup on the floor",
        cup.position,
        Vec3::new(2.0, 2.3, 0.0),
        1e-4,
    );
    assert_eq!(cup.rests_on, ["ground.slab0"]);
    assert_eq!(s.selection, ["cup1"]);
}

#[test]
fn fig21_moving_the_pointer_back_puts_the_cup_back_on_the_table_without_hysteresis() {
    let grab = Vec3::new(2.0, 3.0, 0.85);
    let start = state(&replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &[])));
    // Off the table (it falls), then back along the same path to where it was grabbed.
    let path = [
        Vec3::new(2.0, 2.75, 0.85),
        Vec3::new(2.0, 2.3, 0.85),
        Vec3::new(2.0, 2.75, 0.85),
        grab,
    ];
    let frames = drag("left", &["shift"], grab, &path);
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let s = state(&app);
    let cup = object(&s, "cup1");
    let before = object(&start, "cup1");
    assert_eq!(cup.position, before.position, "exactly the grab pose");
    assert_eq!(cup.rotation, before.rotation);
    assert_eq!(cup.rests_on, ["table1"]);
}

#[test]
fn fig18_a_fallen_cup_dragged_back_under_the_table_top_is_lifted_onto_it_when_hidden() {
    // The pointer goes off the table and the button comes up there; then a second drag brings
    // it back onto the table top, where it now rests on the table again.
    let grab = Vec3::new(2.0, 3.0, 0.85);
    let mut frames = drag("left", &["shift"], grab, &[Vec3::new(2.0, 2.3, 0.85)]);
    let on_floor = Vec3::new(2.0, 2.3, 0.1); // the fallen cup's top
    frames.extend(drag(
        "left",
        &["shift"],
        on_floor,
        &[Vec3::new(2.0, 3.2, 0.1)],
    ));
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(2.0, 1.4, 2.2), 90.0, -45.0, &frames),
    );
    let s = state(&app);
    let cup = object(&s, "cup1");
    // Dragged under the table top while the table top hides the cup's top from this high
    // eye: it is lifted onto the table.
    assert_near(
        "the cup on the table top",
        cup.position,
        Vec3::new(2.0, 3.2, 0.75),
        1e-4,
    );
    assert_eq!(cup.rests_on, ["table1"]);
}

#[test]
fn fig18_a_cup_slides_under_the_table_while_its_selection_point_is_visible() {
    let grab = Vec3::new(2.0, 2.0, 0.1); // cup2's top, on the floor in front of the table
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(2.0, 2.5, 0.1), Vec3::new(2.0, 3.0, 0.1)],
    );
    // A low eye sees under the table top.
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(2.0, 0.5, 0.4), 90.0, -5.0, &frames),
    );
    let s = state(&app);
    let cup = object(&s, "cup2");
    assert_near(
        "the cup under the table",
        cup.position,
        Vec3::new(2.0, 3.0, 0.0),
        1e-4,
    );
    assert_eq!(cup.rests_on, ["ground.slab0"]);
}

#[test]
fn fig18_a_cup_dragged_under_the_table_jumps_onto_the_top_when_its_selection_point_is_hidden() {
    let grab = Vec3::new(2.0, 2.0, 0.1);
    // Under the table but not under cup1 (at x = 2 on the top), so it lands on the top itself.
    let under = [Vec3::new(2.2, 2.5, 0.1), Vec3::new(2.3, 3.0, 0.1)];
    let frames = drag("left", &["shift"], grab, &under);
    // A high eye near the table: the table top hides the floor under it.
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(2.0, 1.9, 2.0), 90.0, -60.0, &frames),
    );
    let s = state(&app);
    let cup = object(&s, "cup2");
    assert_near(
        "the cup on the table top",
        cup.position,
        Vec3::new(2.3, 3.0, 0.75),
        1e-4,
    );
    assert_eq!(cup.rests_on, ["table1"]);
}

#[test]
fn fig12_a_crate_dragged_onto_the_ramp_turns_to_its_slope() {
    let grab = Vec3::new(6.0, 4.6, 0.3); // the crate's top
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(6.0, 3.8, 0.3), Vec3::new(6.0, 3.0, 0.3)],
    );
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(6.0, 5.7, 1.6), -90.0, -35.0, &frames),
    );
    let s = state(&app);
    let crate_ = object(&s, "crate1");
    // The ramp (y 2..4) falls from 0.5 m at y = 2 to 0 at y = 4: its normal leans to +Y.
    let slope = (0.5f32 / 2.0).atan();
    let normal = Vec3::new(0.0, slope.sin(), slope.cos());
    let up = crate_.rotation * Vec3::Z;
    assert!(
        (up - normal).length() < 1e-4,
        "the crate's up {up} is the ramp's normal {normal}"
    );
    // Its bottom lies on the ramp: the bottom face's centre is on the slope plane.
    let bottom = crate_.position;
    let height_of_ramp = |y: f32| 0.5 * (4.0 - y) / 2.0;
    let above = (bottom.z - height_of_ramp(bottom.y)) * slope.cos();
    assert!(
        above.abs() < 1e-3,
        "the crate's bottom is {above} m off the ramp"
    );
    assert_eq!(crate_.rests_on, ["ramp1"]);
}

#[test]
fn fig13_the_crate_dragged_off_the_ramp_changes_support_to_the_floor_and_stands_upright() {
    let grab = Vec3::new(6.0, 4.6, 0.3);
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(6.0, 3.0, 0.3), Vec3::new(5.0, 3.0, 0.3)],
    );
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(6.0, 5.7, 1.6), -90.0, -35.0, &frames),
    );
    let s = state(&app);
    let crate_ = object(&s, "crate1");
    assert_near(
        "the crate on the floor",
        crate_.position,
        Vec3::new(5.0, 3.0, 0.0),
        1e-4,
    );
    assert!(
        (crate_.rotation * Vec3::Z - Vec3::Z).length() < 1e-5,
        "upright"
    );
    assert_eq!(crate_.rests_on, ["ground.slab0"]);
}

#[test]
fn a_ceiling_lamp_under_anti_gravity_rises_to_the_ceiling_and_stays_on_it() {
    let grab = Vec3::new(4.0, 4.0, 2.0); // the lamp's bottom, seen from below
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(3.5, 4.2, 2.0), Vec3::new(3.0, 4.5, 2.0)],
    );
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(4.0, 2.0, 1.6), 90.0, 15.0, &frames),
    );
    let s = state(&app);
    let lamp = object(&s, "lamp1");
    // Its top (0.1 m above its origin) meets the ceiling at 2.8 m.
    assert_near(
        "the lamp on the ceiling",
        lamp.position,
        Vec3::new(3.0, 4.5, 2.7),
        1e-4,
    );
    assert_eq!(lamp.rests_on, ["ground.ceiling"]);
}

#[test]
fn ctrl_click_warps_the_selection_onto_the_surface_under_the_cursor() {
    let cup_top = Vec3::new(2.0, 3.0, 0.85);
    let floor_spot = Vec3::new(3.5, 1.5, 0.0);
    let table_spot = Vec3::new(1.8, 3.2, 0.75);
    let frames = [
        frame(&[pointer(cup_top), down("left", &["shift"]), up("left")]),
        frame(&[pointer(floor_spot), down("left", &["ctrl"]), up("left")]),
    ];
    let eye = Vec3::new(2.5, 0.4, 1.8);
    let app = replay(scene(ROOM), &session(eye, 80.0, -30.0, &frames));
    let s = state(&app);
    let cup = object(&s, "cup1");
    assert_near(
        "the cup warped to the floor",
        cup.position,
        floor_spot,
        2e-3,
    );
    assert_eq!(cup.rests_on, ["ground.slab0"]);
    // And onto the table top.
    let mut frames = frames.to_vec();
    frames.push(frame(&[
        pointer(table_spot),
        down("left", &["ctrl"]),
        up("left"),
    ]));
    let app = replay(scene(ROOM), &session(eye, 80.0, -30.0, &frames));
    let s = state(&app);
    let cup = object(&s, "cup1");
    assert_near(
        "the cup warped onto the table",
        cup.position,
        table_spot,
        2e-3,
    );
    assert_eq!(cup.rests_on, ["table1"]);
}

#[test]
fn undo_and_redo_take_a_drag_back_and_forth_as_one_chunk() {
    let grab = Vec3::new(2.0, 3.0, 0.85);
    let start = state(&replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &[])));
    let mut frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(2.0, 2.75, 0.85), Vec3::new(2.0, 2.3, 0.85)],
    );
    frames.push(frame(&[command("undo")]));
    let undone = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &frames),
    ));
    assert_eq!(
        object(&undone, "cup1").position,
        object(&start, "cup1").position
    );
    assert!(
        object(&undone, "cup1").rests_on.is_empty(),
        "links as before the drag"
    );
    frames.push(frame(&[command("redo")]));
    let redone = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &frames),
    ));
    assert_near(
        "redone",
        object(&redone, "cup1").position,
        Vec3::new(2.0, 2.3, 0.0),
        1e-4,
    );
    assert_eq!(object(&redone, "cup1").rests_on, ["ground.slab0"]);
}

#[test]
fn numeric_offset_and_rotation_move_the_selection_exactly() {
    let frames = [
        frame(&[
            pointer(Vec3::new(6.0, 4.6, 0.3)),
            down("left", &["shift"]),
            up("left"),
        ]),
        frame(&[command("selection.offset=-1,0.5,0")]),
        frame(&[command("selection.rotate=z,90")]),
    ];
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(6.0, 5.7, 1.6), -90.0, -35.0, &frames),
    );
    let s = state(&app);
    let crate_ = object(&s, "crate1");
    assert_near("offset", crate_.position, Vec3::new(5.0, 5.1, 0.0), 1e-5);
    let x = crate_.rotation * Vec3::X;
    assert!(
        (x - Vec3::Y).length() < 1e-5,
        "turned 90° about z: x axis {x}"
    );
    assert_eq!(app.edit_log().done.len(), 2);
}

#[test]
fn a_cup_resting_on_the_table_travels_with_the_table_and_stays_behind_with_grouping_off() {
    // Nudge the cup on the table (it now rests on the table), then drag the table by its top.
    let cup_top = Vec3::new(2.0, 3.0, 0.85);
    let mut frames = drag("left", &["shift"], cup_top, &[Vec3::new(2.1, 3.0, 0.85)]);
    let table_top = Vec3::new(1.7, 3.0, 0.75);
    frames.extend(drag(
        "left",
        &["shift"],
        table_top,
        &[Vec3::new(1.2, 3.4, 0.75)],
    ));
    let s = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &frames),
    ));
    assert_near(
        "the table",
        object(&s, "table1").position,
        Vec3::new(1.5, 3.4, 0.0),
        1e-4,
    );
    assert_near(
        "the cup with it",
        object(&s, "cup1").position,
        Vec3::new(1.6, 3.4, 0.75),
        1e-4,
    );
    let mut off = vec![frame(&[command("option.grouping=off")])];
    off.extend(frames);
    let s = state(&replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &off)));
    assert_near(
        "the cup stays",
        object(&s, "cup1").position,
        Vec3::new(2.1, 3.0, 0.75),
        1e-4,
    );
}

#[test]
fn behaviour_commands_change_the_chain_of_the_selected_object_at_run_time() {
    // Without pseudo-gravity the cup stays at the table top's height when dragged off it; with
    // anti-gravity added instead it rises to the ceiling.
    let cup_top = Vec3::new(2.0, 3.0, 0.85);
    let select = frame(&[pointer(cup_top), down("left", &["shift"]), up("left")]);
    let off_table = [Vec3::new(2.0, 2.3, 0.85)];
    let mut frames = vec![
        select.clone(),
        frame(&[command("behavior.remove=pseudo-gravity")]),
    ];
    frames.extend(drag("left", &["shift"], cup_top, &off_table));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    assert!(app
        .behaviors()
        .of(app.objects().entity(1).expect("an object"))
        .associations
        .is_empty());
    let s = state(&app);
    assert_near(
        "floating",
        object(&s, "cup1").position,
        Vec3::new(2.0, 2.3, 0.75),
        1e-4,
    );
    assert!(object(&s, "cup1").rests_on.is_empty());
    let mut frames = vec![
        select,
        frame(&[
            command("behavior.add=anti-gravity"),
            command("behavior.move=anti-gravity,0"),
        ]),
        frame(&[command("behavior.remove=pseudo-gravity")]),
    ];
    frames.extend(drag("left", &["shift"], cup_top, &off_table));
    let s = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &frames),
    ));
    assert_near(
        "on the ceiling",
        object(&s, "cup1").position,
        Vec3::new(2.0, 2.3, 2.7),
        1e-4,
    );
    assert_eq!(object(&s, "cup1").rests_on, ["ground.ceiling"]);
}

#[test]
fn an_unknown_procedure_is_refused_with_a_notice_and_changes_nothing() {
    let cup_top = Vec3::new(2.0, 3.0, 0.85);
    let frames = [
        frame(&[pointer(cup_top), down("left", &["shift"]), up("left")]),
        frame(&[command("behavior.add=levitate")]),
    ];
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    assert!(app
        .notice()
        .is_some_and(|n| n.contains("unknown association `levitate`")));
    assert_eq!(
        app.behaviors()
            .of(app.objects().entity(1).expect("an object"))
            .associations,
        ["pseudo-gravity"]
    );
}

#[test]
fn a_drag_session_replays_to_the_same_state_hash_every_time() {
    let grab = Vec3::new(2.0, 3.0, 0.85);
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(2.0, 2.75, 0.85), Vec3::new(2.0, 2.3, 0.85)],
    );
    let json = session(TABLE_EYE, 90.0, -25.0, &frames);
    let a = replay(scene(ROOM), &json);
    let b = replay(scene(ROOM), &json);
    assert_eq!(state(&a).hash, state(&b).hash);
    assert_eq!(a.state_hash(), b.state_hash());
}

#[test]
fn fig13_a_cup_grasped_at_its_foot_stays_on_the_table_top_it_stands_on() {
    // The selection point on the cup's side at the very bottom: on the table top itself.
    let foot = Vec3::new(2.0, 2.96, 0.75);
    let frames = drag(
        "left",
        &["shift"],
        foot,
        &[Vec3::new(2.1, 2.9, 0.75), Vec3::new(2.2, 2.8, 0.75)],
    );
    let s = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &frames),
    ));
    assert_near(
        "still on the table",
        object(&s, "cup1").position,
        Vec3::new(2.2, 2.84, 0.75),
        1e-3,
    );
    assert_eq!(object(&s, "cup1").rests_on, ["table1"]);
}

#[test]
fn scaling_is_refused_until_the_option_turns_it_on() {
    let top = Vec3::new(6.0, 4.6, 0.3);
    let above = [Vec3::new(6.0, 4.6, 0.5), Vec3::new(6.0, 4.6, 0.8)];
    let eye = Vec3::new(6.0, 5.7, 1.6);
    let mut frames = vec![
        frame(&[pointer(top), down("left", &["shift"]), up("left")]),
        frame(&[command("behavior.relocation=scale")]),
    ];
    frames.extend(drag("left", &["shift"], top, &above));
    let app = replay(scene(ROOM), &session(eye, -90.0, -35.0, &frames));
    assert!(app
        .notice()
        .is_some_and(|n| n.contains("option.scaling=on")));
    let s = state(&app);
    assert_eq!(object(&s, "crate1").scale.to_vec3(), Vec3::ONE);
    let mut on = vec![frame(&[command("option.scaling=on")])];
    on.extend(frames);
    let s = state(&replay(scene(ROOM), &session(eye, -90.0, -35.0, &on)));
    let crate_ = object(&s, "crate1");
    let scale = crate_.scale.to_vec3();
    assert!(
        scale.x > 1.2 && scale.x == scale.y && scale.y == scale.z,
        "grown evenly: {scale}"
    );
    // About its bottom centre: it still stands on the floor where it stood.
    assert_near(
        "bottom centre kept",
        crate_.position,
        Vec3::new(6.0, 4.6, 0.0),
        1e-4,
    );
}
