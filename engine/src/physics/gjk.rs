//! Distances between convex pieces (GJK) with warm-started closest features (thesis §4.2.2).
//!
//! The thesis keeps, in the link between two objects, the closest features of every pair of
//! their convex sub-pieces (its n×m "FPair" matrix, fig. 24) and restarts the Lin–Canny
//! feature walk from them, so that a small motion costs expected constant time. Here the
//! closest features come from GJK (Gilbert–Johnson–Keerthi) run on the Minkowski difference
//! `A − B` of two placed pieces: the final simplex of a query — at most four pairs of support
//! vertex indices, one index into each piece — is the witness of the closest features, and
//! the next query of the same pair starts from it ([`Witness`], kept per pair of pieces in a
//! [`PairCache`]). After a small motion the old simplex is re-evaluated at the new poses, and
//! usually one support query confirms it: a few iterations instead of a search from scratch.
//!
//! The numerics:
//! - Support points are found in each piece's local frame (the direction mapped by the
//!   transpose of the placement's linear part, so scaled placements work too) and placed in
//!   `f64`; the simplex arithmetic is all `f64`.
//! - The sub-algorithm that finds the point of the simplex closest to the origin and the
//!   smallest sub-simplex holding it is the signed-volumes method (Montanari, Petrinic and
//!   Barbieri 2017): barycentric coordinates from signed volumes (tetrahedron), signed areas on
//!   the best-conditioned axis projection (triangle) and a projection on the segment, falling
//!   back to the faces or edges whose opposite coordinate is not positive. A degenerate
//!   simplex (flat tetrahedron, collinear triangle, repeated point) is handled by its faces or
//!   edges.
//! - Termination: the relative progress `(|v|² − v·w) ≤ 10⁻⁶ |v|²` (the distance is then
//!   within 10⁻⁶ relative of the true one), a support point already in the simplex, no
//!   decrease of `|v|`, or [`MAX_ITERATIONS`].
//! - Overlap: the origin inside the simplex (or `|v|` below [`INTERSECTION_TOLERANCE`]) sets
//!   [`Closest::intersecting`] and a distance of 0.
//!
//! The witness features ([`Feature`]) are the distinct support indices of each side of the
//! final simplex: one vertex, two (an edge, or a diagonal across a face) or three (a face);
//! [`faces_with`] names the piece's faces around one, where contacts are looked for. The
//! separating direction [`Closest::normal`] is kept from the `f64` simplex, so it is accurate
//! even when the closest points nearly coincide.

use glam::{Affine3A, DAffine3, DMat3, DVec3, Vec3};

use super::convex::ConvexPiece;

/// The most support queries a distance query makes.
pub const MAX_ITERATIONS: u32 = 64;
/// Relative progress below which GJK stops: `|v|² − v·w ≤ REL_TOLERANCE · |v|²`.
pub const REL_TOLERANCE: f64 = 1e-6;
/// Distances below this (metres) count as contact: the pieces intersect.
pub const INTERSECTION_TOLERANCE: f64 = 1e-9;

/// A feature of a convex piece by its vertex indices: a vertex, an edge or a face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feature {
    /// One vertex.
    Vertex(u32),
    /// The segment between two vertices (an edge of the hull, or a diagonal on a face).
    Edge([u32; 2]),
    /// The triangle of three vertices, on one face of the hull.
    Face([u32; 3]),
}

/// The final simplex of a query: up to four pairs of support vertex indices (piece A, piece B).
///
/// It is what the next query of the same pair starts from (the warm start).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Witness {
    len: u8,
    a: [u32; 4],
    b: [u32; 4],
}

impl Witness {
    /// The number of simplex vertices (0 for an empty witness).
    #[must_use]
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }

    /// Whether the witness holds no simplex.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The pairs `(index in A, index in B)` of the simplex vertices.
    pub fn pairs(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (0..self.len()).map(|k| (self.a[k], self.b[k]))
    }
}

