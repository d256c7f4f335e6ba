//! The spatial index: ray and point probes over every object and structure piece of the world.
//!
//! # Design (DESIGN §7, §5)
//!
//! Two levels of bounding volume hierarchies, both from `obvhs`:
//!
//! - **One BVH per class mesh** ([`ClassBvh`], in the class's local coordinates), built once when
//!   the class is added. It is an `obvhs` `CwBvh` (a compressed eight-wide BVH, the fast traversal
//!   format; it cannot be refitted, which static class meshes never need). Its triangles are
//!   stored again in BVH order, as a corner and two edges, so traversal reads them sequentially.
//!   Structure pieces (walls, slabs, stairs) are meshes already in world coordinates: they are
//!   simply classes whose one instance has the identity placement.
//! - **One top-level BVH over instances** (`obvhs` `Bvh2`, one instance per leaf), whose leaves are
//!   the instances' world bounds: the class bounds transformed by the instance's placement (an
//!   `Affine3A`, world from local; rotation, non-uniform scale and mirroring are all allowed).
//!
//! A ray probe walks the top level nearest box first; at each instance leaf it transforms the ray
//! into the instance's local space with the stored inverse placement, **keeping the direction
//! unnormalised**, so the ray parameter `t` of a local hit is the same `t` in world space and hits
//! of different instances compare directly. The first hit is exact: the smallest `t` over all
//! enabled, non-excluded instances, ties broken by instance id, then slot, then triangle index, so
//! the answer does not depend on the shape of either tree (refit and rebuild give the same hits).
//!
//! Hits count from [`MIN_T`] (`1e-4` in ray-parameter units): `obvhs` clamps the entry distance of
//! `CwBvh` nodes to `1e-4` whatever the ray's `tmin`, so nearer hits could not be found reliably;
//! the brute-force reference in [`reference`] uses the same range.
//!
//! # Edits and [`SpatialIndex::update`]
//!
//! Edits ([`SpatialIndex::add_instance`], [`SpatialIndex::set_placement`],
//! [`SpatialIndex::remove_instance`]) change the instance records at once and mark the top level
//! out of date; [`SpatialIndex::update`] (the `sync_spatial` system, once a frame) brings it up to
//! date, and probes must not be asked in between (checked in debug builds). The policy:
//!
//! - instances added or removed → **rebuild** the top level (≈ 1 ms for 14,000 instances);
//! - only placements changed → **refit**: each moved leaf gets its new box and its ancestors are
//!   re-fitted bottom-up (stopping where a box no longer changes). The refit tracks the tree's
//!   cost (the summed half surface area of its inner nodes); when that exceeds
//!   [`REBUILD_COST_RATIO`] times the cost right after the last rebuild, the top level is rebuilt
//!   instead, since far moves leave loose boxes that every later probe pays for;
//! - enabling or disabling an instance (stowing it in the knapsack) changes nothing in the trees:
//!   disabled instances stay in the top level and are skipped by every probe.
//!
//! Everything is deterministic: slots are reused last-freed first, the top level is built from the
//! live slots in slot order, and no hash-map order is observable.

mod class_bvh;
mod error;
mod handles;
mod hit;
mod index;
mod instances;
mod probe;
pub mod reference;
pub mod top_level;

pub use class_bvh::ClassBvh;
pub use error::SpatialError;
pub use handles::{ClassId, InstanceSlot};
pub use hit::Hit;
pub use index::{SpatialIndex, UpdateKind};
pub use probe::{exclude_none, MIN_T, VISIBLE_TARGET_EPSILON};
pub use top_level::REBUILD_COST_RATIO;
