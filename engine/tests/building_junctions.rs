//! Wall junctions that need exact splitting, and plans that must be refused with the position
//! of the statement at fault.

mod building_support;

use building_support::{pos, Plan};
use glam::Vec3;
use walkedit_engine::building::plan::{Direction, Storey};
use walkedit_engine::building::{build, CellGraph};
use walkedit_engine::geom::Aabb;

/// A diagonal wall across a room, from corner to corner, and a stem from a point on the
/// diagonal that `f32` cannot hold exactly up to the north wall: both stem ends are
/// T-junctions on wall interiors.
fn diagonal_room() -> Storey {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    p.room(0.0, 0.0, 8.0, 4.0);
    p.wall(0.0, 0.0, 8.0, 4.0);
    let x = 10.0f32 / 3.0;
    p.wall(x, x / 2.0, x, 4.0);
    p.slab(0.0, 0.0, 8.0, 4.0);
    p.done()
}

#[test]
fn t_junctions_on_wall_interiors_close_rooms_exactly() {
    let storeys = [diagonal_room()];
    let (g, warnings) = CellGraph::from_storeys(&storeys).expect("builds");
    assert!(warnings.is_empty(), "{warnings:?}");
    let rooms: Vec<_> = g.cells.iter().filter(|c| !c.outdoors).collect();
    assert_eq!(
        rooms.len(),
        3,
        "{:?}",
        rooms.iter().map(|c| c.area()).collect::<Vec<_>>()
    );
    let mut areas: Vec<f32> = rooms.iter().map(|c| c.area()).collect();
    areas.sort_by(f32::total_cmp);
    let left = 40.0 / 3.0 - 100.0 / 36.0;
    let expected = [16.0 - left, left, 16.0];
    for (a, e) in areas.iter().zip(expected) {
        assert!((a - e).abs() < 1e-3, "{areas:?} vs {expected:?}");
    }
    assert!(g.portals.is_empty());
    let below = g.cell_at(Vec3::new(6.0, 1.0, 1.0)).unwrap();
    let left_cell = g.cell_at(Vec3::new(1.0, 3.0, 1.0)).unwrap();
    let right_cell = g.cell_at(Vec3::new(6.0, 3.8, 1.0)).unwrap();
    assert_ne!(below, left_cell);
    assert_ne!(left_cell, right_cell);
    assert_ne!(below, right_cell);
    assert!(!g.reachable_from(below)[left_cell.index()]);
    let b = build(&storeys).expect("builds");
    assert_eq!(
        b.structure
            .pieces
            .iter()
            .filter(|p| p.name.contains(".wall"))
            .count(),
        6
    );
}

#[test]
fn a_wall_drawn_to_another_walls_face_is_joined_with_a_warning() {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    p.room(0.0, 0.0, 8.0, 4.0);
    let stem = p.wall(4.0, 0.1, 4.0, 3.9); // ends on the inner faces, not the centre lines
    p.door(4.0, 1.0, 4.0, 2.0, 2.0);
    p.slab(0.0, 0.0, 8.0, 4.0);
    let storeys = [p.done()];
    let (g, warnings) = CellGraph::from_storeys(&storeys).expect("builds");
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings
        .iter()
        .all(|w| w.at == stem && w.message.contains("moved")));
    assert_eq!(g.cells.iter().filter(|c| !c.outdoors).count(), 2);
    assert_eq!(g.portals.len(), 1);
}

#[test]
fn crossing_walls_are_an_error_naming_both() {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    p.room(0.0, 0.0, 8.0, 4.0);
    let first = p.wall(0.0, 2.0, 8.0, 2.0);
    let second = p.wall(4.0, 0.0, 4.0, 4.0);
    p.slab(0.0, 0.0, 8.0, 4.0);
    let storeys = [p.done()];
    let e = build(&storeys).expect_err("an X crossing");
    assert_eq!(e.at, second);
    assert_eq!(e.related, Some(first));
    assert!(e.message.contains("crosses"), "{}", e.message);
    assert!(e.message.contains("line 6, column 1"), "{}", e.message);
    let files = [walkedit_engine::scene::SourceFile {
        path: "plan.walk".into(),
        display: "plan.walk".into(),
        included_from: None,
    }];
    let text = e.render(&files);
    assert!(text.starts_with("plan.walk:7:1: "), "{text}");
    assert!(text.ends_with("(see plan.walk:6:1)"), "{text}");
}

#[test]
fn overlapping_walls_are_an_error() {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    let first = p.wall(0.0, 0.0, 5.0, 0.0);
    let second = p.wall(3.0, 0.0, 8.0, 0.0);
    let storeys = [p.done()];
    let e = build(&storeys).expect_err("overlap");
    assert_eq!((e.at, e.related), (second, Some(first)));
}