/// The result of a distance query between two placed convex pieces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closest {
    /// The distance between the pieces (0 when they intersect).
    pub distance: f32,
    /// The closest point on piece A (world coordinates).
    pub point_a: Vec3,
    /// The closest point on piece B (world coordinates).
    pub point_b: Vec3,
    /// The unit direction from A to B of the closest points (computed in `f64` from the
    /// final simplex, so it is accurate even when the points nearly coincide; zero when the
    /// pieces intersect).
    pub normal: Vec3,
    /// The feature of A that the closest point lies on.
    pub feature_a: Feature,
    /// The feature of B that the closest point lies on.
    pub feature_b: Feature,
    /// Whether the pieces touch or overlap (then the points and features are those of the
    /// final simplex and only indicative).
    pub intersecting: bool,
    /// Support queries made (each scans a piece's vertices once per side).
    pub iterations: u32,
    /// The final simplex, the warm start of the next query of this pair.
    pub witness: Witness,
}

/// The distance, closest points and witness features of pieces `a` and `b` placed by
/// `pose_a` and `pose_b`, starting from `warm` (the previous query's witness) when given.
///
/// Empty pieces behave as a single point at their origin.
#[must_use]
pub fn distance(
    a: &ConvexPiece,
    pose_a: &Affine3A,
    b: &ConvexPiece,
    pose_b: &Affine3A,
    warm: Option<&Witness>,
) -> Closest {
    let pa = Placed::new(a, pose_a);
    let pb = Placed::new(b, pose_b);
    let mut iterations = 0;
    let mut simplex = Simplex::default();
    // A witness of other pieces (an index out of range) is no warm start.
    let valid = |w: &&Witness| {
        !w.is_empty()
            && w.pairs().all(|(ia, ib)| {
                (ia as usize) < a.vertices.len().max(1) && (ib as usize) < b.vertices.len().max(1)
            })
    };
    if let Some(w) = warm.filter(valid) {
        for (ia, ib) in w.pairs() {
            simplex.push(pa.vertex(ia), pb.vertex(ib), ia, ib);
        }
    }
    if simplex.len == 0 {
        let dir = pb.centre() - pa.centre();
        let dir = if dir.length_squared() > 0.0 {
            dir
        } else {
            DVec3::X
        };
        let (ia, va) = pa.support(dir);
        let (ib, vb) = pb.support(-dir);
        iterations += 1;
        simplex.push(va, vb, ia, ib);
    }
    let mut v = simplex.reduce();
    let mut inside = simplex.len == 4;
    while !inside && v.length_squared() > INTERSECTION_TOLERANCE * INTERSECTION_TOLERANCE {
        if iterations >= MAX_ITERATIONS {
            break;
        }
        let (ia, va) = pa.support(-v);
        let (ib, vb) = pb.support(v);
        iterations += 1;
        let w = va - vb;
        let vv = v.length_squared();
        if vv - v.dot(w) <= REL_TOLERANCE * vv || simplex.contains(ia, ib) {
            break;
        }
        let before = simplex;
        simplex.push(va, vb, ia, ib);
        let next = simplex.reduce();
        if next.length_squared() >= vv {
            // No progress: rounding; the previous simplex is the answer.
            simplex = before;
            break;
        }
        v = next;
        inside = simplex.len == 4;
    }
    let intersecting = inside || v.length_squared() <= INTERSECTION_TOLERANCE.powi(2);
    simplex.result(intersecting, iterations)
}

impl Feature {
    /// The vertex indices of the feature.
    #[must_use]
    pub fn vertices(&self) -> &[u32] {
        match self {
            Self::Vertex(v) => std::slice::from_ref(v),
            Self::Edge(e) => e,
            Self::Face(f) => f,
        }
    }
}

