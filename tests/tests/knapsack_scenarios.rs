//! Knapsack scenarios on `tests/scenes/furnished-room.walk` (thesis §3.4), replayed as
//! sessions: a loaded table cut, carried to another spot and pasted; what is stowed is
//! invisible and intangible; copies get unique names, the same on every replay; an undone
//! paste puts the item back in the knapsack.

use glam::Vec3;
use walkedit::app::{pick_at, world_to_pixel, SelectBy};
use walkedit::commands;
use walkedit_engine::visibility::VisibleSet;
use walkedit_tests::scenario::{
    assert_near, command, down, drag, frame, object, pointer, replay, scene, session, state, up,
};

const ROOM: &str = "furnished-room.walk";

/// Looking north at the table from its south side, above it.
const TABLE_EYE: Vec3 = Vec3::new(2.0, 0.6, 1.6);

/// A point on the table top, clear of the cup.
const TABLE_TOP: Vec3 = Vec3::new(1.7, 3.0, 0.75);

/// The other spot: looking north at the free floor east of the table.
fn other_spot() -> String {
    concat!(
        "{ \"camera\": { \"eye\": [4.5, 0.5, 1.6], \"yaw_deg\": 90, \"pitch_deg\": -40, ",
        "\"fov_y_deg\": 60, \"mode\": \"fly\" } }"
    )
    .to_owned()
}

/// Where the table is pasted: the floor in view from the other spot.
const PASTE_AT: Vec3 = Vec3::new(4.5, 2.0, 0.0);

/// Where the second cup is warped to on the table top.
const CUP2_ON_TABLE: Vec3 = Vec3::new(2.3, 3.2, 0.75);

/// Warp the floor cup onto the table (ctrl+click there with it selected) and nudge the cup on
/// the table: both now rest on the table. Then select the table.
fn loaded_table_selected() -> Vec<String> {
    let mut frames = vec![
        frame(&[
            pointer(Vec3::new(2.0, 2.0, 0.1)),
            down("left", &["shift"]),
            up("left"),
        ]),
        frame(&[pointer(CUP2_ON_TABLE), down("left", &["ctrl"]), up("left")]),
    ];
    let cup_top = Vec3::new(2.0, 3.0, 0.85);
    frames.extend(drag(
        "left",
        &["shift"],
        cup_top,
        &[Vec3::new(2.1, 3.0, 0.85)],
    ));
    frames.push(frame(&[
        pointer(TABLE_TOP),
        down("left", &["shift"]),
        up("left"),
    ]));
    frames
}

/// The frames of cutting the loaded table, walking to the other spot and pasting it there.
fn cut_walk_paste() -> Vec<String> {
    let mut frames = loaded_table_selected();
    frames.push(frame(&[command("knapsack.cut")]));
    frames.push(frame(&[other_spot()]));
    frames.push(frame(&[pointer(PASTE_AT)]));
    frames.push(frame(&[command("knapsack.paste")]));
    frames
}

#[test]
fn a_cut_table_and_the_cup_on_it_arrive_together_where_it_is_pasted_and_settle() {
    let app = replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &cut_walk_paste()),
    );
    let s = state(&app);
    let table = object(&s, "table1");
    let cup = object(&s, "cup1");
    assert_near("the table on the floor", table.position, PASTE_AT, 1e-3);
    assert_eq!(table.rests_on, ["ground.slab0"]);
    assert_near(
        "the cup where it sat on the table",
        cup.position,
        PASTE_AT + Vec3::new(0.1, 0.0, 0.75),
        1e-3,
    );
    assert_eq!(cup.rests_on, ["table1"]);
    let cup2 = object(&s, "cup2");
    assert_near(
        "the warped cup where it sat on the table",
        cup2.position,
        PASTE_AT + (CUP2_ON_TABLE - Vec3::new(2.0, 3.0, 0.0)),
        1e-3,
    );
    assert_eq!(cup2.rests_on, ["table1"]);
    assert!(!table.stowed && !cup.stowed && !cup2.stowed);
    assert!(app.knapsack().items.is_empty());
    assert_eq!(s.selection, ["table1"]);
    assert_eq!(app.notice(), None);
}

