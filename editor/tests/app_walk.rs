//! Walking and flying in the `room` preset, the schedule's order, and determinism.

mod app_support;

use app_support::{app_in_room, centre, click_at, object, pose, room, SHIFT, VIEWPORT};
use glam::Vec3;
use walkedit::app::{App, KEY_WALK_SPEED, WALK_RADIUS};
use walkedit::input::{CameraMode, Event, Mods};

/// Walking east at 2 m/s for `frames` frames.
fn walk_east(app: &mut App, frames: usize) {
    for _ in 0..frames {
        app.step(&[Event::Walk {
            forward: 2.0,
            strafe: 0.0,
            turn_deg: 0.0,
            pitch_deg: 0.0,
        }]);
    }
}

#[test]
fn walking_into_a_wall_stops_before_it_and_flying_passes_through() {
    // Facing the east wall (inner face at x = 3.5) from the middle of the room.
    let start = Vec3::new(2.0, 2.4, 1.6);
    let mut app = App::new(room(), VIEWPORT, pose(start, 0.0, 0.0, CameraMode::Walk));
    walk_east(&mut app, 128); // 4 m of intent
    let eye = app.pose().eye;
    assert!(
        eye.x < 3.5 - WALK_RADIUS + 1e-3,
        "stopped short of the wall: {eye}"
    );
    assert!(eye.x > 3.0, "walked up to it: {eye}");
    assert!((eye.y - start.y).abs() < 1e-4 && eye.z == start.z, "{eye}");
    // At an angle it slides along the wall instead of stopping.
    app.step(&[Event::Walk {
        forward: 0.0,
        strafe: 0.0,
        turn_deg: 30.0,
        pitch_deg: 0.0,
    }]);
    let before = app.pose().eye;
    walk_east(&mut app, 16);
    let after = app.pose().eye;
    assert!(after.y > before.y + 0.2, "slid north: {before} → {after}");
    assert!(after.x < 3.5, "still inside: {after}");
    // Fly mode: through the wall and out of the building.
    app.step(&[
        Event::Command("view.fly".into()),
        Event::Walk {
            forward: 0.0,
            strafe: 0.0,
            turn_deg: -30.0,
            pitch_deg: 0.0,
        },
    ]);
    assert_eq!(app.pose().mode, CameraMode::Fly);
    walk_east(&mut app, 64);
    assert!(app.pose().eye.x > 3.7, "flew through: {}", app.pose().eye);
}

#[test]
fn keys_walk_at_walking_speed_and_turns_clamp_the_pitch() {
    // North along x = 2.2: the walking capsule (radius 0.25) clears the desk's east end (x 1.73).
    let mut app = App::new(
        room(),
        VIEWPORT,
        pose(Vec3::new(2.2, 2.4, 1.6), 90.0, 0.0, CameraMode::Walk),
    );
    for _ in 0..64 {
        app.step(&[Event::Key("w".into(), Mods::NONE)]);
    }
    let eye = app.pose().eye;
    assert!((eye.y - (2.4 + KEY_WALK_SPEED)).abs() < 1e-3, "{eye}");
    assert!((eye.x - 2.2).abs() < 1e-4, "{eye}");
    // Ctrl+S is a shortcut, not a step back.
    app.step(&[Event::Key(
        "s".into(),
        Mods {
            ctrl: true,
            ..Mods::NONE
        },
    )]);
    assert_eq!(app.pose().eye, eye);
    app.step(&[Event::Walk {
        forward: 0.0,
        strafe: 0.0,
        turn_deg: 0.0,
        pitch_deg: 120.0,
    }]);
    assert_eq!(app.pose().pitch_deg, 89.0);
    app.step(&[Event::Command("view.toggle_mode".into())]);
    assert_eq!(app.pose().mode, CameraMode::Fly);
    // A camera event sets the pose and mode.
    let set = pose(Vec3::new(1.0, 1.0, 1.7), 10.0, -5.0, CameraMode::Walk);
    app.step(&[Event::Camera(set)]);
    assert_eq!(app.pose(), set);
    assert_eq!(app.frame_number(), 68);
}

