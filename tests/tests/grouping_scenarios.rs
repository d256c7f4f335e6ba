//! Implicit grouping scenarios (thesis §2.3.2 fig. 6, §3.2.4, §3.2.5 figs. 16 and 17), replayed
//! as sessions on `tests/scenes/grouping-*.walk`. No object has links at load: every group
//! below is found by the gathering the selection starts.

use glam::Vec3;
use walkedit::app::{App, GroupJob};
use walkedit_ecs::Entity;
use walkedit_systems::entity_index::ObjectEntities;
use walkedit_tests::scenario::{
    assert_near, command, down, drag, frame, object, pointer, replay, scene, session, state, up,
};

const ROOM: &str = "grouping-room.walk";
const CELLS: &str = "grouping-cells.walk";
const CYCLES: &str = "grouping-cycles.walk";
const DESK: &str = "grouping-desk.walk";

/// Looking north at the fig. 6 table from its south side, above it.
const TABLE_EYE: Vec3 = Vec3::new(2.0, 0.6, 1.6);
/// Looking north at the fig. 16 table.
const BLOCKS_EYE: Vec3 = Vec3::new(5.5, 0.6, 1.6);

/// A click with `mods` over `at`: press and release in one frame (selects, moves nothing).
fn click(mods: &[&str], at: Vec3) -> String {
    frame(&[pointer(at), down("left", mods), up("left")])
}

/// `n` frames with no events (the gathering steps on).
fn idle(n: usize) -> Vec<String> {
    vec![frame(&[]); n]
}

/// The points from `a` to `b` in `n` equal steps (`b` last).
fn path(a: Vec3, b: Vec3, n: usize) -> Vec<Vec3> {
    (1..=n).map(|i| a.lerp(b, i as f32 / n as f32)).collect()
}

fn position(app: &App, name: &str) -> Vec3 {
    object(&state(app), name).position
}

fn index(app: &App, name: &str) -> usize {
    app.object_row(name)
        .unwrap_or_else(|| panic!("no object {name}"))
}

/// The entity of object `name`.
fn entity(app: &App, name: &str) -> Entity {
    app.world()
        .resource::<ObjectEntities>()
        .of(index(app, name))
        .unwrap_or_else(|| panic!("no entity for {name}"))
}

fn job(app: &App) -> &GroupJob {
    app.world().resource::<GroupJob>()
}

#[test]
fn fig6_the_table_carries_box_c_and_cup_b_and_cup_a_stays_on_the_floor() {
    let start = state(&replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &[])));
    assert!(
        start.objects.iter().all(|o| o.rests_on.is_empty()),
        "no links at load"
    );
    let grab = Vec3::new(1.6, 3.0, 0.75);
    let to = Vec3::new(1.6, 3.8, 0.75);
    let frames = drag("left", &["shift"], grab, &path(grab, to, 8));
    let s = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &frames),
    ));
    assert_near(
        "the table",
        object(&s, "tableT").position,
        Vec3::new(2.0, 3.8, 0.0),
        1e-4,
    );
    assert_near(
        "box C with it",
        object(&s, "boxC").position,
        Vec3::new(2.3, 3.8, 0.75),
        1e-4,
    );
    assert_near(
        "cup B on box C",
        object(&s, "cupB").position,
        Vec3::new(2.3, 3.8, 1.05),
        1e-4,
    );
    assert_eq!(
        object(&s, "cupA").position,
        object(&start, "cupA").position,
        "cup A stays where it was"
    );
    assert_eq!(object(&s, "cupA").rests_on, ["ground.slab0"]);
    assert_eq!(object(&s, "boxC").rests_on, ["tableT"]);
    assert_eq!(object(&s, "cupB").rests_on, ["boxC"]);
}

#[test]
fn fig6_with_grouping_off_the_table_moves_alone() {
    let grab = Vec3::new(1.6, 3.0, 0.75);
    let to = Vec3::new(1.6, 3.8, 0.75);
    let mut frames = vec![frame(&[command("option.grouping=off")])];
    frames.extend(drag("left", &["shift"], grab, &path(grab, to, 8)));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    assert_near(
        "the table",
        position(&app, "tableT"),
        Vec3::new(2.0, 3.8, 0.0),
        1e-4,
    );
    assert_eq!(position(&app, "boxC"), Vec3::new(2.3, 3.0, 0.75));
    assert_eq!(position(&app, "cupB"), Vec3::new(2.3, 3.0, 1.05));
    assert_eq!(job(&app).gathering().queries(), 0, "no gathering ran");
}

