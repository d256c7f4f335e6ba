//! Live structure editing (thesis §5.1) replayed on `tests/scenes/structure-room.walk`: a wall
//! dragged with its joins, openings and the picture on it, the chair on the floor staying; walls
//! drawn and deleted, doors cut, cells splitting and merging; invalid drags stopped with a
//! notice; undo and redo; the visible sets staying conservative after the edit.

use glam::{Vec3, Vec4};
use walkedit::app::App;
use walkedit::session::state::StateDoc;
use walkedit_engine::database::ProbeTarget;
use walkedit_engine::geom::Ray;
use walkedit_engine::spatial::exclude_none;
use walkedit_engine::view::Camera;
use walkedit_engine::visibility::{Visibility, VisibleSet};
use walkedit_tests::scenario::{
    assert_near, command, drag, frame, object, replay, scene, session, state,
};

const ROOM: &str = "structure-room.walk";

/// The plan of `name` in `s`.
fn plan(s: &StateDoc, name: &str) -> [[f32; 2]; 2] {
    s.structure
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no {name} in the state"))
        .plan
}

/// The cell of the app's building at `p`, and its area.
fn cell_area(app: &App, p: Vec3) -> f32 {
    let cells = &app.db().cells;
    let c = cells.cell_at(p).expect("a cell there");
    cells.cells[c.index()].area()
}

/// The frames of a shift-drag of the east wall 1 m east, grabbed at its inner face from the
/// east room.
fn east_wall_out() -> Vec<String> {
    let grab = Vec3::new(9.9, 1.5, 1.5);
    let through: Vec<Vec3> = (1..=10)
        .map(|i| grab + Vec3::X * (i as f32 * 0.1))
        .collect();
    drag("left", &["shift"], grab, &through)
}

const EYE: Vec3 = Vec3::new(7.0, 1.5, 1.6);

#[test]
fn dragging_a_wall_out_grows_its_room_stretches_its_joins_and_carries_the_picture() {
    let before = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &[])));
    let app = replay(scene(ROOM), &session(EYE, 0.0, 0.0, &east_wall_out()));
    let after = state(&app);
    assert_eq!(app.notice(), None);
    assert_eq!(plan(&after, "ground.wall1"), [[11.0, 0.0], [11.0, 6.0]]);
    // The south and north walls stretch to the new corners; the partition stays.
    assert_eq!(plan(&after, "ground.wall0"), [[0.0, 0.0], [11.0, 0.0]]);
    assert_eq!(plan(&after, "ground.wall2"), [[11.0, 6.0], [0.0, 6.0]]);
    assert_eq!(plan(&after, "ground.wall4"), plan(&before, "ground.wall4"));
    // The east room's cell grows by 1 m × 6 m.
    let grown = cell_area(&app, Vec3::new(8.0, 1.0, 1.0));
    assert!((grown - 36.0).abs() < 1e-3, "east room area {grown}");
    assert_eq!(after.cells, before.cells);
    // The picture went with the wall; the chair stayed.
    assert_near(
        "picture",
        object(&after, "east_picture").position,
        object(&before, "east_picture").position + Vec3::X,
        1e-4,
    );
    assert_eq!(
        object(&after, "chair").position,
        object(&before, "chair").position
    );
    // Probes meet the wall where it is now.
    let ray = Ray::new(Vec3::new(8.0, 1.0, 1.0), Vec3::X);
    let hit = app
        .db()
        .spatial
        .first_hit(&ray, f32::MAX, &exclude_none)
        .unwrap();
    assert!(
        (hit.point.x - 10.9).abs() < 1e-4,
        "the wall's face: {}",
        hit.point
    );
    conservative_from_around(&app, 50);
}

