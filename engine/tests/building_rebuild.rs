//! Rebuilding one storey after an edit of its walls or openings makes exactly what a whole
//! build of the edited plans makes: the same structure pieces in the same order, the same
//! cells with the same ids, the same portals; an edit that breaks the plan changes nothing.

mod building_support;

use building_support::Plan;
use glam::{Vec2, Vec3};
use walkedit_engine::building::plan::{Direction, Storey};
use walkedit_engine::building::{build, rebuild_storey, BuiltBuilding};

/// Two storeys of two rooms joined by a door, a stairwell between them, an elevator.
fn storey(name: &str, z: f32, first_line: u32, upper: bool) -> Storey {
    let mut p = Plan::new(name, z, 3.0, first_line);
    p.room(0.0, 0.0, 10.0, 6.0);
    p.wall(5.0, 0.0, 5.0, 6.0);
    p.door(5.0, 2.0, 5.0, 3.0, 2.1);
    p.slab(0.0, 0.0, 10.0, 6.0);
    if upper {
        p.hole(1.0, 3.5, 4.0, 5.0);
    } else {
        p.door(7.0, 0.0, 8.0, 0.0, 2.1);
        p.stairs(1.0, 3.5, 4.0, 5.0, Direction::PosX, 15);
    }
    p.done()
}

/// An edit of a storey's plan, in place.
type Edit = Box<dyn Fn(&mut Storey)>;

fn building() -> Vec<Storey> {
    vec![
        storey("ground", 0.0, 1, false),
        storey("upper", 3.0, 100, true),
    ]
}

/// Rebuilds storey `s` of `edited` into `built` (built from the plans before the edit) and
/// checks it against a whole build of `edited`.
fn rebuilt_matches_whole(mut built: BuiltBuilding, edited: &[Storey], s: usize) -> BuiltBuilding {
    let before = built.structure.pieces.len();
    let r = rebuild_storey(
        edited,
        s,
        &mut built.structure,
        &mut built.cells,
        &mut built.platforms,
    )
    .expect("the edit is valid");
    let whole = build(edited).expect("the edited plans build");
    assert_eq!(built.structure, whole.structure, "structure pieces");
    assert_eq!(built.cells.cells, whole.cells.cells, "cells");
    assert_eq!(built.cells.portals, whole.cells.portals, "portals");
    assert_eq!(built.platforms, whole.platforms, "platforms");
    for x in 0..=24 {
        for y in 0..=14 {
            let p = Vec3::new(
                x as f32 * 0.5 - 1.0,
                y as f32 * 0.5 - 0.5,
                1.0 + 3.0 * (s as f32),
            );
            assert_eq!(
                built.cells.cell_at(p),
                whole.cells.cell_at(p),
                "cell at {p}"
            );
        }
    }
    assert_eq!(
        r.new_walls.len() as isize - r.old_walls.len() as isize,
        whole.structure.pieces.len() as isize - before as isize
    );
    built
}

#[test]
fn moving_a_wall_rebuilds_its_storey_as_a_whole_build_would() {
    let plans = building();
    let built = build(&plans).unwrap();
    let mut edited = plans.clone();
    // The partition moves 1 m east with its door; its ends stay on the outer walls.
    let w = &mut edited[0].walls[4];
    w.a.x += 1.0;
    w.b.x += 1.0;
    edited[0].openings[0].a.x += 1.0;
    edited[0].openings[0].b.x += 1.0;
    let cells_before = built.cells.cells.len();
    let built = rebuilt_matches_whole(built, &edited, 0);
    assert_eq!(built.cells.cells.len(), cells_before);
    let west = built.cells.cell_at(Vec3::new(5.5, 1.0, 1.0)).unwrap();
    assert_eq!(built.cells.cell_at(Vec3::new(0.5, 1.0, 1.0)), Some(west));
    // Area of the west room: 6 × 6 m between centre lines.
    let area = built.cells.cells[west.index()].area();
    assert!((area - 36.0).abs() < 1e-3, "west room area {area}");
}

#[test]
fn adding_and_deleting_walls_renumbers_the_later_pieces_and_cells() {
    let plans = building();
    let built = build(&plans).unwrap();
    let cells_before = built.cells.cells.len();
    // A wall splitting the east room of the ground storey in two.
    let mut split = plans.clone();
    let at = split[0].walls[0].at;
    split[0].walls.push(walkedit_engine::building::plan::Wall {
        a: Vec2::new(5.0, 3.0),
        b: Vec2::new(10.0, 3.0),
        thickness: 0.2,
        at,
    });
    let built = rebuilt_matches_whole(built, &split, 0);
    assert_eq!(built.cells.cells.len(), cells_before + 1, "one more room");
    // Deleting the partition of the upper storey merges its rooms.
    let mut merged = split.clone();
    merged[1].walls.remove(4);
    merged[1].openings.remove(0);
    let built = rebuilt_matches_whole(built, &merged, 1);
    assert_eq!(
        built.cells.cells.len(),
        cells_before,
        "one room fewer upstairs"
    );
    let a = built.cells.cell_at(Vec3::new(2.0, 1.0, 4.0));
    let b = built.cells.cell_at(Vec3::new(8.0, 1.0, 4.0));
    assert_eq!(a, b, "the upper rooms are one");
}

