//! The structure as convex pieces (`physics::structure`): on every generated preset, the
//! prisms cover every vertex of the structure's meshes, are convex and closed, and leave door
//! openings and stair holes open.

use glam::{Vec2, Vec3};
use walkedit_engine::building::plan::OpeningKind;
use walkedit_engine::building::{build, PieceKind, Structure};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::structure::ConvexStructure;

fn structure(preset: Preset) -> (Structure, Vec<walkedit_engine::building::plan::Storey>) {
    let generated = generate(preset, 1);
    let storeys = generated.ast.storeys.clone();
    let built = build(&storeys).unwrap_or_else(|e| panic!("{preset}: {e:?}"));
    (built.structure, storeys)
}

/// The pieces (of structure piece `owner`, or of any when `None`) within `tolerance` of `p`.
fn holding(s: &ConvexStructure, p: Vec3, tolerance: f32, owner: Option<usize>) -> Vec<usize> {
    let q = Aabb::from_corners(p, p);
    s.meeting(&q, tolerance)
        .into_iter()
        .filter(|&i| owner.is_none_or(|o| s.solids[i].owner == o))
        .filter(|&i| s.solids[i].piece.outside_distance(p) <= tolerance)
        .collect()
}

#[test]
fn every_structure_vertex_lies_in_the_pieces_of_its_structure_piece() {
    for preset in Preset::ALL {
        let (structure, _) = structure(preset);
        let convex = ConvexStructure::build(&structure);
        assert!(!convex.is_empty(), "{preset}: no pieces");
        for (n, piece) in structure.pieces.iter().enumerate() {
            for &v in &piece.mesh.positions {
                assert!(
                    !holding(&convex, v, 1e-4, Some(n)).is_empty(),
                    "{preset}: vertex {v} of {} lies in none of its pieces",
                    piece.name
                );
            }
        }
    }
}

#[test]
fn pieces_are_convex_and_closed() {
    for preset in Preset::ALL {
        let (structure, _) = structure(preset);
        let convex = ConvexStructure::build(&structure);
        for (i, s) in convex.solids.iter().enumerate() {
            let p = &s.piece;
            // Closed: Euler's formula, and every edge on exactly two faces.
            assert_eq!(
                p.vertices.len() + p.faces.len(),
                p.edges.len() + 2,
                "{preset}: piece {i} is not a closed polyhedron"
            );
            for e in &p.edges {
                let on = p
                    .faces
                    .iter()
                    .filter(|f| {
                        let k = f.vertices.len();
                        (0..k).any(|j| {
                            let (a, b) = (f.vertices[j], f.vertices[(j + 1) % k]);
                            [a.min(b), a.max(b)] == *e
                        })
                    })
                    .count();
                assert_eq!(on, 2, "{preset}: piece {i} edge {e:?} on {on} faces");
            }
            // Convex: every vertex on or behind every face plane; the faces' own on theirs.
            for f in &p.faces {
                assert!((f.normal.length() - 1.0).abs() < 1e-5);
                for (k, &v) in p.vertices.iter().enumerate() {
                    let d = f.normal.dot(v) - f.offset;
                    if f.vertices.contains(&(k as u32)) {
                        assert!(d.abs() < 1e-4, "{preset}: piece {i} face off its plane");
                    } else {
                        assert!(d < 1e-4, "{preset}: piece {i} is not convex ({d})");
                    }
                }
            }
            assert_eq!(s.bounds, p.bounds());
            assert!(s.owner < structure.pieces.len());
        }
    }
}

#[test]
fn door_openings_and_stair_holes_stay_open() {
    let mut doors = 0;
    let mut holes = 0;
    for preset in Preset::ALL {
        let (structure, storeys) = structure(preset);
        let convex = ConvexStructure::build(&structure);
        for st in &storeys {
            for o in &st.openings {
                let mid = (o.a + o.b) * 0.5;
                let z = match o.kind {
                    OpeningKind::Door { head } => head * 0.5,
                    OpeningKind::Window { sill, head } => (sill + head) * 0.5,
                };
                let p = mid.extend(st.z + z);
                let inside = holding(&convex, p, -1e-3, None);
                assert!(
                    inside.is_empty(),
                    "{preset}: the middle {p} of an opening of {} lies in {:?}",
                    st.name,
                    inside
                        .iter()
                        .map(|&i| &structure.pieces[convex.solids[i].owner].name)
                        .collect::<Vec<_>>()
                );
                doors += 1;
            }
            for h in &st.holes {
                let mid: Vec2 = (h.min + h.max) * 0.5;
                // In the thickness of the slab the hole cuts: no slab or ceiling there.
                let p = mid.extend(st.z - 0.1);
                let slabs: Vec<usize> = holding(&convex, p, -1e-3, None)
                    .into_iter()
                    .filter(|&i| {
                        matches!(
                            structure.pieces[convex.solids[i].owner].kind,
                            PieceKind::Slab | PieceKind::Ceiling
                        )
                    })
                    .collect();
                assert!(
                    slabs.is_empty(),
                    "{preset}: the middle {p} of a hole of {} lies in a slab",
                    st.name
                );
                holes += 1;
            }
        }
    }
    assert!(doors > 10 && holes > 0, "{doors} openings, {holes} holes");
}

#[test]
fn a_slab_point_and_a_wall_point_lie_in_pieces() {
    let (structure, storeys) = structure(Preset::Room);
    let convex = ConvexStructure::build(&structure);
    let st = &storeys[0];
    let slab = st.slabs[0];
    let mid = (slab.min * 0.7 + slab.max * 0.3 + Vec2::new(0.013, 0.0)).extend(st.z - 0.1);
    assert!(!holding(&convex, mid, -1e-3, None).is_empty(), "{mid}");
    let w = &st.walls[0];
    let on_wall = (w.a * 0.9 + w.b * 0.1).extend(st.z + 0.3);
    assert!(
        !holding(&convex, on_wall, -1e-3, None).is_empty(),
        "{on_wall}"
    );
}
