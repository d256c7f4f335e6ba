//! Articulated objects (thesis §5.2, §5.3): a cabinet whose drawer slides and whose door turns,
//! replayed as sessions on `tests/scenes/articulated-room.walk`. The drawer starts 0.3 m out
//! with a cup standing in it; a second cup stands on the cabinet's top.

use glam::Vec3;
use walkedit::session::state::StateDoc;
use walkedit_tests::scenario::{
    assert_near, command, down, drag, frame, object, pointer, replay, scene, session, state, up,
};

const ROOM: &str = "articulated-room.walk";

/// In front of the cabinet (north of it), looking south and down at its front.
const FRONT_EYE: Vec3 = Vec3::new(1.7, 2.6, 1.3);
const FRONT_YAW: f32 = -90.0;
const FRONT_PITCH: f32 = -20.0;

/// A point of the drawer's front panel (left of its handle) with the drawer at `value`.
fn drawer_front(value: f32) -> Vec3 {
    Vec3::new(1.55, 1.2 - 0.3 + value, 0.6)
}

/// The points from `a` to `b` in `n` equal steps (`b` last).
fn path(a: Vec3, b: Vec3, n: usize) -> Vec<Vec3> {
    (1..=n).map(|i| a.lerp(b, i as f32 / n as f32)).collect()
}

/// Object `name`'s joint `part` in `s`.
fn joint(s: &StateDoc, name: &str, part: &str) -> f32 {
    object(s, name)
        .joints
        .iter()
        .find(|(p, _)| p == part)
        .map(|(_, v)| *v)
        .unwrap_or_else(|| panic!("{name} has no joint {part}: {:?}", object(s, name).joints))
}

fn run(frames: &[String]) -> StateDoc {
    state(&replay(
        scene(ROOM),
        &session(FRONT_EYE, FRONT_YAW, FRONT_PITCH, frames),
    ))
}

/// A shift-click over `at`: selects what is there.
fn click(at: Vec3) -> String {
    frame(&[pointer(at), down("left", &["shift"]), up("left")])
}

#[test]
fn the_scene_loads_parts_at_their_joint_values_and_lists_them_as_joints() {
    let s = run(&[]);
    let names: Vec<&str> = s.objects.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names,
        ["cab", "cupD", "cupT", "chairF"],
        "parts are no objects"
    );
    assert_eq!(
        object(&s, "cab").joints,
        [("drawer".to_owned(), 0.3), ("door".to_owned(), 0.0)]
    );
    assert!(object(&s, "cupD").joints.is_empty());
}

#[test]
fn dragging_the_drawer_front_opens_it_to_its_limit_and_closes_it_again() {
    let grab = drawer_front(0.3);
    let far_out = grab + Vec3::new(0.0, 0.6, 0.0);
    let mut frames = drag("left", &["shift"], grab, &path(grab, far_out, 8));
    let opened = run(&frames);
    assert!(
        (joint(&opened, "cab", "drawer") - 0.45).abs() < 1e-4,
        "held at its limit: {}",
        joint(&opened, "cab", "drawer")
    );
    assert_near(
        "the cabinet stays",
        object(&opened, "cab").position,
        Vec3::new(2.0, 0.6, 0.0),
        1e-6,
    );
    assert_near(
        "the cup in the drawer rides out with it",
        object(&opened, "cupD").position,
        Vec3::new(1.7, 1.05, 0.52),
        1e-4,
    );
    assert_near(
        "the cup on the top stays",
        object(&opened, "cupT").position,
        Vec3::new(2.3, 0.7, 0.75),
        1e-6,
    );
    assert_eq!(object(&opened, "cupD").rests_on, ["cab:drawer"]);
    // Pushing it back in past closed holds it at 0.
    let front = drawer_front(0.45);
    let far_in = front - Vec3::new(0.0, 0.9, 0.0);
    frames.extend(drag("left", &["shift"], front, &path(front, far_in, 8)));
    let closed = run(&frames);
    assert!(joint(&closed, "cab", "drawer").abs() < 1e-4);
    assert_near(
        "the cup rides in with it",
        object(&closed, "cupD").position,
        Vec3::new(1.7, 0.6, 0.52),
        1e-4,
    );
}

#[test]
fn moving_the_pointer_back_restores_the_grab_value_exactly() {
    let grab = drawer_front(0.3);
    let out = grab + Vec3::new(0.0, 0.1, 0.0);
    let mut through = path(grab, out, 4);
    through.extend(path(out, grab, 4));
    let s = run(&drag("left", &["shift"], grab, &through));
    assert!((joint(&s, "cab", "drawer") - 0.3).abs() < 1e-5);
}

