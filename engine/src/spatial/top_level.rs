//! The top level: a BVH over the world bounds of instances, one instance per leaf.
//!
//! `obvhs` builds it as a binary `Bvh2` (PLOC with reinsertion, one instance per leaf); the
//! result is then collapsed into a four-wide tree of our own layout, which probes traverse and
//! refits update. Measured on the 14,400-instance hall-like scene, traversing the `Bvh2` itself
//! cost a ray about 34 node pairs of 2 × 48 bytes and left the index slower than parry3d; the
//! four-wide node holds its children's boxes as structure of arrays in two cache lines, is
//! tested in one SIMD pass and halves the depth (about 12 nodes a ray). Children are visited
//! nearest entry first (leaves and nodes alike) and a subtree taken off the stack is skipped
//! when the best hit so far is nearer than its entry. Each leaf's probe data ([`TopLeaf`]: the
//! inverse placement, the class BVH root, id and slot) is one cache line, in tree order. When a
//! node is entered, its entered children's memory is read at once (a word of each) and the
//! value discarded: a prefetch in safe code, so the loads overlap instead of each waiting until
//! its child is taken off the stack (about 10 % of a probe on the hall-like scene).
//!
//! Refit: a moved leaf's box goes into its lane, and each ancestor's lane in its parent becomes
//! the union of its children, bottom-up, until a box no longer changes. Additions go onto a
//! short pending list that probes test one by one; removals leave a dead leaf that probes skip
//! (see [`TopLevel::needs_rebuild`] for when the tree is rebuilt instead).

use std::time::Duration;

use glam::{Affine3A, Mat3A, Vec3, Vec3A, Vec4};
use obvhs::{
    aabb::Aabb as BvhAabb,
    bvh2::{builder::build_bvh2, Bvh2},
    ray::Ray as BvhRay,
    BvhBuildParams,
};

use super::class_bvh::NO_ROOT;
use super::InstanceSlot;
use crate::geom::Aabb;

/// The top level is rebuilt when refits have grown its cost (the summed half surface area of
/// its inner nodes' boxes) past this multiple of its cost right after the last rebuild.
pub const REBUILD_COST_RATIO: f32 = 1.3;

/// Instances added or removed since the last rebuild that the top level absorbs without one:
/// at most this many, and at most one in sixteen of its leaves.
pub const MAX_EDITS_BEFORE_REBUILD: usize = 32;

/// The slot of a removed (dead) leaf.
const DEAD_SLOT: u32 = u32::MAX;

/// Boxes entered up to this fraction beyond the current bound are still visited: a hit on a
/// box's face can compute a hair nearer than the box's own entry, and an equal hit in a
/// coincident instance (duplicated walls) must still be seen for ties to go to the smaller id.
const TIE_SLACK: f32 = 1e-4;

/// The farthest box entry visited for `bound` (see [`TIE_SLACK`]).
#[inline(always)]
fn reach(bound: f32) -> f32 {
    (bound + bound.abs() * TIE_SLACK).min(f32::MAX)
}

thread_local! {
    /// The top-level traversal stack, kept per thread so a probe neither allocates nor clears
    /// a fixed array.
    static TRAVERSAL_STACK: std::cell::Cell<Vec<(u32, f32)>> =
        const { std::cell::Cell::new(Vec::new()) };
}

/// Build settings of the binary tree: one instance per leaf, and the most reinsertion
/// `obvhs` offers (two full passes). On the hall-like scene that is ~60 ms a rebuild (rare: the
/// pending list and dead leaves absorb edits) for about a third fewer nodes visited per ray
/// than `medium_build`'s ~7 ms.
const TOP_BUILD: BvhBuildParams = BvhBuildParams {
    max_prims_per_leaf: 1,
    ..BvhBuildParams::very_slow_build()
};

/// Children per node.
const WIDTH: usize = 4;
/// A child that is a leaf: its leaf index with this bit set.
const LEAF_BIT: u32 = 1 << 31;
/// No parent (the root).
const NO_PARENT: u32 = u32::MAX;