#[test]
fn fig16_the_table_carries_the_stacked_blocks() {
    let grab = Vec3::new(5.9, 3.2, 0.75);
    let to = Vec3::new(5.9, 4.0, 0.75);
    let frames = drag("left", &["shift"], grab, &path(grab, to, 8));
    let app = replay(scene(ROOM), &session(BLOCKS_EYE, 90.0, -25.0, &frames));
    let d = Vec3::new(0.0, 0.8, 0.0);
    assert_near(
        "the table",
        position(&app, "table2"),
        Vec3::new(5.5, 3.0, 0.0) + d,
        1e-4,
    );
    for (name, at) in [
        ("block1", Vec3::new(5.3, 3.0, 0.75)),
        ("block2", Vec3::new(5.35, 3.0, 0.95)),
        ("block3", Vec3::new(5.4, 3.0, 1.15)),
    ] {
        assert_near(name, position(&app, name), at + d, 1e-4);
    }
}

#[test]
fn fig16_moving_the_bottom_block_carries_the_blocks_above_it_but_not_the_table() {
    // Grasped at its south face, below block 2's overhang.
    let grab = Vec3::new(5.3, 2.9, 0.85);
    let to = Vec3::new(5.3, 2.7, 0.85);
    let frames = drag("left", &["shift"], grab, &path(grab, to, 4));
    let app = replay(scene(ROOM), &session(BLOCKS_EYE, 90.0, -25.0, &frames));
    assert_eq!(app.selected_rows(), [index(&app, "block1")]);
    let d = Vec3::new(0.0, -0.2, 0.0);
    for (name, at) in [
        ("block1", Vec3::new(5.3, 3.0, 0.75)),
        ("block2", Vec3::new(5.35, 3.0, 0.95)),
        ("block3", Vec3::new(5.4, 3.0, 1.15)),
    ] {
        assert_near(name, position(&app, name), at + d, 1e-4);
    }
    assert_eq!(
        position(&app, "table2"),
        Vec3::new(5.5, 3.0, 0.0),
        "the table it rests on stays"
    );
    let s = state(&app);
    assert_eq!(object(&s, "block1").rests_on, ["table2"]);
    assert_eq!(object(&s, "table2").rests_on, ["ground.slab0"]);
}

#[test]
fn fig17_the_cell_search_reaches_block_3_through_block_2_and_never_checks_cell_d() {
    let eye = Vec3::new(1.0, 1.5, 1.6);
    let mut frames = vec![click(&["shift"], Vec3::new(3.0, 1.5, 0.75))];
    frames.extend(idle(3));
    let selected = replay(scene(CELLS), &session(eye, 0.0, -30.0, &frames));
    assert_eq!(selected.selected_rows(), [index(&selected, "table")]);
    let gathering = job(&selected).gathering();
    assert!(gathering.is_done());
    let cell = |name: &str| {
        let row = index(&selected, name);
        selected.object_record(row).expect("an object").cells
    };
    let (a, d) = (cell("table")[0], cell("block7")[0]);
    assert_eq!(cell("block2").len(), 2, "block 2 lies in cells A and B");
    assert_eq!(cell("block3").len(), 2, "block 3 lies in cells B and C");
    assert!(cell("block6").contains(&d), "block 6 reaches into cell D");
    let b = cell("block2")[1];
    let c = *cell("block3").iter().find(|&&x| x != b).unwrap();
    assert_eq!(gathering.explored_cells(), [a, b, c], "A, then B, then C");
    for name in ["block1", "block2", "block3", "block4", "block5", "block6"] {
        assert!(
            gathering.ever_queried(entity(&selected, name)),
            "{name} was asked"
        );
    }
    assert!(
        !gathering.ever_queried(entity(&selected, "block7")),
        "the objects of cell D are never asked"
    );
    let members: Vec<Entity> = ["table", "block2", "block3"]
        .iter()
        .map(|n| entity(&selected, n))
        .collect();
    assert_eq!(gathering.members(), members);

    frames.push(frame(&[command("selection.offset=-0.5,0,0")]));
    let moved = replay(scene(CELLS), &session(eye, 0.0, -30.0, &frames));
    let d = Vec3::new(-0.5, 0.0, 0.0);
    for (name, at) in [
        ("table", Vec3::new(3.3, 1.5, 0.0)),
        ("block2", Vec3::new(3.88, 1.5, 0.75)),
        ("block3", Vec3::new(4.5, 1.5, 0.8)),
    ] {
        assert_near(name, position(&moved, name), at + d, 1e-4);
    }
    for (name, at) in [
        ("block1", Vec3::new(1.0, 3.0, 0.0)),
        ("block4", Vec3::new(2.0, 0.6, 0.0)),
        ("block5", Vec3::new(6.0, 3.0, 0.0)),
        ("block6", Vec3::new(8.0, 1.5, 0.0)),
        ("block7", Vec3::new(9.0, 3.0, 0.0)),
    ] {
        assert_eq!(position(&moved, name), at, "{name} stays");
    }
}