#[test]
fn openings_off_their_wall_are_errors() {
    let base = || {
        let mut p = Plan::new("ground", 0.0, 3.0, 1);
        p.room(0.0, 0.0, 8.0, 4.0);
        p.slab(0.0, 0.0, 8.0, 4.0);
        p
    };
    let mut p = base();
    let off = p.door(2.0, 0.5, 3.0, 0.5, 2.1);
    let e = build(&[p.done()]).expect_err("door off its wall");
    assert_eq!(e.at, off);
    assert!(e.message.contains("centre line"), "{}", e.message);

    let mut p = base();
    let out = p.window(7.5, 0.0, 8.5, 0.0, 1.0, 2.0);
    let e = build(&[p.done()]).expect_err("window past the wall's end");
    assert_eq!(e.at, out);
    assert_eq!(e.related, Some(pos(2)));
    assert!(e.message.contains("sticks out"), "{}", e.message);

    // Within 1 mm of the centre line is on it.
    let mut p = base();
    p.door(2.0, 0.0009, 3.0, -0.0009, 2.1);
    assert!(build(&[p.done()]).is_ok());

    let mut p = base();
    p.wall(4.0, 0.0, 4.0, 4.0);
    let across = p.door(3.5, 0.0, 4.5, 0.0, 2.1);
    let e = build(&[p.done()]).expect_err("door across a junction");
    assert_eq!(e.at, across);
    assert!(e.message.contains("junction"), "{}", e.message);
}

#[test]
fn bad_statements_are_errors_or_warnings_with_their_positions() {
    let base = || {
        let mut p = Plan::new("ground", 0.0, 3.0, 1);
        p.room(0.0, 0.0, 8.0, 4.0);
        p.slab(0.0, 0.0, 8.0, 4.0);
        p
    };
    let mut p = base();
    let zero = p.wall(2.0, 2.0, 2.0, 2.0);
    assert_eq!(build(&[p.done()]).unwrap_err().at, zero);

    let mut p = base();
    let tall = p.door(1.0, 0.0, 2.0, 0.0, 3.5);
    assert_eq!(build(&[p.done()]).unwrap_err().at, tall);

    let mut p = base();
    let inverted = p.window(1.0, 0.0, 2.0, 0.0, 1.5, 1.5);
    let e = build(&[p.done()]).unwrap_err();
    assert_eq!(e.at, inverted);
    assert!(e.message.contains("sill"), "{}", e.message);

    let mut p = base();
    let lift = p.elevator("lift", 1.0, 1.0, 2.5, 2.5, &[0.0, 6.0]);
    let e = build(&[p.done()]).unwrap_err();
    assert_eq!(e.at, lift);
    assert!(e.message.contains("outside the building"), "{}", e.message);

    let mut p = base();
    // Beside the building: off the slab, and crossed by no wall (that is an error).
    let hole = p.hole(8.5, 1.0, 9.5, 2.0);
    let steep = p.stairs(1.0, 1.0, 2.0, 2.0, Direction::PosX, 5);
    let outside = p.stairs(20.0, 1.0, 22.0, 2.0, Direction::PosY, 15);
    let b = build(&[p.done()]).expect("warnings only");
    let at: Vec<_> = b.warnings.iter().map(|w| w.at).collect();
    // The hole also opens onto nothing: there is no storey below.
    assert_eq!(at, vec![hole, steep, outside, hole], "{:?}", b.warnings);
    assert!(b.warnings[3].message.contains("lowest storey"));

    for bad in [f32::NAN, f32::INFINITY, 1e30, -3e7] {
        let mut p = base();
        let w = p.wall(0.0, 1.0, bad, 1.0);
        assert_eq!(build(&[p.done()]).unwrap_err().at, w, "coordinate {bad}");
    }
    let mut p = base();
    let thin = p.wall_t(1.0, 1.0, 2.0, 1.0, 0.0);
    assert_eq!(build(&[p.done()]).unwrap_err().at, thin);
}

#[test]
fn x_junctions_of_four_walls_make_four_rooms() {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    p.room(0.0, 0.0, 8.0, 8.0);
    for (x, y) in [(0.0, 4.0), (8.0, 4.0), (4.0, 0.0), (4.0, 8.0)] {
        p.wall(4.0, 4.0, x, y);
    }
    p.door(1.0, 4.0, 2.0, 4.0, 2.0);
    p.door(4.0, 1.0, 4.0, 2.0, 2.0);
    p.door(6.0, 4.0, 7.0, 4.0, 2.0);
    p.slab(0.0, 0.0, 8.0, 8.0);
    let (g, w) = CellGraph::from_storeys(&[p.done()]).expect("builds");
    assert!(w.is_empty(), "{w:?}");
    assert_eq!(g.cells.iter().filter(|c| !c.outdoors).count(), 4);
    assert_eq!(g.portals.len(), 3);
    let c = g.cell_at(Vec3::new(1.0, 1.0, 1.0)).unwrap();
    let reach = g.reachable_from(c);
    assert_eq!(
        reach.iter().filter(|&&r| r).count(),
        4,
        "all rooms, not outdoors"
    );
    // A box on the junction touches all four rooms.
    let b = Aabb::from_corners(Vec3::new(3.9, 3.9, 0.0), Vec3::new(4.1, 4.1, 1.0));
    assert_eq!(g.cells_touching(&b).len(), 4);
}
