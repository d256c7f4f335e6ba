//! Mass properties of a solid: volume, centre of mass and inertia tensor (thesis §4.2).
//!
//! The pseudo-static simulation applies forces and torques through each object's centre of
//! mass and turns them into accelerations with its mass and inertia tensor; the thesis's
//! converter computed the centre of mass from pyramids on the facets but left the inertia
//! tensor undone. Here all three come from the divergence theorem over a closed triangle
//! mesh: every triangle with the origin spans a signed tetrahedron, and the volume integrals
//! of 1, x, y, z, x², y², z², xy, yz, zx are sums of closed-form terms per triangle (Eberly,
//! "Polyhedral Mass Properties (Revisited)", 2002, after Mirtich 1996). Density is uniform
//! 1, so the mass equals the volume. The sums run in `f64` about the bounds' centre, which
//! keeps classes far from their origin precise. The inertia tensor is about the centre of
//! mass, in the class's local axes.
//!
//! A mesh that is not closed (some edge not matched by an opposite one) has no volume; the
//! caller then uses the convex pieces' union ([`pieces_mass`], overlaps counted twice) or the
//! bounding box ([`box_mass`]).

use std::collections::BTreeMap;

use glam::{DMat3, DVec3, Mat3, Vec3};

use super::convex::ConvexPiece;
use crate::geom::Aabb;
use crate::mesh::MeshData;

/// Volume, centre of mass and inertia tensor at density 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// The volume (also the mass, density being 1).
    pub volume: f32,
    /// The centre of mass, in local coordinates.
    pub centre: Vec3,
    /// The inertia tensor about the centre of mass, in local axes.
    pub inertia: Mat3,
}

impl MassProperties {
    /// Whether every figure is finite and the volume and principal moments positive.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        let finite = self.volume.is_finite()
            && self.centre.is_finite()
            && self.inertia.to_cols_array().iter().all(|x| x.is_finite());
        let d = [
            self.inertia.x_axis.x,
            self.inertia.y_axis.y,
            self.inertia.z_axis.z,
        ];
        finite && self.volume > 0.0 && d.iter().all(|&m| m > 0.0)
    }
}

/// The running volume integrals of a set of triangles, about a reference point.
#[derive(Clone, Copy, Debug, Default)]
struct Integrals {
    /// ∫1, ∫x, ∫y, ∫z, ∫x², ∫y², ∫z², ∫xy, ∫yz, ∫zx (unscaled).
    sum: [f64; 10],
}

impl Integrals {
    fn add(&mut self, p0: DVec3, p1: DVec3, p2: DVec3) {
        let d = (p1 - p0).cross(p2 - p0);
        let sub = |w0: f64, w1: f64, w2: f64| {
            let t0 = w0 + w1;
            let f1 = t0 + w2;
            let t1 = w0 * w0;
            let t2 = t1 + w1 * t0;
            let f2 = t2 + w2 * f1;
            let f3 = w0 * t1 + w1 * t2 + w2 * f2;
            let g = [
                f2 + w0 * (f1 + w0),
                f2 + w1 * (f1 + w1),
                f2 + w2 * (f1 + w2),
            ];
            (f1, f2, f3, g)
        };
        let (f1x, f2x, f3x, gx) = sub(p0.x, p1.x, p2.x);
        let (_, f2y, f3y, gy) = sub(p0.y, p1.y, p2.y);
        let (_, f2z, f3z, gz) = sub(p0.z, p1.z, p2.z);
        let s = &mut self.sum;
        s[0] += d.x * f1x;
        s[1] += d.x * f2x;
        s[2] += d.y * f2y;
        s[3] += d.z * f2z;
        s[4] += d.x * f3x;
        s[5] += d.y * f3y;
        s[6] += d.z * f3z;
        s[7] += d.x * (p0.y * gx[0] + p1.y * gx[1] + p2.y * gx[2]);
        s[8] += d.y * (p0.z * gy[0] + p1.z * gy[1] + p2.z * gy[2]);
        s[9] += d.z * (p0.x * gz[0] + p1.x * gz[1] + p2.x * gz[2]);
    }

    /// The scaled integrals: volume, first moments, second moments.
    fn scaled(&self) -> [f64; 10] {
        let k = [6.0, 24.0, 24.0, 24.0, 60.0, 60.0, 60.0, 120.0, 120.0, 120.0];
        std::array::from_fn(|i| self.sum[i] / k[i])
    }

    fn merged(mut self, other: &Integrals) -> Integrals {
        for (a, b) in self.sum.iter_mut().zip(other.sum) {
            *a += b;
        }
        self
    }

