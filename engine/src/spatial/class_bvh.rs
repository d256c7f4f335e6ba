//! The bottom level: one compressed wide BVH per class mesh, in the class's local coordinates.

use std::collections::HashMap;
use std::time::Duration;

use glam::{UVec2, Vec3, Vec3A, Vec4};
use obvhs::{
    cwbvh::{
        builder::build_cwbvh_from_tris,
        node::{extract_byte64, CwBvhNode},
        Traversal,
    },
    ray::Ray as BvhRay,
    traverse,
    triangle::Triangle,
    BvhBuildParams,
};

use super::SpatialError;
use crate::geom::Aabb;
use crate::mesh::MeshData;

/// Build settings of class BVHs: built once per class, so a slower, better build pays off.
const CLASS_BUILD: BvhBuildParams = BvhBuildParams::very_slow_build();

/// How the BVHs of meshes rebuilt while the user edits (structure dragged live) are built: fast,
/// as the frame waits for them (they are small; probes pay little for the looser tree).
pub(crate) const LIVE_BUILD: BvhBuildParams = BvhBuildParams::fast_build();

/// A ray as `obvhs` takes it. Negative zeros in the direction become positive: `obvhs` takes
/// the octant from `d < 0` but the inverse from the sign bit, and a `-0.0` component makes
/// `CwBvh` nodes miss rays they should hit. The inverse direction is `obvhs`'s
/// `safe_inverse` (components below `f32::EPSILON` in size invert to `±1/ε`), computed without
/// branches.
#[inline(always)]
pub(crate) fn bvh_ray(origin: Vec3A, direction: Vec3A, tmin: f32, tmax: f32) -> BvhRay {
    let direction = direction + Vec3A::ZERO;
    BvhRay {
        origin,
        direction,
        inv_direction: direction.signum() / direction.abs().max(Vec3A::splat(f32::EPSILON)),
        tmin,
        tmax,
    }
}

/// The near clip `obvhs` applies to `CwBvh` node entries.
const CW_NODE_EPSILON: f32 = 1e-4;

/// Which children of `node` the ray enters: the same hit mask as `obvhs`'s
/// `CwBvhNode::intersect_ray` (the same arithmetic, lane for lane), with the quantised child
/// planes widened from bytes to floats eight at a time in plain code the compiler vectorises,
/// rather than one `_mm_set_ps` of four bytes at a time.
#[inline(always)]
fn intersect_node(node: &CwBvhNode, ray: &BvhRay, oct_inv4: u32) -> u32 {
    let adj_inv = node.compute_extent() * ray.inv_direction;
    let adj_origin = (Vec3A::from(node.p) - ray.origin) * ray.inv_direction;
    // (An indexed loop: the compiler turns it into two byte-to-float unpacks; `map` it does
    // not.)
    let widen = |q: &[u8; 8]| {
        let mut out = [0.0f32; 8];
        for i in 0..8 {
            out[i] = f32::from(q[i]);
        }
        out
    };
    let pick = |negative: bool, lo: &[u8; 8], hi: &[u8; 8]| {
        if negative {
            (widen(hi), widen(lo))
        } else {
            (widen(lo), widen(hi))
        }
    };
    let (near_x, far_x) = pick(ray.direction.x < 0.0, &node.child_min_x, &node.child_max_x);
    let (near_y, far_y) = pick(ray.direction.y < 0.0, &node.child_min_y, &node.child_max_y);
    let (near_z, far_z) = pick(ray.direction.z < 0.0, &node.child_min_z, &node.child_max_z);
    let half = |a: &[f32; 8], h: usize| Vec4::from_slice(&a[h * 4..h * 4 + 4]);
    let mut entered = 0u32;
    for h in 0..2 {
        let tmin = (half(&near_x, h) * adj_inv.x + Vec4::splat(adj_origin.x))
            .max(
                (half(&near_y, h) * adj_inv.y + Vec4::splat(adj_origin.y))
                    .max(half(&near_z, h) * adj_inv.z + Vec4::splat(adj_origin.z)),
            )
            .max(Vec4::splat(CW_NODE_EPSILON));
        let tmax = (half(&far_x, h) * adj_inv.x + Vec4::splat(adj_origin.x))
            .min(
                (half(&far_y, h) * adj_inv.y + Vec4::splat(adj_origin.y))
                    .min(half(&far_z, h) * adj_inv.z + Vec4::splat(adj_origin.z)),
            )
            .min(Vec4::splat(ray.tmax));
        entered |= tmin.cmple(tmax).bitmask() << (4 * h);
    }
    let (child_bits8, bit_index8) = node.get_child_and_index_bits(oct_inv4);
    let mut hit_mask = 0;
    while entered != 0 {
        let child = entered.trailing_zeros() as usize;
        entered &= entered - 1;
        hit_mask |= extract_byte64(child_bits8, child) << extract_byte64(bit_index8, child);
    }
    hit_mask
}

