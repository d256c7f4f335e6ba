//! Writing faces into a [`MeshData`] with a given outward direction, from `f64` plan geometry.
//!
//! Structure is built in `f64` and stored in `f32`; these helpers wind every face so its
//! normal points along the outward direction asked for, and drop faces of (near) zero area.

use glam::{DVec2, DVec3, Vec3};

use crate::mesh::MeshData;

/// Faces with less area than this (m²) are dropped (the threshold of
/// [`MeshData::degenerate_triangles`], so no degenerate triangle is ever written).
const MIN_AREA: f64 = 2e-6;

/// A plan point at height `z`, as `f64`.
#[must_use]
pub(crate) fn at_z(p: DVec2, z: f64) -> DVec3 {
    DVec3::new(p.x, p.y, z)
}

/// Adds the planar quad `p` (in order around its boundary), wound to face `outward`.
pub(crate) fn quad(mesh: &mut MeshData, p: [DVec3; 4], outward: DVec3, color: [f32; 3]) {
    let n = (p[1] - p[0]).cross(p[2] - p[0]) + (p[2] - p[0]).cross(p[3] - p[0]);
    if n.length() * 0.5 <= MIN_AREA {
        return;
    }
    let q = p.map(|v| v.as_vec3());
    if n.dot(outward) >= 0.0 {
        mesh.push_quad(q[0], q[1], q[2], q[3], color);
    } else {
        mesh.push_quad(q[0], q[3], q[2], q[1], color);
    }
}

/// Adds triangle `p`, wound to face `outward`.
pub(crate) fn tri(mesh: &mut MeshData, p: [DVec3; 3], outward: DVec3, color: [f32; 3]) {
    let n = (p[1] - p[0]).cross(p[2] - p[0]);
    if n.length() * 0.5 <= MIN_AREA {
        return;
    }
    let q: [Vec3; 3] = p.map(|v| v.as_vec3());
    if n.dot(outward) >= 0.0 {
        mesh.push_triangle(q[0], q[1], q[2], color);
    } else {
        mesh.push_triangle(q[0], q[2], q[1], color);
    }
}

/// Adds a vertical wall face over the plan segment `a → b` from `z0` to `z1`, facing the plan
/// direction `outward`.
pub(crate) fn vertical(
    mesh: &mut MeshData,
    a: DVec2,
    b: DVec2,
    z0: f64,
    z1: f64,
    outward: DVec2,
    color: [f32; 3],
) {
    if z1 - z0 <= 0.0 {
        return;
    }
    quad(
        mesh,
        [at_z(a, z0), at_z(b, z0), at_z(b, z1), at_z(a, z1)],
        DVec3::new(outward.x, outward.y, 0.0),
        color,
    );
}

/// Adds a horizontal plan triangle at height `z`, facing up or down.
pub(crate) fn flat(mesh: &mut MeshData, t: [DVec2; 3], z: f64, up: bool, color: [f32; 3]) {
    let out = if up { DVec3::Z } else { DVec3::NEG_Z };
    tri(mesh, t.map(|p| at_z(p, z)), out, color);
}

/// Adds a horizontal plan quad at height `z`, facing up or down.
pub(crate) fn flat_quad(mesh: &mut MeshData, q: [DVec2; 4], z: f64, up: bool, color: [f32; 3]) {
    let out = if up { DVec3::Z } else { DVec3::NEG_Z };
    quad(mesh, q.map(|p| at_z(p, z)), out, color);
}

/// The total area of a mesh's triangles.
#[cfg(test)]
#[must_use]
pub(crate) fn mesh_area(mesh: &MeshData) -> f64 {
    (0..mesh.triangle_count())
        .map(|i| {
            let [a, b, c] = mesh.triangle(i).map(|v| v.as_dvec3());
            (b - a).cross(c - a).length() * 0.5
        })
        .sum()
}