/// Checks the portal walk is conservative from `n` eyes in and around the east room: every
/// object and piece a pixel ray hits is in the visible set.
fn conservative_from_around(app: &App, n: usize) {
    let db = app.db();
    let vis = app.world().resource::<Visibility>();
    // The index brought along by the edits sees what one built afresh sees.
    let fresh = Visibility::new(db, &app.objects());
    let mut again = VisibleSet::new();
    let mut set = VisibleSet::new();
    let aspect = 16.0 / 9.0;
    for k in 0..n {
        let f = k as f32 / n as f32;
        let eye = Vec3::new(
            5.6 + 5.0 * f,
            0.6 + 4.8 * ((k * 7 % n) as f32 / n as f32),
            1.6,
        );
        let camera = Camera::new(
            eye,
            360.0 * ((k * 11 % n) as f32 / n as f32),
            -20.0 + 40.0 * f,
        );
        vis.compute(db, &camera, aspect, &mut set);
        fresh.compute(db, &camera, aspect, &mut again);
        assert_eq!(
            set.instances, again.instances,
            "eye {k}: the same objects as a fresh index"
        );
        assert_eq!(
            set.pieces, again.pieces,
            "eye {k}: the same pieces as a fresh index"
        );
        let inverse = camera.view_projection(aspect).inverse();
        for y in 0..18 {
            for x in 0..32 {
                let ndc = Vec4::new(
                    (x as f32 + 0.5) / 16.0 - 1.0,
                    (y as f32 + 0.5) / 9.0 - 1.0,
                    0.5,
                    1.0,
                );
                let far = inverse * ndc;
                let ray = Ray::new(eye, far.truncate() / far.w - eye);
                let Some(hit) = db.spatial.first_hit(&ray, f32::MAX, &exclude_none) else {
                    continue;
                };
                match ProbeTarget::from_id(hit.id) {
                    ProbeTarget::Object(i) => assert!(
                        set.instances.binary_search(&(i as u32)).is_ok(),
                        "eye {k} {eye}: object {i} hit but not visible"
                    ),
                    ProbeTarget::Structure(p) => assert!(
                        set.pieces.binary_search(&(p as u32)).is_ok(),
                        "eye {k} {eye}: piece {} hit but not visible",
                        db.structure.pieces[p].name
                    ),
                    ProbeTarget::Platform(_) => {}
                }
            }
        }
    }
}

#[test]
fn undo_and_redo_of_a_wall_drag_restore_each_state_exactly() {
    let before = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &[])));
    let moved = state(&replay(
        scene(ROOM),
        &session(EYE, 0.0, 0.0, &east_wall_out()),
    ));
    let mut frames = east_wall_out();
    frames.push(frame(&[command("undo")]));
    let undone = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &frames)));
    assert_eq!(undone.structure, before.structure);
    assert_eq!(undone.objects, before.objects);
    assert_eq!(undone.hash, before.hash);
    frames.push(frame(&[command("redo")]));
    let redone = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &frames)));
    assert_eq!(redone.structure, moved.structure);
    assert_eq!(redone.objects, moved.objects);
    assert_eq!(redone.hash, moved.hash);
    assert_ne!(moved.hash, before.hash);
}

#[test]
fn a_drawn_wall_splits_a_room_a_door_cut_into_it_lets_the_walker_through_beside_it_not() {
    let split = frame(&[command("structure.wall=5,4.5,10,4.5")]);
    let door = frame(&[command("structure.door=7,4.5,8,4.5")]);
    let before = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &[])));
    let app = replay(
        scene(ROOM),
        &session(EYE, 0.0, 0.0, std::slice::from_ref(&split)),
    );
    assert_eq!(app.notice(), None);
    let after = state(&app);
    assert_eq!(after.cells, before.cells + 1, "the east room is split");
    assert_eq!(plan(&after, "ground.wall5"), [[5.0, 4.5], [10.0, 4.5]]);
    let south = app.db().cells.cell_at(Vec3::new(8.0, 2.0, 1.0));
    let north = app.db().cells.cell_at(Vec3::new(8.0, 5.0, 1.0));
    assert_ne!(south, north);
    // The door joins them again by a portal.
    let app = replay(
        scene(ROOM),
        &session(EYE, 0.0, 0.0, &[split.clone(), door.clone()]),
    );
    assert_eq!(app.notice(), None);
    let s = state(&app);
    assert_eq!(plan(&s, "ground.door1"), [[7.0, 4.5], [8.0, 4.5]]);
    let cells = &app.db().cells;
    let (south, north) = (
        cells.cell_at(Vec3::new(8.0, 2.0, 1.0)).unwrap(),
        cells.cell_at(Vec3::new(8.0, 5.0, 1.0)).unwrap(),
    );
    assert!(
        cells.neighbours(south).any(|(_, c)| c == north),
        "a portal joins them"
    );
    // A walker heading north through the door gets through; one beside it is stopped.
    let walk = |x: f32| {
        let mut frames = vec![split.clone(), door.clone(), frame(&[command("view.walk")])];
        let step = "{ \"walk\": { \"forward\": 2.0, \"strafe\": 0.0, \"turn_deg\": 0.0, \"pitch_deg\": 0.0 } }";
        frames.extend((0..128).map(|_| frame(&[step.to_owned()])));
        replay(
            scene(ROOM),
            &session(Vec3::new(x, 2.0, 1.6), 90.0, 0.0, &frames),
        )
        .pose()
        .eye
    };
    let through = walk(7.5);
    assert!(through.y > 5.0, "through the door: {through}");
    let beside = walk(6.0);
    assert!(beside.y < 4.4, "stopped by the wall: {beside}");
}