/// The faces of `piece` holding every vertex of `feature`, in face order: a vertex's incident
/// faces, an edge's two faces (one for a diagonal across a face), a triangle's face — the
/// neighbourhood where contacts around the closest features are looked for (thesis §4.2.4).
/// Empty for a piece without faces.
pub fn faces_with<'a>(
    piece: &'a ConvexPiece,
    feature: &'a Feature,
) -> impl Iterator<Item = usize> + 'a {
    piece
        .faces
        .iter()
        .enumerate()
        .filter(|(_, f)| feature.vertices().iter().all(|v| f.vertices.contains(v)))
        .map(|(i, _)| i)
}

/// The warm-start witnesses of a linked pair of objects: one per pair of their pieces (the
/// thesis's n×m matrix of closest features).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PairCache {
    pieces_a: usize,
    pieces_b: usize,
    witnesses: Vec<Witness>,
}

impl PairCache {
    /// An empty cache for objects of `pieces_a` and `pieces_b` pieces.
    #[must_use]
    pub fn new(pieces_a: usize, pieces_b: usize) -> Self {
        Self {
            pieces_a,
            pieces_b,
            witnesses: vec![Witness::default(); pieces_a * pieces_b],
        }
    }

    /// The last witness of piece `i` of A and piece `j` of B (`None` before the first query).
    #[must_use]
    pub fn witness(&self, i: usize, j: usize) -> Option<&Witness> {
        if i >= self.pieces_a || j >= self.pieces_b {
            return None;
        }
        self.witnesses
            .get(i * self.pieces_b + j)
            .filter(|w| !w.is_empty())
    }

    /// Stores the witness of piece `i` of A and piece `j` of B (ignored out of range).
    pub fn store(&mut self, i: usize, j: usize, witness: Witness) {
        if i < self.pieces_a && j < self.pieces_b {
            self.witnesses[i * self.pieces_b + j] = witness;
        }
    }

    /// Forgets every witness (keeps the shape of the matrix).
    pub fn clear(&mut self) {
        self.witnesses.fill(Witness::default());
    }

    /// Makes the cache fit objects of `pieces_a` and `pieces_b` pieces, clearing it if it did not.
    pub fn fit(&mut self, pieces_a: usize, pieces_b: usize) {
        if (self.pieces_a, self.pieces_b) != (pieces_a, pieces_b) {
            *self = Self::new(pieces_a, pieces_b);
        }
    }
}

/// The closest pair of pieces of two objects and their distance query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectClosest {
    /// The piece of object A.
    pub piece_a: usize,
    /// The piece of object B.
    pub piece_b: usize,
    /// The distance query of that pair.
    pub closest: Closest,
    /// Support queries made over all pairs.
    pub iterations: u32,
}

/// The distance between two objects made of convex pieces (the smallest over all pairs of
/// pieces), warm-started from and updating `cache`; `None` when either has no piece.
///
/// A pair whose bounding spheres are farther apart than the best distance so far is skipped
/// (its witness stays as it was, still a fine warm start later).
#[must_use]
pub fn object_distance(
    a: &[ConvexPiece],
    pose_a: &Affine3A,
    b: &[ConvexPiece],
    pose_b: &Affine3A,
    cache: &mut PairCache,
) -> Option<ObjectClosest> {
    cache.fit(a.len(), b.len());
    let spheres_a: Vec<Sphere> = if a.len() * b.len() > 1 {
        a.iter().map(|p| Sphere::of(p, pose_a)).collect()
    } else {
        Vec::new()
    };
    let spheres_b: Vec<Sphere> = if a.len() * b.len() > 1 {
        b.iter().map(|p| Sphere::of(p, pose_b)).collect()
    } else {
        Vec::new()
    };
    let mut best: Option<ObjectClosest> = None;
    let mut iterations = 0;
    for (i, pa) in a.iter().enumerate() {
        for (j, pb) in b.iter().enumerate() {
            if let (Some(best), Some(sa), Some(sb)) = (&best, spheres_a.get(i), spheres_b.get(j)) {
                if sa.gap(sb) >= best.closest.distance {
                    continue;
                }
            }
            let c = distance(pa, pose_a, pb, pose_b, cache.witness(i, j));
            iterations += c.iterations;
            cache.store(i, j, c.witness);
            if best.is_none_or(|b| c.distance < b.closest.distance) {
                best = Some(ObjectClosest {
                    piece_a: i,
                    piece_b: j,
                    closest: c,
                    iterations: 0,
                });
            }
        }
    }
    best.map(|b| ObjectClosest { iterations, ..b })
}

