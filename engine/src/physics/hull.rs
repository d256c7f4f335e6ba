//! The convex hull of a point set (3D quickhull), as a [`ConvexPiece`] (thesis §4.2).
//!
//! The physical database stores every class as convex pieces; each piece is the hull of part
//! of the class's mesh. The hull is built incrementally in the quickhull manner: an initial
//! tetrahedron from extreme points, then, farthest point first, every point that lies more
//! than a tolerance outside the current hull is added — the faces it sees (found by walking
//! from the face it is farthest from, so the visible region stays connected) are removed and
//! the horizon is coned to the new point. Arithmetic is in `f64`; the tolerance is
//! [`TOLERANCE`] times the point set's extent, so duplicates and points on or within that
//! distance of the hull are dropped. Finally coplanar triangles (normals within
//! [`COPLANAR_COS`], vertices within the tolerance of the plane) are merged into convex
//! polygon faces, and only the vertices the faces use are kept.

use std::collections::{BTreeMap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};

use glam::{DVec3, Vec3};
use thiserror::Error;

use super::convex::{edges_of, ConvexFace, ConvexPiece};

/// The hull's distance tolerance, relative to the largest extent of the points.
pub const TOLERANCE: f64 = 1e-6;
/// Adjacent hull triangles whose normals' cosine exceeds this are merged into one face.
pub const COPLANAR_COS: f64 = 1.0 - 1e-6;

/// Why a point set has no solid hull.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum HullError {
    /// A coordinate is NaN or infinite.
    #[error("a point is not finite")]
    NonFinite,
    /// All points lie on one plane (or line, or point), within the tolerance.
    #[error("fewer than 4 non-coplanar points")]
    Degenerate,
}

#[derive(Clone, Copy)]
struct Tri {
    v: [u32; 3],
    n: DVec3,
    d: f64,
    alive: bool,
}

impl Tri {
    fn new(p: &[DVec3], v: [u32; 3]) -> Self {
        let [a, b, c] = v.map(|i| p[i as usize]);
        let n = (b - a).cross(c - a).normalize_or_zero();
        Self {
            v,
            n,
            d: n.dot(a),
            alive: true,
        }
    }

    fn dist(&self, x: DVec3) -> f64 {
        self.n.dot(x) - self.d
    }
}

