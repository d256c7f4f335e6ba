//! Wall junctions are solid: rays through the corner regions of L, T, X and angled junctions
//! cross the wall solid exactly once (two faces), with no cracks and no doubled faces.

mod building_support;

use building_support::{area, hits, volume, Plan};
use glam::Vec3;
use walkedit_engine::building::build;
use walkedit_engine::building::plan::Storey;
use walkedit_engine::mesh::MeshData;

fn walls(s: Storey) -> Vec<MeshData> {
    build(&[s])
        .expect("builds")
        .structure
        .pieces
        .into_iter()
        .filter(|p| p.name.contains(".wall"))
        .map(|p| p.mesh)
        .collect()
}

/// Vertical rays at `inside` cross the wall solid once; at `outside` they miss it.
fn check_vertical(meshes: &[MeshData], inside: &[(f32, f32)], outside: &[(f32, f32)]) {
    for &(x, y) in inside {
        let h = hits(meshes, Vec3::new(x, y, -1.0), Vec3::Z);
        assert_eq!(h.len(), 2, "inside at ({x}, {y}): {h:?}");
        assert!(
            (h[0] - 1.0).abs() < 1e-4 && (h[1] - 3.8).abs() < 1e-4,
            "{h:?}"
        );
    }
    for &(x, y) in outside {
        let h = hits(meshes, Vec3::new(x, y, -1.0), Vec3::Z);
        assert!(h.is_empty(), "outside at ({x}, {y}): {h:?}");
    }
}

#[test]
fn l_corner() {
    let mut p = Plan::new("s", 0.0, 3.0, 1);
    p.wall(0.0, 0.0, 4.0, 0.0);
    p.wall(0.0, 0.0, 0.0, 4.0);
    let m = walls(p.done());
    check_vertical(
        &m,
        &[
            (-0.07, -0.03),
            (0.08, -0.09),
            (-0.09, 0.06),
            (0.03, 0.07),
            (-0.02, -0.08),
        ],
        &[(0.13, 0.12), (-0.12, -0.11), (0.5, 0.11), (-0.11, 0.5)],
    );
    // Horizontal rays across the corner, in both walls' thickness: in at the outer face, out
    // at the free end or the inner face.
    let h = hits(&m, Vec3::new(-1.0, -0.05, 1.0), Vec3::X);
    assert_eq!(h.len(), 2, "{h:?}");
    assert!(
        (h[0] - 0.9).abs() < 1e-4 && (h[1] - 5.0).abs() < 1e-4,
        "{h:?}"
    );
    let h = hits(&m, Vec3::new(0.05, -1.0, 1.0), Vec3::Y);
    assert_eq!(h.len(), 2, "{h:?}");
    assert!(
        (h[0] - 0.9).abs() < 1e-4 && (h[1] - 5.0).abs() < 1e-4,
        "{h:?}"
    );
    // The two walls together: an L of centre length 8 (4 + 4), closed.
    let vol: f64 = m.iter().map(volume).sum();
    assert!((vol - 8.0 * 0.2 * 2.8).abs() < 1e-3, "{vol}");
    let a: f64 = m.iter().map(area).sum();
    let expected = (4.1 + 4.1 + 3.9 + 3.9 + 0.2 + 0.2) * 2.8 + 2.0 * 8.0 * 0.2;
    assert!((a - expected).abs() < 1e-3, "area {a} vs {expected}");
}

#[test]
fn t_junction() {
    let mut p = Plan::new("s", 0.0, 3.0, 1);
    p.wall(-3.0, 0.0, 3.0, 0.0);
    p.wall(0.0, 0.0, 0.0, 3.0); // the stem ends on the through wall's interior
    let m = walls(p.done());
    check_vertical(
        &m,
        &[
            (0.03, 0.07),
            (-0.06, 0.09),
            (0.09, -0.04),
            (-0.05, -0.08),
            (0.02, 0.13),
            (0.013, 0.02),
        ],
        &[(0.14, 0.12), (-0.13, 0.11), (0.05, -0.12)],
    );
    // Along the through wall under the stem: one solid from end to end.
    let h = hits(&m, Vec3::new(-4.0, 0.05, 1.0), Vec3::X);
    assert_eq!(h.len(), 2, "{h:?}");
    // Across the stem's foot.
    let h = hits(&m, Vec3::new(0.02, -1.0, 1.0), Vec3::Y);
    assert_eq!(h.len(), 2, "{h:?}");
    assert!(
        (h[0] - 0.9).abs() < 1e-4 && (h[1] - 4.0).abs() < 1e-4,
        "{h:?}"
    );
    let vol: f64 = m.iter().map(volume).sum();
    assert!((vol - (6.0 * 0.2 + 2.9 * 0.2) * 2.8).abs() < 1e-3, "{vol}");
}