/// A bounding sphere in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sphere {
    /// The centre.
    pub centre: Vec3,
    /// The radius.
    pub radius: f32,
}

impl Sphere {
    /// The sphere around the placed piece's bounding box (centre of the box, half its diagonal
    /// scaled by the placement's largest axis scale).
    pub(crate) fn of(piece: &ConvexPiece, pose: &Affine3A) -> Self {
        let bounds = piece.bounds();
        if bounds.is_empty() {
            return Self {
                centre: pose.translation.into(),
                radius: 0.0,
            };
        }
        let m = pose.matrix3;
        let scale = m
            .x_axis
            .length()
            .max(m.y_axis.length())
            .max(m.z_axis.length());
        Self {
            centre: pose.transform_point3(bounds.center()),
            radius: 0.5 * (bounds.max - bounds.min).length() * scale,
        }
    }

    /// The gap between the two spheres (negative when they overlap).
    pub(crate) fn gap(&self, other: &Self) -> f32 {
        self.centre.distance(other.centre) - self.radius - other.radius
    }
}

// ----- placed pieces -------------------------------------------------------------------------

/// A piece under a placement: support queries in world coordinates, in `f64`.
struct Placed<'a> {
    piece: &'a ConvexPiece,
    pose: DAffine3,
    /// The transpose of the placement's linear part (maps world directions to local ones).
    to_local: DMat3,
}

impl<'a> Placed<'a> {
    fn new(piece: &'a ConvexPiece, pose: &Affine3A) -> Self {
        let pose = pose.as_daffine3();
        Self {
            piece,
            to_local: pose.matrix3.transpose(),
            pose,
        }
    }

    /// The support vertex's index and world position along the world `direction`.
    fn support(&self, direction: DVec3) -> (u32, DVec3) {
        let (i, v) = self.piece.support((self.to_local * direction).as_vec3());
        (i, self.pose.transform_point3(v.as_dvec3()))
    }

    /// Vertex `i` in world coordinates (the origin for an index out of range).
    fn vertex(&self, i: u32) -> DVec3 {
        let v = self
            .piece
            .vertices
            .get(i as usize)
            .copied()
            .unwrap_or(Vec3::ZERO);
        self.pose.transform_point3(v.as_dvec3())
    }

    /// A point inside: the world centre of the piece's bounds.
    fn centre(&self) -> DVec3 {
        let b = self.piece.bounds();
        let c = if b.is_empty() { Vec3::ZERO } else { b.center() };
        self.pose.transform_point3(c.as_dvec3())
    }
}

// ----- the simplex and the signed-volumes sub-algorithm --------------------------------------

/// A GJK simplex on the Minkowski difference: up to four points `w = a − b` with the support
/// points and indices that made them, and the barycentric coordinates of the closest point.
#[derive(Clone, Copy, Debug, Default)]
struct Simplex {
    len: usize,
    w: [DVec3; 4],
    a: [DVec3; 4],
    b: [DVec3; 4],
    ia: [u32; 4],
    ib: [u32; 4],
    lambda: [f64; 4],
}

impl Simplex {
    fn push(&mut self, a: DVec3, b: DVec3, ia: u32, ib: u32) {
        if self.len == 4 {
            return;
        }
        let k = self.len;
        self.w[k] = a - b;
        self.a[k] = a;
        self.b[k] = b;
        self.ia[k] = ia;
        self.ib[k] = ib;
        self.lambda[k] = 0.0;
        self.len += 1;
    }

    fn contains(&self, ia: u32, ib: u32) -> bool {
        (0..self.len).any(|k| self.ia[k] == ia && self.ib[k] == ib)
    }

