//! Convex pieces: the shapes the collision code works on (thesis §4.2, DESIGN §11).
//!
//! The thesis's collision detection works on convex polyhedra: every class is approximated by
//! a union of convex pieces, and distances and times of impact are computed between pairs of
//! pieces. A piece is stored in the class's local coordinates with its full boundary
//! representation — vertices, polygon faces with outward unit normals and plane offsets, and
//! edges — so that both support-function queries (GJK) and feature-based queries can use it.

use glam::{Affine3A, Mat3, Vec3};

use crate::geom::Aabb;

/// A convex piece: its vertices (the hull's), its faces as vertex-index polygons with outward
/// unit normals, and its edges (index pairs), in the class's local coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexPiece {
    /// The hull's vertices (every one is extreme).
    pub vertices: Vec<Vec3>,
    /// The faces, each a convex polygon counter-clockwise seen from outside.
    pub faces: Vec<ConvexFace>,
    /// The edges as vertex-index pairs, the smaller index first, each once.
    pub edges: Vec<[u32; 2]>,
}

/// One face of a convex piece.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexFace {
    /// The polygon's vertex indices, counter-clockwise seen from outside.
    pub vertices: Vec<u32>,
    /// The outward unit normal.
    pub normal: Vec3,
    /// The plane offset: `normal · x = offset` on the face.
    pub offset: f32,
}

impl ConvexPiece {
    /// The vertex farthest along `direction` (the support point) and its index; the first such
    /// vertex on ties, vertex 0 for a zero direction.
    #[must_use]
    pub fn support(&self, direction: Vec3) -> (u32, Vec3) {
        let mut best = (0u32, self.vertices.first().copied().unwrap_or(Vec3::ZERO));
        let mut best_dot = f32::NEG_INFINITY;
        for (i, &v) in self.vertices.iter().enumerate() {
            let d = v.dot(direction);
            if d > best_dot {
                best_dot = d;
                best = (i as u32, v);
            }
        }
        best
    }

    /// The piece mapped by `m` (any invertible affine map: normals by its inverse transpose,
    /// offsets recomputed; a map that mirrors reverses the faces' winding so they stay
    /// counter-clockwise from outside).
    #[must_use]
    pub fn transformed(&self, m: &Affine3A) -> Self {
        let vertices: Vec<Vec3> = self
            .vertices
            .iter()
            .map(|&v| m.transform_point3(v))
            .collect();
        let linear = Mat3::from(m.matrix3);
        let normal_map = linear.inverse().transpose();
        let mirrored = linear.determinant() < 0.0;
        let faces = self
            .faces
            .iter()
            .map(|f| {
                let normal = (normal_map * f.normal).normalize_or_zero();
                let mut polygon = f.vertices.clone();
                if mirrored {
                    polygon.reverse();
                }
                let offset = polygon
                    .first()
                    .map_or(0.0, |&v| normal.dot(vertices[v as usize]));
                ConvexFace {
                    vertices: polygon,
                    normal,
                    offset,
                }
            })
            .collect();
        Self {
            vertices,
            faces,
            edges: self.edges.clone(),
        }
    }

