//! Stairs: step geometry from floor to the next floor, inside the footprint; elevators.

mod building_support;

use building_support::{hits, volume, Plan};
use glam::Vec3;
use walkedit_engine::building::plan::Direction;
use walkedit_engine::building::{build, PieceKind};

#[test]
fn stairs_rise_to_the_next_storey_in_equal_steps() {
    for (dir, rect) in [
        (Direction::PosX, (1.0, 1.0, 4.0, 2.0)),
        (Direction::NegX, (1.0, 1.0, 4.0, 2.0)),
        (Direction::PosY, (1.0, 1.0, 2.2, 5.5)),
        (Direction::NegY, (1.0, 1.0, 2.2, 5.5)),
    ] {
        let mut g = Plan::new("ground", 0.0, 3.5, 1);
        g.slab(0.0, 0.0, 6.0, 6.0);
        g.stairs(rect.0, rect.1, rect.2, rect.3, dir, 18);
        let mut u = Plan::new("first", 3.24, 3.0, 50);
        u.slab(0.0, 0.0, 6.0, 6.0);
        u.hole(rect.0, rect.1, rect.2, rect.3);
        let b = build(&[g.done(), u.done()]).expect("builds");
        assert!(b.warnings.is_empty(), "{:?}", b.warnings);
        let piece = b.structure.piece("ground.stairs0").expect("stairs piece");
        assert_eq!(piece.kind, PieceKind::Stairs);
        let m = &piece.mesh;
        // Treads: upward faces above the floor, at 18 distinct heights, the last at 3.24.
        let mut treads: Vec<f32> = (0..m.triangle_count())
            .filter_map(|i| {
                let [a, b, c] = m.triangle(i);
                let n = (b - a).cross(c - a);
                (n.z > 0.0 && n.x.abs() + n.y.abs() < 1e-6).then_some(a.z)
            })
            .collect();
        treads.sort_by(f32::total_cmp);
        treads.dedup_by(|a, b| (*a - *b).abs() < 1e-4);
        assert_eq!(treads.len(), 18, "{dir:?}: {treads:?}");
        assert!((treads[17] - 3.24).abs() < 1e-5);
        for (k, z) in treads.iter().enumerate() {
            #[allow(clippy::cast_precision_loss)]
            let expected = 3.24 * (k + 1) as f32 / 18.0;
            assert!((z - expected).abs() < 1e-4, "{dir:?}: tread {k} at {z}");
        }
        for i in 0..m.triangle_count() {
            for v in m.triangle(i) {
                assert!(
                    v.x >= rect.0 - 1e-5
                        && v.x <= rect.2 + 1e-5
                        && v.y >= rect.1 - 1e-5
                        && v.y <= rect.3 + 1e-5,
                    "{dir:?}: vertex {v} outside the footprint"
                );
                assert!(v.z >= -1e-6 && v.z <= 3.24 + 1e-5);
            }
        }
        // Solid down to the floor: the volume of the staircase of columns.
        let (w, d) = (rect.2 - rect.0, rect.3 - rect.1);
        let area = f64::from(w * d);
        let expected = area * 3.24 * (19.0 / 36.0); // Σ (k+1)/18 · 1/18 over k < 18
        assert!(
            (volume(m) - expected).abs() < 1e-3,
            "{dir:?}: {} vs {expected}",
            volume(m)
        );
        // Walking up: the first tread is at the low end.
        let low = match dir {
            Direction::PosX => Vec3::new(rect.0 + 0.05, 1.5, 10.0),
            Direction::NegX => Vec3::new(rect.2 - 0.05, 1.5, 10.0),
            Direction::PosY => Vec3::new(1.5, rect.1 + 0.05, 10.0),
            Direction::NegY => Vec3::new(1.5, rect.3 - 0.05, 10.0),
        };
        let h = hits([m], low, -Vec3::Z);
        assert!((10.0 - h[0] - 3.24 / 18.0).abs() < 1e-4, "{dir:?}: {h:?}");
    }
}