/// The convex hull of `points`, with coplanar triangles merged into polygon faces.
pub fn convex_hull(points: &[Vec3]) -> Result<ConvexPiece, HullError> {
    if points.iter().any(|p| !p.is_finite()) {
        return Err(HullError::NonFinite);
    }
    let p: Vec<DVec3> = points.iter().map(|v| v.as_dvec3()).collect();
    if p.len() < 4 {
        return Err(HullError::Degenerate);
    }
    let (lo, hi) = p
        .iter()
        .fold((p[0], p[0]), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    let extent = (hi - lo)
        .max_element()
        .max(hi.abs().max(lo.abs()).max_element() * 1e-3);
    let eps = TOLERANCE * extent.max(f64::MIN_POSITIVE);
    if p.len() > PREFILTER_ABOVE {
        // Points well inside the hull of the extreme points in a few directions are inside
        // the hull: drop them before the main pass (which is linear in the hull's faces per
        // point).
        let mut extreme: Vec<usize> = DIRECTIONS
            .iter()
            .map(|d| farthest(&p, |x| x.dot(DVec3::from_array(*d))).0)
            .collect();
        extreme.sort_unstable();
        extreme.dedup();
        let inner: Vec<DVec3> = extreme.iter().map(|&i| p[i]).collect();
        if let Ok(core) = hull_core(&inner, eps) {
            let planes: Vec<(DVec3, f64)> = core
                .faces
                .iter()
                .map(|f| (f.normal.as_dvec3(), f64::from(f.offset)))
                .collect();
            let kept: Vec<DVec3> = p
                .iter()
                .copied()
                .filter(|x| planes.iter().any(|(n, d)| n.dot(*x) - d > -4.0 * eps))
                .chain(inner)
                .collect();
            return hull_core(&kept, eps);
        }
    }
    hull_core(&p, eps)
}

/// Directed edges to their triangles; a multiplicative hash (the map is never iterated, so
/// its order is not observable).
type EdgeMap = HashMap<(u32, u32), usize, BuildHasherDefault<EdgeHasher>>;

/// A Fibonacci-multiplicative hasher for small integer keys.
#[derive(Default)]
struct EdgeHasher(u64);

impl Hasher for EdgeHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u32(&mut self, n: u32) {
        self.write_u64(u64::from(n));
    }

    fn write_u64(&mut self, n: u64) {
        self.0 = (self.0.rotate_left(5) ^ n).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

/// Point sets larger than this are first filtered by an inner polytope.
const PREFILTER_ABOVE: usize = 64;

/// The directions whose extreme points span the inner polytope: the 26 of a 3 × 3 × 3 grid.
const DIRECTIONS: [[f64; 3]; 26] = {
    let mut out = [[0.0; 3]; 26];
    let mut n = 0;
    let mut i = 0;
    while i < 27 {
        if i != 13 {
            out[n] = [
                (i % 3) as f64 - 1.0,
                ((i / 3) % 3) as f64 - 1.0,
                (i / 9) as f64 - 1.0,
            ];
            n += 1;
        }
        i += 1;
    }
    out
};

/// The hull proper of `p` at tolerance `eps`.
fn hull_core(p: &[DVec3], eps: f64) -> Result<ConvexPiece, HullError> {
    if p.len() < 4 {
        return Err(HullError::Degenerate);
    }
    let simplex = initial_simplex(p, eps).ok_or(HullError::Degenerate)?;
    let mut tris: Vec<Tri> = Vec::new();
    let centre = simplex.iter().map(|&i| p[i as usize]).sum::<DVec3>() / 4.0;
    for f in [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]] {
        let mut v = f.map(|k| simplex[k]);
        let mut t = Tri::new(p, v);
        if t.dist(centre) > 0.0 {
            v.swap(1, 2);
            t = Tri::new(p, v);
        }
        tris.push(t);
    }
    // Directed edge (a, b) → the triangle that has it (looked up only, never iterated).
    let mut edge_owner = EdgeMap::default();
    for (i, t) in tris.iter().enumerate() {
        for k in 0..3 {
            edge_owner.insert((t.v[k], t.v[(k + 1) % 3]), i);
        }
    }
    // Conflict lists: every point outside the hull waits on one face it is outside of.
    let mut outside: Vec<Vec<u32>> = vec![Vec::new(); tris.len()];
    for pi in 0..p.len() as u32 {
        if simplex.contains(&pi) {
            continue;
        }
        if let Some(f) = (0..tris.len()).find(|&f| tris[f].dist(p[pi as usize]) > eps) {
            outside[f].push(pi);
        }
    }
    // `seen[i] == stamp`: triangle i is visible from the current apex.
    let mut seen: Vec<u32> = vec![0; tris.len()];
    let mut stamp = 0u32;
    let mut cursor = 0;
    while cursor < tris.len() {
        if !tris[cursor].alive || outside[cursor].is_empty() {
            cursor += 1;
            continue;
        }
        let start = cursor;
        // The apex: the farthest of the face's outside points.
        let pi = *outside[start]
            .iter()
            .max_by(|&&a, &&b| {
                let (da, db) = (
                    tris[start].dist(p[a as usize]),
                    tris[start].dist(p[b as usize]),
                );
                da.total_cmp(&db).then(b.cmp(&a))
            })
            .unwrap_or(&outside[start][0]);
        let x = p[pi as usize];
        // The visible region: connected triangles that `x` is above.
        stamp += 1;
        seen.resize(tris.len(), 0);
        seen[start] = stamp;
        let mut stack = vec![start];
        let mut region = Vec::new();
        while let Some(i) = stack.pop() {
            region.push(i);
            let v = tris[i].v;
            for k in 0..3 {
                if let Some(&j) = edge_owner.get(&(v[(k + 1) % 3], v[k])) {
                    if seen[j] != stamp && tris[j].alive && tris[j].dist(x) > eps * 0.5 {
                        seen[j] = stamp;
                        stack.push(j);
                    }
                }
            }
        }
        region.sort_unstable();
        let mut horizon = Vec::new();
        for &i in &region {
            let v = tris[i].v;
            for k in 0..3 {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                match edge_owner.get(&(b, a)) {
                    Some(&j) if seen[j] == stamp => {}
                    _ => horizon.push((a, b)),
                }
            }
        }
        let mut orphans = Vec::new();
        for &i in &region {
            tris[i].alive = false;
            orphans.append(&mut outside[i]);
            let v = tris[i].v;
            for k in 0..3 {
                edge_owner.remove(&(v[k], v[(k + 1) % 3]));
            }
        }
        let first_new = tris.len();
        for (a, b) in horizon {
            let t = Tri::new(p, [a, b, pi]);
            let i = tris.len();
            for (e0, e1) in [(a, b), (b, pi), (pi, a)] {
                edge_owner.insert((e0, e1), i);
            }
            tris.push(t);
            outside.push(Vec::new());
        }
        orphans.sort_unstable();
        for q in orphans {
            if q == pi {
                continue;
            }
            let y = p[q as usize];
            if let Some(f) = (first_new..tris.len()).find(|&f| tris[f].dist(y) > eps) {
                outside[f].push(q);
            }
        }
        cursor = cursor.min(first_new);
    }
    Ok(merge_faces(p, &tris, &edge_owner, eps))
}

/// Four affinely independent points: the extreme pair, the farthest from their line, the
/// farthest from their plane; `None` if the set is flat within `eps`.
fn initial_simplex(p: &[DVec3], eps: f64) -> Option<[u32; 4]> {
    let mut ext = [0usize; 6];
    for (i, x) in p.iter().enumerate() {
        for axis in 0..3 {
            if x[axis] < p[ext[axis * 2]][axis] {
                ext[axis * 2] = i;
            }
            if x[axis] > p[ext[axis * 2 + 1]][axis] {
                ext[axis * 2 + 1] = i;
            }
        }
    }
    let (mut a, mut b, mut best) = (0, 0, -1.0);
    for i in 0..6 {
        for j in i + 1..6 {
            let d = (p[ext[i]] - p[ext[j]]).length_squared();
            if d > best {
                (a, b, best) = (ext[i], ext[j], d);
            }
        }
    }
    if best.sqrt() <= eps {
        return None;
    }
    let dir = (p[b] - p[a]).normalize();
    let (c, dc) = farthest(p, |x| {
        let r = x - p[a];
        (r - dir * r.dot(dir)).length()
    });
    if dc <= eps {
        return None;
    }
    let n = (p[b] - p[a]).cross(p[c] - p[a]).normalize();
    let (d, dd) = farthest(p, |x| n.dot(x - p[a]).abs());
    if dd <= eps {
        return None;
    }
    Some([a, b, c, d].map(|i| i as u32))
}

fn farthest(p: &[DVec3], f: impl Fn(DVec3) -> f64) -> (usize, f64) {
    p.iter()
        .enumerate()
        .map(|(i, &x)| (i, f(x)))
        .fold(
            (0, -1.0),
            |acc, (i, d)| if d > acc.1 { (i, d) } else { acc },
        )
}

/// Merges coplanar adjacent triangles into polygons and compacts the vertices.
fn merge_faces(p: &[DVec3], tris: &[Tri], edge_owner: &EdgeMap, eps: f64) -> ConvexPiece {
    let alive: Vec<usize> = (0..tris.len()).filter(|&i| tris[i].alive).collect();
    let mut group = vec![usize::MAX; tris.len()];
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for &seed in &alive {
        if group[seed] != usize::MAX {
            continue;
        }
        let g = groups.len();
        let s = tris[seed];
        group[seed] = g;
        let mut members = vec![seed];
        let mut stack = vec![seed];
        while let Some(i) = stack.pop() {
            let v = tris[i].v;
            for k in 0..3 {
                let Some(&j) = edge_owner.get(&(v[(k + 1) % 3], v[k])) else {
                    continue;
                };
                if group[j] != usize::MAX || !tris[j].alive {
                    continue;
                }
                let t = tris[j];
                if t.n.dot(s.n) > COPLANAR_COS
                    && t.v.iter().all(|&q| s.dist(p[q as usize]).abs() <= eps)
                {
                    group[j] = g;
                    members.push(j);
                    stack.push(j);
                }
            }
        }
        groups.push(members);
    }
    let mut remap: BTreeMap<u32, u32> = BTreeMap::new();
    let mut vertices = Vec::new();
    let mut faces = Vec::with_capacity(groups.len());
    for members in &groups {
        let mut members = members.clone();
        members.sort_unstable();
        let members = &members;
        // Boundary edges of the group, chained into the polygon (counter-clockwise outside).
        let mut next: BTreeMap<u32, u32> = BTreeMap::new();
        for &i in members {
            let v = tris[i].v;
            for k in 0..3 {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                let inner = edge_owner
                    .get(&(b, a))
                    .is_some_and(|&j| members.binary_search(&j).is_ok());
                if !inner {
                    next.insert(a, b);
                }
            }
        }
        let Some((&first, _)) = next.iter().next() else {
            continue;
        };
        let mut poly = vec![first];
        let mut cur = first;
        while let Some(&n) = next.get(&cur) {
            if n == first || poly.len() > next.len() {
                break;
            }
            poly.push(n);
            cur = n;
        }
        // The normal and offset: the area-weighted mean over the group's triangles.
        let normal = members
            .iter()
            .map(|&i| {
                let [a, b, c] = tris[i].v.map(|q| p[q as usize]);
                (b - a).cross(c - a)
            })
            .sum::<DVec3>()
            .normalize_or_zero();
        let offset = poly
            .iter()
            .map(|&q| normal.dot(p[q as usize]))
            .fold(f64::NEG_INFINITY, f64::max);
        let indices = poly
            .iter()
            .map(|&q| {
                *remap.entry(q).or_insert_with(|| {
                    vertices.push(p[q as usize].as_vec3());
                    (vertices.len() - 1) as u32
                })
            })
            .collect();
        faces.push(ConvexFace {
            vertices: indices,
            normal: normal.as_vec3(),
            offset: offset as f32,
        });
    }
    let edges = edges_of(&faces);
    ConvexPiece {
        vertices,
        faces,
        edges,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_hull(points: &[Vec3], piece: &ConvexPiece) {
        let (v, e, f) = (piece.vertices.len(), piece.edges.len(), piece.faces.len());
        assert_eq!(
            v as i64 - e as i64 + f as i64,
            2,
            "Euler: V {v} E {e} F {f}"
        );
        for p in points {
            let d = piece.outside_distance(*p);
            assert!(d <= 1e-5, "{p} is {d} outside");
        }
        for face in &piece.faces {
            assert!((face.normal.length() - 1.0).abs() < 1e-5);
            for &q in &face.vertices {
                let d = face.normal.dot(piece.vertices[q as usize]) - face.offset;
                assert!(d.abs() < 1e-5, "vertex off its face by {d}");
            }
            // Every vertex lies behind every face: the normals point out.
            for w in &piece.vertices {
                assert!(face.normal.dot(*w) - face.offset <= 1e-5);
            }
        }
    }

    #[test]
    fn cube_with_duplicates_and_inner_points_has_six_quads() {
        let mut points = Vec::new();
        for k in 0..8 {
            let c = Vec3::new((k & 1) as f32, ((k >> 1) & 1) as f32, ((k >> 2) & 1) as f32);
            points.push(c);
            points.push(c);
        }
        // Face centres, edge midpoints and the centre: coplanar, collinear and inside.
        points.extend([
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(0.5, 0.5, 1.0),
            Vec3::new(0.5, 0.0, 0.0),
            Vec3::new(1.0, 0.5, 1.0),
            Vec3::splat(0.5),
        ]);
        let h = convex_hull(&points).unwrap();
        assert_eq!((h.vertices.len(), h.faces.len(), h.edges.len()), (8, 6, 12));
        assert!(h.faces.iter().all(|f| f.vertices.len() == 4));
        check_hull(&points, &h);
    }

    #[test]
    fn tetrahedron_has_four_triangles() {
        let points = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z, Vec3::splat(0.1)];
        let h = convex_hull(&points).unwrap();
        assert_eq!((h.vertices.len(), h.faces.len(), h.edges.len()), (4, 4, 6));
        check_hull(&points, &h);
    }

    #[test]
    fn random_points_lie_inside_their_hull() {
        // A seeded linear congruential generator: deterministic point clouds.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            ((state >> 40) as f32) / ((1u64 << 24) as f32) * 2.0 - 1.0
        };
        for n in [10, 100, 1000] {
            let points: Vec<Vec3> = (0..n).map(|_| Vec3::new(next(), next(), next())).collect();
            let h = convex_hull(&points).unwrap();
            check_hull(&points, &h);
            // On a sphere every point is extreme.
            let sphere: Vec<Vec3> = points.iter().map(|p| p.normalize() * 3.0).collect();
            let hs = convex_hull(&sphere).unwrap();
            check_hull(&sphere, &hs);
        }
    }

    #[test]
    fn flat_and_few_points_are_refused() {
        assert_eq!(
            convex_hull(&[Vec3::ZERO, Vec3::X, Vec3::Y]),
            Err(HullError::Degenerate)
        );
        let square = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::ONE.with_z(0.0),
            Vec3::splat(0.5).with_z(0.0),
        ];
        assert_eq!(convex_hull(&square), Err(HullError::Degenerate));
        let line: Vec<Vec3> = (0..10).map(|i| Vec3::X * i as f32).collect();
        assert_eq!(convex_hull(&line), Err(HullError::Degenerate));
        assert_eq!(convex_hull(&[Vec3::ZERO; 5]), Err(HullError::Degenerate));
        let bad = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.0, 0.0, f32::NAN)];
        assert_eq!(convex_hull(&bad), Err(HullError::NonFinite));
    }
}