    /// The bounding box of the vertices.
    #[must_use]
    #[inline]
    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(self.vertices.iter().copied())
    }

    /// The box as a piece: 8 vertices, 6 quadrilateral faces, 12 edges.
    #[must_use]
    pub fn from_box(aabb: &Aabb) -> Self {
        let vertices = aabb.corners().to_vec();
        // Corner k has x from bit 0, y from bit 1, z from bit 2 (as `Aabb::corners`).
        let quads: [([u32; 4], Vec3, f32); 6] = [
            ([0, 2, 3, 1], Vec3::NEG_Z, -aabb.min.z),
            ([4, 5, 7, 6], Vec3::Z, aabb.max.z),
            ([0, 1, 5, 4], Vec3::NEG_Y, -aabb.min.y),
            ([2, 6, 7, 3], Vec3::Y, aabb.max.y),
            ([0, 4, 6, 2], Vec3::NEG_X, -aabb.min.x),
            ([1, 3, 7, 5], Vec3::X, aabb.max.x),
        ];
        let faces = quads
            .iter()
            .map(|(v, normal, offset)| ConvexFace {
                vertices: v.to_vec(),
                normal: *normal,
                offset: *offset,
            })
            .collect::<Vec<_>>();
        let edges = edges_of(&faces);
        Self {
            vertices,
            faces,
            edges,
        }
    }

    /// The largest signed distance of `p` outside any face plane (≤ 0 inside).
    #[must_use]
    pub fn outside_distance(&self, p: Vec3) -> f32 {
        self.faces
            .iter()
            .map(|f| f.normal.dot(p) - f.offset)
            .fold(f32::NEG_INFINITY, f32::max)
    }
}

/// The box around `pieces` placed at `pose` (the point at the pose's origin for no piece).
#[must_use]
pub fn placed_bounds(pieces: &[ConvexPiece], pose: &Affine3A) -> Aabb {
    pieces
        .iter()
        .map(|p| p.bounds().transformed(pose))
        .reduce(|a, b| a.union(b))
        .unwrap_or_else(|| Aabb::from_corners(pose.translation.into(), pose.translation.into()))
}

/// The unique edges of a set of polygon faces, the smaller index first, sorted.
#[must_use]
pub fn edges_of(faces: &[ConvexFace]) -> Vec<[u32; 2]> {
    let mut edges: Vec<[u32; 2]> = faces
        .iter()
        .flat_map(|f| {
            let n = f.vertices.len();
            (0..n).map(move |i| {
                let (a, b) = (f.vertices[i], f.vertices[(i + 1) % n]);
                [a.min(b), a.max(b)]
            })
        })
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_piece_is_closed_and_outward() {
        let b = Aabb::from_corners(Vec3::new(-1.0, -2.0, 0.0), Vec3::new(1.0, 2.0, 3.0));
        let p = ConvexPiece::from_box(&b);
        assert_eq!((p.vertices.len(), p.faces.len(), p.edges.len()), (8, 6, 12));
        for f in &p.faces {
            let c = f
                .vertices
                .iter()
                .map(|&i| p.vertices[i as usize])
                .sum::<Vec3>()
                / 4.0;
            assert!((f.normal.dot(c) - f.offset).abs() < 1e-6);
            // Counter-clockwise from outside: the polygon's winding agrees with the normal.
            let [a, b1, c1] = [0, 1, 2].map(|k| p.vertices[f.vertices[k] as usize]);
            assert!((b1 - a).cross(c1 - a).dot(f.normal) > 0.0);
        }
        assert!(p.outside_distance(b.center()) < 0.0);
        assert_eq!(p.support(Vec3::new(1.0, 1.0, 1.0)).1, b.max);
        assert_eq!(p.bounds(), b);
    }

    #[test]
    fn a_mapped_piece_keeps_outward_normals_and_its_winding() {
        let p = ConvexPiece::from_box(&Aabb::from_corners(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0)));
        let turned = Affine3A::from_scale_rotation_translation(
            Vec3::new(2.0, 1.0, -1.0),
            glam::Quat::from_rotation_z(0.7),
            Vec3::new(4.0, -1.0, 2.0),
        );
        let q = p.transformed(&turned);
        let centre = turned.transform_point3(Vec3::new(0.5, 1.0, 1.5));
        for f in &q.faces {
            let [a, b, c] = [0, 1, 2].map(|k| q.vertices[f.vertices[k] as usize]);
            assert!((b - a).cross(c - a).dot(f.normal) > 0.0, "winding");
            assert!(f.normal.dot(centre) < f.offset, "outward");
            for &v in &f.vertices {
                assert!((f.normal.dot(q.vertices[v as usize]) - f.offset).abs() < 1e-4);
            }
        }
    }
}