/// A four-wide node: its children's boxes as structure of arrays, and what each child is.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct Node4 {
    min_x: [f32; WIDTH],
    min_y: [f32; WIDTH],
    min_z: [f32; WIDTH],
    max_x: [f32; WIDTH],
    max_y: [f32; WIDTH],
    max_z: [f32; WIDTH],
    /// A node index, or a leaf index with [`LEAF_BIT`].
    child: [u32; WIDTH],
    /// Bit `i` set: lane `i` holds a child.
    lanes: u32,
}

impl Node4 {
    const EMPTY: Self = Self {
        min_x: [0.0; WIDTH],
        min_y: [0.0; WIDTH],
        min_z: [0.0; WIDTH],
        max_x: [0.0; WIDTH],
        max_y: [0.0; WIDTH],
        max_z: [0.0; WIDTH],
        child: [0; WIDTH],
        lanes: 0,
    };

    fn set_lane(&mut self, lane: usize, b: &BvhAabb) {
        self.min_x[lane] = b.min.x;
        self.min_y[lane] = b.min.y;
        self.min_z[lane] = b.min.z;
        self.max_x[lane] = b.max.x;
        self.max_y[lane] = b.max.y;
        self.max_z[lane] = b.max.z;
    }

    fn lane(&self, lane: usize) -> BvhAabb {
        BvhAabb::new(
            Vec3A::new(self.min_x[lane], self.min_y[lane], self.min_z[lane]),
            Vec3A::new(self.max_x[lane], self.max_y[lane], self.max_z[lane]),
        )
    }

    /// The union of the children's boxes.
    fn bounds(&self) -> BvhAabb {
        (0..WIDTH)
            .filter(|&l| self.lanes & (1 << l) != 0)
            .fold(BvhAabb::empty(), |b, l| b.union(&self.lane(l)))
    }

    /// Entry parameters of the ray into the four boxes, and the mask of boxes it enters
    /// within `[tmin, limit]`.
    #[inline(always)]
    fn intersect(&self, ray: &SimdRay, limit: f32) -> (Vec4, u32) {
        let tx0 = (Vec4::from_array(self.min_x) - ray.ox) * ray.ix;
        let tx1 = (Vec4::from_array(self.max_x) - ray.ox) * ray.ix;
        let ty0 = (Vec4::from_array(self.min_y) - ray.oy) * ray.iy;
        let ty1 = (Vec4::from_array(self.max_y) - ray.oy) * ray.iy;
        let tz0 = (Vec4::from_array(self.min_z) - ray.oz) * ray.iz;
        let tz1 = (Vec4::from_array(self.max_z) - ray.oz) * ray.iz;
        let near = tx0.min(tx1).max(ty0.min(ty1)).max(tz0.min(tz1));
        let far = tx0.max(tx1).min(ty0.max(ty1)).min(tz0.max(tz1));
        let enter = near.max(ray.tmin);
        let leave = far.min(Vec4::splat(limit));
        (enter, enter.cmple(leave).bitmask() & self.lanes)
    }

    /// The mask of boxes that meet the box `[lo, hi]`.
    #[inline(always)]
    fn meeting(&self, lo: Vec3A, hi: Vec3A) -> u32 {
        let meet = Vec4::from_array(self.min_x).cmple(Vec4::splat(hi.x))
            & Vec4::from_array(self.max_x).cmpge(Vec4::splat(lo.x))
            & Vec4::from_array(self.min_y).cmple(Vec4::splat(hi.y))
            & Vec4::from_array(self.max_y).cmpge(Vec4::splat(lo.y))
            & Vec4::from_array(self.min_z).cmple(Vec4::splat(hi.z))
            & Vec4::from_array(self.max_z).cmpge(Vec4::splat(lo.z));
        meet.bitmask() & self.lanes
    }

    /// The mask of boxes that hold `p`.
    #[inline(always)]
    fn holding(&self, p: Vec3A) -> u32 {
        let (x, y, z) = (Vec4::splat(p.x), Vec4::splat(p.y), Vec4::splat(p.z));
        let inside = Vec4::from_array(self.min_x).cmple(x)
            & Vec4::from_array(self.max_x).cmpge(x)
            & Vec4::from_array(self.min_y).cmple(y)
            & Vec4::from_array(self.max_y).cmpge(y)
            & Vec4::from_array(self.min_z).cmple(z)
            & Vec4::from_array(self.max_z).cmpge(z);
        inside.bitmask() & self.lanes
    }
}