#[test]
fn deleting_the_partition_merges_the_rooms_and_undo_splits_them_again() {
    let before = state(&replay(scene(ROOM), &session(EYE, 180.0, 0.0, &[])));
    let select = frame(&[
        walkedit_tests::scenario::pointer(Vec3::new(5.1, 1.0, 1.5)),
        walkedit_tests::scenario::down("left", &["shift"]),
    ]);
    let release = frame(&[walkedit_tests::scenario::up("left")]);
    let frames = vec![select, release, frame(&[command("delete")])];
    let app = replay(scene(ROOM), &session(EYE, 180.0, 0.0, &frames));
    assert_eq!(app.notice(), None);
    let after = state(&app);
    assert_eq!(after.cells, before.cells - 1, "the rooms merged");
    assert!(
        after.structure.iter().all(|p| p.name != "ground.door0"),
        "its door went too"
    );
    assert!(after.structure.iter().all(|p| p.name != "ground.wall4"));
    let cells = &app.db().cells;
    assert_eq!(
        cells.cell_at(Vec3::new(3.0, 1.0, 1.0)),
        cells.cell_at(Vec3::new(8.0, 1.0, 1.0))
    );
    let mut undo = frames.clone();
    undo.push(frame(&[command("undo")]));
    let undone = state(&replay(scene(ROOM), &session(EYE, 180.0, 0.0, &undo)));
    assert_eq!(undone.structure, before.structure);
    assert_eq!(undone.cells, before.cells);
    assert_eq!(undone.hash, before.hash);
}

#[test]
fn a_wall_dragged_into_the_stairwell_stops_at_its_edge_with_a_notice() {
    // The partition (x = 5) dragged 4 m west, across the stairs (x 1 .. 2.5).
    let grab = Vec3::new(5.1, 1.0, 1.5);
    let through: Vec<Vec3> = (1..=8).map(|i| grab - Vec3::X * (i as f32 * 0.5)).collect();
    let app = replay(
        scene(ROOM),
        &session(EYE, 180.0, 0.0, &drag("left", &["shift"], grab, &through)),
    );
    let notice = app.notice().unwrap_or_default().to_owned();
    assert!(notice.contains("stairs"), "{notice}");
    let s = state(&app);
    let [a, b] = plan(&s, "ground.wall4");
    assert_eq!(a[0], b[0]);
    assert!(
        (a[0] - 2.5).abs() <= 0.011,
        "stopped at the stairs' edge, not {}",
        a[0]
    );
    // Its door went with it.
    let [d0, _] = plan(&s, "ground.door0");
    assert_eq!(d0[0], a[0]);
}

/// The frames of every kind of structure edit: the east wall dragged out, a wall drawn, a door
/// cut into it, the partition selected and deleted.
fn every_edit() -> Vec<String> {
    let mut frames = east_wall_out();
    frames.push(frame(&[command("structure.wall=6,4.5,11,4.5")]));
    frames.push(frame(&[command("structure.door=8,4.5,9,4.5")]));
    frames.push(frame(&[command("selection.clear")]));
    frames.push(frame(&[
        command("view.fly"),
        r#"{ "camera": { "eye": [7, 1.5, 1.6], "yaw_deg": 180, "pitch_deg": 0, "fov_y_deg": 60, "mode": "fly" } }"#
            .to_owned(),
    ]));
    frames.push(frame(&[
        walkedit_tests::scenario::pointer(Vec3::new(5.1, 1.0, 1.5)),
        walkedit_tests::scenario::down("left", &["shift"]),
    ]));
    frames.push(frame(&[walkedit_tests::scenario::up("left")]));
    frames.push(frame(&[command("delete")]));
    frames
}