#[test]
fn the_joint_command_sets_the_value_and_undo_and_redo_carry_it() {
    let select = click(drawer_front(0.3));
    let set = frame(&[command("joint.drawer=0.1")]);
    let s = run(&[select.clone(), set.clone()]);
    assert!((joint(&s, "cab", "drawer") - 0.1).abs() < 1e-5);
    assert_near(
        "the cup rides",
        object(&s, "cupD").position,
        Vec3::new(1.7, 0.7, 0.52),
        1e-4,
    );
    let beyond = frame(&[command("joint.drawer=2")]);
    let s = run(&[select.clone(), beyond.clone()]);
    assert!((joint(&s, "cab", "drawer") - 0.45).abs() < 1e-5, "held");
    let undo = frame(&[command("undo")]);
    let s = run(&[select.clone(), set.clone(), undo.clone()]);
    assert!((joint(&s, "cab", "drawer") - 0.3).abs() < 1e-5);
    assert_near(
        "the cup back",
        object(&s, "cupD").position,
        Vec3::new(1.7, 0.9, 0.52),
        1e-4,
    );
    let s = run(&[select, set, undo, frame(&[command("redo")])]);
    assert!((joint(&s, "cab", "drawer") - 0.1).abs() < 1e-5);
}

#[test]
fn the_door_turns_about_its_hinge_within_its_limits() {
    // The door's front face is at y = 0.9, its hinge at x = 2.04; grab it near its free edge.
    let grab = Vec3::new(2.5, 0.9, 0.4);
    // Swing the pointer round the hinge, past 100 degrees.
    let hinge = Vec3::new(2.04, 0.9, 0.4);
    let r = grab.x - hinge.x;
    let arc: Vec<Vec3> = (1..=8)
        .map(|i| {
            let a = (i as f32 * 15.0).to_radians();
            hinge + Vec3::new(r * a.cos(), r * a.sin(), 0.0)
        })
        .collect();
    let s = run(&drag("left", &["shift"], grab, &arc));
    let v = joint(&s, "cab", "door");
    assert!(
        (v - 100.0).abs() < 1e-3,
        "the door stops at 100 degrees: {v}"
    );
    let half: Vec<Vec3> = arc[..3].to_vec();
    let s = run(&drag("left", &["shift"], grab, &half));
    let v = joint(&s, "cab", "door");
    assert!((v - 45.0).abs() < 0.5, "the door follows the pointer: {v}");
}

#[test]
fn stepping_up_to_the_whole_object_moves_it_with_its_parts_and_their_contents() {
    let select = click(drawer_front(0.3));
    let whole = frame(&[command("selection.whole")]);
    let grab = drawer_front(0.3);
    let to = grab + Vec3::new(1.0, 0.0, 0.0);
    let mut frames = vec![select, whole];
    frames.extend(drag("left", &["shift"], grab, &path(grab, to, 6)));
    let app = replay(
        scene(ROOM),
        &session(FRONT_EYE, FRONT_YAW, FRONT_PITCH, &frames),
    );
    let s = state(&app);
    assert_near(
        "the cabinet moved",
        object(&s, "cab").position,
        Vec3::new(3.0, 0.6, 0.0),
        1e-3,
    );
    assert!(
        (joint(&s, "cab", "drawer") - 0.3).abs() < 1e-4,
        "still open"
    );
    assert_near(
        "the cup in the drawer came along",
        object(&s, "cupD").position,
        Vec3::new(2.7, 0.9, 0.52),
        1e-3,
    );
    assert_near(
        "the cup on the top came along",
        object(&s, "cupT").position,
        Vec3::new(3.3, 0.7, 0.75),
        1e-3,
    );
    assert_eq!(s.selection, ["cab"]);
}