/// A triangle as traversal reads it: one corner and the two edges leaving it.
#[derive(Clone, Copy, Debug)]
struct PackedTriangle {
    a: Vec3A,
    e1: Vec3A,
    e2: Vec3A,
}

impl PackedTriangle {
    fn new([a, b, c]: [Vec3; 3]) -> Self {
        let a = Vec3A::from(a);
        Self {
            a,
            e1: Vec3A::from(b) - a,
            e2: Vec3A::from(c) - a,
        }
    }

    /// Möller–Trumbore, two-sided, as `geom::ray_triangle`: the ray parameter of the hit if it
    /// lies in `[tmin, tmax]`, otherwise infinity.
    #[inline(always)]
    fn intersect(&self, ray: &BvhRay) -> f32 {
        let p = ray.direction.cross(self.e2);
        let det = self.e1.dot(p);
        if det == 0.0 {
            return f32::INFINITY;
        }
        let inv = 1.0 / det;
        let s = ray.origin - self.a;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return f32::INFINITY;
        }
        let q = s.cross(self.e1);
        let v = ray.direction.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return f32::INFINITY;
        }
        let t = self.e2.dot(q) * inv;
        if t >= ray.tmin && t <= ray.tmax {
            t
        } else {
            f32::INFINITY
        }
    }

    /// The (unnormalised) face normal `e1 × e2`.
    fn normal(&self) -> Vec3A {
        self.e1.cross(self.e2)
    }
}

/// The best hit found so far by a closest-hit probe, ordered by `(t, id, slot, triangle)`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Closest {
    /// Ray parameter of the best hit (the probe's `t_max` while nothing was hit).
    pub t: f32,
    /// Caller's id of the instance hit.
    pub id: u32,
    /// Slot index of the instance hit (`u32::MAX`: nothing hit).
    pub slot: u32,
    /// Triangle index in the class mesh.
    pub triangle: u32,
    /// The triangle's local face normal (unnormalised).
    pub local_normal: Vec3A,
}

impl Closest {
    /// Nothing hit yet; hits up to and including `t_max` count.
    pub fn none(t_max: f32) -> Self {
        Self {
            t: t_max,
            id: u32::MAX,
            slot: u32::MAX,
            triangle: u32::MAX,
            local_normal: Vec3A::ZERO,
        }
    }

    /// Whether some hit was recorded.
    pub fn found(&self) -> bool {
        self.slot != u32::MAX
    }

    /// Whether a hit at `t` on `(id, slot, triangle)` comes before the best so far.
    #[inline(always)]
    pub fn beaten_by(&self, t: f32, id: u32, slot: u32, triangle: u32) -> bool {
        t < self.t || (t == self.t && (id, slot, triangle) < (self.id, self.slot, self.triangle))
    }
}

/// Meshes of at most this many triangles share one BVH with their translated copies.
const SHARED_MAX_TRIANGLES: usize = 64;