/// A ray splatted for four-wide box tests.
struct SimdRay {
    ox: Vec4,
    oy: Vec4,
    oz: Vec4,
    ix: Vec4,
    iy: Vec4,
    iz: Vec4,
    tmin: Vec4,
}

impl SimdRay {
    fn new(ray: &BvhRay) -> Self {
        Self {
            ox: Vec4::splat(ray.origin.x),
            oy: Vec4::splat(ray.origin.y),
            oz: Vec4::splat(ray.origin.z),
            ix: Vec4::splat(ray.inv_direction.x),
            iy: Vec4::splat(ray.inv_direction.y),
            iz: Vec4::splat(ray.inv_direction.z),
            tmin: Vec4::splat(ray.tmin),
        }
    }
}

/// What a ray probe needs of an instance, stored in leaf order next to the tree: one cache
/// line. The columns of the linear part of local-from-world carry, in their fourth lanes, the
/// translation of world-from-local.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct TopLeaf {
    columns: [Vec4; 3],
    /// The class's BVH root in the class arena; `NO_ROOT` when the class has no triangles or
    /// the instance is disabled (probes then have nothing to test).
    pub root: u32,
    /// The caller's id.
    pub id: u32,
    /// The slot index.
    pub slot: u32,
    /// The slot's generation (for the hit's handle).
    pub generation: u32,
}

impl TopLeaf {
    /// The leaf of the instance in `slot`, placed by world-from-local `placement` with inverse
    /// `inverse`, whose class BVH starts at `root` with its origin at `offset` in class
    /// coordinates.
    pub fn new(
        placement: &Affine3A,
        inverse: &Affine3A,
        (root, offset): (u32, Vec3),
        id: u32,
        slot: InstanceSlot,
    ) -> Self {
        // World from BVH coordinates is `placement` after a move by `offset`: same linear part,
        // origin at the world position of `offset`.
        let t = placement.transform_point3a(offset.into());
        let m = inverse.matrix3;
        Self {
            columns: [
                m.x_axis.extend(t.x),
                m.y_axis.extend(t.y),
                m.z_axis.extend(t.z),
            ],
            root,
            id,
            slot: slot.index,
            generation: slot.generation,
        }
    }

    /// The instance's slot.
    pub fn handle(&self) -> InstanceSlot {
        InstanceSlot {
            index: self.slot,
            generation: self.generation,
        }
    }

    /// Local-from-world's linear part.
    pub fn inverse_linear(&self) -> Mat3A {
        let [c0, c1, c2] = self.columns;
        Mat3A::from_cols(
            Vec3A::from_vec4(c0),
            Vec3A::from_vec4(c1),
            Vec3A::from_vec4(c2),
        )
    }

    /// `ray` (world space) in this instance's local space, same `t`, with `tmax`. The
    /// translation is taken off before the linear part is applied: far from the world origin
    /// this keeps the local origin exact to the instance's own scale (transforming the point
    /// whole loses ~1e-5 m at 80 m, which a grazing ray turns into millimetres along `t`).
    #[inline(always)]
    pub fn local_ray(&self, ray: &BvhRay, tmax: f32) -> BvhRay {
        let [c0, c1, c2] = self.columns;
        let linear = self.inverse_linear();
        let translation = Vec3A::new(c0.w, c1.w, c2.w);
        super::class_bvh::bvh_ray(
            linear * (ray.origin - translation),
            linear * ray.direction,
            ray.tmin,
            tmax,
        )
    }
}

/// Where an instance is in the top level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LeafRef {
    /// Nowhere: its bounds are empty (a class without vertices), so no probe can find it.
    None,
    /// A leaf of the tree.
    Tree(u32),
    /// An entry of the pending list (added since the last rebuild).
    Pending(u32),
}