#[test]
fn what_is_cut_is_invisible_and_intangible() {
    let mut frames = loaded_table_selected();
    frames.push(frame(&[command("knapsack.cut")]));
    frames.push(frame(&[]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let s = state(&app);
    assert!(object(&s, "table1").stowed && object(&s, "cup1").stowed);
    assert!(object(&s, "cup2").stowed, "it rested on the table");
    assert!(!object(&s, "ramp1").stowed);
    assert!(s.selection.is_empty());
    let visible = &app.world().resource::<VisibleSet>().instances;
    for stowed in [0u32, 1, 2] {
        assert!(
            !visible.contains(&stowed),
            "stowed object {stowed} is in the visible set: {visible:?}"
        );
    }
    assert!(!visible.is_empty(), "the rest of the room is still visible");
    // A probe through where the table top was hits the floor behind it.
    let pixel = world_to_pixel(&app.camera(), app.viewport(), TABLE_TOP).expect("in view");
    for by in [SelectBy::Faces, SelectBy::Boxes] {
        let hit = pick_at(
            &app.objects(),
            app.world().resource(),
            app.viewport(),
            Some(pixel),
            by,
        );
        assert!(
            hit.is_none_or(|h| app.objects().row(h.object).is_some_and(|r| r > 2)),
            "{by:?}: the pick saw a stowed object: {hit:?}"
        );
    }
    // Before the cut the same pixel picks the table.
    let app = replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &loaded_table_selected()),
    );
    let hit = pick_at(
        &app.objects(),
        app.world().resource(),
        app.viewport(),
        Some(pixel),
        SelectBy::Faces,
    );
    assert_eq!(hit.and_then(|h| app.objects().row(h.object)), Some(0));
}

#[test]
fn undoing_a_paste_puts_the_item_back_in_the_knapsack() {
    let mut frames = cut_walk_paste();
    frames.push(frame(&[command("undo")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let s = state(&app);
    assert_eq!(app.knapsack().items.len(), 1);
    assert_eq!(
        app.knapsack().items[0].objects(app.world()),
        Some((0, vec![0, 1, 2])),
        "the item names the desk and what rests on it"
    );
    assert!(object(&s, "table1").stowed && object(&s, "cup1").stowed);
    // Redo pastes it again, exactly.
    frames.push(frame(&[command("redo")]));
    let redone = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &frames),
    ));
    let pasted = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &cut_walk_paste()),
    ));
    assert_eq!(redone.hash, pasted.hash);
    // Undoing the cut as well puts everything back where it was, selected as before.
    frames.pop();
    frames.push(frame(&[command("undo")]));
    let undone = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &frames),
    ));
    let before = state(&replay(
        scene(ROOM),
        &session(TABLE_EYE, 90.0, -25.0, &loaded_table_selected()),
    ));
    let strip = |mut s: walkedit::session::state::StateDoc| {
        s.avatar = before.avatar;
        s.compute_hash()
    };
    assert_eq!(strip(undone), before.hash);
}

#[test]
fn copies_have_unique_names_the_same_on_every_replay() {
    let mut frames = loaded_table_selected();
    frames.push(frame(&[command("knapsack.copy")]));
    frames.push(frame(&[command("knapsack.copy")]));
    frames.push(frame(&[other_spot()]));
    frames.push(frame(&[pointer(PASTE_AT)]));
    frames.push(frame(&[command("knapsack.paste_copy")]));
    let json = session(TABLE_EYE, 90.0, -25.0, &frames);
    let a = state(&replay(scene(ROOM), &json));
    let b = state(&replay(scene(ROOM), &json));
    assert_eq!(a, b, "two replays agree, names included");
    // 6 objects, two copies of the loaded table in the knapsack, one more pasted.
    assert_eq!(a.objects.len(), 15);
    let mut names: Vec<&str> = a.objects.iter().map(|o| o.name.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 15, "names are unique: {names:?}");
    let copies: Vec<&walkedit::session::state::ObjectState> = a.objects[6..].iter().collect();
    for (copy, source) in copies.iter().zip(["table1", "cup1", "cup2"].iter().cycle()) {
        assert!(
            copy.name.starts_with(&format!("{source}_")),
            "{} is a copy of {source}",
            copy.name
        );
    }
    assert!(
        copies[..6].iter().all(|c| c.stowed),
        "the copies in the knapsack"
    );
    assert!(copies[6..].iter().all(|c| !c.stowed), "the pasted copy");
    // The pasted copy of the cup rests on the pasted copy of the table, which is where the
    // originals' offset puts it; the originals stayed.
    assert_eq!(copies[7].rests_on, [copies[6].name.clone()]);
    assert_near("the pasted table copy", copies[6].position, PASTE_AT, 1e-3);
    assert_near(
        "the pasted cup copy",
        copies[7].position,
        PASTE_AT + Vec3::new(0.1, 0.0, 0.75),
        1e-3,
    );
    assert_near(
        "the original table",
        object(&a, "table1").position,
        Vec3::new(2.0, 3.0, 0.0),
        1e-6,
    );
}