#[test]
fn saved_structure_edits_reload_to_the_same_structure_and_touch_only_their_lines() {
    let scenes = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let dir = std::env::temp_dir().join(format!("walkedit-structure-wb-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(ROOM);
    std::fs::copy(scenes.join(ROOM), &file).unwrap();
    let original = std::fs::read_to_string(&file).unwrap();
    let load = || {
        walkedit_engine::database::load_path(&file, &mut walkedit_engine::progress::Silent)
            .unwrap()
            .0
    };
    let app = replay(load(), &session(EYE, 0.0, 0.0, &every_edit()));
    let edited = state(&app);
    let line = walkedit::save::Saver::default()
        .save_world(app.world())
        .expect("the save is written");
    assert!(
        line.contains("4 statement(s) replaced, 2 added, 2 removed"),
        "{line}"
    );
    let text = std::fs::read_to_string(&file).unwrap();
    // Moved walls rewritten in place, the deleted partition and its door gone, the new wall
    // and door after the ground storey's last statement; every other line as it was.
    let lines: Vec<&str> = text.lines().collect();
    let old: Vec<&str> = original.lines().collect();
    assert_eq!(lines[..5], old[..5], "the comments and the storey line");
    assert_eq!(lines[5], "wall 0 0 11 0 thickness=0.2");
    assert_eq!(lines[6], "wall 11 0 11 6 thickness=0.2");
    assert_eq!(lines[7], "wall 11 6 0 6 thickness=0.2");
    assert_eq!(lines[8], old[8], "the west wall");
    assert_eq!(lines[9], old[11], "the slab (partition and door removed)");
    assert_eq!(lines[10], old[12], "the stairs");
    assert_eq!(lines[11], "wall 6 4.5 11 4.5 thickness=0.2");
    assert_eq!(lines[12], "door 8 4.5 9 4.5 head=2.1");
    let n = old.len();
    assert_eq!(lines.len(), n);
    assert_eq!(
        lines[13..n - 2],
        old[13..n - 2],
        "the upper storey and the classes"
    );
    assert_eq!(
        lines[n - 2],
        "instance east_picture picture rotate z 90 translate 10.885 3 1.2",
        "the picture moved with the wall"
    );
    assert_eq!(lines[n - 1], old[n - 1], "the chair stayed");
    let again = state(&replay(load(), &session(EYE, 0.0, 0.0, &[])));
    let planned = |s: &StateDoc| -> Vec<(String, [[f32; 2]; 2])> {
        s.structure
            .iter()
            .map(|p| (p.name.clone(), p.plan))
            .collect()
    };
    assert_eq!(planned(&again), planned(&edited));
    assert_eq!(again.cells, edited.cells);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_edit_script_of_structure_edits_redone_onto_a_fresh_load_gives_the_same_state() {
    let app = replay(scene(ROOM), &session(EYE, 0.0, 0.0, &every_edit()));
    let edited = state(&app);
    let log = app.world().resource::<walkedit::app::EditLog>();
    let script = walkedit::app::script_of(app.world(), log);
    let text = script.to_text();
    assert!(text.contains("move-wall ground 1 11 0 11 6"), "{text}");
    assert!(text.contains("add-wall ground 6 4.5 11 4.5 0.2"), "{text}");
    assert!(text.contains("add-door ground 8 4.5 9 4.5 2.1"), "{text}");
    assert!(text.contains("delete-wall ground 4"), "{text}");
    let (parsed, lines) =
        walkedit::script::Script::parse_with_lines(&text, "s.walkscript").unwrap();
    assert_eq!(parsed, script);
    let mut fresh = replay(scene(ROOM), &session(EYE, 0.0, 0.0, &[]));
    walkedit::app::redo_script(fresh.world_mut(), &parsed, &lines, "s.walkscript").unwrap();
    let redone = state(&fresh);
    assert_eq!(redone.structure, edited.structure);
    assert_eq!(redone.objects, edited.objects);
    assert_eq!(redone.cells, edited.cells);
    // The avatar and selection differ (the script moves neither); the plan and objects agree.
    let mut same = redone.clone();
    same.avatar = edited.avatar;
    same.selection.clone_from(&edited.selection);
    assert_eq!(same.compute_hash(), edited.compute_hash());
    // A script whose structure edit cannot be built is refused before anything changes.
    let bad = walkedit::script::Script::parse(
        "walkedit-script 1\nmove-wall ground 4 2 0 2 6\nchunk\n",
        "bad",
    )
    .unwrap();
    let mut fresh = replay(scene(ROOM), &session(EYE, 0.0, 0.0, &[]));
    let e = walkedit::app::redo_script(fresh.world_mut(), &bad, &[2, 3], "bad").unwrap_err();
    assert!(
        e.to_string().contains("bad:2:1") && e.to_string().contains("stairs"),
        "{e}"
    );
}

/// The frames of a drag with `button` and shift, grabbed at `grab`, the pointer going in
/// `steps` equal steps to `to`.
fn drag_to(button: &str, grab: Vec3, to: Vec3, steps: usize) -> Vec<String> {
    let through: Vec<Vec3> = (1..=steps)
        .map(|i| grab + (to - grab) * (i as f32 / steps as f32))
        .collect();
    drag(button, &["shift"], grab, &through)
}

#[test]
fn a_drag_near_an_end_moves_that_end_and_snaps_to_the_wall_it_meets() {
    // The partition's north end (5, 6), gripped near it from the east room, goes 1 m east
    // along the north wall (the pointer 3 cm off the way: the end snaps onto the wall).
    let grab = Vec3::new(5.1, 5.8, 1.5);
    let frames = drag_to("left", grab, Vec3::new(6.1, 5.77, 1.5), 10);
    let app = replay(scene(ROOM), &session(EYE, 90.0, 0.0, &frames));
    assert_eq!(app.notice(), None);
    let s = state(&app);
    assert_eq!(plan(&s, "ground.wall4"), [[5.0, 0.0], [6.0, 6.0]]);
    // Its door stays as far from the fixed end, on the new line.
    let [a, b] = plan(&s, "ground.door0");
    let dir = Vec3::new(1.0, 6.0, 0.0).normalize();
    for (p, t) in [(a, 2.5), (b, 3.5)] {
        assert_near(
            "door end",
            Vec3::new(p[0], p[1], 0.0),
            Vec3::new(5.0, 0.0, 0.0) + dir * t,
            1e-4,
        );
    }
    // Pulled off the north wall the end would open the rooms into each other: it stops.
    let frames = drag_to("left", grab, Vec3::new(5.1, 4.5, 1.5), 4);
    let app = replay(scene(ROOM), &session(EYE, 90.0, 0.0, &frames));
    assert!(
        app.notice().is_some_and(|n| n.contains("join two rooms")),
        "{:?}",
        app.notice()
    );
    // It stops while the wall network still joins it to the north wall (within half its
    // thickness of the centre line).
    let [a, b] = plan(&state(&app), "ground.wall4");
    assert_eq!(a, [5.0, 0.0]);
    assert!(b[0] == 5.0 && b[1] >= 5.9 - 1e-4 && b[1] <= 6.0, "{b:?}");
}

#[test]
fn a_middle_drag_turns_a_wall_about_its_middle_and_snaps_to_a_right_angle() {
    // A free-standing wall drawn in the east room, x 7 .. 9 at y = 1.5, turned by a pointer
    // going round its middle (8, 1.5) by 88°: it snaps to 90°.
    let drawn = frame(&[command("structure.wall=7,1.5,9,1.5")]);
    let middle = Vec3::new(8.0, 1.5, 1.5);
    let grab = Vec3::new(8.8, 1.6, 1.5);
    let round: Vec<Vec3> = (1..=8)
        .map(|i| {
            let angle = (i as f32 * 11.0).to_radians();
            middle + glam::Quat::from_rotation_z(angle) * (grab - middle)
        })
        .collect();
    let mut frames = vec![drawn];
    frames.extend(drag("middle", &["shift"], grab, &round));
    let eye = Vec3::new(8.0, 4.5, 2.5);
    let app = replay(scene(ROOM), &session(eye, -90.0, -30.0, &frames));
    assert_eq!(app.notice(), None);
    let [a, b] = plan(&state(&app), "ground.wall5");
    assert!(
        (a[0] - 8.0).abs() < 1e-4 && (b[0] - 8.0).abs() < 1e-4,
        "upright: {a:?} {b:?}"
    );
    assert!(
        (a[1] - 0.5).abs() < 1e-4 && (b[1] - 2.5).abs() < 1e-4,
        "about its middle: {a:?} {b:?}"
    );
}

#[test]
fn a_door_slides_along_its_wall_and_stops_at_the_wall_end() {
    // Grabbed through its hole from the east room and slid north.
    let grab = Vec3::new(5.0, 3.0, 1.0);
    let app = replay(
        scene(ROOM),
        &session(EYE, 180.0, -5.0, &drag_to("left", grab, grab + Vec3::Y, 5)),
    );
    assert_eq!(app.notice(), None);
    let s = state(&app);
    assert_eq!(plan(&s, "ground.door0"), [[5.0, 3.5], [5.0, 4.5]]);
    assert_eq!(
        plan(&s, "ground.wall4"),
        [[5.0, 0.0], [5.0, 6.0]],
        "the wall stays"
    );
    let app = replay(
        scene(ROOM),
        &session(
            EYE,
            180.0,
            -5.0,
            &drag_to("left", grab, grab + Vec3::Y * 5.0, 5),
        ),
    );
    assert_eq!(
        plan(&state(&app), "ground.door0"),
        [[5.0, 5.0], [5.0, 6.0]],
        "stopped at the end"
    );
}

#[test]
fn with_collision_on_a_wall_stops_at_the_chair_it_would_cut_through() {
    // The east wall dragged 3 m west, into the room, past the chair (x 7.75 .. 8.25).
    let grab = Vec3::new(9.9, 1.5, 1.5);
    let mut frames = vec![frame(&[command("option.collision=on")])];
    frames.extend(drag_to("left", grab, grab - Vec3::X * 3.0, 6));
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(6.0, 1.5, 1.6), 0.0, 0.0, &frames),
    );
    assert!(
        app.notice().is_some_and(|n| n.contains("chair")),
        "{:?}",
        app.notice()
    );
    let [a, _] = plan(&state(&app), "ground.wall1");
    assert!(
        (a[0] - 8.351).abs() < 2e-3,
        "its face at the chair's: {}",
        a[0]
    );
}

#[test]
fn a_wall_moved_onto_the_walking_avatar_pushes_it_out() {
    // Walking in the east room at x = 9.2, the user drags the east wall 2 m west past
    // themselves (collision off): they end up west of its new face.
    let eye = Vec3::new(9.2, 1.5, 1.6);
    let grab = Vec3::new(9.9, 2.5, 1.5);
    let mut frames = vec![frame(&[command("view.walk")])];
    frames.extend(drag_to("left", grab, grab - Vec3::X * 2.0, 20));
    let app = replay(scene(ROOM), &session(eye, 20.0, 0.0, &frames));
    let [a, _] = plan(&state(&app), "ground.wall1");
    assert!((a[0] - 8.0).abs() < 1e-3, "the wall moved: {}", a[0]);
    let eye = app.pose().eye;
    assert!(
        eye.x < 7.9 - walkedit::app::WALK_RADIUS + 2e-3,
        "pushed out: {eye}"
    );
}

/// The frames of a plain left click (no modifier) over the world point `p`.
fn click(p: Vec3) -> Vec<String> {
    vec![
        frame(&[
            walkedit_tests::scenario::pointer(p),
            walkedit_tests::scenario::down("left", &[]),
        ]),
        frame(&[walkedit_tests::scenario::up("left")]),
    ]
}

#[test]
fn the_wall_tool_draws_click_move_click_snapping_and_the_door_tool_cuts_a_door_where_clicked() {
    // From above the east room: the wall tool's clicks on the floor at (5.03, 4.5) and
    // (9.98, 4.52) draw a wall from the partition to the east wall (both ends snapped onto
    // them, the second square to the first), then Escape's command stops the tool.
    let eye = Vec3::new(7.5, 3.0, 2.6);
    let mut frames = vec![frame(&[command("structure.tool=wall")])];
    frames.extend(click(Vec3::new(5.03, 4.5, 0.0)));
    frames.extend(click(Vec3::new(9.98, 4.52, 0.0)));
    frames.push(frame(&[command("structure.tool=select")]));
    let app = replay(scene(ROOM), &session(eye, 90.0, -80.0, &frames));
    assert_eq!(app.notice(), None);
    let s = state(&app);
    assert_eq!(plan(&s, "ground.wall5"), [[5.0, 4.5], [10.0, 4.5]]);
    assert_eq!(
        s.cells,
        state(&replay(scene(ROOM), &session(eye, 90.0, -80.0, &[]))).cells + 1
    );
    // The door tool: a click on the new wall cuts a door of the width set (1 m) centred there.
    frames.push(frame(&[command("option.door_width=1")]));
    frames.push(frame(&[command("structure.tool=door")]));
    frames.extend(click(Vec3::new(7.5, 4.4, 1.0)));
    let app = replay(scene(ROOM), &session(eye, 90.0, -80.0, &frames));
    assert_eq!(app.notice(), None);
    assert_eq!(plan(&state(&app), "ground.door1"), [[7.0, 4.5], [8.0, 4.5]]);
    // A click beside any wall cuts nothing and says so.
    let mut frames = vec![frame(&[command("structure.tool=window")])];
    frames.extend(click(Vec3::new(7.5, 3.0, 0.0)));
    let app = replay(scene(ROOM), &session(eye, 90.0, -80.0, &frames));
    assert!(
        app.notice().is_some_and(|n| n.contains("click on a wall")),
        "{:?}",
        app.notice()
    );
}

#[test]
fn structure_commands_cut_at_a_point_move_a_wall_by_numbers_and_select_a_wall() {
    let frames = vec![
        frame(&[command("structure.window_at=2,0.05")]),
        frame(&[command("structure.set_wall=1,10.5,0,10.5,6")]),
        frame(&[command("structure.select=4")]),
    ];
    let app = replay(scene(ROOM), &session(EYE, 0.0, 0.0, &frames));
    assert_eq!(app.notice(), None);
    let s = state(&app);
    assert_eq!(plan(&s, "ground.window0"), [[1.4, 0.0], [2.6, 0.0]]);
    assert_eq!(plan(&s, "ground.wall1"), [[10.5, 0.0], [10.5, 6.0]]);
    assert_eq!(
        plan(&s, "ground.wall0"),
        [[0.0, 0.0], [10.5, 0.0]],
        "the south wall stretched"
    );
    assert_near(
        "the picture went with the wall",
        object(&s, "east_picture").position,
        Vec3::new(10.385, 3.0, 1.2),
        1e-4,
    );
    let edit = app.world().resource::<walkedit::app::StructureEdit>();
    assert_eq!(
        edit.selected.map(|e| app.objects().name(e).to_owned()),
        Some("ground.wall4".to_owned())
    );
    // Each is one gesture.
    let mut undo = frames.clone();
    undo.push(frame(&[command("undo")]));
    let s = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &undo)));
    assert_eq!(plan(&s, "ground.wall1"), [[10.0, 0.0], [10.0, 6.0]]);
    assert!(s.structure.iter().any(|p| p.name == "ground.window0"));
    // A window too wide for its wall, and a wall the storey lacks, are refused.
    let refused = |c: &str| {
        let app = replay(
            scene(ROOM),
            &session(EYE, 0.0, 0.0, &[frame(&[command(c)])]),
        );
        app.notice().unwrap_or_default().to_owned()
    };
    assert!(refused("structure.set_wall=99,0,0,1,0").contains("no wall 99"));
    assert!(refused("structure.door_at=30,30").contains("no wall there"));
}