/// The top-level tree over instance leaves, plus the instances added since it was built (the
/// pending list, tested one by one) and the count of its leaves removed since (dead leaves,
/// skipped).
#[derive(Clone, Default)]
pub(crate) struct TopLevel {
    /// Instances added since the build: their world bounds and leaf data.
    pending: Vec<(BvhAabb, TopLeaf)>,
    /// Leaves removed since the build.
    dead: usize,
    nodes: Vec<Node4>,
    /// Per node: its parent and its lane there (`NO_PARENT` for the root).
    parents: Vec<(u32, u8)>,
    /// Per leaf index: the instance.
    leaves: Vec<TopLeaf>,
    /// Per leaf index: the node and lane holding its box.
    leaf_lanes: Vec<(u32, u8)>,
    /// The depth of the tree, which bounds the traversal stack.
    depth: usize,
    /// The summed half area of the boxes of inner nodes now.
    cost: f64,
    /// The same right after the last build.
    built_cost: f64,
}

impl TopLevel {
    /// Builds the top level over `(leaf data, world bounds)` entries; returns the leaf index of
    /// each entry, in the same order.
    pub fn build(entries: &[(TopLeaf, Aabb)]) -> (Self, Vec<u32>) {
        if entries.is_empty() {
            return (Self::default(), Vec::new());
        }
        let aabbs: Vec<BvhAabb> = entries
            .iter()
            .map(|(_, b)| BvhAabb::new(b.min.into(), b.max.into()))
            .collect();
        let bvh = build_bvh2(&aabbs, TOP_BUILD, &mut Duration::default());
        // Leaf index = the Bvh2's primitive position, which follows the tree (good locality).
        let leaves: Vec<TopLeaf> = bvh
            .primitive_indices
            .iter()
            .map(|&i| entries[i as usize].0)
            .collect();
        let mut leaf_of_entry = vec![0u32; entries.len()];
        for (position, &i) in bvh.primitive_indices.iter().enumerate() {
            leaf_of_entry[i as usize] = position as u32;
        }
        let mut top = Self {
            leaves,
            leaf_lanes: vec![(0, 0); entries.len()],
            ..Self::default()
        };
        top.collapse(&bvh);
        (top, leaf_of_entry)
    }

    /// Turns the binary tree into four-wide nodes, depth first, and computes parents, leaf
    /// lanes, depth and cost.
    fn collapse(&mut self, bvh: &Bvh2) {
        let root = &bvh.nodes[0];
        // (Bvh2 node whose children fill a new node, parent, lane in parent, depth)
        let mut work: Vec<(u32, u32, u8, usize)> = Vec::new();
        if root.is_leaf() {
            let mut node = Node4::EMPTY;
            node.set_lane(0, root.aabb());
            node.child[0] = root.first_index | LEAF_BIT;
            node.lanes = 1;
            self.leaf_lanes[root.first_index as usize] = (0, 0);
            self.nodes.push(node);
            self.parents.push((NO_PARENT, 0));
            self.depth = 1;
            return;
        }
        work.push((0, NO_PARENT, 0, 1));
        while let Some((bvh_index, parent, parent_lane, depth)) = work.pop() {
            let index = self.nodes.len() as u32;
            self.depth = self.depth.max(depth);
            // Open the largest inner child until there are four children (or only leaves).
            let first = bvh.nodes[bvh_index as usize].first_index;
            let mut kids = vec![first, first + 1];
            while kids.len() < WIDTH {
                let widest = kids
                    .iter()
                    .enumerate()
                    .filter(|(_, &k)| !bvh.nodes[k as usize].is_leaf())
                    .max_by(|(_, &a), (_, &b)| {
                        let area = |k: u32| bvh.nodes[k as usize].aabb().half_area();
                        area(a).total_cmp(&area(b))
                    })
                    .map(|(i, _)| i);
                let Some(i) = widest else { break };
                let k = kids.remove(i);
                let f = bvh.nodes[k as usize].first_index;
                kids.extend([f, f + 1]);
            }
            let mut node = Node4::EMPTY;
            for (lane, &k) in kids.iter().enumerate() {
                let child = &bvh.nodes[k as usize];
                node.set_lane(lane, child.aabb());
                node.lanes |= 1 << lane;
                if child.is_leaf() {
                    debug_assert_eq!(child.prim_count, 1);
                    node.child[lane] = child.first_index | LEAF_BIT;
                    self.leaf_lanes[child.first_index as usize] = (index, lane as u8);
                } else {
                    self.cost += f64::from(child.aabb().half_area());
                    // Its node index is set when it is taken off the work list.
                    work.push((k, index, lane as u8, depth + 1));
                }
            }
            self.nodes.push(node);
            self.parents.push((parent, parent_lane));
            if parent != NO_PARENT {
                self.nodes[parent as usize].child[parent_lane as usize] = index;
            }
        }
        self.built_cost = self.cost;
    }

