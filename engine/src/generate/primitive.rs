//! Meshes of the primitive classes (`box`, `cylinder`, `wedge`), for the generator's own
//! placement and checks. Each has its origin at the centre of its bottom face (DESIGN §13).

use glam::Vec3;

use crate::geom::Aabb;
use crate::mesh::MeshData;
use crate::scene::ClassSource;

use super::shapes;

/// The grey the generator's primitive meshes are drawn in.
const GREY: [f32; 3] = [0.6, 0.6, 0.6];

/// The local bounds a primitive class declares (a cylinder's circumscribed box); `None` for a
/// mesh class.
#[must_use]
pub fn primitive_bounds(source: &ClassSource) -> Option<Aabb> {
    let (hx, hy, h) = match *source {
        ClassSource::Mesh { .. } => return None,
        ClassSource::Box { w, d, h } | ClassSource::Wedge { w, d, h } => (w * 0.5, d * 0.5, h),
        ClassSource::Cylinder { r, h, .. } => (r, r, h),
    };
    Some(Aabb::from_corners(
        Vec3::new(-hx, -hy, 0.0),
        Vec3::new(hx, hy, h),
    ))
}

/// The triangles of a primitive class; `None` for a mesh class.
#[must_use]
pub fn primitive_mesh(source: &ClassSource) -> Option<MeshData> {
    let mut m = MeshData::default();
    match *source {
        ClassSource::Mesh { .. } => return None,
        ClassSource::Box { .. } => m.push_box(&primitive_bounds(source)?, GREY),
        ClassSource::Cylinder { r, h, sides } => {
            shapes::cylinder(&mut m, Vec3::ZERO, r, 0.0, h, sides.max(3), GREY);
        }
        ClassSource::Wedge { w, d, h } => {
            let (x, y) = (w * 0.5, d * 0.5);
            let b0 = Vec3::new(-x, -y, 0.0);
            let b1 = Vec3::new(x, -y, 0.0);
            let b2 = Vec3::new(x, y, 0.0);
            let b3 = Vec3::new(-x, y, 0.0);
            let t0 = Vec3::new(-x, -y, h);
            let t1 = Vec3::new(x, -y, h);
            m.push_quad(b0, b3, b2, b1, GREY); // bottom
            m.push_quad(b0, b1, t1, t0, GREY); // back (−Y)
            m.push_quad(t0, t1, b2, b3, GREY); // slope
            m.push_triangle(b1, b2, t1, GREY); // +X side
            m.push_triangle(b0, t0, b3, GREY); // −X side
        }
    }
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wedge_is_closed_and_outward() {
        let src = ClassSource::Wedge {
            w: 1.0,
            d: 2.0,
            h: 0.5,
        };
        let m = primitive_mesh(&src).unwrap();
        assert_eq!(m.triangle_count(), 8);
        assert_eq!(m.bounds(), primitive_bounds(&src).unwrap());
        let c = Vec3::new(0.0, -0.5, 0.15);
        for i in 0..m.triangle_count() {
            let [p, q, r] = m.triangle(i);
            assert!((q - p).cross(r - p).dot((p + q + r) / 3.0 - c) > 0.0, "{i}");
        }
    }
}