#[test]
fn stairs_at_the_top_storey_rise_by_its_height() {
    let mut g = Plan::new("roof", 6.0, 2.5, 1);
    g.slab(0.0, 0.0, 6.0, 6.0);
    g.stairs(1.0, 1.0, 4.0, 2.0, Direction::PosX, 10);
    let b = build(&[g.done()]).expect("builds");
    let m = &b.structure.piece("roof.stairs0").unwrap().mesh;
    assert!((m.bounds().max.z - 8.5).abs() < 1e-5);
    assert!((m.bounds().min.z - 6.0).abs() < 1e-5);
}

#[test]
fn an_elevator_has_a_car_and_a_three_sided_shaft() {
    let mut storeys = Vec::new();
    for (k, name) in ["ground", "first", "second"].iter().enumerate() {
        #[allow(clippy::cast_precision_loss)]
        let z = 3.0 * k as f32;
        let mut p = Plan::new(name, z, 3.0, 1 + 20 * u32::try_from(k).unwrap());
        p.room(0.0, 0.0, 8.0, 6.0);
        p.slab(0.0, 0.0, 8.0, 6.0);
        if k == 0 {
            // Against the south wall: the open side must face north, into the room.
            p.elevator("lift", 3.0, 0.1, 5.0, 2.1, &[6.0, 0.0, 3.0]);
        }
        storeys.push(p.done());
    }
    let b = build(&storeys).expect("builds");
    assert!(b.warnings.is_empty(), "{:?}", b.warnings);
    assert_eq!(b.platforms.len(), 1);
    let lift = &b.platforms[0];
    assert_eq!(lift.name, "lift");
    assert_eq!(lift.stops, vec![0.0, 3.0, 6.0]);
    assert_eq!(lift.open_side, Direction::PosY);
    assert_eq!(lift.car_origin(2).map(|p| p.z), Some(6.0));
    let car = lift.car.bounds();
    assert!(car.min.z < 0.0 && car.max.z > 2.0, "{car:?}");
    assert!(
        (car.center().truncate()).length() < 0.2,
        "local coordinates: {car:?}"
    );
    assert_eq!(lift.shaft.len(), 1);
    let shaft = &b.structure.pieces[lift.shaft[0]];
    assert_eq!(shaft.name, "ground.shaft0");
    assert_eq!(shaft.kind, PieceKind::ElevatorShaft);
    // Shaft from the lowest stop to the ceiling of the top stop's storey.
    assert!((shaft.mesh.bounds().min.z - 0.0).abs() < 1e-5);
    assert!((shaft.mesh.bounds().max.z - 8.8).abs() < 1e-5);
    // Open to the north at every stop, closed on the other three sides.
    for z in [1.0, 4.0, 7.0] {
        let from = |p: Vec3, d: Vec3| hits([&shaft.mesh], p, d).len();
        assert_eq!(
            from(Vec3::new(4.0, 5.0, z), -Vec3::Y),
            2,
            "back wall at z {z}"
        );
        assert_eq!(
            from(Vec3::new(4.0, 1.1, z), Vec3::Y),
            0,
            "open side at z {z}"
        );
        assert_eq!(
            from(Vec3::new(1.0, 1.1, z), Vec3::X),
            4,
            "two side walls at z {z}"
        );
    }
    // The slabs of the upper storeys have the shaft cut out; the ground slab does not.
    let down = |name: &str| {
        hits(
            [&b.structure.piece(name).unwrap().mesh],
            Vec3::new(4.0, 1.1, 20.0),
            -Vec3::Z,
        )
        .len()
    };
    assert_eq!(down("ground.slab0"), 2);
    assert_eq!(down("first.slab0"), 0);
    assert_eq!(down("second.slab0"), 0);
    // Vertical portals through the shaft join the storeys.
    let vertical = b
        .cells
        .portals
        .iter()
        .filter(|p| p.kind == walkedit_engine::building::PortalKind::Vertical)
        .count();
    assert_eq!(vertical, 2);
    let ground = b.cells.cell_at(Vec3::new(6.0, 4.0, 1.0)).unwrap();
    let top = b.cells.cell_at(Vec3::new(6.0, 4.0, 7.0)).unwrap();
    assert!(b.cells.reachable_from(ground)[top.index()]);
    // The car is not structure.
    assert!(b.structure.pieces.iter().all(|p| !p.name.contains("lift")));
}
