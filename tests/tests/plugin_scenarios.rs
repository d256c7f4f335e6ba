//! The example run-time plug-ins (`plugins/*.luau`) in scenario replays on
//! `plugins/examples.walk`, which loads them with `plugin` statements: grid-snap keeps a
//! dragged stool on its grid, the Luau offset-from-wall keeps a chair half a metre from the
//! wall, the Luau door-clearance reports what the Rust one reports, and a replay with
//! plug-ins ends with the same state hash on every run.

use std::path::PathBuf;

use glam::{EulerRot, Vec3};
use walkedit::app::App;
use walkedit_engine::database::{load_path, Loaded};
use walkedit_engine::progress::Silent;
use walkedit_tests::scenario::{assert_near, drag, object, replay, session, state};

fn examples() -> Loaded {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../plugins/examples.walk");
    load_path(&path, &mut Silent)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .0
}

/// The eye in the west room, looking east and down.
fn eye() -> Vec3 {
    Vec3::new(0.5, 2.0, 1.8)
}

fn run(frames: &[String]) -> App {
    replay(examples(), &session(eye(), 0.0, -30.0, frames))
}

#[test]
fn the_scene_loads_its_three_plugins() {
    let app = run(&[]);
    let loaded: Vec<_> = app
        .script_plugins()
        .0
        .iter()
        .map(|p| p.file.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        loaded,
        [
            "offset-from-wall.luau",
            "grid-snap.luau",
            "door-clearance.luau"
        ]
    );
    assert!(app
        .schedule()
        .systems()
        .any(|s| s.name() == "door_clearance_luau" && s.origin() == Some("door-clearance.luau")));
}

#[test]
fn a_dragged_stool_lands_on_the_grid_turned_by_a_multiple_of_fifteen_degrees() {
    let grab = Vec3::new(1.03, 1.07, 0.6);
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(1.5, 1.6, 0.6), Vec3::new(2.237, 1.731, 0.6)],
    );
    let s = state(&run(&frames));
    let stool = object(&s, "stool1");
    for c in [stool.position.x, stool.position.y] {
        let cells = c / 0.1;
        assert!(
            (cells - cells.round()).abs() < 1e-3,
            "{} on the grid",
            stool.position
        );
    }
    assert_near(
        "where the pointer took it, snapped",
        stool.position,
        Vec3::new(2.2, 1.7, 0.0),
        1e-3,
    );
    let (yaw, _, _) = stool.rotation.to_euler(EulerRot::ZYX);
    assert!(
        yaw.to_degrees().abs() < 1e-3,
        "7° snaps to 0°: {}",
        yaw.to_degrees()
    );
    assert_eq!(stool.rests_on, ["ground.slab0"]);
}

#[test]
fn the_luau_offset_from_wall_keeps_the_chair_half_a_metre_from_the_east_wall() {
    let grab = Vec3::new(5.75, 2.0, 0.45);
    let frames = drag(
        "left",
        &["shift"],
        grab,
        &[Vec3::new(6.5, 2.1, 0.45), Vec3::new(7.6, 2.2, 0.45)],
    );
    let s = state(&replay(
        examples(),
        &session(Vec3::new(4.5, 2.0, 1.8), 0.0, -20.0, &frames),
    ));
    let chair = object(&s, "chair1");
    // Its east side 0.5 m from the wall's face at x = 7.9: its centre at 7.9 - 0.5 - 0.25.
    assert!((chair.position.x - 7.15).abs() < 1e-3, "{}", chair.position);
    assert!(chair.position.z.abs() < 1e-4, "{}", chair.position);
    assert!(
        chair.rests_on.contains(&"ground.wall1".to_owned()),
        "{:?}",
        chair.rests_on
    );
}

