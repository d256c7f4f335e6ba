//! The physical data of one class — its polyobject: convex pieces and mass properties
//! (thesis §4.2, "one polyobject structure per WK object class containing all physical data").
//!
//! How the pieces are made depends on how the class is given:
//!
//! - a `box` primitive is its box, exactly; other primitives (`cylinder`, `wedge`) are convex
//!   and are one piece, the hull of their vertices;
//! - a mesh is split into its parts — the connected components of its triangles once
//!   coincident vertices are welded, which for an OBJ are its objects and groups as modelled
//!   (the OBJ loader merges them into one mesh) — each part one piece if there are at most
//!   [`MAX_PIECES`] of them, else the whole mesh one piece; then the approximate convex
//!   decomposition ([`super::decompose`]) splits pieces while the hull excess is too large.
//!
//! A part that is not closed (a cup's open shell, a lamp shade, a picture's canvas) does not
//! bound a solid; it is replaced by its convex hull — the union-of-hulls approximation — or,
//! if flat, by its bounding box thickened to [`MIN_THICKNESS`]. Mass properties then come
//! from the closed parts and these stand-ins together ([`super::mass`]). A mesh with an open
//! part is reported ([`Fallback::Open`]) so that a modeller's OBJ file can be warned about; a
//! mesh of one open part is, when its hull is its box, exactly its bounding box. A mesh
//! whose every part is flat falls back to its (thickened) bounding box.

use std::collections::BTreeMap;

use glam::Vec3;

use super::convex::ConvexPiece;
use super::decompose::{decompose, hull_of, Triangle};
use super::mass::{
    box_mass, is_closed, mesh_mass, piece_mass, triangles_closed, triangles_mass, MassProperties,
};
use crate::geom::Aabb;
use crate::mesh::MeshData;

/// The thinnest a fallback box may be on any axis, in metres.
pub const MIN_THICKNESS: f32 = 0.01;

/// How a class is given, which decides how its pieces are built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A `box` primitive: one box piece.
    Box,
    /// A convex primitive (`cylinder`, `wedge`): one hull piece.
    Convex,
    /// A mesh: its parts, decomposed.
    Mesh,
}

/// The physical data of a class, in its local coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct PolyObject {
    /// The convex pieces whose union approximates the class (at least one).
    pub pieces: Vec<ConvexPiece>,
    /// Volume, centre of mass and inertia tensor at density 1.
    pub mass: MassProperties,
    /// The hull excess of the pieces (0 for a convex class; see [`super::decompose`]).
    pub excess: f32,
}

/// Why a class's physical data is approximate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Fallback {
    /// Some part of the mesh is not closed; its convex hull stands in for it.
    #[error("the mesh is not closed (its open parts are taken as their convex hulls)")]
    Open,
    /// The mesh is flat: it is taken as its bounding box.
    #[error("the mesh is flat; its physical shape is its bounding box")]
    Flat,
    /// The mesh encloses no positive volume (inside-out winding): taken as its bounding box.
    #[error("the mesh encloses no positive volume (inside-out?); its physical shape is its bounding box")]
    Inverted,
}

impl PolyObject {
    /// The box as the physical data (thickened to [`MIN_THICKNESS`] where flatter).
    #[must_use]
    pub fn from_box(bounds: &Aabb) -> Self {
        let b = thickened(bounds);
        Self {
            pieces: vec![ConvexPiece::from_box(&b)],
            mass: box_mass(&b),
            excess: 0.0,
        }
    }

    /// The bounds of the pieces.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.pieces
            .iter()
            .fold(Aabb::EMPTY, |b, p| b.union(p.bounds()))
    }

    /// The largest distance of `p` outside the union of the pieces (≤ 0 inside).
    #[must_use]
    pub fn outside_distance(&self, p: Vec3) -> f32 {
        self.pieces
            .iter()
            .map(|c| c.outside_distance(p))
            .fold(f32::INFINITY, f32::min)
    }
}

fn thickened(b: &Aabb) -> Aabb {
    if b.is_empty() {
        return Aabb::from_corners(Vec3::ZERO, Vec3::splat(MIN_THICKNESS));
    }
    let c = b.center();
    let half = (b.size().max(Vec3::splat(MIN_THICKNESS))) * 0.5;
    Aabb::from_corners(c - half, c + half)
}

