//! The spatial index: ray and point probes over every object and structure piece of the world.
//!
//! # Design (DESIGN §7, §5)
//!
//! Two levels of bounding volume hierarchies, both built by `obvhs`:
//!
//! - **One BVH per class mesh** ([`ClassBvh`], in the class's local coordinates), built once when
//!   the class is added: an `obvhs` `CwBvh` (compressed eight-wide, the fast traversal format; it
//!   cannot be refitted, which static class meshes never need). All classes' nodes and
//!   triangles live in one arena, triangles in BVH order as a corner and two edges. Structure
//!   pieces (walls, slabs, stairs) are meshes already in world coordinates: simply classes whose
//!   one instance has the identity placement. Small meshes (≤ 64 triangles) that are copies of
//!   each other up to a translation (to a millionth of their size) share one BVH, so the
//!   repeated walls of a building cost one BVH.
//! - **One top-level BVH over instances**, one instance per leaf, whose boxes are the instances'
//!   world bounds: the class bounds transformed by the instance's placement (an `Affine3A`,
//!   world from local; rotation, non-uniform scale and mirroring are all allowed). `obvhs`
//!   builds it as a `Bvh2`, which is then collapsed into a four-wide tree of our own layout for
//!   traversal and refit (see `top_level.rs` for why).
//!
//! A ray probe walks the top level nearest box first; at each instance leaf it transforms the ray
//! into the instance's local space with the stored inverse placement (taking the translation off
//! before the linear part, which keeps far-from-origin rays precise), **keeping the direction
//! unnormalised**, so the ray parameter `t` of a local hit is the same `t` in world space and hits
//! of different instances compare directly. The first hit is exact: the smallest `t` over all
//! enabled, non-excluded instances, ties broken by instance id, then slot, then triangle index, so
//! the answer does not depend on the shape of either tree (refit and rebuild give the same hits).
//!
//! Hits count from [`MIN_T`] (`1e-4` in ray-parameter units): `obvhs` clamps the entry distance of
//! `CwBvh` nodes to `1e-4` whatever the ray's `tmin`, so nearer hits could not be found reliably;
//! the brute-force reference in [`reference`](mod@reference) uses the same range. (A second `obvhs` trap: a
//! `-0.0` direction component makes `CwBvh` nodes miss rays they should hit, because the octant
//! is taken from `d < 0` and the inverse from the sign bit; directions are cleaned first.)
//!
//! # Edits and [`SpatialIndex::update`]
//!
//! Edits ([`SpatialIndex::add_instance`], [`SpatialIndex::set_placement`],
//! [`SpatialIndex::remove_instance`]) change the instance records at once; [`SpatialIndex::update`]
//! (the `sync_spatial` system, once a frame) brings the top level up to date, and probes must not
//! be asked in between (checked in debug builds). The policy:
//!
//! - moved instances → **refit**: each moved leaf gets its new box and its ancestors are re-fitted
//!   bottom-up (stopping where a box no longer changes);
//! - added instances → a **pending list** that every probe tests one by one; removed instances →
//!   a **dead leaf** that every probe skips. Neither touches the tree;
//! - **rebuild** (~60 ms for 14,000 instances with the thorough build chosen for fast probes; see
//!   `docs/benchmarks.md`) when
//!   additions plus removals since the last rebuild exceed [`MAX_EDITS_BEFORE_REBUILD`] or a
//!   sixteenth of the leaves (small indexes rebuild at once), or when refits have grown the tree's
//!   cost (the summed half surface area of its inner boxes) past [`REBUILD_COST_RATIO`] times its
//!   cost right after the last rebuild: far moves leave loose boxes that every later probe pays
//!   for. [`SpatialIndex::rebuild`] forces one (after loading a scene, say);
//! - enabling or disabling an instance (stowing it in the knapsack) takes effect at once and
//!   changes nothing in the trees: disabled instances stay and are skipped by every probe.
//!
//! Everything is deterministic: slots are reused last-freed first, the top level is built from the
//! live slots in slot order, and no hash-map order is observable (the BVH-sharing table is only
//! looked up).

mod class_bvh;
mod error;
mod handles;
mod hit;
mod index;
mod instances;
mod probe;
pub mod reference;
mod top_level;

pub use class_bvh::ClassBvh;
pub use error::SpatialError;
pub use handles::{ClassId, InstanceSlot};
pub use hit::Hit;
pub use index::{SpatialIndex, UpdateKind};
pub use probe::{exclude_none, MIN_T, VISIBLE_TARGET_EPSILON};
pub use top_level::{MAX_EDITS_BEFORE_REBUILD, REBUILD_COST_RATIO};