    /// Finds the point of the simplex closest to the origin, reduces the simplex to the
    /// vertices with positive barycentric coordinates and returns the point.
    fn reduce(&mut self) -> DVec3 {
        let sub = match self.len {
            0 => return DVec3::ZERO,
            1 => Sub::new(&[0], &[1.0]),
            2 => s1d(&self.w, [0, 1]),
            3 => s2d(&self.w, [0, 1, 2]),
            _ => s3d(&self.w),
        };
        let old = *self;
        self.len = sub.len;
        for (slot, (&k, &l)) in sub.keep().iter().zip(sub.lambda()).enumerate() {
            self.w[slot] = old.w[k];
            self.a[slot] = old.a[k];
            self.b[slot] = old.b[k];
            self.ia[slot] = old.ia[k];
            self.ib[slot] = old.ib[k];
            self.lambda[slot] = l;
        }
        (0..self.len).map(|k| self.w[k] * self.lambda[k]).sum()
    }

    fn result(&self, intersecting: bool, iterations: u32) -> Closest {
        let n = self.len.max(1);
        let point_a: DVec3 = (0..self.len).map(|k| self.a[k] * self.lambda[k]).sum();
        let point_b: DVec3 = (0..self.len).map(|k| self.b[k] * self.lambda[k]).sum();
        let mut witness = Witness::default();
        for k in 0..self.len {
            witness.a[k] = self.ia[k];
            witness.b[k] = self.ib[k];
        }
        witness.len = self.len as u8;
        let v = point_a - point_b;
        let normal = if intersecting || v.length_squared() == 0.0 {
            Vec3::ZERO
        } else {
            (-v / v.length()).as_vec3()
        };
        Closest {
            normal,
            distance: if intersecting {
                0.0
            } else {
                point_a.distance(point_b) as f32
            },
            point_a: point_a.as_vec3(),
            point_b: point_b.as_vec3(),
            feature_a: feature(&self.ia[..n.min(self.len)]),
            feature_b: feature(&self.ib[..n.min(self.len)]),
            intersecting,
            iterations,
            witness,
        }
    }
}

/// The feature spanned by the distinct indices (the first three of them, sorted).
fn feature(indices: &[u32]) -> Feature {
    let mut distinct = [0u32; 4];
    let mut n = 0;
    for &i in indices {
        if !distinct[..n].contains(&i) {
            distinct[n] = i;
            n += 1;
        }
    }
    distinct[..n].sort_unstable();
    match distinct[..n] {
        [] => Feature::Vertex(0),
        [v] => Feature::Vertex(v),
        [a, b] => Feature::Edge([a, b]),
        [a, b, c, ..] => Feature::Face([a, b, c]),
    }
}

/// A sub-simplex: the kept vertex indices and their barycentric coordinates.
#[derive(Clone, Copy, Debug)]
struct Sub {
    len: usize,
    keep: [usize; 4],
    lambda: [f64; 4],
}

impl Sub {
    fn new(keep: &[usize], lambda: &[f64]) -> Self {
        let mut s = Self {
            len: keep.len(),
            keep: [0; 4],
            lambda: [0.0; 4],
        };
        s.keep[..keep.len()].copy_from_slice(keep);
        s.lambda[..keep.len()].copy_from_slice(lambda);
        s
    }

    fn keep(&self) -> &[usize] {
        &self.keep[..self.len]
    }

    fn lambda(&self) -> &[f64] {
        &self.lambda[..self.len]
    }
}

/// Whether `a` and `b` have the same strict sign.
fn same_sign(a: f64, b: f64) -> bool {
    (a > 0.0 && b > 0.0) || (a < 0.0 && b < 0.0)
}

