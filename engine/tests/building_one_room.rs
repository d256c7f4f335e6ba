//! One room: four walls, one door, one slab.

mod building_support;

use building_support::{area, pos, same_corners, volume, Plan};
use glam::Vec3;
use walkedit_engine::building::{build, CellGraph, PieceKind, PortalKind};
use walkedit_engine::geom::Aabb;

fn one_room() -> walkedit_engine::building::plan::Storey {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    p.room(0.0, 0.0, 6.0, 4.0); // lines 2..=5
    p.door(2.0, 0.0, 3.0, 0.0, 2.1); // line 6
    p.slab(0.0, 0.0, 6.0, 4.0); // line 7
    p.done()
}

#[test]
fn one_room_has_one_cell_and_one_door_portal() {
    let storeys = [one_room()];
    let (g, warnings) = CellGraph::from_storeys(&storeys).expect("builds");
    assert!(warnings.is_empty(), "{warnings:?}");
    let rooms: Vec<_> = g.cells.iter().filter(|c| !c.outdoors).collect();
    assert_eq!(rooms.len(), 1);
    assert_eq!(g.cells.len(), 2, "one room and the storey's outdoors");
    let room = g.find("ground.cell0").expect("room");
    let out = g.find("ground.outdoors").expect("outdoors");
    assert!((g.cells[room.index()].area() - 24.0).abs() < 1e-4);
    let b = g.cells[room.index()].bounds;
    assert!((b.min - Vec3::new(0.0, 0.0, 0.0)).abs().max_element() < 1e-5);
    assert!((b.max - Vec3::new(6.0, 4.0, 3.0)).abs().max_element() < 1e-5);

    assert_eq!(g.portals.len(), 1);
    let door = &g.portals[0];
    assert_eq!(door.kind, PortalKind::Door);
    assert_eq!(door.at, pos(6));
    assert_eq!((door.a, door.b), (room.min(out), room.max(out)));
    let quad = [
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(3.0, 0.0, 2.1),
        Vec3::new(2.0, 0.0, 2.1),
    ];
    assert!(
        same_corners(&door.polygon, &quad, 1e-5),
        "{:?}",
        door.polygon
    );
    // The normal points from a into b.
    let a_is_room = door.a == room;
    let n = door.normal();
    assert!((n.y.abs() - 1.0).abs() < 1e-5);
    assert_eq!(
        n.y < 0.0,
        a_is_room,
        "room is at +y of the door, outdoors at -y"
    );

    assert_eq!(g.cell_at(Vec3::new(3.0, 2.0, 1.0)), Some(room));
    assert_eq!(g.cell_at(Vec3::new(3.0, -2.0, 1.0)), Some(out));
    assert_eq!(g.cell_at(Vec3::new(300.0, -2.0, 1.0)), Some(out));
    assert_eq!(
        g.cell_at(Vec3::new(3.0, 2.0, 3.5)),
        None,
        "above the only storey"
    );
    assert_eq!(g.cell_at(Vec3::new(3.0, 2.0, -0.5)), None);
    let straddle = Aabb::from_corners(Vec3::new(2.2, -0.3, 0.0), Vec3::new(2.8, 0.3, 1.0));
    assert_eq!(
        g.cells_touching(&straddle),
        vec![room.min(out), room.max(out)]
    );
    let inside = Aabb::from_corners(Vec3::new(1.0, 1.0, 0.0), Vec3::new(2.0, 2.0, 1.0));
    assert_eq!(g.cells_touching(&inside), vec![room]);
    assert!(g.reachable_from(room).iter().all(|&r| r));
}