#[test]
fn an_undo_during_a_wall_drag_ends_the_drag_and_takes_it_back() {
    let before = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &[])));
    let mut frames = east_wall_out();
    let release = frames.pop().expect("the release frame");
    frames.push(frame(&[command("undo")]));
    // The pointer goes on moving and the button is let go later: nothing more happens.
    frames.push(frame(&[walkedit_tests::scenario::pointer(Vec3::new(
        11.5, 1.5, 1.5,
    ))]));
    frames.push(release);
    let app = replay(scene(ROOM), &session(EYE, 0.0, 0.0, &frames));
    let s = state(&app);
    assert_eq!(s.structure, before.structure);
    assert_eq!(s.objects, before.objects);
    assert!(!app
        .world()
        .resource::<walkedit::app::StructureEdit>()
        .dragging());
    assert_eq!(
        app.world()
            .resource::<walkedit::app::EditLog>()
            .undone
            .len(),
        1
    );
}

#[test]
fn drawing_a_wall_and_cutting_a_door_are_undone_and_redone_one_gesture_at_a_time() {
    let before = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &[])));
    let drawn = vec![
        frame(&[command("structure.wall=5,4.5,10,4.5")]),
        frame(&[command("structure.door=7,4.5,8,4.5")]),
    ];
    let both = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &drawn)));
    let mut frames = drawn.clone();
    frames.push(frame(&[command("undo")]));
    let wall_only = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &frames)));
    assert!(wall_only.structure.iter().all(|p| p.name != "ground.door1"));
    assert!(wall_only.structure.iter().any(|p| p.name == "ground.wall5"));
    frames.push(frame(&[command("undo")]));
    let none = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &frames)));
    assert_eq!(none.structure, before.structure);
    assert_eq!(none.cells, before.cells);
    assert_eq!(none.hash, before.hash);
    frames.push(frame(&[command("redo")]));
    frames.push(frame(&[command("redo")]));
    let again = state(&replay(scene(ROOM), &session(EYE, 0.0, 0.0, &frames)));
    assert_eq!(again.structure, both.structure);
    assert_eq!(again.cells, both.cells);
    assert_eq!(again.hash, both.hash);
}