/// Closest point of segment `w[i0] w[i1]` to the origin: kept indices and their coordinates.
fn s1d(w: &[DVec3; 4], [i0, i1]: [usize; 2]) -> Sub {
    let (p, q) = (w[i0], w[i1]);
    let t = q - p;
    let tt = t.length_squared();
    if tt <= f64::EPSILON * p.length_squared().max(q.length_squared()) || tt == 0.0 {
        return if p.length_squared() <= q.length_squared() {
            Sub::new(&[i0], &[1.0])
        } else {
            Sub::new(&[i1], &[1.0])
        };
    }
    let u = -p.dot(t) / tt;
    if u <= 0.0 {
        Sub::new(&[i0], &[1.0])
    } else if u >= 1.0 {
        Sub::new(&[i1], &[1.0])
    } else {
        Sub::new(&[i0, i1], &[1.0 - u, u])
    }
}

/// The squared distance to the origin of the point of `w` given by `keep` and `lambda`.
fn dist2(w: &[DVec3; 4], keep: &[usize], lambda: &[f64]) -> f64 {
    keep.iter()
        .zip(lambda)
        .map(|(&k, &l)| w[k] * l)
        .sum::<DVec3>()
        .length_squared()
}

/// The best of several candidate sub-simplices (smallest distance to the origin).
fn best_of(w: &[DVec3; 4], candidates: impl Iterator<Item = Sub>) -> Sub {
    let mut best: Option<(f64, Sub)> = None;
    for c in candidates {
        let d = dist2(w, c.keep(), c.lambda());
        if best.as_ref().is_none_or(|(bd, _)| d < *bd) {
            best = Some((d, c));
        }
    }
    best.map_or(Sub::new(&[0], &[1.0]), |(_, c)| c)
}

/// Closest point of triangle `w[i0] w[i1] w[i2]` to the origin (signed areas on the axis
/// projection where the triangle is largest).
fn s2d(w: &[DVec3; 4], idx: [usize; 3]) -> Sub {
    let [s0, s1, s2] = idx.map(|i| w[i]);
    let n = (s1 - s0).cross(s2 - s0);
    let nn = n.length_squared();
    let scale = (s1 - s0).length_squared() * (s2 - s0).length_squared();
    if nn <= 1e-24 * scale || nn == 0.0 {
        return best_of(
            w,
            (0..3).map(|j| s1d(w, [idx[(j + 1) % 3], idx[(j + 2) % 3]])),
        );
    }
    // The origin projected on the triangle's plane.
    let p = n * (s0.dot(n) / nn);
    // Drop the axis along which the normal is largest.
    let k = if n.x.abs() >= n.y.abs() && n.x.abs() >= n.z.abs() {
        0
    } else if n.y.abs() >= n.z.abs() {
        1
    } else {
        2
    };
    let (x, y) = ((k + 1) % 3, (k + 2) % 3);
    let area = |a: DVec3, b: DVec3, c: DVec3| {
        (b[x] - a[x]) * (c[y] - a[y]) - (b[y] - a[y]) * (c[x] - a[x])
    };
    let mu = area(s0, s1, s2);
    let c = [area(p, s1, s2), area(s0, p, s2), area(s0, s1, p)];
    if c.iter().all(|&cj| same_sign(cj, mu)) {
        return Sub::new(&idx, &[c[0] / mu, c[1] / mu, c[2] / mu]);
    }
    // The origin projects outside across the edges opposite non-positive coordinates.
    best_of(
        w,
        (0..3)
            .filter(|&j| !same_sign(c[j], mu))
            .map(|j| s1d(w, [idx[(j + 1) % 3], idx[(j + 2) % 3]])),
    )
}