/// The loaded desk's things and where they stand at load.
const ON_DESK: [(&str, Vec3); 11] = [
    ("cup1", Vec3::new(2.4, 2.8, 0.75)),
    ("cup2", Vec3::new(2.6, 2.8, 0.75)),
    ("cup3", Vec3::new(2.8, 2.8, 0.75)),
    ("cup4", Vec3::new(3.0, 2.8, 0.75)),
    ("cup5", Vec3::new(3.2, 2.8, 0.75)),
    ("cup6", Vec3::new(3.4, 2.8, 0.75)),
    ("cup7", Vec3::new(3.6, 2.8, 0.75)),
    ("book1", Vec3::new(2.6, 3.2, 0.75)),
    ("book2", Vec3::new(3.4, 3.2, 0.75)),
    ("cup8", Vec3::new(2.6, 3.2, 0.79)),
    ("cup9", Vec3::new(3.4, 3.2, 0.79)),
];
const DESK_AT: Vec3 = Vec3::new(3.0, 3.0, 0.0);
const DESK_EYE: Vec3 = Vec3::new(3.0, 1.0, 1.8);

/// One query per frame, then a drag of the desk by its east end over 20 frames.
fn desk_frames(release: bool) -> Vec<String> {
    let grab = Vec3::new(3.75, 3.3, 0.75);
    let to = Vec3::new(3.75, 3.8, 0.75);
    let mut frames = vec![frame(&[command("option.grouping_steps=1")])];
    let mut moves = drag("left", &["shift"], grab, &path(grab, to, 20));
    if !release {
        moves.truncate(7);
    }
    frames.extend(moves);
    frames
}

#[test]
fn a_loaded_desk_moved_one_query_a_frame_gathers_everything_on_it_some_of_it_late() {
    let d = Vec3::new(0.0, 0.5, 0.0);
    // Six frames into the drag: the desk has moved, the first things found have jumped to
    // it, the last are still where they were.
    let mid = replay(
        scene(DESK),
        &session(DESK_EYE, 90.0, -35.0, &desk_frames(false)),
    );
    assert!(mid.drag().is_active());
    let desk_moved = position(&mid, "desk1") - DESK_AT;
    assert!(desk_moved.y > 0.1, "the desk moved: {desk_moved}");
    let arrived = ON_DESK
        .iter()
        .filter(|(name, at)| (position(&mid, name) - (*at + desk_moved)).length() < 1e-4)
        .count();
    let behind = ON_DESK
        .iter()
        .filter(|(name, at)| position(&mid, name) == *at)
        .count();
    assert_eq!(
        arrived + behind,
        ON_DESK.len(),
        "each is either on the desk or behind"
    );
    assert!(
        arrived >= 1 && behind >= 1,
        "{arrived} arrived, {behind} behind"
    );

    // After the drag everything sits exactly where it sat relative to the desk, and the whole
    // move undoes as one chunk, the late joiners back where they stood before the drag.
    let mut app = replay(
        scene(DESK),
        &session(DESK_EYE, 90.0, -35.0, &desk_frames(true)),
    );
    assert_near("the desk", position(&app, "desk1"), DESK_AT + d, 1e-4);
    for (name, at) in ON_DESK {
        assert_near(name, position(&app, name), at + d, 1e-4);
    }
    for name in ["bin1", "bin2", "bin3"] {
        let i = index(&app, name);
        assert_eq!(
            app.object_record(i).expect("an object").placement,
            scene(DESK).instances[i].placement,
            "{name} on the floor stays"
        );
    }
    assert_eq!(app.edit_log().done.len(), 1);
    assert_eq!(app.edit_log().done[0].ops.len(), 1 + ON_DESK.len());
    app.step(&[walkedit::input::Event::Command("undo".to_owned())]);
    let original = scene(DESK);
    for (i, expected) in original.instances.iter().enumerate() {
        let instance = app.object_record(i).expect("an object");
        assert_eq!(
            instance.placement, expected.placement,
            "{} back where it was",
            instance.name
        );
    }
}

