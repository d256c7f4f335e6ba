//! Primitive classes: `box`, `cylinder` and `wedge`, with their origin at the centre of the
//! bottom face (DESIGN §13).

use glam::Vec3;

use crate::geom::Aabb;
use crate::mesh::MeshData;

/// The colour of primitives (no material): a light grey.
pub const PRIMITIVE_COLOR: [f32; 3] = [0.72, 0.72, 0.7];

/// A box: x in ±w/2, y in ±d/2, z in 0..h (its back faces −Y).
#[must_use]
pub fn box_mesh(w: f32, d: f32, h: f32, color: [f32; 3]) -> MeshData {
    let mut mesh = MeshData::default();
    mesh.push_box(
        &Aabb::from_corners(
            Vec3::new(-w / 2.0, -d / 2.0, 0.0),
            Vec3::new(w / 2.0, d / 2.0, h),
        ),
        color,
    );
    mesh
}

/// A cylinder of radius `r` standing on the origin, z in 0..h, with `sides` flat sides and
/// smooth side normals.
#[must_use]
pub fn cylinder_mesh(r: f32, h: f32, sides: u32, color: [f32; 3]) -> MeshData {
    let sides = sides.max(3);
    let ring: Vec<Vec3> = (0..sides)
        .map(|i| {
            let a = std::f32::consts::TAU * i as f32 / sides as f32;
            Vec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    let mut mesh = MeshData::default();
    // Side: smooth normals, one quad per side.
    for i in 0..sides as usize {
        let (n0, n1) = (ring[i], ring[(i + 1) % ring.len()]);
        let base = mesh.positions.len() as u32;
        mesh.positions
            .extend([n0 * r, n1 * r, n1 * r + Vec3::Z * h, n0 * r + Vec3::Z * h]);
        mesh.normals.extend([n0, n1, n1, n0]);
        mesh.colors.extend([color; 4]);
        mesh.indices
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    // Caps: fans around the centre.
    for i in 0..sides as usize {
        let (a, b) = (ring[i] * r, ring[(i + 1) % ring.len()] * r);
        mesh.push_triangle(Vec3::ZERO, b, a, color);
        let top = Vec3::Z * h;
        mesh.push_triangle(top, a + top, b + top, color);
    }
    mesh
}

/// A wedge: the box's footprint, its top sloping from height `h` at −Y down to 0 at +Y.
#[must_use]
pub fn wedge_mesh(w: f32, d: f32, h: f32, color: [f32; 3]) -> MeshData {
    let (x0, x1, y0, y1) = (-w / 2.0, w / 2.0, -d / 2.0, d / 2.0);
    let p = |x, y, z| Vec3::new(x, y, z);
    let mut mesh = MeshData::default();
    // Bottom, back (−Y, full height), slope, and the two triangular sides.
    mesh.push_quad(
        p(x0, y0, 0.0),
        p(x0, y1, 0.0),
        p(x1, y1, 0.0),
        p(x1, y0, 0.0),
        color,
    );
    mesh.push_quad(
        p(x0, y0, 0.0),
        p(x1, y0, 0.0),
        p(x1, y0, h),
        p(x0, y0, h),
        color,
    );
    mesh.push_quad(
        p(x0, y0, h),
        p(x1, y0, h),
        p(x1, y1, 0.0),
        p(x0, y1, 0.0),
        color,
    );
    mesh.push_triangle(p(x0, y0, 0.0), p(x0, y0, h), p(x0, y1, 0.0), color);
    mesh.push_triangle(p(x1, y0, 0.0), p(x1, y1, 0.0), p(x1, y0, h), color);
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outward(mesh: &MeshData, inside: Vec3) {
        for i in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.triangle(i);
            let n = (b - a).cross(c - a);
            assert!(
                n.dot((a + b + c) / 3.0 - inside) > 0.0,
                "triangle {i} faces inward"
            );
        }
    }

    #[test]
    fn primitives_stand_on_the_origin_with_outward_faces() {
        let b = box_mesh(2.0, 1.0, 0.5, PRIMITIVE_COLOR);
        assert_eq!(
            b.bounds(),
            Aabb::from_corners(Vec3::new(-1.0, -0.5, 0.0), Vec3::new(1.0, 0.5, 0.5))
        );
        outward(&b, Vec3::new(0.0, 0.0, 0.25));

        let c = cylinder_mesh(0.5, 2.0, 16, PRIMITIVE_COLOR);
        let cb = c.bounds();
        assert!((cb.min.z, cb.max.z) == (0.0, 2.0));
        assert!((cb.max.x - 0.5).abs() < 1e-6);
        assert_eq!(c.triangle_count(), 16 * 4);
        outward(&c, Vec3::new(0.0, 0.0, 1.0));

        let w = wedge_mesh(1.0, 2.0, 1.0, PRIMITIVE_COLOR);
        assert_eq!(
            w.bounds(),
            Aabb::from_corners(Vec3::new(-0.5, -1.0, 0.0), Vec3::new(0.5, 1.0, 1.0))
        );
        assert_eq!(w.triangle_count(), 8);
        outward(&w, Vec3::new(0.0, -0.5, 0.2));
        assert_eq!(w.degenerate_triangles(), 0);
    }
}