#[test]
fn joint_values_are_written_back_and_reload() {
    use walkedit::save::Saver;
    use walkedit_engine::database::load_path;
    use walkedit_engine::progress::Silent;
    use walkedit_systems::objects::placed_instances;
    let scenes = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let dir = std::env::temp_dir().join(format!("walkedit-wb-joints-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("models")).unwrap();
    for file in [ROOM, "models/cabinet.obj", "models/cabinet.mtl"] {
        std::fs::copy(scenes.join(file), dir.join(file)).unwrap();
    }
    let path = dir.join(ROOM);
    let db = load_path(&path, &mut Silent).unwrap().0;
    let frames = [
        click(drawer_front(0.3)),
        frame(&[command("joint.drawer=0.05")]),
        click(Vec3::new(2.5, 0.9, 0.4)),
        frame(&[command("joint.door=30")]),
    ];
    let app = replay(db, &session(FRONT_EYE, FRONT_YAW, FRONT_PITCH, &frames));
    assert_eq!(app.notice(), None);
    // Nothing changed is written as it was: only the cabinet's and the drawer cup's lines.
    let line = Saver::default()
        .save(app.db(), &placed_instances(app.world()))
        .expect("the save is written");
    assert!(line.contains("2 statement(s) replaced"), "{line}");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.lines().any(|l| l.starts_with("instance cab cabinet")
            && l.ends_with("joint drawer 0.05 joint door 30")),
        "{text}"
    );
    let reloaded = load_path(&path, &mut Silent)
        .expect("the saved scene reloads")
        .0;
    let s = walkedit::session::state::state_of(
        &reloaded,
        0,
        walkedit::session::state::AvatarState {
            eye: FRONT_EYE,
            mode: walkedit::input::CameraMode::Fly,
        },
        &[],
    );
    assert!((joint(&s, "cab", "drawer") - 0.05).abs() < 1e-6);
    assert!((joint(&s, "cab", "door") - 30.0).abs() < 1e-4);
    assert_near(
        "the cup saved where the drawer took it",
        object(&s, "cupD").position,
        Vec3::new(1.7, 0.65, 0.52),
        1e-4,
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_knapsack_copy_of_the_cabinet_copies_its_parts_at_their_values() {
    let select = click(drawer_front(0.3));
    let copy = frame(&[command("knapsack.copy")]);
    let spot = Vec3::new(4.0, 3.0, 0.0);
    let paste = frame(&[pointer(spot), command("knapsack.paste")]);
    let app = replay(
        scene(ROOM),
        &session(FRONT_EYE, FRONT_YAW, FRONT_PITCH, &[select, copy, paste]),
    );
    assert_eq!(app.notice(), None);
    let s = state(&app);
    let copies: Vec<_> = s
        .objects
        .iter()
        .filter(|o| o.name.starts_with("cab_") && !o.stowed)
        .collect();
    assert_eq!(copies.len(), 1, "one whole copy: {:?}", s.objects);
    let names: Vec<&str> = copies[0].joints.iter().map(|(p, _)| p.as_str()).collect();
    assert_eq!(names, ["drawer", "door"], "the copy's parts hang on it");
    assert!((joint(&s, &copies[0].name, "drawer") - 0.3).abs() < 1e-5);
    assert!(joint(&s, &copies[0].name, "door").abs() < 1e-4);
    let drawer_copy = format!("{}:drawer", copies[0].name);
    let cup = s
        .objects
        .iter()
        .find(|o| o.name.starts_with("cupD_") && !o.stowed)
        .expect("the cup in the drawer was copied with it");
    assert_eq!(cup.rests_on, [drawer_copy]);
}

/// The blocked room: the articulated room with a block before the drawer and a cabinet by the
/// east wall.
const BLOCKED: &str = "articulated-blocked.walk";

#[test]
fn with_collision_on_the_drawer_stops_at_what_is_in_front_of_it() {
    let collide = frame(&[command("option.collision=on")]);
    let grab = drawer_front(0.3);
    let out = grab + Vec3::new(0.0, 0.15, 0.0);
    let mut frames = vec![collide];
    frames.extend(drag("left", &["shift"], grab, &path(grab, out, 6)));
    let app = replay(
        scene(BLOCKED),
        &session(FRONT_EYE, FRONT_YAW, FRONT_PITCH, &frames),
    );
    let s = state(&app);
    // The bottom of the drawer's front (y = 1.2 at 0.3, z from 0.5) meets the low block's face
    // at y = 1.25: the drawer stops 5 cm further out, not at the 0.45 the pointer asks.
    let v = joint(&s, "cab", "drawer");
    assert!(
        (v - 0.35).abs() < 0.005,
        "the drawer stops at the block: {v}"
    );
    assert_near(
        "the block stays",
        object(&s, "blockF").position,
        Vec3::new(1.7, 1.4, 0.0),
        1e-6,
    );
    // Without collision checking it passes through.
    let s = state(&replay(
        scene(BLOCKED),
        &session(
            FRONT_EYE,
            FRONT_YAW,
            FRONT_PITCH,
            &drag("left", &["shift"], grab, &path(grab, out, 6)),
        ),
    ));
    assert!((joint(&s, "cab", "drawer") - 0.45).abs() < 1e-4);
}

#[test]
fn with_collision_on_a_cabinet_door_stops_at_the_wall() {
    // cab2's door: hinge at (4.04, 4.6), its front face at y = 4.6, the wall's at 4.9; grab it
    // near its free end from above and swing the pointer round the hinge, to 90 degrees.
    let hinge = Vec3::new(4.04, 4.6, 0.4);
    let grab = Vec3::new(4.5, 4.6, 0.4);
    let arc: Vec<Vec3> = (1..=9)
        .map(|i| {
            let a = (i as f32 * 10.0).to_radians();
            hinge + 0.46 * Vec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    let (eye, yaw, pitch) = (Vec3::new(4.3, 4.85, 2.5), -90.0, -80.0);
    let mut frames = vec![frame(&[command("option.collision=on")])];
    frames.extend(drag("left", &["shift"], grab, &arc));
    let s = state(&replay(scene(BLOCKED), &session(eye, yaw, pitch, &frames)));
    let v = joint(&s, "cab2", "door");
    // The free edge (0.52 m from the hinge) reaches the wall face 0.3 m out at asin(0.3 / 0.52).
    assert!((v - 35.2).abs() < 1.0, "the door stops at the wall: {v}");
    let s = state(&replay(
        scene(BLOCKED),
        &session(eye, yaw, pitch, &drag("left", &["shift"], grab, &arc)),
    ));
    let v = joint(&s, "cab2", "door");
    assert!(
        (v - 90.0).abs() < 0.5,
        "without collision it swings on: {v}"
    );
}

#[test]
fn pseudo_gravity_drops_a_cup_into_the_open_drawer() {
    // The cup on the cabinet's top, slid off its front edge over the drawer standing 0.3 m out
    // (its inside: x 1.46..1.94, y 0.9..1.18 beyond the carcass, bottom at z 0.52).
    let grab = Vec3::new(2.3, 0.7, 0.85);
    let over = Vec3::new(1.8, 1.05, 0.85);
    // Seen from above the drawer, so its bottom is in sight over its front.
    let s = state(&replay(
        scene(ROOM),
        &session(
            Vec3::new(1.8, 2.2, 2.4),
            -90.0,
            -50.0,
            &drag("left", &["shift"], grab, &path(grab, over, 8)),
        ),
    ));
    let cup = object(&s, "cupT");
    assert!(
        (cup.position.z - 0.52).abs() < 1e-3,
        "the cup fell into the drawer: {}",
        cup.position
    );
    assert_eq!(cup.rests_on, ["cab:drawer"]);
}

#[test]
fn simulate_settles_the_whole_cabinet_with_its_parts_fixed_at_their_values() {
    let lift = frame(&[command("selection.offset=0,0,0.2")]);
    let frames = [
        click(drawer_front(0.3)),
        frame(&[command("selection.whole")]),
        lift,
        frame(&[command("simulate")]),
    ];
    let s = run(&frames);
    let cab = object(&s, "cab");
    assert!(
        cab.position.z.abs() < 0.01,
        "it settled on the floor: {}",
        cab.position
    );
    assert!(
        (joint(&s, "cab", "drawer") - 0.3).abs() < 1e-4,
        "the drawer held"
    );
    assert!(joint(&s, "cab", "door").abs() < 1e-3, "the door held");
}

#[test]
fn an_edit_script_carries_joint_values_and_copies_of_the_cabinet() {
    let grab = drawer_front(0.3);
    let mut frames = drag(
        "left",
        &["shift"],
        grab,
        &path(grab, grab + Vec3::Y * 0.1, 4),
    );
    frames.push(click(Vec3::new(2.5, 0.9, 0.4)));
    frames.push(frame(&[command("joint.door=45")]));
    frames.push(frame(&[command("selection.whole")]));
    frames.push(frame(&[command("knapsack.copy")]));
    frames.push(frame(&[
        pointer(Vec3::new(4.0, 3.0, 0.0)),
        command("knapsack.paste"),
    ]));
    let edited = replay(
        scene(ROOM),
        &session(FRONT_EYE, FRONT_YAW, FRONT_PITCH, &frames),
    );
    let after = state(&edited);
    assert!((joint(&after, "cab", "drawer") - 0.4).abs() < 1e-4);
    assert!((joint(&after, "cab", "door") - 45.0).abs() < 1e-3);
    let text = edited.script().to_text();
    let mut again = replay(
        scene(ROOM),
        &session(FRONT_EYE, FRONT_YAW, FRONT_PITCH, &[]),
    );
    again
        .redo_script(&text, "joints.script")
        .unwrap_or_else(|e| panic!("the script redoes: {e}\n{text}"));
    let redone = state(&again);
    for o in &after.objects {
        let r = object(&redone, &o.name);
        assert!(
            (r.position - o.position).length() < 1e-4,
            "{}: {} vs {}",
            o.name,
            r.position,
            o.position
        );
        assert_eq!(r.joints.len(), o.joints.len(), "{}", o.name);
        for ((p, a), (q, b)) in r.joints.iter().zip(&o.joints) {
            assert_eq!(p, q);
            assert!((a - b).abs() < 1e-3, "{}: {p} {a} vs {b}", o.name);
        }
    }
    assert!(
        redone
            .objects
            .iter()
            .any(|o| o.name.starts_with("cab_") && !o.joints.is_empty()),
        "the copy is articulated"
    );
}