#[test]
fn x_junction_and_angled_corner() {
    let mut p = Plan::new("s", 0.0, 3.0, 1);
    for (x, y) in [(3.0, 0.0), (-3.0, 0.0), (0.0, 3.0), (0.0, -3.0)] {
        p.wall(0.0, 0.0, x, y);
    }
    let m = walls(p.done());
    check_vertical(
        &m,
        &[(0.03, 0.07), (-0.06, 0.09), (0.09, -0.04), (-0.05, -0.08)],
        &[(0.12, 0.11), (-0.13, 0.12), (0.11, -0.14), (-0.12, -0.11)],
    );

    // A 45° corner and a 135° corner.
    let mut p = Plan::new("s", 0.0, 3.0, 1);
    p.wall(0.0, 0.0, 4.0, 0.0);
    p.wall(0.0, 0.0, 3.0, 3.0);
    p.wall(4.0, 0.0, 7.0, -3.0);
    let m = walls(p.done());
    check_vertical(
        &m,
        &[
            (0.1, 0.05),
            (-0.05, -0.07),
            (0.3, 0.09),
            (4.0, 0.05),
            (4.08, -0.06),
            (3.95, -0.05),
        ],
        &[(1.0, 0.3), (4.2, 0.15), (-0.3, 0.0), (0.5, 0.5 - 0.2)],
    );
}

#[test]
fn walls_of_different_thickness_meet_without_cracks() {
    let mut p = Plan::new("s", 0.0, 3.0, 1);
    p.wall_t(-3.0, 0.0, 0.0, 0.0, 0.4);
    p.wall_t(0.0, 0.0, 3.0, 0.0, 0.2);
    p.wall_t(0.0, 0.0, 0.0, 3.0, 0.1);
    let m = walls(p.done());
    check_vertical(
        &m,
        &[
            (-0.03, 0.18),
            (-0.1, -0.15),
            (0.04, -0.09),
            (0.02, 0.08),
            (0.01, 0.3),
        ],
        &[(0.1, -0.15), (0.1, 0.15), (-0.1, 0.25)],
    );
    // Along the thick wall's face at y = -0.15, the step face at x = 0 ends the solid.
    let h = hits(&m, Vec3::new(-4.0, -0.15, 1.0), Vec3::X);
    assert_eq!(h.len(), 2, "{h:?}");
    assert!((h[1] - 4.0).abs() < 1e-4, "{h:?}");
}

#[test]
fn openings_are_cut_through_and_their_reveals_closed() {
    let mut p = Plan::new("s", 0.0, 3.0, 1);
    p.wall(0.0, 0.0, 6.0, 0.0);
    p.window(1.0, 0.0, 2.0, 0.0, 0.9, 2.0);
    p.door(3.0, 0.0, 4.0, 0.0, 2.1);
    p.window(5.5, 0.0, 4.5, 0.0, 1.0, 2.9); // drawn backwards; its head is above the wall top
    let m = walls(p.done());
    let (t, h) = (0.2, 2.8);
    let vol: f64 = m.iter().map(volume).sum();
    let expected_vol = 6.0 * t * h - t * 1.1 - t * 2.1 - t * 1.8;
    assert!((vol - expected_vol).abs() < 1e-3, "{vol} vs {expected_vol}");
    let faces = 2.0 * (6.0 * h - 1.1 - 2.1 - 1.8);
    let top_bottom = (6.0 - 1.0) * t + (6.0 - 1.0) * t;
    let ends = 2.0 * t * h;
    let window1 = 2.0 * t * 1.1 + 2.0 * t;
    let door = 2.0 * t * 2.1 + t;
    let window2 = 2.0 * t * 1.8 + t;
    let expected = faces + top_bottom + ends + window1 + door + window2;
    let a: f64 = m.iter().map(area).sum();
    assert!((a - expected).abs() < 1e-3, "area {a} vs {expected}");
    let across = |x: f32, z: f32| hits(&m, Vec3::new(x, -1.0, z), Vec3::Y).len();
    assert_eq!(across(1.5, 0.5), 2, "below the sill");
    assert_eq!(across(1.5, 1.5), 0, "through the window");
    assert_eq!(across(1.5, 2.5), 2, "above the head");
    assert_eq!(across(3.5, 1.0), 0, "through the door");
    assert_eq!(across(3.5, 2.5), 2, "above the door");
    assert_eq!(across(5.0, 2.7), 0, "the window reaches the wall top");
    assert_eq!(across(2.5, 1.5), 2, "between the openings");
}

#[test]
fn sharp_corners_are_mitred_inside_and_bevelled_outside() {
    // Two walls meeting at 20°: the inner mitre lies 0.58 m out along the bisector, the outer
    // mitre would reach as far behind the node and is bevelled instead.
    let mut p = Plan::new("s", 0.0, 3.0, 1);
    let (c, s) = (20f32.to_radians().cos(), 20f32.to_radians().sin());
    p.wall(0.0, 0.0, 4.0, 0.0);
    p.wall(0.0, 0.0, 4.0 * c, 4.0 * s);
    let m = walls(p.done());
    check_vertical(
        &m,
        &[
            (-0.01, 0.0),
            (0.45, 0.09),
            (0.3, 0.05),
            (1.0, 0.08),
            (0.52, 0.1),
        ],
        &[(-0.03, 0.0), (0.7, 0.13), (1.0, 0.2), (-0.05, -0.05)],
    );
}