/// Closest point of the tetrahedron `w[0..4]` to the origin (signed volumes).
fn s3d(w: &[DVec3; 4]) -> Sub {
    let vol = |a: DVec3, b: DVec3, c: DVec3, d: DVec3| (b - a).dot((c - a).cross(d - a));
    let [s0, s1, s2, s3] = *w;
    let total = vol(s0, s1, s2, s3);
    let scale = (s1 - s0).length() * (s2 - s0).length() * (s3 - s0).length();
    let faces = |j: usize| -> [usize; 3] {
        match j {
            0 => [1, 2, 3],
            1 => [0, 2, 3],
            2 => [0, 1, 3],
            _ => [0, 1, 2],
        }
    };
    if total.abs() <= 1e-12 * scale || total == 0.0 {
        return best_of(w, (0..4).map(|j| s2d(w, faces(j))));
    }
    let o = DVec3::ZERO;
    let c = [
        vol(o, s1, s2, s3),
        vol(s0, o, s2, s3),
        vol(s0, s1, o, s3),
        vol(s0, s1, s2, o),
    ];
    if c.iter().all(|&cj| same_sign(cj, total)) {
        return Sub::new(
            &[0, 1, 2, 3],
            &[c[0] / total, c[1] / total, c[2] / total, c[3] / total],
        );
    }
    best_of(
        w,
        (0..4)
            .filter(|&j| !same_sign(c[j], total))
            .map(|j| s2d(w, faces(j))),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Aabb;

    fn unit_box() -> ConvexPiece {
        ConvexPiece::from_box(&Aabb::from_corners(Vec3::splat(-0.5), Vec3::splat(0.5)))
    }

    fn w(points: &[DVec3]) -> [DVec3; 4] {
        let mut out = [DVec3::ZERO; 4];
        out[..points.len()].copy_from_slice(points);
        out
    }

    #[test]
    fn segment_keeps_the_interior_or_the_nearer_end() {
        let pts = w(&[DVec3::new(-1.0, 1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)]);
        let sub = s1d(&pts, [0, 1]);
        assert_eq!(sub.keep(), &[0, 1]);
        assert!((sub.lambda()[0] - 0.5).abs() < 1e-12);
        let pts = w(&[DVec3::new(1.0, 1.0, 0.0), DVec3::new(2.0, 1.0, 0.0)]);
        assert_eq!(s1d(&pts, [0, 1]).keep(), &[0]);
    }

    #[test]
    fn triangle_interior_edge_and_degenerate() {
        let pts = w(&[
            DVec3::new(-1.0, -1.0, 1.0),
            DVec3::new(1.0, -1.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
        ]);
        let sub = s2d(&pts, [0, 1, 2]);
        assert_eq!(sub.len, 3);
        assert!((dist2(&pts, sub.keep(), sub.lambda()) - 1.0).abs() < 1e-12);
        // The origin beyond edge 0–1: the closest point is on it.
        let pts = w(&[
            DVec3::new(-1.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 3.0, 0.0),
        ]);
        let sub = s2d(&pts, [0, 1, 2]);
        assert_eq!(sub.keep(), &[0, 1]);
        assert!((dist2(&pts, sub.keep(), sub.lambda()) - 1.0).abs() < 1e-12);
        // Collinear: handled by its edges.
        let pts = w(&[
            DVec3::new(-1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
        ]);
        let sub = s2d(&pts, [0, 1, 2]);
        assert!((dist2(&pts, sub.keep(), sub.lambda()) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn tetrahedron_inside_and_outside() {
        let pts = w(&[
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(-1.0, -1.0, 1.0),
            DVec3::new(-1.0, 1.0, -1.0),
            DVec3::new(1.0, -1.0, -1.0),
        ]);
        let sub = s3d(&pts);
        assert_eq!(sub.len, 4);
        assert!((sub.lambda().iter().sum::<f64>() - 1.0).abs() < 1e-12);
        let shifted = pts.map(|p| p + DVec3::new(0.0, 0.0, 3.0));
        let sub = s3d(&shifted);
        assert!(sub.len < 4);
        // The lowest points are vertices 2 and 3, an edge at z = 2.
        assert!((dist2(&shifted, sub.keep(), sub.lambda()) - 4.0).abs() < 1e-9);
    }

    #[test]
    fn boxes_face_to_face_and_overlapping() {
        let b = unit_box();
        let far = Affine3A::from_translation(Vec3::new(1.75, 0.2, 0.1));
        let c = distance(&b, &Affine3A::IDENTITY, &b, &far, None);
        assert!(!c.intersecting);
        assert!((c.distance - 0.75).abs() < 1e-6, "{c:?}");
        assert!((c.point_a.x - 0.5).abs() < 1e-6 && (c.point_b.x - 1.25).abs() < 1e-6);
        let near = Affine3A::from_translation(Vec3::new(0.9, 0.2, 0.1));
        let c = distance(&b, &Affine3A::IDENTITY, &b, &near, None);
        assert!(c.intersecting && c.distance == 0.0, "{c:?}");
    }

    #[test]
    fn warm_start_repeats_in_one_iteration() {
        let b = unit_box();
        let rot = Affine3A::from_rotation_translation(
            glam::Quat::from_euler(glam::EulerRot::XYZ, 0.3, 0.5, 0.7),
            Vec3::new(0.4, 1.9, 0.3),
        );
        let cold = distance(&b, &Affine3A::IDENTITY, &b, &rot, None);
        let warm = distance(&b, &Affine3A::IDENTITY, &b, &rot, Some(&cold.witness));
        assert!(warm.iterations <= 1, "{warm:?}");
        assert!((warm.distance - cold.distance).abs() < 1e-6);
    }

    #[test]
    fn features_name_their_faces() {
        let b = unit_box();
        // Vertex 7 (+½, +½, +½) lies on the +x, +y and +z faces.
        let corner: Vec<usize> = faces_with(&b, &Feature::Vertex(7)).collect();
        assert_eq!(corner.len(), 3);
        assert!(corner
            .iter()
            .all(|&f| b.faces[f].normal.dot(Vec3::ONE) > 0.0));
        // The edge 6–7 (y = z = +½) between the +y and +z faces; the diagonal 4–7 on +z only.
        assert_eq!(faces_with(&b, &Feature::Edge([6, 7])).count(), 2);
        let diagonal: Vec<usize> = faces_with(&b, &Feature::Edge([4, 7])).collect();
        assert_eq!(diagonal.len(), 1);
        assert_eq!(b.faces[diagonal[0]].normal, Vec3::Z);
        assert_eq!(faces_with(&b, &Feature::Face([4, 5, 7])).count(), 1);
    }

    #[test]
    fn bad_input_does_not_panic() {
        let b = unit_box();
        let empty = ConvexPiece {
            vertices: Vec::new(),
            faces: Vec::new(),
            edges: Vec::new(),
        };
        let far = Affine3A::from_translation(Vec3::new(3.0, 0.0, 0.0));
        let c = distance(&empty, &Affine3A::IDENTITY, &b, &far, None);
        assert!((c.distance - 2.5).abs() < 1e-6, "{c:?}");
        let nan = Affine3A::from_translation(Vec3::NAN);
        let c = distance(&b, &nan, &b, &far, None);
        assert!(c.iterations <= MAX_ITERATIONS);
        // A witness of another, larger piece is ignored rather than trusted.
        let stale = Witness {
            len: 1,
            a: [100, 0, 0, 0],
            b: [0; 4],
        };
        let c = distance(&b, &Affine3A::IDENTITY, &b, &far, Some(&stale));
        assert!((c.distance - 2.0).abs() < 1e-6, "{c:?}");
    }

    #[test]
    fn pair_cache_fits_and_stores() {
        let mut cache = PairCache::new(2, 3);
        assert!(cache.witness(1, 2).is_none());
        let b = unit_box();
        let pieces = vec![b.clone(), b.clone()];
        let far = Affine3A::from_translation(Vec3::new(3.0, 0.0, 0.0));
        let c = object_distance(&pieces, &Affine3A::IDENTITY, &[b], &far, &mut cache).unwrap();
        assert!((c.closest.distance - 2.0).abs() < 1e-6);
        assert!(cache.witness(0, 0).is_some());
        assert!(cache.witness(0, 2).is_none());
    }
}