#[test]
fn the_schedule_runs_its_systems_in_design_order() {
    let app = app_in_room();
    let table = app.schedule().to_string();
    println!("{table}");
    let names: Vec<&str> = app.schedule().systems().map(|s| s.name()).collect();
    assert_eq!(
        names,
        [
            "input",
            "camera",
            "avatar_gravity",
            "pick",
            "drag",
            "structure",
            "relocate",
            "associate",
            "group",
            "commit",
            "undo",
            "knapsack",
            "shared_receive",
            "sync_spatial",
            "shared_publish",
            "mark_selection",
            "visibility",
            "render"
        ]
    );
    let rows: Vec<&str> = table.lines().skip(2).collect();
    for (row, name) in rows.iter().zip(&names) {
        assert!(row.contains(&format!(" {name} ")), "{row}");
    }
    assert!(
        rows[1].contains("res Avatar"),
        "camera writes the avatar: {}",
        rows[1]
    );
    assert!(
        rows[2].contains("res Avatar") && rows[2].contains("res Elevators"),
        "avatar_gravity writes the avatar and the cars: {}",
        rows[2]
    );
}

/// The state hashes of a short session: a walk, a hover, a shift-click, a toggle.
fn session_hashes(turn: f32) -> Vec<u64> {
    let mut app = app_in_room();
    let chair = object(&app, "chair1");
    let mut frames: Vec<Vec<Event>> = vec![
        vec![Event::Walk {
            forward: 0.5,
            strafe: 0.2,
            turn_deg: turn,
            pitch_deg: -1.0,
        }],
        // The selection's grouping search finishes within the click's frame, so the empty
        // frame at the end has nothing left to do.
        vec![
            Event::Key("Shift".into(), SHIFT),
            Event::Command("option.grouping_steps=256".into()),
        ],
    ];
    frames.push(click_at(centre(&app, chair), SHIFT));
    frames.push(vec![Event::Command("view.hint_lines".into())]);
    frames.push(vec![]);
    frames
        .iter()
        .map(|events| {
            app.step(events);
            app.state_hash()
        })
        .collect()
}

#[test]
fn the_same_events_give_the_same_hashes_and_different_events_different_ones() {
    let first = session_hashes(2.0);
    assert_eq!(first, session_hashes(2.0));
    let other = session_hashes(3.0);
    assert_ne!(first[0], other[0]);
    let mut sorted = first.clone();
    sorted.dedup();
    assert_eq!(sorted.len(), 4, "an empty frame changes nothing: {first:?}");
    assert_eq!(first[3], first[4]);
}

#[test]
fn walking_through_the_door_passes_and_a_corner_holds() {
    // The door is in the south wall at x 0.4..1.3: walking south through its middle leaves the
    // room.
    let mut app = App::new(
        room(),
        VIEWPORT,
        pose(Vec3::new(0.85, 1.0, 1.6), -90.0, 0.0, CameraMode::Walk),
    );
    walk_east(&mut app, 64); // forward: south
    let eye = app.pose().eye;
    assert!(eye.y < -0.5, "out through the door: {eye}");
    // Into the south-west corner at 45° (the one corner without furniture), fast: held inside
    // by both walls.
    let mut app = App::new(
        room(),
        VIEWPORT,
        pose(Vec3::new(1.0, 1.0, 1.6), -135.0, 0.0, CameraMode::Walk),
    );
    for _ in 0..128 {
        app.step(&[Event::Walk {
            forward: 6.0,
            strafe: 0.0,
            turn_deg: 0.0,
            pitch_deg: 0.0,
        }]);
    }
    let eye = app.pose().eye;
    assert!(eye.x > 0.1 && eye.y > 0.1, "inside the corner: {eye}");
    assert!(eye.x < 0.6 && eye.y < 0.6, "walked into it: {eye}");
    // Towards the north-west corner over the desk: the walking capsule stops at the desk (its
    // south edge at y 3.88) and slides west along it, no longer passing over it.
    let mut app = App::new(
        room(),
        VIEWPORT,
        pose(Vec3::new(1.0, 3.0, 1.6), 135.0, 0.0, CameraMode::Walk),
    );
    for _ in 0..128 {
        app.step(&[Event::Walk {
            forward: 6.0,
            strafe: 0.0,
            turn_deg: 0.0,
            pitch_deg: 0.0,
        }]);
    }
    let eye = app.pose().eye;
    assert!(eye.y < 3.88 - WALK_RADIUS + 0.02, "held by the desk: {eye}");
    assert!(
        eye.x < 0.6 && eye.x > 0.1,
        "slid along it to the wall: {eye}"
    );
    assert_eq!(eye.z, 1.6, "the eye stays at its height");
}