#[test]
fn a_selected_wall_shows_its_box_and_one_under_the_pointer_with_shift_its_hover_box() {
    let plain = replay(scene(ROOM), &session(EYE, 0.0, 0.0, &[frame(&[])]));
    let lines = |app: &App| app.packet().overlays.vertex_count();
    let base = lines(&plain);
    let select = vec![
        frame(&[
            walkedit_tests::scenario::pointer(Vec3::new(9.9, 1.5, 1.5)),
            walkedit_tests::scenario::down("left", &["shift"]),
        ]),
        frame(&[walkedit_tests::scenario::up("left")]),
        frame(&[]),
    ];
    let selected = replay(scene(ROOM), &session(EYE, 0.0, 0.0, &select));
    assert_eq!(
        selected
            .world()
            .resource::<walkedit::app::StructureEdit>()
            .selected
            .map(|e| selected.objects().name(e).to_owned()),
        Some("ground.wall1".to_owned())
    );
    assert_eq!(lines(&selected), base + 24, "the wall's box: 12 edges");
    // With shift held over the partition, its hover box too.
    let mut hover = select.clone();
    hover.push(frame(&[
        walkedit_tests::scenario::pointer(Vec3::new(5.1, 2.0, 1.5)),
        r#"{ "key": "Shift", "mods": ["shift"] }"#.to_owned(),
    ]));
    let hovering = replay(
        scene(ROOM),
        &session(Vec3::new(7.0, 1.5, 1.6), 180.0, 0.0, &hover),
    );
    let edit = hovering.world().resource::<walkedit::app::StructureEdit>();
    assert_eq!(
        edit.hover.map(|e| hovering.objects().name(e).to_owned()),
        Some("ground.wall4".to_owned())
    );
}

#[test]
fn a_door_moved_with_its_wall_is_checked_again_for_what_stands_in_its_way() {
    // The partition (and its door) dragged 2.5 m east: the door's clear way reaches the chair.
    let grab = Vec3::new(5.1, 1.0, 1.5);
    let before = state(&replay(
        scene(ROOM),
        &session(EYE, 180.0, 0.0, &[frame(&[])]),
    ));
    assert!(
        before.warnings.iter().all(|w| w.object != "chair"),
        "{:?}",
        before.warnings
    );
    let frames = drag_to("left", grab, grab + Vec3::X * 2.5, 10);
    let app = replay(
        scene(ROOM),
        &session(Vec3::new(9.0, 1.0, 1.6), 180.0, 0.0, &frames),
    );
    let s = state(&app);
    assert_eq!(plan(&s, "ground.door0"), [[7.5, 2.5], [7.5, 3.5]]);
    assert!(
        s.warnings
            .iter()
            .any(|w| w.object == "chair" && w.message.contains("ground.door0")),
        "{:?}",
        s.warnings
    );
}