/// No BVH: the class has no triangles.
pub(crate) const NO_ROOT: u32 = u32::MAX;

/// A class mesh as the index knows it: its triangles and bounds (local coordinates) and where
/// its BVH starts in the index's class arena.
#[derive(Clone, Debug)]
pub struct ClassBvh {
    /// The triangle corners in class-mesh order.
    triangles: Vec<[Vec3; 3]>,
    /// The bounds of the mesh's vertices.
    bounds: Aabb,
    /// The root node in the arena, or [`NO_ROOT`].
    pub(crate) root: u32,
    /// Where the BVH's origin lies in the class's coordinates (the BVH holds the triangles
    /// moved by `-offset`).
    pub(crate) offset: Vec3,
}

impl ClassBvh {
    /// The bounds of the mesh's vertices (local coordinates).
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The number of triangles of the mesh.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The corners of triangle `i` (local coordinates).
    #[must_use]
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        self.triangles[i]
    }
}

/// Every class's BVH in one place: the `CwBvh` nodes of all classes concatenated (child and
/// primitive offsets rebased), and their triangles in BVH order. A probe then reaches a class
/// by its root index alone, with no per-class indirection. Small meshes (up to
/// [`SHARED_MAX_TRIANGLES`]) that stand away from their origin are stored moved to their own
/// minimum corner, and a mesh whose
/// moved triangles match an earlier one's to a millionth of its size (two cells of
/// [`share_key`]'s grid) shares that BVH: structure pieces are meshes in world coordinates,
/// and a building repeats walls and slabs of one size, which then cost one BVH and stay in
/// cache for every ray. (Translated copies rarely match bit for bit: `4.05 − 3.95` and
/// `14.05 − 13.95` round differently in `f32`; the shared mesh is the copy's own to within
/// the precision of its world coordinates.)
#[derive(Clone, Debug, Default)]
pub(crate) struct ClassArena {
    /// `CwBvh` nodes of all classes.
    nodes: Vec<CwBvhNode>,
    /// Triangles of all classes in BVH primitive order (duplicates where the builder split one).
    packed: Vec<PackedTriangle>,
    /// The class-mesh triangle index of each entry of `packed`.
    order: Vec<u32>,
    /// Small meshes (moved to their corner) by [`share_key`]: each with its root and its moved
    /// triangles. Looked up, never iterated.
    shared: HashMap<Vec<i32>, Vec<SharedMesh>>,
}

/// The sharing key of a small mesh moved to its corner: its corners rounded to a grid of
/// `2^(⌊log₂ size⌋ − 20)` (about a millionth of its size), with that exponent.
fn share_key(local: &[[Vec3; 3]]) -> Vec<i32> {
    let size = local
        .iter()
        .flatten()
        .fold(0.0f32, |m, p| m.max(p.max_element()));
    let exponent = if size > 0.0 {
        size.log2().floor() as i32 - SHARE_GRID_BITS
    } else {
        0
    };
    let cell = 2f32.powi(exponent);
    std::iter::once(exponent)
        .chain(
            local
                .iter()
                .flatten()
                .flat_map(|p| (*p / cell).round().to_array().map(|c| c as i32)),
        )
        .collect()
}

/// A small mesh whose BVH others may share: its root and its triangles moved to its corner.
type SharedMesh = (u32, Vec<[Vec3; 3]>);

/// [`share_key`]'s grid: `2^-20` of a mesh's size.
const SHARE_GRID_BITS: i32 = 20;

impl ClassArena {
    /// The root of an earlier small mesh with the same key whose moved corners are all within
    /// two grid cells of `local`'s.
    fn find_shared(&self, key: &[i32], local: &[[Vec3; 3]]) -> Option<u32> {
        let cell = 2f32.powi(key[0]);
        self.shared.get(key)?.iter().find_map(|(root, other)| {
            let close = other.len() == local.len()
                && other
                    .iter()
                    .flatten()
                    .zip(local.iter().flatten())
                    .all(|(a, b)| (*a - *b).abs().max_element() <= 2.0 * cell);
            close.then_some(*root)
        })
    }