#[test]
fn one_room_walls_are_closed_with_the_door_cut() {
    let storeys = [one_room()];
    let b = build(&storeys).expect("builds");
    let names: Vec<&str> = b.structure.pieces.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "ground.wall0",
            "ground.wall1",
            "ground.wall2",
            "ground.wall3",
            "ground.slab0",
            "ground.ceiling"
        ]
    );
    for (i, p) in b.structure.pieces.iter().take(4).enumerate() {
        assert_eq!(p.kind, PieceKind::Wall);
        assert_eq!(p.at, pos(2 + u32::try_from(i).unwrap()));
        assert_eq!(p.mesh.degenerate_triangles(), 0);
    }
    let walls: Vec<_> = b.structure.pieces.iter().take(4).map(|p| &p.mesh).collect();
    let total: f64 = walls.iter().map(|m| area(m)).sum();
    // Walls rise 2.8 m (3 m storey minus the 0.2 m slab above), 0.2 m thick around a
    // 6 × 4 centre-line rectangle.
    let h = 2.8;
    let faces = (20.8 + 19.2) * h; // outer and inner perimeters
    let caps = 2.0 * 20.0 * 0.2; // top and bottom rings
    let door = -2.0 * 1.0 * 2.1 - 1.0 * 0.2 // both faces and the floor under the door
        + 2.0 * 0.2 * 2.1 + 1.0 * 0.2; // two reveals and the head
    let expected = faces + caps + door;
    assert!(
        (total - expected).abs() < 1e-3,
        "area {total}, expected {expected}"
    );
    // Outward winding and closure: the enclosed volume is the wall solid's.
    let vol: f64 = walls.iter().map(|m| volume(m)).sum();
    let expected_vol = 20.0 * 0.2 * h - 1.0 * 0.2 * 2.1;
    assert!(
        (vol - expected_vol).abs() < 1e-3,
        "volume {vol}, expected {expected_vol}"
    );
    // Each wall on its own is closed too (its junction faces are shared with its neighbours,
    // so only the union is closed; but every piece winds outward).
    for m in &walls {
        assert!(volume(m) > 0.0);
    }
    let slab = &b.structure.pieces[4].mesh;
    assert!((volume(slab) - 24.0 * 0.2).abs() < 1e-3);
    let ceiling = &b.structure.pieces[5].mesh;
    assert!((ceiling.bounds().max.z - 3.0).abs() < 1e-6);
    assert!((volume(ceiling) - 24.0 * 0.2).abs() < 1e-3);
}

/// The same room with its slab drawn to the walls' outer or inner faces.
fn one_room_with_slab(
    x0: f32,
    y0: f32,
    x1: f32,
    y1: f32,
) -> walkedit_engine::building::plan::Storey {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    p.room(0.0, 0.0, 6.0, 4.0);
    p.door(2.0, 0.0, 3.0, 0.0, 2.1);
    p.slab(x0, y0, x1, y1);
    p.done()
}

#[test]
fn slabs_drawn_to_the_wall_faces_give_the_same_room() {
    for (slab, what) in [
        ([-0.1, -0.1, 6.1, 4.1], "outer faces"),
        ([0.1, 0.1, 5.9, 3.9], "inner faces"),
    ] {
        let storeys = [one_room_with_slab(slab[0], slab[1], slab[2], slab[3])];
        let (g, warnings) = CellGraph::from_storeys(&storeys).expect("builds");
        assert!(warnings.is_empty(), "{what}: {warnings:?}");
        assert_eq!(
            g.cells.len(),
            2,
            "{what}: {:?}",
            g.cells
                .iter()
                .map(|c| (&c.name, c.area()))
                .collect::<Vec<_>>()
        );
        let room = g.find("ground.cell0").unwrap();
        assert!((g.cells[room.index()].area() - 24.0).abs() < 1e-3, "{what}");
        assert_eq!(g.portals.len(), 1, "{what}: {:?}", g.portals);
        assert_eq!(g.portals[0].kind, PortalKind::Door);
        assert_eq!(
            g.cell_at(Vec3::new(3.0, -0.05, 1.0)),
            g.find("ground.outdoors"),
            "{what}"
        );
        assert_eq!(g.cell_at(Vec3::new(3.0, 0.05, 1.0)), Some(room), "{what}");
    }
}

#[test]
fn an_open_deck_meets_the_outdoors_through_an_open_portal() {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    p.wall(0.0, 4.0, 0.0, 0.0);
    p.wall(0.0, 0.0, 6.0, 0.0);
    p.wall(6.0, 0.0, 6.0, 4.0);
    let slab = p.slab(0.0, 0.0, 6.0, 4.0);
    let storeys = [p.done()];
    let (g, warnings) = CellGraph::from_storeys(&storeys).expect("builds");
    assert!(warnings.is_empty(), "{warnings:?}");
    let deck = g.find("ground.cell0").unwrap();
    let out = g.find("ground.outdoors").unwrap();
    assert_eq!(g.cells.len(), 2);
    assert_eq!(g.portals.len(), 1, "{:?}", g.portals);
    let open = &g.portals[0];
    assert_eq!(open.kind, PortalKind::Open);
    assert_eq!((open.a, open.b, open.at), (deck, out, slab));
    let quad = [
        Vec3::new(0.0, 4.0, 0.0),
        Vec3::new(6.0, 4.0, 0.0),
        Vec3::new(6.0, 4.0, 2.8),
        Vec3::new(0.0, 4.0, 2.8),
    ];
    assert!(
        same_corners(&open.polygon, &quad, 1e-5),
        "{:?}",
        open.polygon
    );
    assert!(open.normal().y > 0.99, "from the deck out");
    assert!(g.reachable_from(deck)[out.index()]);
}