    /// The mass properties, the integrals having been taken about `origin`.
    fn properties(&self, origin: DVec3) -> MassProperties {
        let i = self.scaled();
        let m = i[0];
        let c = if m.abs() > 0.0 {
            DVec3::new(i[1], i[2], i[3]) / m
        } else {
            DVec3::ZERO
        };
        let xx = i[5] + i[6] - m * (c.y * c.y + c.z * c.z);
        let yy = i[4] + i[6] - m * (c.z * c.z + c.x * c.x);
        let zz = i[4] + i[5] - m * (c.x * c.x + c.y * c.y);
        let xy = -(i[7] - m * c.x * c.y);
        let yz = -(i[8] - m * c.y * c.z);
        let zx = -(i[9] - m * c.z * c.x);
        let inertia = DMat3::from_cols(
            DVec3::new(xx, xy, zx),
            DVec3::new(xy, yy, yz),
            DVec3::new(zx, yz, zz),
        );
        MassProperties {
            volume: m as f32,
            centre: (c + origin).as_vec3(),
            inertia: inertia.as_mat3(),
        }
    }
}

fn reference(bounds: &Aabb) -> DVec3 {
    if bounds.is_empty() {
        DVec3::ZERO
    } else {
        bounds.center().as_dvec3()
    }
}

fn mesh_integrals(mesh: &MeshData, origin: DVec3) -> Integrals {
    let mut acc = Integrals::default();
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle(t).map(|v| v.as_dvec3() - origin);
        acc.add(a, b, c);
    }
    acc
}

/// The mass properties of a closed, outward-wound triangle mesh (see [`is_closed`]).
#[must_use]
pub fn mesh_mass(mesh: &MeshData) -> MassProperties {
    let origin = reference(&mesh.bounds());
    mesh_integrals(mesh, origin).properties(origin)
}

fn piece_integrals(piece: &ConvexPiece, origin: DVec3) -> Integrals {
    let mut acc = Integrals::default();
    for f in &piece.faces {
        let v = |k: usize| piece.vertices[f.vertices[k] as usize].as_dvec3() - origin;
        for k in 1..f.vertices.len().saturating_sub(1) {
            acc.add(v(0), v(k), v(k + 1));
        }
    }
    acc
}

/// The mass properties of one convex piece.
#[must_use]
pub fn piece_mass(piece: &ConvexPiece) -> MassProperties {
    let origin = reference(&piece.bounds());
    piece_integrals(piece, origin).properties(origin)
}

/// The mass properties of the pieces taken together (where they overlap, counted twice).
#[must_use]
pub fn pieces_mass(pieces: &[ConvexPiece]) -> MassProperties {
    let bounds = pieces.iter().fold(Aabb::EMPTY, |b, p| b.union(p.bounds()));
    let origin = reference(&bounds);
    pieces
        .iter()
        .fold(Integrals::default(), |acc, p| {
            acc.merged(&piece_integrals(p, origin))
        })
        .properties(origin)
}

/// The mass properties of a solid box.
#[must_use]
pub fn box_mass(b: &Aabb) -> MassProperties {
    let s = b.size();
    let m = s.x * s.y * s.z;
    MassProperties {
        volume: m,
        centre: b.center(),
        inertia: Mat3::from_diagonal(
            Vec3::new(
                s.y * s.y + s.z * s.z,
                s.z * s.z + s.x * s.x,
                s.x * s.x + s.y * s.y,
            ) * (m / 12.0),
        ),
    }
}

/// Whether the mesh is closed and consistently wound: once vertices at the same position are
/// welded, every directed edge is matched by as many of its opposite.
#[must_use]
pub fn is_closed(mesh: &MeshData) -> bool {
    let triangles: Vec<[Vec3; 3]> = (0..mesh.triangle_count())
        .map(|i| mesh.triangle(i))
        .collect();
    triangles_closed(&triangles)
}

/// [`is_closed`] for a triangle soup.
#[must_use]
pub fn triangles_closed(triangles: &[[Vec3; 3]]) -> bool {
    let mut weld: BTreeMap<[u32; 3], u32> = BTreeMap::new();
    let mut id = |p: Vec3| {
        let n = weld.len() as u32;
        *weld
            .entry(p.to_array().map(|c| (c + 0.0).to_bits()))
            .or_insert(n)
    };
    let mut balance: BTreeMap<(u32, u32), i32> = BTreeMap::new();
    let mut any = false;
    for t in triangles {
        let v = t.map(&mut id);
        if v[0] == v[1] || v[1] == v[2] || v[2] == v[0] {
            continue;
        }
        any = true;
        for k in 0..3 {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            let key = (a.min(b), a.max(b));
            *balance.entry(key).or_insert(0) += if a < b { 1 } else { -1 };
        }
    }
    any && balance.values().all(|&n| n == 0)
}

