//! An L-shaped room of six walls: one cell, point location and box queries in the concave
//! corner.

mod building_support;

use building_support::{hits, Plan};
use glam::Vec3;
use walkedit_engine::building::{build, CellGraph};
use walkedit_engine::geom::Aabb;

fn l_room() -> walkedit_engine::building::plan::Storey {
    let mut p = Plan::new("ground", 0.0, 3.0, 1);
    p.wall(0.0, 0.0, 6.0, 0.0);
    p.wall(6.0, 0.0, 6.0, 3.0);
    p.wall(6.0, 3.0, 3.0, 3.0);
    p.wall(3.0, 3.0, 3.0, 6.0);
    p.wall(3.0, 6.0, 0.0, 6.0);
    p.wall(0.0, 6.0, 0.0, 0.0);
    p.slab(0.0, 0.0, 6.0, 3.0);
    p.slab(0.0, 3.0, 3.0, 6.0);
    p.done()
}

#[test]
fn an_l_shaped_room_is_one_cell() {
    let storeys = [l_room()];
    let (g, warnings) = CellGraph::from_storeys(&storeys).expect("builds");
    assert!(warnings.is_empty(), "{warnings:?}");
    let room = g.find("ground.cell0").unwrap();
    let out = g.find("ground.outdoors").unwrap();
    assert_eq!(g.cells.len(), 2);
    assert!((g.cells[room.index()].area() - 27.0).abs() < 1e-4);
    assert!(g.portals.is_empty());
    // Right in the concave corner at (3, 3).
    assert_eq!(g.cell_at(Vec3::new(2.999, 2.999, 1.0)), Some(room));
    assert_eq!(g.cell_at(Vec3::new(2.999, 3.001, 1.0)), Some(room));
    assert_eq!(g.cell_at(Vec3::new(3.001, 2.999, 1.0)), Some(room));
    assert_eq!(g.cell_at(Vec3::new(3.001, 3.001, 1.0)), Some(out));
    assert_eq!(g.cell_at(Vec3::new(4.5, 4.5, 1.0)), Some(out));
    let corner = Aabb::from_corners(Vec3::new(2.5, 2.5, 0.0), Vec3::new(2.99, 2.99, 1.0));
    assert_eq!(g.cells_touching(&corner), vec![room]);
    let across = Aabb::from_corners(Vec3::new(2.9, 2.9, 0.0), Vec3::new(3.1, 3.1, 1.0));
    assert_eq!(g.cells_touching(&across), vec![room, out]);
    let notch = Aabb::from_corners(Vec3::new(3.05, 3.05, 0.0), Vec3::new(5.0, 5.0, 1.0));
    assert_eq!(g.cells_touching(&notch), vec![out]);
}

#[test]
fn the_concave_corner_is_solid() {
    let storeys = [l_room()];
    let b = build(&storeys).expect("builds");
    let meshes: Vec<_> = b
        .structure
        .pieces
        .iter()
        .filter(|p| p.name.contains("wall"))
        .map(|p| &p.mesh)
        .collect();
    // Vertical rays through the corner square of the reflex corner at (3, 3): inside the wall
    // solid they cross the bottom and the top once each.
    for (x, y) in [
        (2.93, 2.95),
        (3.07, 3.02),
        (2.96, 3.08),
        (3.09, 2.93),
        (3.01, 2.99),
    ] {
        let h = hits(meshes.iter().copied(), Vec3::new(x, y, -1.0), Vec3::Z);
        assert_eq!(h.len(), 2, "at ({x}, {y}): {h:?}");
    }
    // Just outside the wall faces.
    for (x, y) in [(2.88, 2.88), (3.12, 3.12)] {
        let h = hits(meshes.iter().copied(), Vec3::new(x, y, -1.0), Vec3::Z);
        assert!(h.is_empty(), "at ({x}, {y}): {h:?}");
    }
}