#[test]
fn moving_a_dependent_elsewhere_breaks_its_association() {
    // The table moves box C and cup B once (the links are now cached); box C is then dragged
    // off the table onto the floor, taking cup B; the table's next move leaves both behind.
    let mut frames = vec![click(&["shift"], Vec3::new(1.6, 3.0, 0.75))];
    frames.extend(idle(2));
    frames.push(frame(&[command("selection.offset=0,0.4,0")]));
    let c_top = Vec3::new(2.2, 3.3, 1.05);
    frames.extend(drag(
        "left",
        &["shift"],
        c_top,
        &path(c_top, Vec3::new(2.2, 1.6, 1.05), 6),
    ));
    frames.push(click(&["shift"], Vec3::new(1.6, 3.4, 0.75)));
    frames.extend(idle(2));
    frames.push(frame(&[command("selection.offset=0.5,0,0")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let s = state(&app);
    assert_near(
        "the table",
        object(&s, "tableT").position,
        Vec3::new(2.5, 3.4, 0.0),
        1e-4,
    );
    assert_near(
        "box C on the floor",
        object(&s, "boxC").position,
        Vec3::new(2.3, 1.7, 0.0),
        1e-4,
    );
    assert_near(
        "cup B still on box C",
        object(&s, "cupB").position,
        Vec3::new(2.3, 1.7, 0.3),
        1e-4,
    );
    assert_eq!(object(&s, "boxC").rests_on, ["ground.slab0"]);
    assert_eq!(object(&s, "cupB").rests_on, ["boxC"]);
}

#[test]
fn a_stale_link_whose_reference_moved_away_is_dropped_when_met() {
    // Box C's link to the table is cached; the table then moves alone (grouping off), leaving
    // box C and cup B in the air. With grouping on again the next gathering finds the link
    // stale, drops it and asks box C afresh: it rests on the floor below, not on the table.
    let mut frames = vec![click(&["shift"], Vec3::new(1.6, 3.0, 0.75))];
    frames.extend(idle(2));
    frames.push(frame(&[command("option.grouping=off")]));
    frames.push(frame(&[command("selection.offset=0,1,0")]));
    frames.push(frame(&[command("option.grouping=on")]));
    frames.extend(idle(2));
    frames.push(frame(&[command("selection.offset=1,0,0")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let s = state(&app);
    assert_near(
        "the table",
        object(&s, "tableT").position,
        Vec3::new(3.0, 4.0, 0.0),
        1e-4,
    );
    assert_eq!(object(&s, "boxC").position, Vec3::new(2.3, 3.0, 0.75));
    assert_eq!(object(&s, "cupB").position, Vec3::new(2.3, 3.0, 1.05));
    assert_eq!(object(&s, "boxC").rests_on, ["ground.slab0"]);
}

#[test]
fn a_pendant_lamp_under_a_table_does_not_lock_the_table_to_it() {
    // The table's ray from its centre meets the lamp and the lamp's ray meets the table top:
    // a loop, broken at the larger object's link. The table carries the lamp; the lamp moves
    // alone.
    let mut frames = vec![click(&["shift"], Vec3::new(1.7, 3.0, 0.75))];
    frames.extend(idle(2));
    let selected = replay(
        scene(CYCLES),
        &session(Vec3::new(2.0, 0.6, 1.6), 90.0, -25.0, &frames),
    );
    let s = state(&selected);
    assert_eq!(object(&s, "lamp1").rests_on, ["table1"]);
    assert!(
        object(&s, "table1").rests_on.is_empty(),
        "the loop is broken"
    );
    frames.push(frame(&[command("selection.offset=1,0,0")]));
    let app = replay(
        scene(CYCLES),
        &session(Vec3::new(2.0, 0.6, 1.6), 90.0, -25.0, &frames),
    );
    assert_near(
        "the table",
        position(&app, "table1"),
        Vec3::new(3.0, 3.0, 0.0),
        1e-4,
    );
    assert_near(
        "the lamp with it",
        position(&app, "lamp1"),
        Vec3::new(3.0, 3.0, 0.2),
        1e-4,
    );

    // From low down, looking at the lamp's south face under the table top.
    let mut frames = vec![click(&["shift"], Vec3::new(2.0, 2.85, 0.45))];
    frames.extend(idle(2));
    frames.push(frame(&[command("selection.offset=0,0,-0.1")]));
    let app = replay(
        scene(CYCLES),
        &session(Vec3::new(2.0, 1.0, 0.45), 90.0, 0.0, &frames),
    );
    assert_eq!(app.selected_rows(), [index(&app, "lamp1")]);
    assert_near(
        "the lamp",
        position(&app, "lamp1"),
        Vec3::new(2.0, 3.0, 0.1),
        1e-4,
    );
    assert_eq!(
        position(&app, "table1"),
        Vec3::new(2.0, 3.0, 0.0),
        "the table stays"
    );
}

#[test]
fn two_wedges_resting_on_each_other_do_not_lock_each_other() {
    // Fitted slope to slope, each wedge's ray meets the other: the loop breaks at the larger
    // base's link, so the base carries the cap and the cap moves alone.
    let eye = Vec3::new(5.5, 1.2, 2.0);
    let mut frames = vec![click(&["shift"], Vec3::new(5.9, 2.5, 0.2))];
    frames.extend(idle(2));
    frames.push(frame(&[command("selection.offset=0,-1,0")]));
    let app = replay(scene(CYCLES), &session(eye, 90.0, -30.0, &frames));
    assert_eq!(app.selected_rows(), [index(&app, "base1")]);
    let s = state(&app);
    assert!(
        object(&s, "base1").rests_on.is_empty(),
        "the loop is broken"
    );
    assert_eq!(object(&s, "cap1").rests_on, ["base1"]);
    assert_near(
        "the base",
        position(&app, "base1"),
        Vec3::new(5.5, 2.0, 0.0),
        1e-4,
    );
    assert_near(
        "the cap with it",
        position(&app, "cap1"),
        Vec3::new(5.5, 2.0, 0.5),
        1e-4,
    );

    let mut frames = vec![click(&["shift"], Vec3::new(5.5, 3.2, 0.5))];
    frames.extend(idle(2));
    frames.push(frame(&[command("selection.offset=0,0,0.3")]));
    let app = replay(scene(CYCLES), &session(eye, 90.0, -30.0, &frames));
    assert_eq!(app.selected_rows(), [index(&app, "cap1")]);
    assert_near(
        "the cap",
        position(&app, "cap1"),
        Vec3::new(5.5, 3.0, 0.8),
        1e-4,
    );
    assert_eq!(
        position(&app, "base1"),
        Vec3::new(5.5, 3.0, 0.0),
        "the base stays"
    );
}

#[test]
fn back_to_back_on_wall_objects_do_not_lock_each_other() {
    // Each finds the other's back as its closest wall: the loop breaks at the bookcase's link
    // to the smaller locker. The bookcase carries the locker against it; the locker moves
    // away alone.
    let eye = Vec3::new(6.0, 1.5, 1.6);
    let mut frames = vec![click(&["shift"], Vec3::new(4.5, 1.6, 1.0))]; // the case's east side
    frames.extend(idle(2));
    let selected = replay(scene(CYCLES), &session(eye, 180.0, -10.0, &frames));
    assert_eq!(selected.selected_rows(), [index(&selected, "case1")]);
    let s = state(&selected);
    assert_eq!(
        object(&s, "case1").rests_on,
        ["ground.slab0"],
        "the loop is broken"
    );
    assert_eq!(object(&s, "locker1").rests_on, ["case1", "ground.slab0"]);
    frames.push(frame(&[command("selection.offset=0,1,0")]));
    let app = replay(scene(CYCLES), &session(eye, 180.0, -10.0, &frames));
    assert_near(
        "the bookcase",
        position(&app, "case1"),
        Vec3::new(4.0, 2.675, 0.0),
        1e-4,
    );
    assert_near(
        "the locker with it",
        position(&app, "locker1"),
        Vec3::new(4.0, 2.325, 0.0),
        1e-4,
    );

    let mut frames = vec![click(&["shift"], Vec3::new(4.3, 1.3, 0.6))]; // the locker's east side
    frames.extend(idle(2));
    frames.push(frame(&[command("selection.offset=0,-0.5,0")]));
    let app = replay(scene(CYCLES), &session(eye, 180.0, -10.0, &frames));
    assert_eq!(app.selected_rows(), [index(&app, "locker1")]);
    assert_near(
        "the locker",
        position(&app, "locker1"),
        Vec3::new(4.0, 0.825, 0.0),
        1e-4,
    );
    assert_eq!(
        position(&app, "case1"),
        Vec3::new(4.0, 1.675, 0.0),
        "the bookcase stays"
    );
}

#[test]
fn alt_click_takes_a_member_and_what_rests_on_it_out_of_the_group() {
    let mut frames = vec![click(&["shift"], Vec3::new(1.6, 3.0, 0.75))];
    frames.extend(idle(2));
    frames.push(click(&["alt"], Vec3::new(2.3, 2.85, 0.9))); // box C's south face
    frames.extend(idle(2));
    frames.push(frame(&[command("selection.offset=0,0.5,0")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    assert_eq!(app.selected_rows(), [index(&app, "tableT")]);
    assert_eq!(job(&app).excluded(), [entity(&app, "boxC")]);
    assert_near(
        "the table",
        position(&app, "tableT"),
        Vec3::new(2.0, 3.5, 0.0),
        1e-4,
    );
    assert_eq!(position(&app, "boxC"), Vec3::new(2.3, 3.0, 0.75));
    assert_eq!(position(&app, "cupB"), Vec3::new(2.3, 3.0, 1.05));
}

#[test]
fn alt_click_adds_an_object_with_its_dependents() {
    // Cup A on the floor, then box C added by hand: cup B, resting on box C, comes with it;
    // the table box C rests on does not.
    let mut frames = vec![click(&["shift"], Vec3::new(2.0, 2.16, 0.05))]; // cup A's south face
    frames.push(click(&["alt"], Vec3::new(2.3, 2.85, 0.9)));
    frames.extend(idle(2));
    frames.push(frame(&[command("selection.offset=0.5,0,0")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    assert_eq!(
        app.selected_rows(),
        [index(&app, "cupA"), index(&app, "boxC")]
    );
    let d = Vec3::new(0.5, 0.0, 0.0);
    assert_near(
        "cup A",
        position(&app, "cupA"),
        Vec3::new(2.0, 2.2, 0.0) + d,
        1e-4,
    );
    assert_near(
        "box C",
        position(&app, "boxC"),
        Vec3::new(2.3, 3.0, 0.75) + d,
        1e-4,
    );
    assert_near(
        "cup B",
        position(&app, "cupB"),
        Vec3::new(2.3, 3.0, 1.05) + d,
        1e-4,
    );
    assert_eq!(position(&app, "tableT"), Vec3::new(2.0, 3.0, 0.0));
}

#[test]
fn a_grouping_session_replays_to_the_same_state_hash_every_time() {
    let json = session(DESK_EYE, 90.0, -35.0, &desk_frames(true));
    let a = state(&replay(scene(DESK), &json));
    let b = state(&replay(scene(DESK), &json));
    assert_eq!(a.hash, b.hash);
    assert_eq!(a, b);
}

#[test]
fn a_quick_release_leaves_nothing_on_the_desk_behind() {
    // One query a frame and the button up three frames into the drag: the release finishes the
    // search first, so everything on the desk arrives with it, in the same undo chunk.
    let grab = Vec3::new(3.75, 3.3, 0.75);
    let to = Vec3::new(3.75, 3.8, 0.75);
    let mut frames = vec![frame(&[command("option.grouping_steps=1")])];
    frames.extend(drag("left", &["shift"], grab, &path(grab, to, 3)));
    // The search after the release asks again, at rest, what it asked during the drag.
    frames.extend(idle(20));
    let app = replay(scene(DESK), &session(DESK_EYE, 90.0, -35.0, &frames));
    let d = Vec3::new(0.0, 0.5, 0.0);
    assert_near("the desk", position(&app, "desk1"), DESK_AT + d, 1e-4);
    for (name, at) in ON_DESK {
        assert_near(name, position(&app, name), at + d, 1e-4);
    }
    assert_eq!(app.edit_log().done.len(), 1);
    assert_eq!(app.edit_log().done[0].ops.len(), 1 + ON_DESK.len());
    let s = state(&app);
    assert_eq!(object(&s, "cup2").rests_on, ["desk1"]);
    assert_eq!(object(&s, "book1").rests_on, ["desk1"]);
    assert_eq!(object(&s, "cup8").rests_on, ["book1"]);
    assert!(job(&app).gathering().is_done());
}