/// The mass properties of a closed triangle soup (overlapping closed parts count twice).
#[must_use]
pub fn triangles_mass(triangles: &[[Vec3; 3]]) -> MassProperties {
    let bounds = Aabb::from_points(triangles.iter().flatten().copied());
    let origin = reference(&bounds);
    let mut acc = Integrals::default();
    for t in triangles {
        let [a, b, c] = t.map(|v| v.as_dvec3() - origin);
        acc.add(a, b, c);
    }
    acc.properties(origin)
}

#[cfg(test)]
mod tests {
    use glam::{Affine3A, Quat};

    use super::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() <= 1e-5 * (1.0 + b.abs())
    }

    fn cube_mesh(b: &Aabb) -> MeshData {
        let mut m = MeshData::default();
        m.push_box(b, [1.0; 3]);
        m
    }

    #[test]
    fn unit_cube() {
        let m = cube_mesh(&Aabb::from_corners(Vec3::ZERO, Vec3::ONE));
        assert!(is_closed(&m));
        let p = mesh_mass(&m);
        assert!(close(p.volume, 1.0));
        assert!(p.centre.abs_diff_eq(Vec3::splat(0.5), 1e-6));
        assert!(p
            .inertia
            .abs_diff_eq(Mat3::from_diagonal(Vec3::splat(1.0 / 6.0)), 1e-6));
    }

    #[test]
    fn box_mesh_matches_the_closed_form() {
        let b = Aabb::from_corners(Vec3::new(-1.0, 2.0, 0.0), Vec3::new(2.0, 2.5, 4.0));
        let p = mesh_mass(&cube_mesh(&b));
        let q = box_mass(&b);
        assert!(close(p.volume, 6.0) && close(q.volume, 6.0));
        assert!(p.centre.abs_diff_eq(q.centre, 1e-5));
        assert!(
            p.inertia.abs_diff_eq(q.inertia, 1e-4),
            "{:?} {:?}",
            p.inertia,
            q.inertia
        );
        let piece = piece_mass(&ConvexPiece::from_box(&b));
        assert!(piece.inertia.abs_diff_eq(q.inertia, 1e-4));
    }

    #[test]
    fn moved_cube_rotates_its_tensor() {
        let base = cube_mesh(&Aabb::from_corners(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0)));
        let rot = Quat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1);
        let xf = Affine3A::from_rotation_translation(rot, Vec3::new(10.0, -5.0, 3.0));
        let mut moved = base.clone();
        for p in &mut moved.positions {
            *p = xf.transform_point3(*p);
        }
        let (a, b) = (mesh_mass(&base), mesh_mass(&moved));
        assert!(close(b.volume, 6.0));
        assert!(b.centre.abs_diff_eq(xf.transform_point3(a.centre), 1e-4));
        let r = Mat3::from_quat(rot);
        let expected = r * a.inertia * r.transpose();
        assert!(
            b.inertia.abs_diff_eq(expected, 1e-4),
            "{:?} {expected:?}",
            b.inertia
        );
    }

    #[test]
    fn tetrahedron_matches_the_closed_form() {
        // The corner tetrahedron 0, a·X, b·Y, c·Z: V = abc/6, centroid (a, b, c)/4, and about
        // it Ixx = V(b² + c²)·3/80, Ixy = V·ab/80 (products of inertia are negated moments).
        let (a, b, c) = (1.0f32, 2.0, 3.0);
        let [o, x, y, z] = [Vec3::ZERO, Vec3::X * a, Vec3::Y * b, Vec3::Z * c];
        let mut m = MeshData::default();
        m.push_triangle(o, y, x, [1.0; 3]);
        m.push_triangle(o, x, z, [1.0; 3]);
        m.push_triangle(o, z, y, [1.0; 3]);
        m.push_triangle(x, y, z, [1.0; 3]);
        assert!(is_closed(&m));
        let p = mesh_mass(&m);
        let v = a * b * c / 6.0;
        assert!(close(p.volume, v));
        assert!(p.centre.abs_diff_eq(Vec3::new(a, b, c) / 4.0, 1e-6));
        let i = p.inertia;
        assert!(close(i.x_axis.x, v * 3.0 / 80.0 * (b * b + c * c)));
        assert!(close(i.y_axis.y, v * 3.0 / 80.0 * (a * a + c * c)));
        assert!(close(i.z_axis.z, v * 3.0 / 80.0 * (a * a + b * b)));
        assert!(close(i.y_axis.x, v * a * b / 80.0));
        assert!(close(i.z_axis.y, v * b * c / 80.0));
        assert!(close(i.x_axis.z, v * c * a / 80.0));
    }

    #[test]
    fn open_mesh_is_not_closed() {
        let mut m = cube_mesh(&Aabb::from_corners(Vec3::ZERO, Vec3::ONE));
        m.indices.truncate(m.indices.len() - 6);
        assert!(!is_closed(&m));
        assert!(!is_closed(&MeshData::default()));
    }
}