#[test]
fn renaming_refuses_a_taken_name_and_deleting_an_item_keeps_its_objects_stowed() {
    let mut frames = loaded_table_selected();
    frames.push(frame(&[command("knapsack.cut")]));
    frames.push(frame(&[command("knapsack.rename=cup2")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    assert!(app.notice().is_some_and(|n| n.contains("taken")));
    assert_eq!(app.object_record(0).expect("an object").name, "table1");
    frames.push(frame(&[command("knapsack.rename=desk7")]));
    frames.push(frame(&[command("knapsack.delete")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let s = state(&app);
    assert!(object(&s, "desk7").stowed);
    assert!(app.knapsack().items.is_empty());
    frames.push(frame(&[command("undo")]));
    frames.push(frame(&[command("undo")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    assert_eq!(app.knapsack().items.len(), 1);
    assert_eq!(app.object_record(0).expect("an object").name, "table1");
}

#[test]
fn the_knapsack_commands_pass_the_session_check() {
    for name in [
        "delete",
        "knapsack.cut",
        "knapsack.copy",
        "knapsack.paste",
        "knapsack.paste_copy",
        "knapsack.delete",
        "knapsack.rename=desk2",
        "knapsack.select=0",
        "knapsack.load=models/table.obj",
    ] {
        assert_eq!(commands::check(name), Ok(()), "{name}");
    }
}

#[test]
fn an_obj_file_loads_into_the_knapsack_and_pastes_like_any_item() {
    // `models/table.obj` is found beside the scene; its class and instance names are taken,
    // so both get a suffix.
    let mut frames = vec![frame(&[command("knapsack.load=models/table.obj")])];
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    assert_eq!(app.notice(), None);
    let s = state(&app);
    assert_eq!(s.objects.len(), 7);
    let loaded = &s.objects[6];
    assert!(loaded.stowed);
    assert!(loaded.name.starts_with("table1_"), "{}", loaded.name);
    assert!(loaded.class.starts_with("table_"), "{}", loaded.class);
    assert_eq!(app.knapsack().items.len(), 1);
    frames.push(frame(&[other_spot()]));
    frames.push(frame(&[pointer(PASTE_AT)]));
    frames.push(frame(&[command("knapsack.paste")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let s = state(&app);
    let loaded = &s.objects[6];
    assert!(!loaded.stowed);
    assert_near(
        "the loaded table on the floor",
        loaded.position,
        PASTE_AT,
        1e-3,
    );
    assert_eq!(loaded.rests_on, ["ground.slab0"]);
    // Undoing the paste and the load leaves the scene as it was.
    frames.push(frame(&[command("undo")]));
    frames.push(frame(&[command("undo")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let s = state(&app);
    assert_eq!(s.objects.len(), 6);
    assert!(app.knapsack().items.is_empty());
    frames.push(frame(&[command("redo")]));
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    assert_eq!(state(&app).objects.len(), 7);
    assert_eq!(app.knapsack().items.len(), 1);
}

#[test]
fn a_walk_files_instances_each_become_an_item_and_a_missing_file_is_refused() {
    let dir = std::env::temp_dir().join(format!("walkedit-knapsack-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("stools.walk");
    std::fs::write(
        &path,
        "box stool 0.4 0.4 0.45\nbehave stool on-horizontal pseudo-gravity\n\
         instance stool1 stool\ninstance stool2 stool translate 1 0 0\n",
    )
    .unwrap();
    let frames = vec![
        frame(&[command(&format!("knapsack.load={}", path.display()))]),
        frame(&[command("knapsack.load=no/such/file.walk")]),
    ];
    let app = replay(scene(ROOM), &session(TABLE_EYE, 90.0, -25.0, &frames));
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        app.notice()
            .is_some_and(|n| n.starts_with("knapsack.load:")),
        "{:?}",
        app.notice()
    );
    let s = state(&app);
    assert_eq!(s.objects.len(), 8);
    assert_eq!(
        (s.objects[6].name.as_str(), s.objects[7].name.as_str()),
        ("stool1", "stool2")
    );
    assert!(s.objects[6].stowed && s.objects[7].stowed);
    // A loaded object's body is its loaded class's physical data.
    let objects = app.objects();
    let stool = objects.entity(7).expect("an object");
    let body = objects.body(stool).expect("a body");
    assert!(std::sync::Arc::ptr_eq(
        body,
        &objects.class(stool).expect("its class").physics
    ));
    assert!(
        (body.mass.volume - 0.4 * 0.4 * 0.45).abs() < 1e-4,
        "{:?}",
        body.mass
    );
    assert_eq!(app.knapsack().items.len(), 2);
    assert_eq!(
        app.behaviors()
            .of(app.objects().entity(7).expect("an object"))
            .associations,
        ["pseudo-gravity"]
    );
}
