//! Class meshes follow the world conventions (DESIGN §2): bottom at local z = 0, origin at the
//! bottom centre, wall objects' backs flat on −Y; real sizes; realistic polygon counts; clean
//! triangles (no zero area, unit normals, one colour per triangle).

use glam::Vec3;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::mesh::MeshData;

fn all_meshes() -> Vec<(String, MeshData)> {
    let mut v = generate(Preset::Hall, 1).meshes;
    v.extend(
        generate(Preset::Stack, 1)
            .meshes
            .into_iter()
            .filter(|(n, _)| n == "table"),
    );
    // The rigid desk and file cabinet (the room's; the hall's have drawers).
    v.extend(
        generate(Preset::Room, 1)
            .meshes
            .into_iter()
            .filter(|(n, _)| n == "desk" || n == "file_cabinet"),
    );
    v
}

fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn meshes_stand_on_their_origin() {
    for (name, m) in all_meshes() {
        let b = m.bounds();
        assert!(b.min.z.abs() < 1e-6, "{name}: bottom at {}", b.min.z);
        let (c, s) = (b.center(), b.size());
        assert!(
            b.min.x < 0.0 && b.max.x > 0.0 && b.min.y < 0.0 && b.max.y > 0.0,
            "{name}: origin outside its footprint"
        );
        assert!(
            c.x.abs() <= 0.15 * s.x && c.y.abs() <= 0.15 * s.y,
            "{name}: origin far from the bottom centre ({c})"
        );
        assert_eq!(m.degenerate_triangles(), 0, "{name}");
        assert!(m.indices.iter().all(|&i| (i as usize) < m.positions.len()));
        assert_eq!(m.normals.len(), m.positions.len());
        assert!(
            m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4),
            "{name}: normals"
        );
        for t in m.indices.chunks_exact(3) {
            let col = m.colors[t[0] as usize];
            assert!(
                t.iter().all(|&i| m.colors[i as usize] == col),
                "{name}: a triangle with two colours"
            );
        }
    }
}

#[test]
fn meshes_have_real_sizes_and_polygon_counts() {
    // Class, size, tolerance on the size, triangle count range.
    type Expect = (&'static str, [f32; 3], f32, (usize, usize));
    let expect: &[Expect] = &[
        ("desk", [1.6, 0.8, 0.75], 1e-6, (50, 1000)),
        ("chair", [0.5, 0.5, 0.92], 0.03, (1000, 3000)),
        ("monitor", [0.55, 0.2, 0.45], 1e-6, (50, 1000)),
        ("keyboard", [0.45, 0.15, 0.03], 1e-6, (500, 3000)),
        ("book_b", [0.03, 0.2, 0.25], 1e-6, (12, 100)),
        ("cup", [0.107, 0.08, 0.1], 0.003, (100, 300)),
        ("bookcase", [0.9, 0.35, 1.9], 1e-6, (50, 500)),
        ("file_cabinet", [0.47, 0.65, 1.32], 0.01, (50, 1000)),
        ("desk_drawers", [1.6, 0.8, 0.75], 1e-6, (50, 1000)),
        ("file_cabinet_drawers", [0.47, 0.63, 1.32], 0.01, (50, 1500)),
        ("picture_a", [0.6, 0.03, 0.45], 1e-6, (20, 500)),
        ("whiteboard", [1.8, 0.04, 1.2], 1e-6, (20, 500)),
        ("plant", [0.7, 0.7, 1.0], 0.2, (2000, 4000)),
        ("trash_can", [0.3, 0.3, 0.35], 0.002, (100, 500)),
        ("sofa", [2.0, 0.9, 0.85], 0.01, (1000, 4000)),
        ("piano", [1.5, 1.9, 1.85], 0.1, (10_000, 20_000)),
        ("table", [1.2, 0.8, 0.75], 1e-6, (12, 500)),
    ];
    let meshes = all_meshes();
    for (name, size, tol, (lo, hi)) in expect {
        let m = &meshes
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("no {name}"))
            .1;
        let s = m.bounds().size();
        assert!(
            close(s.x, size[0], *tol) && close(s.y, size[1], *tol) && close(s.z, size[2], *tol),
            "{name}: {s}"
        );
        let n = m.triangle_count();
        assert!((*lo..=*hi).contains(&n), "{name}: {n} triangles");
    }
}

#[test]
fn wall_objects_have_a_flat_back_on_minus_y() {
    for (name, m) in all_meshes() {
        if !(name.starts_with("picture") || name == "whiteboard") {
            continue;
        }
        let b = m.bounds();
        let back: f32 = (0..m.triangle_count())
            .map(|i| m.triangle(i))
            .filter(|[p, q, r]| [p, q, r].iter().all(|v| (v.y - b.min.y).abs() < 1e-6))
            .filter(|[p, q, r]| (*q - *p).cross(*r - *p).y < 0.0)
            .map(|[p, q, r]| (q - p).cross(r - p).length() * 0.5)
            .sum();
        let s = b.size();
        assert!(
            back > 0.9 * s.x * s.z,
            "{name}: back area {back} of {}",
            s.x * s.z
        );
    }
}

#[test]
fn ceiling_fixtures_hang_from_their_top() {
    for (name, m) in all_meshes() {
        if !(name == "ceiling_light" || name == "pendant_lamp") {
            continue;
        }
        let b = m.bounds();
        // Something flat faces up at the very top: the canopy that meets the ceiling.
        let top_faces = (0..m.triangle_count())
            .map(|i| m.triangle(i))
            .filter(|t| t.iter().all(|v| (v.z - b.max.z).abs() < 1e-6))
            .filter(|[p, q, r]| (*q - *p).cross(*r - *p).dot(Vec3::Z) > 0.0)
            .count();
        assert!(top_faces > 0, "{name}");
    }
}
