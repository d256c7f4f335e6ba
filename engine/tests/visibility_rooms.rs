//! Culling correctness of the portal walk on two rooms joined by a door: what a closed wall
//! hides, what a door shows, what lies behind the eye, and what an eye standing in the
//! doorway sees.

use std::path::Path;

use glam::Vec3;
use walkedit_engine::database::{load_scene, LoadReport, Loaded};
use walkedit_engine::progress::Silent;
use walkedit_engine::scene::load_scene_with;
use walkedit_engine::view::Camera;
use walkedit_engine::visibility::{Fallback, Visibility, VisibleSet};

const ASPECT: f32 = 16.0 / 9.0;

/// Two 5 × 6 m rooms side by side (west: x 0..5, east: x 5..10), a door in the wall between
/// them at y 2.5..3.5, an outer door on the south, and crates.
const TWO_ROOMS: &str = "\
storey ground 0 3
wall 0 0 10 0
wall 10 0 10 6
wall 10 6 0 6
wall 0 6 0 0
wall 5 0 5 6
door 5 2.5 5 3.5 head=2.1
door 1 0 2 0 head=2.1
slab 0 0 10 6
box crate 0.5 0.5 0.5
instance hidden crate translate 8 1 0
instance seen crate translate 8 4.5 0
instance behind crate translate 0.6 0.6 0
instance west_ahead crate translate 4 5.5 0
instance east_ahead crate translate 6 5.5 0
";

fn two_rooms() -> Loaded {
    let scene = load_scene_with(Path::new("/v/two.walk"), &mut |_| Ok(TWO_ROOMS.to_string()))
        .expect("the scene parses");
    let db = load_scene(scene, None, &mut Silent, &mut LoadReport::default()).expect("loads");
    assert!(db.warnings.is_empty(), "{:?}", db.warnings);
    db
}

fn index_of(db: &Loaded, name: &str) -> u32 {
    db.instances
        .iter()
        .position(|i| i.name == name)
        .unwrap_or_else(|| panic!("no instance {name}")) as u32
}

struct Seen {
    portal: VisibleSet,
    frustum: VisibleSet,
}

fn look(db: &Loaded, camera: Camera) -> Seen {
    let vis = Visibility::new(db, &db.instances);
    let mut portal = VisibleSet::new();
    let stats = vis.compute(db, &camera, ASPECT, &mut portal);
    assert_eq!(stats.fallback, None, "{stats:?}");
    assert!(stats.eye_cell.is_some());
    let mut frustum = VisibleSet::new();
    vis.compute_frustum_only(db, &camera, ASPECT, &mut frustum);
    Seen { portal, frustum }
}

fn has(set: &VisibleSet, db: &Loaded, name: &str) -> bool {
    set.instances.contains(&index_of(db, name))
}

#[test]
fn a_closed_wall_hides_the_next_room() {
    let db = two_rooms();
    // In the west room looking east-south-east: the door between the rooms is out of view.
    let seen = look(&db, Camera::new(Vec3::new(1.0, 1.0, 1.6), -30.0, 0.0));
    assert!(has(&seen.frustum, &db, "hidden"), "in the frustum");
    assert!(!has(&seen.portal, &db, "hidden"), "behind the wall");
    assert!(!has(&seen.portal, &db, "seen"));
    let east = db
        .cells
        .cell_at(Vec3::new(8.0, 3.0, 1.0))
        .expect("east room");
    assert!(
        !seen.portal.cells.contains(&east),
        "{:?}",
        seen.portal.cells
    );
}

#[test]
fn a_door_in_view_shows_what_is_behind_it_and_only_that() {
    let db = two_rooms();
    // Looking east-north-east: the door is in view, `seen` lies behind it on the line of
    // sight, `hidden` is in the next room too but off to the side of the door.
    let seen = look(&db, Camera::new(Vec3::new(1.0, 1.0, 1.6), 20.0, 0.0));
    assert!(
        has(&seen.portal, &db, "seen"),
        "{:?}",
        seen.portal.instances
    );
    assert!(has(&seen.frustum, &db, "hidden"));
    assert!(
        !has(&seen.portal, &db, "hidden"),
        "off the door's rectangle"
    );
    let east = db
        .cells
        .cell_at(Vec3::new(8.0, 3.0, 1.0))
        .expect("east room");
    assert!(seen.portal.cells.contains(&east));
    assert!(
        seen.portal
            .portals
            .iter()
            .any(|(p, r)| db.cells.portals[p.index()].other(east).is_some() && !r.is_empty()),
        "the door is among the portals passed: {:?}",
        seen.portal.portals
    );
}

#[test]
fn what_is_behind_the_eye_is_not_seen() {
    let db = two_rooms();
    let seen = look(&db, Camera::new(Vec3::new(1.0, 1.0, 1.6), 20.0, 0.0));
    assert!(!has(&seen.portal, &db, "behind"));
    assert!(!has(&seen.frustum, &db, "behind"));
    // Turned round, it is.
    let seen = look(&db, Camera::new(Vec3::new(1.0, 1.0, 1.6), 225.0, -30.0));
    assert!(has(&seen.portal, &db, "behind"));
}