    /// Heap bytes of the nodes and triangles (what probes read), and their counts.
    pub fn footprint(&self) -> (usize, usize, usize) {
        (
            self.nodes.len() * std::mem::size_of::<CwBvhNode>()
                + self.packed.len() * std::mem::size_of::<PackedTriangle>()
                + self.order.len() * 4,
            self.nodes.len(),
            self.packed.len(),
        )
    }

    /// Checks the mesh, builds its BVH into the arena and returns the class record.
    ///
    /// # Errors
    /// A partial triangle, an out-of-range vertex index or a non-finite vertex position.
    pub fn add(&mut self, mesh: &MeshData) -> Result<ClassBvh, SpatialError> {
        self.add_with(mesh, CLASS_BUILD)
    }

    /// [`Self::add`], the BVH built with `params`.
    ///
    /// # Errors
    /// As [`Self::add`].
    pub fn add_with(
        &mut self,
        mesh: &MeshData,
        params: BvhBuildParams,
    ) -> Result<ClassBvh, SpatialError> {
        if !mesh.indices.len().is_multiple_of(3) {
            return Err(SpatialError::PartialTriangle {
                len: mesh.indices.len(),
            });
        }
        if let Some(vertex) = mesh.positions.iter().position(|p| !p.is_finite()) {
            return Err(SpatialError::NonFiniteVertex { vertex });
        }
        let vertices = mesh.positions.len();
        if let Some(i) = mesh.indices.iter().position(|&i| i as usize >= vertices) {
            return Err(SpatialError::IndexOutOfRange {
                triangle: i / 3,
                index: mesh.indices[i],
                vertices,
            });
        }
        let triangles: Vec<[Vec3; 3]> = (0..mesh.triangle_count())
            .map(|i| mesh.triangle(i))
            .collect();
        let bounds = mesh.bounds();
        if triangles.is_empty() {
            return Ok(ClassBvh {
                triangles,
                bounds,
                root: NO_ROOT,
                offset: Vec3::ZERO,
            });
        }
        // Small meshes far from their origin are stored moved to their own corner, so that
        // copies that differ only by where they stand (walls, slabs and boxes of one size)
        // share one BVH.
        let small = triangles.len() <= SHARED_MAX_TRIANGLES;
        // (Only meshes that stand away from their origin by more than their size, such as
        // structure in world coordinates, are moved: a class modelled around its origin keeps
        // its own coordinates and their precision.)
        let corner = triangles
            .iter()
            .flatten()
            .fold(Vec3::INFINITY, |m, &p| m.min(p));
        let size = bounds.size().max_element();
        let offset = if small && corner.abs().max_element() > size {
            corner
        } else {
            Vec3::ZERO
        };
        let local: Vec<[Vec3; 3]> = triangles.iter().map(|t| t.map(|p| p - offset)).collect();
        let key = small.then(|| share_key(&local));
        if let Some(key) = &key {
            if let Some(root) = self.find_shared(key, &local) {
                return Ok(ClassBvh {
                    triangles,
                    bounds,
                    root,
                    offset,
                });
            }
        }
        let tris: Vec<Triangle> = local
            .iter()
            .map(|&[a, b, c]| Triangle {
                v0: a.into(),
                v1: b.into(),
                v2: c.into(),
            })
            .collect();
        let bvh = build_cwbvh_from_tris(&tris, params, &mut Duration::default());
        let root = u32::try_from(self.nodes.len()).expect("arena over u32::MAX nodes");
        let first = u32::try_from(self.packed.len()).expect("arena over u32::MAX triangles");
        self.nodes.extend(bvh.nodes.iter().map(|n| CwBvhNode {
            child_base_idx: n.child_base_idx + root,
            primitive_base_idx: n.primitive_base_idx + first,
            ..*n
        }));
        self.packed.extend(
            bvh.primitive_indices
                .iter()
                .map(|&i| PackedTriangle::new(local[i as usize])),
        );
        self.order.extend_from_slice(&bvh.primitive_indices);
        if let Some(key) = key {
            self.shared.entry(key).or_default().push((root, local));
        }
        Ok(ClassBvh {
            triangles,
            bounds,
            root,
            offset,
        })
    }

