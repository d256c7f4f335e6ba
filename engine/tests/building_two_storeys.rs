//! Two rooms per storey sharing a wall with a door, two storeys joined by a stairwell.

mod building_support;

use building_support::{pos, same_corners, Plan};
use glam::Vec3;
use walkedit_engine::building::plan::{Direction, Storey};
use walkedit_engine::building::{build, CellGraph, PieceKind, PortalKind};
use walkedit_engine::geom::Aabb;

fn storey(name: &str, z: f32, first_line: u32, stairwell: bool) -> Storey {
    let mut p = Plan::new(name, z, 3.0, first_line);
    p.room(0.0, 0.0, 10.0, 6.0);
    p.wall(5.0, 0.0, 5.0, 6.0); // T-junctions with the south and north walls
    p.door(5.0, 2.0, 5.0, 3.0, 2.1);
    p.slab(0.0, 0.0, 10.0, 6.0);
    if stairwell {
        p.hole(1.0, 3.5, 4.0, 5.0);
    } else {
        p.door(7.0, 0.0, 8.0, 0.0, 2.1); // to the outdoors
        p.stairs(1.0, 3.5, 4.0, 5.0, Direction::PosX, 15);
    }
    p.done()
}

fn building() -> [Storey; 2] {
    // Listed top first: the order of the scene does not decide what is above what.
    [
        storey("upper", 3.0, 100, true),
        storey("ground", 0.0, 1, false),
    ]
}

#[test]
fn cells_portals_and_reachability() {
    let storeys = building();
    let (g, warnings) = CellGraph::from_storeys(&storeys).expect("builds");
    assert!(warnings.is_empty(), "{warnings:?}");
    let id = |n: &str| g.find(n).unwrap_or_else(|| panic!("no cell {n}"));
    let names: Vec<&str> = g.cells.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        g.cells.iter().filter(|c| !c.outdoors).count(),
        4,
        "{names:?}"
    );
    assert_eq!(g.cells.iter().filter(|c| c.outdoors).count(), 2);

    let gw = g.cell_at(Vec3::new(2.0, 2.0, 1.0)).unwrap();
    let ge = g.cell_at(Vec3::new(7.0, 2.0, 1.0)).unwrap();
    let uw = g.cell_at(Vec3::new(2.0, 2.0, 4.0)).unwrap();
    let ue = g.cell_at(Vec3::new(7.0, 2.0, 4.5)).unwrap();
    let all = [gw, ge, uw, ue];
    for (i, a) in all.iter().enumerate() {
        assert!(!g.cells[a.index()].outdoors);
        for b in &all[i + 1..] {
            assert_ne!(a, b);
        }
    }
    assert_eq!(g.cells[gw.index()].storey, 1);
    assert_eq!(g.cells[uw.index()].storey, 0);
    assert_eq!(
        g.cell_at(Vec3::new(20.0, 20.0, 1.0)),
        Some(id("ground.outdoors"))
    );
    assert_eq!(
        g.cell_at(Vec3::new(20.0, 20.0, 4.0)),
        Some(id("upper.outdoors"))
    );
    assert_eq!(g.cell_at(Vec3::new(2.0, 2.0, -1.0)), None);
    // The floor of the upper storey belongs to the upper storey.
    assert_eq!(g.cell_at(Vec3::new(2.0, 2.0, 3.0)), Some(uw));

    let doors: Vec<_> = g
        .portals
        .iter()
        .filter(|p| p.kind == PortalKind::Door)
        .collect();
    let vertical: Vec<_> = g
        .portals
        .iter()
        .filter(|p| p.kind == PortalKind::Vertical)
        .collect();
    assert_eq!(doors.len(), 3);
    assert_eq!(vertical.len(), 1);
    let v = vertical[0];
    assert_eq!((v.a, v.b), (gw, uw));
    assert_eq!(v.at, pos(108));
    let hole = [
        Vec3::new(1.0, 3.5, 3.0),
        Vec3::new(4.0, 3.5, 3.0),
        Vec3::new(4.0, 5.0, 3.0),
        Vec3::new(1.0, 5.0, 3.0),
    ];
    assert!(same_corners(&v.polygon, &hole, 1e-5));
    assert!(
        v.normal().z > 0.99,
        "from the storey below into the one above"
    );
    let inner_ground = doors
        .iter()
        .find(|d| d.at == pos(7))
        .expect("ground door between the rooms");
    assert_eq!((inner_ground.a, inner_ground.b), (gw.min(ge), gw.max(ge)));
    let quad = [
        Vec3::new(5.0, 2.0, 0.0),
        Vec3::new(5.0, 3.0, 0.0),
        Vec3::new(5.0, 3.0, 2.1),
        Vec3::new(5.0, 2.0, 2.1),
    ];
    assert!(same_corners(&inner_ground.polygon, &quad, 1e-5));

    let reach = g.reachable_from(uw);
    for c in all {
        assert!(
            reach[c.index()],
            "{} not reachable",
            g.cells[c.index()].name
        );
    }
    assert!(
        reach[id("ground.outdoors").index()],
        "through the front door"
    );
    assert!(
        !reach[id("upper.outdoors").index()],
        "the upper storey has no opening to the outside and outdoors cells are not joined"
    );
    let mut n: Vec<_> = g.neighbours(gw).map(|(_, c)| c).collect();
    n.sort();
    let mut expected = vec![ge, uw];
    expected.sort();
    assert_eq!(n, expected);

    // A box straddling the ground door touches both ground rooms and nothing else.
    let straddle = Aabb::from_corners(Vec3::new(4.8, 2.2, 0.5), Vec3::new(5.2, 2.8, 1.5));
    let mut both = vec![gw, ge];
    both.sort();
    assert_eq!(g.cells_touching(&straddle), both);
    // A box through the stairwell touches the rooms on both storeys.
    let well = Aabb::from_corners(Vec3::new(2.0, 4.0, 2.5), Vec3::new(2.5, 4.5, 3.5));
    let mut up_down = vec![gw, uw];
    up_down.sort();
    assert_eq!(g.cells_touching(&well), up_down);
}

#[test]
fn structure_of_two_storeys() {
    let storeys = building();
    let b = build(&storeys).expect("builds");
    assert!(b.warnings.is_empty(), "{:?}", b.warnings);
    let s = &b.structure;
    for name in [
        "upper.wall0",
        "upper.wall4",
        "upper.slab0",
        "upper.ceiling",
        "ground.wall4",
        "ground.slab0",
        "ground.stairs0",
    ] {
        assert!(s.piece(name).is_some(), "no piece {name}");
    }
    // The ground storey is covered by the upper slab: no ceiling piece of its own.
    assert!(s.piece("ground.ceiling").is_none());
    let stairs = s.piece("ground.stairs0").unwrap();
    assert_eq!(stairs.kind, PieceKind::Stairs);
    assert_eq!(stairs.storey, 1);
    assert!((stairs.mesh.bounds().max.z - 3.0).abs() < 1e-5);
    // The upper slab has the stairwell cut out: a vertical ray through the hole misses it.
    let slab = &s.piece("upper.slab0").unwrap().mesh;
    let through = building_support::hits([slab], Vec3::new(2.5, 4.2, 10.0), -Vec3::Z);
    assert!(through.is_empty(), "{through:?}");
    let solid = building_support::hits([slab], Vec3::new(7.5, 4.2, 10.0), -Vec3::Z);
    assert_eq!(solid.len(), 2);
    assert!((building_support::volume(slab) - (60.0 - 4.5) * 0.2).abs() < 1e-3);
}