#[test]
fn an_eye_in_the_doorway_sees_both_rooms() {
    let db = two_rooms();
    // In the middle of the door, looking north along the wall between the rooms.
    for x in [4.96, 5.0, 5.04] {
        let seen = look(&db, Camera::new(Vec3::new(x, 3.0, 1.6), 90.0, 0.0));
        for name in ["west_ahead", "east_ahead"] {
            assert!(has(&seen.frustum, &db, name), "{name} in the frustum");
            assert!(has(&seen.portal, &db, name), "x = {x}: {name} seen");
        }
        assert_eq!(
            seen.portal.cells.len(),
            2,
            "both rooms: {:?}",
            seen.portal.cells
        );
    }
}

#[test]
fn the_portal_set_is_in_the_frustum_set_and_deterministic() {
    let db = two_rooms();
    let vis = Visibility::new(&db, &db.instances);
    let mut a = VisibleSet::new();
    let mut b = VisibleSet::new();
    let mut f = VisibleSet::new();
    for k in 0..72 {
        let yaw = k as f32 * 5.0;
        for eye in [Vec3::new(1.0, 1.0, 1.6), Vec3::new(7.0, 4.0, 1.2)] {
            let camera = Camera::new(eye, yaw, -10.0);
            vis.compute(&db, &camera, ASPECT, &mut a);
            vis.compute(&db, &camera, ASPECT, &mut b);
            vis.compute_frustum_only(&db, &camera, ASPECT, &mut f);
            assert_eq!(a.instances, b.instances);
            assert_eq!(a.pieces, b.pieces);
            assert_eq!(a.cells, b.cells);
            assert_eq!(a.portals, b.portals);
            assert!(a.instances.iter().all(|i| f.instances.contains(i)));
            assert!(a.pieces.iter().all(|p| f.pieces.contains(p)));
            assert!(a.instances.windows(2).all(|w| w[0] < w[1]), "ascending");
        }
    }
}

#[test]
fn moved_and_removed_instances_are_refiled() {
    let db = two_rooms();
    let mut vis = Visibility::new(&db, &db.instances);
    let camera = Camera::new(Vec3::new(1.0, 1.0, 1.6), -30.0, 0.0);
    let hidden = index_of(&db, "hidden") as usize;
    let mut set = VisibleSet::new();
    vis.compute(&db, &camera, ASPECT, &mut set);
    assert!(!set.instances.contains(&(hidden as u32)));
    // Carry the crate into the west room, in view.
    let offset = Vec3::new(-5.0, 0.0, 0.0);
    let before = db.instances[hidden].bounds;
    let bounds =
        walkedit_engine::geom::Aabb::from_corners(before.min + offset, before.max + offset);
    let cells = db.cells.cells_touching(&bounds);
    vis.update_instance(hidden, &cells, bounds);
    vis.compute(&db, &camera, ASPECT, &mut set);
    assert!(set.instances.contains(&(hidden as u32)));
    vis.remove_instance(hidden);
    // A removed object that moves (a stowed one carried along) stays removed.
    vis.update_instance(hidden, &cells, bounds);
    assert_eq!(vis.instance_cells(hidden), None);
    let stats = vis.compute(&db, &camera, ASPECT, &mut set);
    assert!(!set.instances.contains(&(hidden as u32)));
    assert_eq!(
        stats.instances_visible + stats.instances_culled,
        db.instances.len() - 1
    );
    vis.add_instance(hidden, &cells, bounds);
    vis.compute(&db, &camera, ASPECT, &mut set);
    assert!(set.instances.contains(&(hidden as u32)));
}

#[test]
fn an_eye_outside_every_storey_or_in_a_wall_falls_back_to_the_frustum() {
    let db = two_rooms();
    let vis = Visibility::new(&db, &db.instances);
    let mut set = VisibleSet::new();
    let above = Camera::new(Vec3::new(5.0, 3.0, 20.0), 0.0, -80.0);
    let stats = vis.compute(&db, &above, ASPECT, &mut set);
    assert_eq!(stats.fallback, Some(Fallback::EyeInNoCell));
    assert_eq!(stats.eye_cell, None);
    let mut f = VisibleSet::new();
    vis.compute_frustum_only(&db, &above, ASPECT, &mut f);
    assert_eq!(set.instances, f.instances);
    assert!(!set.instances.is_empty());
    // Inside the wall between the rooms, away from the door.
    let in_wall = Camera::new(Vec3::new(5.02, 1.0, 1.6), 0.0, 0.0);
    let stats = vis.compute(&db, &in_wall, ASPECT, &mut set);
    assert_eq!(stats.fallback, Some(Fallback::EyeInStructure), "{stats:?}");
    assert!(set.instances.contains(&index_of(&db, "hidden")));
}