    /// Updates `best` with the closest hit of the local `ray` on the class whose BVH starts at
    /// `root`, for the instance `(id, slot)`; `ray.tmax` is ignored (the bound is `best.t`).
    /// `state` is scratch, reused across classes.
    #[inline]
    pub fn closest_hit(
        &self,
        root: u32,
        ray: &BvhRay,
        (id, slot): (u32, u32),
        best: &mut Closest,
        state: &mut Traversal,
    ) {
        if root == NO_ROOT {
            return;
        }
        let mut ray = *ray;
        ray.tmax = best.t;
        state.reinit(ray.direction);
        state.current_group.x = root;
        let mut node;
        traverse!(
            self,
            node,
            state,
            intersect_node(node, &ray, state.oct_inv4),
            {
                let p = state.primitive_id as usize;
                let tri = &self.packed[p];
                let t = tri.intersect(&ray);
                if t <= best.t {
                    let triangle = self.order[p];
                    if best.beaten_by(t, id, slot, triangle) {
                        *best = Closest {
                            t,
                            id,
                            slot,
                            triangle,
                            local_normal: tri.normal(),
                        };
                        ray.tmax = t;
                    }
                }
            }
        );
    }

    /// Whether the local `ray` meets any triangle, with `t` in `[ray.tmin, ray.tmax]`, of the
    /// class whose BVH starts at `root`. `state` is scratch.
    #[inline]
    pub fn any_hit(&self, root: u32, ray: &BvhRay, state: &mut Traversal) -> bool {
        if root == NO_ROOT {
            return false;
        }
        state.reinit(ray.direction);
        state.current_group.x = root;
        let mut node;
        let mut hit = false;
        'search: {
            traverse!(
                self,
                node,
                state,
                intersect_node(node, ray, state.oct_inv4),
                {
                    if self.packed[state.primitive_id as usize].intersect(ray) < f32::INFINITY {
                        hit = true;
                        break 'search;
                    }
                }
            );
        }
        hit
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ray(o: Vec3, d: Vec3, tmax: f32) -> BvhRay {
        bvh_ray(o.into(), d.into(), 1e-4, tmax)
    }

    fn unit_box() -> MeshData {
        let mut m = MeshData::default();
        m.push_box(&Aabb::from_corners(Vec3::ZERO, Vec3::ONE), [1.0; 3]);
        m
    }

    #[test]
    fn closest_hit_reports_the_near_face_of_a_box() {
        let mut arena = ClassArena::default();
        // A class before it, so the box's nodes and triangles are rebased.
        let mut other = MeshData::default();
        other.push_box(&Aabb::from_corners(Vec3::ZERO, Vec3::splat(3.0)), [1.0; 3]);
        let first = arena.add(&other).unwrap();
        let c = arena.add(&unit_box()).unwrap();
        assert!(c.root > first.root);
        let mut state = Traversal::default();
        let mut best = Closest::none(f32::MAX);
        let r = ray(Vec3::new(-2.0, 0.5, 0.25), Vec3::X, 0.0);
        arena.closest_hit(c.root, &r, (7, 3), &mut best, &mut state);
        assert!(best.found());
        assert!((best.t - 2.0).abs() < 1e-6);
        assert_eq!((best.id, best.slot), (7, 3));
        // The −X face is triangles 8 and 9 of `push_box`.
        assert!(
            best.triangle == 8 || best.triangle == 9,
            "{}",
            best.triangle
        );
        assert!(best.local_normal.normalize().dot(Vec3A::X).abs() > 0.999);
        let any = |o: Vec3, d: Vec3, tmax: f32| {
            arena.any_hit(c.root, &ray(o, d, tmax), &mut Traversal::default())
        };
        assert!(any(Vec3::new(-2.0, 0.5, 0.25), Vec3::X, 2.5));
        assert!(!any(Vec3::new(-2.0, 0.5, 0.25), Vec3::X, 1.5));
        assert!(!any(Vec3::new(-2.0, 0.5, 0.25), -Vec3::X, 10.0));
        // Negative zeros in the direction (here from negation) must not make nodes miss.
        assert!(any(Vec3::new(0.5, 0.5, 3.0), -Vec3::Z, 10.0));
        assert!(any(
            Vec3::new(0.5, 0.5, 3.0),
            Vec3::new(-0.0, 0.0, -1.0),
            10.0
        ));
    }