#[test]
fn an_edit_beyond_the_frame_rebuilds_every_storey() {
    let plans = building();
    let built = build(&plans).unwrap();
    let mut edited = plans.clone();
    // The east wall of the ground storey moves 3 m out, past the frame; the walls joined to
    // its ends stretch.
    let walls = &mut edited[0].walls;
    for w in walls.iter_mut() {
        for p in [&mut w.a, &mut w.b] {
            if (p.x - 10.0).abs() < 1e-6 {
                p.x = 13.0;
            }
        }
    }
    let built = rebuilt_matches_whole(built, &edited, 0);
    let east = built.cells.cell_at(Vec3::new(12.0, 1.0, 1.0)).unwrap();
    assert!(!built.cells.cells[east.index()].outdoors);
    assert_eq!(
        built
            .cells
            .cell_at(Vec3::new(12.0, 1.0, 4.0))
            .map(|c| built.cells.cells[c.index()].outdoors),
        Some(true)
    );
}

#[test]
fn an_edit_that_breaks_the_plan_is_refused_and_changes_nothing() {
    let plans = building();
    let mut built = build(&plans).unwrap();
    let before = (
        built.structure.clone(),
        built.cells.cells.clone(),
        built.cells.portals.clone(),
    );
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|s: &mut Storey| {
                s.walls[4].a.x = 2.5;
                s.walls[4].b.x = 2.5;
                s.openings[0].a.x = 2.5;
                s.openings[0].b.x = 2.5;
            }),
            "wall crosses the stairs",
        ),
        (
            Box::new(|s: &mut Storey| {
                s.walls[4].b.x = 6.0;
                s.walls[4].b.y = 12.0;
            }),
            "crosses",
        ),
        (
            Box::new(|s: &mut Storey| s.openings[1].a.y = 0.5),
            "sticks out|does not lie",
        ),
        (
            Box::new(|s: &mut Storey| {
                let mut o = s.openings[1];
                o.a.x = 7.5;
                o.b.x = 8.5;
                s.openings.push(o);
            }),
            "overlaps the door",
        ),
        (
            Box::new(|s: &mut Storey| s.walls[4].b = s.walls[4].a),
            "zero length",
        ),
    ];
    for (edit, expected) in cases {
        let mut edited = plans.clone();
        edit(&mut edited[0]);
        let e = rebuild_storey(
            &edited,
            0,
            &mut built.structure,
            &mut built.cells,
            &mut built.platforms,
        )
        .expect_err(expected);
        assert!(
            expected.split('|').any(|x| e.message.contains(x)),
            "`{}` does not say `{expected}`",
            e.message
        );
        assert!(build(&edited).is_err(), "the loader refuses it too");
        assert_eq!(built.structure, before.0);
        assert_eq!(built.cells.cells, before.1);
        assert_eq!(built.cells.portals, before.2);
    }
}

#[test]
fn moving_a_wall_stretches_the_walls_joined_to_it_and_carries_its_openings() {
    use walkedit_engine::building::PlanEdit;
    let plans = building();
    let ground = &plans[0];
    // The room's walls go south, east, north, west (Plan::room), then the partition.
    let east = ground.walls[1];
    let moved = PlanEdit::MoveWall {
        wall: 1,
        a: east.a + Vec2::new(1.0, 0.0),
        b: east.b + Vec2::new(1.0, 0.0),
    }
    .apply(ground);
    assert_eq!(moved.walls[1].a, east.a + Vec2::X);
    // The south and north walls stretch to the new corner; the west wall stays.
    let ends = |w: &walkedit_engine::building::plan::Wall| [w.a, w.b];
    assert!(
        ends(&moved.walls[0]).contains(&Vec2::new(11.0, 0.0)),
        "{:?}",
        moved.walls[0]
    );
    assert!(
        ends(&moved.walls[2]).contains(&Vec2::new(11.0, 6.0)),
        "{:?}",
        moved.walls[2]
    );
    assert_eq!(moved.walls[3], ground.walls[3]);
    // The door in the south wall keeps its place (the wall's fixed end is the west one).
    assert_eq!(moved.openings, ground.openings);
    // The partition moves 1 m east: its door goes with it, its ends slide along the outer walls.
    let part = ground.walls[4];
    let moved = PlanEdit::MoveWall {
        wall: 4,
        a: part.a + Vec2::X,
        b: part.b + Vec2::X,
    }
    .apply(ground);
    assert_eq!(moved.openings[0].a, ground.openings[0].a + Vec2::X);
    assert_eq!(moved.openings[0].b, ground.openings[0].b + Vec2::X);
    assert_eq!(
        moved.walls[0], ground.walls[0],
        "a T-junction end is not a wall end"
    );
    let mut edited = plans.clone();
    edited[0] = moved;
    rebuilt_matches_whole(build(&plans).unwrap(), &edited, 0);
    // Deleting the partition deletes its door.
    let deleted = PlanEdit::DeleteWall(4).apply(ground);
    assert_eq!(deleted.walls.len(), 4);
    assert_eq!(deleted.openings.len(), ground.openings.len() - 1);
    assert_eq!(deleted.openings[0], ground.openings[1]);
}