    /// The number of leaves.
    pub fn leaf_count(&self) -> usize {
        self.leaves.len()
    }

    /// Heap bytes of the nodes and leaf data (what probes read), and the node count.
    pub fn footprint(&self) -> (usize, usize) {
        (
            self.nodes.len() * std::mem::size_of::<Node4>()
                + self.leaves.len() * std::mem::size_of::<TopLeaf>()
                + self.pending.len() * std::mem::size_of::<(BvhAabb, TopLeaf)>(),
            self.nodes.len(),
        )
    }

    /// Leaf data, to update in place (enabling takes effect at once).
    pub fn leaf_mut(&mut self, at: LeafRef) -> Option<&mut TopLeaf> {
        match at {
            LeafRef::None => None,
            LeafRef::Tree(i) => Some(&mut self.leaves[i as usize]),
            LeafRef::Pending(i) => Some(&mut self.pending[i as usize].1),
        }
    }

    /// Takes in an instance added since the build: onto the pending list.
    pub fn add(&mut self, data: TopLeaf, bounds: &Aabb) -> LeafRef {
        self.pending
            .push((BvhAabb::new(bounds.min.into(), bounds.max.into()), data));
        LeafRef::Pending(self.pending.len() as u32 - 1)
    }

    /// Lets go of an instance. A tree leaf becomes dead (skipped by every probe); a pending
    /// entry is swapped out, and the slot index of the entry moved into its place is returned.
    pub fn remove(&mut self, at: LeafRef) -> Option<u32> {
        match at {
            LeafRef::None => None,
            LeafRef::Tree(i) => {
                let leaf = &mut self.leaves[i as usize];
                leaf.root = NO_ROOT;
                leaf.slot = DEAD_SLOT;
                self.dead += 1;
                None
            }
            LeafRef::Pending(i) => {
                self.pending.swap_remove(i as usize);
                self.pending.get(i as usize).map(|(_, leaf)| leaf.slot)
            }
        }
    }

    /// Gives a moved instance its new data and bounds (refitting the tree if it is a leaf).
    pub fn refit(&mut self, at: LeafRef, data: TopLeaf, bounds: &Aabb) {
        match at {
            LeafRef::None => {}
            LeafRef::Tree(i) => self.refit_leaf(i, data, bounds),
            LeafRef::Pending(i) => {
                self.pending[i as usize] =
                    (BvhAabb::new(bounds.min.into(), bounds.max.into()), data);
            }
        }
    }

    /// Whether to rebuild: more additions and removals since the build than
    /// [`MAX_EDITS_BEFORE_REBUILD`] or than a sixteenth of the leaves (so small trees rebuild
    /// at once, large ones absorb a few edits), or refits have degraded the tree.
    pub fn needs_rebuild(&self) -> bool {
        let edits = self.pending.len() + self.dead;
        edits > (self.leaves.len() / 16).min(MAX_EDITS_BEFORE_REBUILD) || self.degraded()
    }

    /// Whether refits have degraded the tree enough to rebuild it (see [`REBUILD_COST_RATIO`]).
    pub fn degraded(&self) -> bool {
        self.cost > f64::from(REBUILD_COST_RATIO) * self.built_cost
    }

    /// The cost now relative to the cost right after the last build (1 after a build).
    pub fn cost_ratio(&self) -> f64 {
        if self.built_cost > 0.0 {
            self.cost / self.built_cost
        } else {
            1.0
        }
    }