    #[test]
    fn translated_copies_of_small_meshes_share_one_bvh() {
        let mut arena = ClassArena::default();
        let boxed = |min: Vec3, size: Vec3| {
            let mut m = MeshData::default();
            m.push_box(&Aabb::from_corners(min, min + size), [1.0; 3]);
            m
        };
        let a = arena
            .add(&boxed(Vec3::new(18.0, 0.0, 0.0), Vec3::new(6.0, 0.1, 2.8)))
            .unwrap();
        let b = arena
            .add(&boxed(Vec3::new(12.0, 4.0, 3.0), Vec3::new(6.0, 0.1, 2.8)))
            .unwrap();
        let c = arena
            .add(&boxed(Vec3::new(12.0, 4.0, 3.0), Vec3::new(4.0, 0.1, 2.8)))
            .unwrap();
        assert_eq!(a.root, b.root);
        assert_ne!(a.root, c.root);
        assert_eq!(b.offset, Vec3::new(12.0, 4.0, 3.0));
        // Each keeps its own triangles and bounds.
        assert_eq!(b.bounds().min, Vec3::new(12.0, 4.0, 3.0));
        assert_eq!(b.triangle(0)[0].x, 12.0);
        // A class modelled around its origin keeps its own coordinates.
        let d = arena
            .add(&boxed(Vec3::new(-0.5, -0.5, 0.0), Vec3::ONE))
            .unwrap();
        assert_eq!(d.offset, Vec3::ZERO);
    }

    #[test]
    fn bad_meshes_are_refused_and_empty_ones_never_hit() {
        let mut arena = ClassArena::default();
        let mut m = MeshData::default();
        m.push_triangle(Vec3::ZERO, Vec3::X, Vec3::Y, [1.0; 3]);
        let mut partial = m.clone();
        partial.indices.push(0);
        assert_eq!(
            arena.add(&partial).unwrap_err(),
            SpatialError::PartialTriangle { len: 4 }
        );
        let mut out = m.clone();
        out.indices[1] = 9;
        assert_eq!(
            arena.add(&out).unwrap_err(),
            SpatialError::IndexOutOfRange {
                triangle: 0,
                index: 9,
                vertices: 3
            }
        );
        let mut nan = m.clone();
        nan.positions[2].x = f32::NAN;
        assert_eq!(
            arena.add(&nan).unwrap_err(),
            SpatialError::NonFiniteVertex { vertex: 2 }
        );
        let one = arena.add(&m).unwrap();
        let down = ray(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z, f32::MAX);
        let mut state = Traversal::default();
        assert!(arena.any_hit(one.root, &down, &mut state));
        let empty = arena.add(&MeshData::default()).unwrap();
        assert_eq!(empty.root, NO_ROOT);
        assert!(!arena.any_hit(empty.root, &down, &mut state));
        let mut best = Closest::none(f32::MAX);
        arena.closest_hit(empty.root, &down, (0, 0), &mut best, &mut state);
        assert!(!best.found());
    }
}