#[test]
fn the_luau_door_clearance_warns_as_the_rust_one_does_and_both_clear_together() {
    let grab = Vec3::new(2.0, 2.8, 0.75);
    let doorway = Vec3::new(3.2, 1.5, 0.75);
    let mut frames = drag("left", &["shift"], grab, &[doorway]);
    let app = run(&frames);
    let by_check = |app: &App, check: &str| -> Vec<(String, String)> {
        app.warnings()
            .all()
            .iter()
            .filter(|w| w.check == check)
            .map(|w| (w.object.clone(), w.message.clone()))
            .collect()
    };
    let rust = by_check(&app, "door_clearance");
    assert_eq!(
        rust,
        [(
            "desk".to_owned(),
            "stands in the clear way of door ground.door0".to_owned()
        )]
    );
    assert_eq!(by_check(&app, "door_clearance_luau"), rust);

    frames.extend(drag(
        "left",
        &["shift"],
        doorway,
        &[Vec3::new(2.0, 3.0, 0.75)],
    ));
    let app = run(&frames);
    assert!(by_check(&app, "door_clearance").is_empty());
    assert!(by_check(&app, "door_clearance_luau").is_empty());
}

#[test]
fn a_replay_with_plugins_ends_with_the_same_hash_every_time() {
    let mut frames = drag(
        "left",
        &["shift"],
        Vec3::new(1.03, 1.07, 0.6),
        &[Vec3::new(1.7, 1.4, 0.6), Vec3::new(2.6, 1.2, 0.6)],
    );
    frames.extend(drag(
        "left",
        &["shift"],
        Vec3::new(2.0, 2.8, 0.75),
        &[Vec3::new(3.2, 1.5, 0.75)],
    ));
    let hashes: Vec<u64> = (0..3).map(|_| state(&run(&frames)).hash).collect();
    assert_eq!(hashes[0], hashes[1]);
    assert_eq!(hashes[1], hashes[2]);
}

#[test]
fn a_plugin_failing_mid_drag_is_skipped_and_the_replay_goes_on() {
    let dir = std::env::temp_dir().join(format!("walkedit-fragile-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // `fragile` lifts the stool 1 m until it has been pushed east of x = 2, then raises.
    std::fs::write(
        dir.join("fragile.luau"),
        "walkedit.association('fragile', function(adp)\n  adp:translate(vector.create(0, 0, 1))\n  \
         if adp.placement.position.x > 2 then error('pushed too far') end\nend)\n",
    )
    .unwrap();
    let scene = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../plugins/examples.walk"),
    )
    .unwrap()
    .lines()
    .filter(|l| !l.starts_with("plugin "))
    .collect::<Vec<_>>()
    .join("\n")
    .replace(
        "behave stool on-horizontal grid-snap pseudo-gravity",
        "behave stool on-horizontal fragile",
    )
    .replace(" offset-from-wall-luau", "");
    std::fs::write(dir.join("room.walk"), scene + "\nplugin \"fragile.luau\"\n").unwrap();
    let db = load_path(&dir.join("room.walk"), &mut Silent).unwrap().0;
    let grab = Vec3::new(1.03, 1.07, 0.6);
    let mut frames = drag(
        "left",
        &["shift"],
        grab,
        &[
            Vec3::new(1.5, 1.2, 0.6),
            Vec3::new(2.5, 1.2, 0.6),
            Vec3::new(1.8, 1.2, 0.6),
        ],
    );
    // A second drag tries the procedure again.
    frames.extend(drag(
        "left",
        &["shift"],
        Vec3::new(1.8, 1.2, 0.6),
        &[Vec3::new(1.6, 1.5, 0.6)],
    ));
    let app = replay(db, &session(eye(), 0.0, -30.0, &frames));
    let s = state(&app);
    let stool = object(&s, "stool1");
    assert!(
        (stool.position.z - 1.0).abs() < 1e-3,
        "lifted again by the second drag: {}",
        stool.position
    );
    let status = app.script_plugins().0[0].host.status();
    assert_eq!(
        status.failures, 1,
        "failed once, then skipped for the rest of that drag"
    );
    assert!(
        status
            .last_error
            .unwrap()
            .starts_with("fragile.luau:3: pushed too far"),
        "the error names the file and line"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