    /// Gives `leaf` its instance's new data and bounds and refits its ancestors, stopping at
    /// the first whose box does not change.
    pub fn refit_leaf(&mut self, leaf: u32, data: TopLeaf, bounds: &Aabb) {
        self.leaves[leaf as usize] = data;
        let (mut node, lane) = self.leaf_lanes[leaf as usize];
        self.nodes[node as usize].set_lane(
            lane as usize,
            &BvhAabb::new(bounds.min.into(), bounds.max.into()),
        );
        loop {
            let (parent, parent_lane) = self.parents[node as usize];
            if parent == NO_PARENT {
                break;
            }
            let fitted = self.nodes[node as usize].bounds();
            let old = self.nodes[parent as usize].lane(parent_lane as usize);
            if fitted == old {
                break;
            }
            self.cost += f64::from(fitted.half_area()) - f64::from(old.half_area());
            self.nodes[parent as usize].set_lane(parent_lane as usize, &fitted);
            node = parent;
        }
    }

    /// Visits the pending entries, then, nearest box first, every leaf whose box the ray enters
    /// at a parameter no greater than the current bound (plus [`TIE_SLACK`]).
    /// `leaf(leaf data, bound)` returns the new bound; returning a bound below `ray.tmin` ends
    /// the traversal.
    #[inline]
    pub fn traverse_ray(
        &self,
        ray: &BvhRay,
        mut bound: f32,
        mut leaf: impl FnMut(&TopLeaf, f32) -> f32,
    ) {
        let mut limit = reach(bound);
        for (b, data) in &self.pending {
            if b.intersect_ray(ray) <= limit {
                bound = leaf(data, bound);
                if bound < ray.tmin {
                    return;
                }
                limit = reach(bound);
            }
        }
        if self.nodes.is_empty() {
            return;
        }
        let simd = SimdRay::new(ray);
        // Taken out of the thread's slot and put back, so a re-entrant probe (from a leaf
        // callback) simply gets a fresh stack.
        let mut stack = TRAVERSAL_STACK.take();
        stack.clear();
        let mut touch = 0u32;
        'walk: {
            // Entries are (child, entry parameter): a node index, or a leaf index with LEAF_BIT.
            // The nearest child of a node is taken next without going through the stack.
            let mut next = Some(0u32);
            loop {
                let child = match next.take() {
                    Some(child) => child,
                    None => loop {
                        let Some((child, entry)) = stack.pop() else {
                            break 'walk;
                        };
                        if entry <= limit {
                            break child;
                        }
                    },
                };
                if child & LEAF_BIT != 0 {
                    bound = leaf(&self.leaves[(child & !LEAF_BIT) as usize], bound);
                    if bound < ray.tmin {
                        break 'walk;
                    }
                    limit = reach(bound);
                    continue;
                }
                let node = &self.nodes[child as usize];
                let (enter, mut mask) = node.intersect(&simd, limit);
                // The entered children, nearest first (at most four: insertion sort, stable, so
                // boxes entered at the same parameter keep lane order).
                let enter = enter.to_array();
                let mut order = [(0.0f32, 0u32); WIDTH];
                let mut count = 0;
                while mask != 0 {
                    let lane = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let item = (enter[lane], node.child[lane]);
                    // Touch what the child will need when it is taken: the load starts now,
                    // and nothing waits for it until then.
                    touch = touch.wrapping_add(if item.1 & LEAF_BIT != 0 {
                        self.leaves[(item.1 & !LEAF_BIT) as usize].root
                    } else {
                        // Both cache lines of the node.
                        let next = &self.nodes[item.1 as usize];
                        next.lanes ^ next.min_x[0].to_bits()
                    });
                    let mut at = count;
                    while at > 0 && order[at - 1].0 > item.0 {
                        order[at] = order[at - 1];
                        at -= 1;
                    }
                    order[at] = item;
                    count += 1;
                }
                if count > 0 {
                    // The others onto the stack, farthest first; the nearest next.
                    for &(t, child) in order[1..count].iter().rev() {
                        stack.push((child, t));
                    }
                    next = Some(order[0].1);
                }
            }
        }
        TRAVERSAL_STACK.set(stack);
        std::hint::black_box(touch);
    }

    /// Calls `leaf(slot index)` for every live leaf and pending entry whose box meets the box
    /// `[lo, hi]`.
    pub fn box_traverse(&self, lo: Vec3A, hi: Vec3A, mut leaf: impl FnMut(u32)) {
        for (b, data) in &self.pending {
            if b.min.cmple(hi).all() && b.max.cmpge(lo).all() {
                leaf(data.slot);
            }
        }
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = vec![0u32];
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index as usize];
            let mut mask = node.meeting(lo, hi);
            while mask != 0 {
                let lane = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let child = node.child[lane];
                if child & LEAF_BIT != 0 {
                    let slot = self.leaves[(child & !LEAF_BIT) as usize].slot;
                    if slot != DEAD_SLOT {
                        leaf(slot);
                    }
                } else {
                    stack.push(child);
                }
            }
        }
    }

    /// Calls `leaf(slot index)` for every live leaf and pending entry whose box holds `point`.
    pub fn point_traverse(&self, point: Vec3A, mut leaf: impl FnMut(u32)) {
        for (b, data) in &self.pending {
            if b.contains_point(point) {
                leaf(data.slot);
            }
        }
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = vec![0u32];
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index as usize];
            let mut mask = node.holding(point);
            while mask != 0 {
                let lane = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let child = node.child[lane];
                if child & LEAF_BIT != 0 {
                    let slot = self.leaves[(child & !LEAF_BIT) as usize].slot;
                    if slot != DEAD_SLOT {
                        leaf(slot);
                    }
                } else {
                    stack.push(child);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;

    fn leaf(slot: u32) -> TopLeaf {
        let handle = InstanceSlot {
            index: slot,
            generation: 0,
        };
        TopLeaf::new(
            &Affine3A::IDENTITY,
            &Affine3A::IDENTITY,
            (0, Vec3::ZERO),
            slot,
            handle,
        )
    }

    /// Every leaf is reachable once, every lane box holds its subtree, and refits keep it so.
    #[test]
    fn the_four_wide_tree_holds_every_leaf_and_refits_tightly() {
        let entries: Vec<(TopLeaf, Aabb)> = (0..300)
            .map(|i| {
                let p = Vec3::new((i % 17) as f32, (i / 17) as f32 * 1.5, (i % 5) as f32);
                (leaf(i), Aabb::from_corners(p, p + Vec3::splat(0.8)))
            })
            .collect();
        let (mut top, leaf_of) = TopLevel::build(&entries);
        assert_eq!(top.leaf_count(), 300);
        let check = |top: &TopLevel, boxes: &[Aabb]| {
            let mut seen = vec![0; boxes.len()];
            // Returns the union of the subtree's leaf boxes.
            fn walk(top: &TopLevel, index: u32, boxes: &[Aabb], seen: &mut [u32]) -> BvhAabb {
                let node = &top.nodes[index as usize];
                let mut all = BvhAabb::empty();
                for lane in 0..WIDTH {
                    if node.lanes & (1 << lane) == 0 {
                        continue;
                    }
                    let child = node.child[lane];
                    let sub = if child & LEAF_BIT != 0 {
                        let slot = top.leaves[(child & !LEAF_BIT) as usize].slot as usize;
                        seen[slot] += 1;
                        BvhAabb::new(boxes[slot].min.into(), boxes[slot].max.into())
                    } else {
                        assert_eq!(top.parents[child as usize], (index, lane as u8));
                        walk(top, child, boxes, seen)
                    };
                    assert_eq!(node.lane(lane), sub, "lane box is not tight");
                    all = all.union(&sub);
                }
                all
            }
            walk(top, 0, boxes, &mut seen);
            assert!(seen.iter().all(|&n| n == 1));
        };
        let mut boxes: Vec<Aabb> = entries.iter().map(|e| e.1).collect();
        check(&top, &boxes);
        for i in (0..300).step_by(7) {
            let b = Aabb::from_corners(
                Vec3::splat(i as f32 * 0.1),
                Vec3::splat(i as f32 * 0.1 + 2.0),
            );
            boxes[i] = b;
            top.refit_leaf(leaf_of[i], leaf(i as u32), &b);
        }
        check(&top, &boxes);
        assert!(top.cost_ratio() > 1.0);
    }
}