/// The class's polyobject, and why it is approximate where it is (for a warning).
#[must_use]
pub fn build(mesh: &MeshData, shape: Shape) -> (PolyObject, Option<Fallback>) {
    let bounds = mesh.bounds();
    let fallback = |why| (PolyObject::from_box(&bounds), Some(why));
    match shape {
        Shape::Box => (PolyObject::from_box(&bounds), None),
        Shape::Convex => {
            let Ok(piece) = hull_of(&triangles(mesh)) else {
                return fallback(Fallback::Flat);
            };
            let mass = if is_closed(mesh) {
                mesh_mass(mesh)
            } else {
                piece_mass(&piece)
            };
            if !mass.is_valid() {
                return fallback(Fallback::Inverted);
            }
            let object = PolyObject {
                pieces: vec![piece],
                mass,
                excess: 0.0,
            };
            (object, None)
        }
        Shape::Mesh => {
            let mut open = false;
            let mut flat = 0usize;
            let parts = components(mesh);
            let count = parts.len();
            let solids: Vec<Vec<Triangle>> = parts
                .into_iter()
                .map(|part| {
                    if triangles_closed(&part) && triangles_mass(&part).volume > 0.0 {
                        return part;
                    }
                    open = true;
                    match hull_of(&part) {
                        Ok(h) => hull_triangles(&h),
                        Err(_) => {
                            flat += 1;
                            let b = thickened(&Aabb::from_points(part.iter().flatten().copied()));
                            hull_triangles(&ConvexPiece::from_box(&b))
                        }
                    }
                })
                .collect();
            if count == 0 || flat == count {
                return fallback(Fallback::Flat);
            }
            let all: Vec<Triangle> = solids.iter().flatten().copied().collect();
            let mass = triangles_mass(&all);
            if !mass.is_valid() {
                return fallback(Fallback::Inverted);
            }
            match decompose(solids, mass.volume) {
                Ok(d) => (
                    PolyObject {
                        pieces: d.pieces,
                        mass,
                        excess: d.excess,
                    },
                    open.then_some(Fallback::Open),
                ),
                Err(_) => fallback(Fallback::Flat),
            }
        }
    }
}

/// A convex piece's faces as triangles (fans), outward-wound.
fn hull_triangles(piece: &ConvexPiece) -> Vec<Triangle> {
    let mut out = Vec::new();
    for f in &piece.faces {
        let v = |k: usize| piece.vertices[f.vertices[k] as usize];
        for k in 1..f.vertices.len().saturating_sub(1) {
            out.push([v(0), v(k), v(k + 1)]);
        }
    }
    out
}

fn triangles(mesh: &MeshData) -> Vec<Triangle> {
    (0..mesh.triangle_count())
        .map(|i| mesh.triangle(i))
        .collect()
}

/// The mesh's triangles grouped by connected component (vertices welded by position), in
/// order of each component's first triangle.
#[must_use]
pub fn components(mesh: &MeshData) -> Vec<Vec<Triangle>> {
    let mut weld: BTreeMap<[u32; 3], usize> = BTreeMap::new();
    let ids: Vec<usize> = mesh
        .positions
        .iter()
        .map(|p| {
            let n = weld.len();
            *weld
                .entry(p.to_array().map(|c| (c + 0.0).to_bits()))
                .or_insert(n)
        })
        .collect();
    let mut parent: Vec<usize> = (0..weld.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for t in mesh.indices.chunks_exact(3) {
        let a = root(&mut parent, ids[t[0] as usize]);
        for &k in &t[1..] {
            let b = root(&mut parent, ids[k as usize]);
            let a = root(&mut parent, a);
            if a != b {
                parent[b.max(a)] = b.min(a);
            }
        }
    }
    let mut slot: BTreeMap<usize, usize> = BTreeMap::new();
    let mut parts: Vec<Vec<Triangle>> = Vec::new();
    for (i, t) in mesh.indices.chunks_exact(3).enumerate() {
        let r = root(&mut parent, ids[t[0] as usize]);
        let n = parts.len();
        let s = *slot.entry(r).or_insert(n);
        if s == n {
            parts.push(Vec::new());
        }
        parts[s].push(mesh.triangle(i));
    }
    parts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_boxes_are_two_pieces_and_an_open_mesh_a_box() {
        let mut m = MeshData::default();
        m.push_box(&Aabb::from_corners(Vec3::ZERO, Vec3::ONE), [1.0; 3]);
        m.push_box(
            &Aabb::from_corners(Vec3::new(3.0, 0.0, 0.0), Vec3::new(4.0, 1.0, 2.0)),
            [1.0; 3],
        );
        assert_eq!(components(&m).len(), 2);
        let (o, why) = build(&m, Shape::Mesh);
        assert_eq!((o.pieces.len(), why), (2, None));
        assert!((o.mass.volume - 3.0).abs() < 1e-5);
        m.indices.truncate(m.indices.len() - 3);
        let (o, why) = build(&m, Shape::Mesh);
        assert_eq!((o.pieces.len(), why), (2, Some(Fallback::Open)));
        // The open box is taken as its hull: the box, volume 2.
        assert!((o.mass.volume - 3.0).abs() < 1e-5, "{}", o.mass.volume);
        assert_eq!(
            o.pieces[1].bounds(),
            Aabb::from_corners(Vec3::new(3.0, 0.0, 0.0), Vec3::new(4.0, 1.0, 2.0))
        );
    }

    #[test]
    fn a_flat_box_is_thickened() {
        let o = PolyObject::from_box(&Aabb::from_corners(Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0)));
        assert!(o.mass.is_valid());
        assert!((o.bounds().size().z - MIN_THICKNESS).abs() < 1e-6);
    }
}
