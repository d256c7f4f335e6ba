//! The probes: first hit of a ray, whether anything blocks a segment, and which instances'
//! bounds hold a point.

use glam::{Vec3, Vec3A};
use obvhs::{cwbvh::Traversal, ray::Ray as BvhRay};

use super::class_bvh::{bvh_ray, Closest, NO_ROOT};
use super::{Hit, InstanceSlot, SpatialIndex};
use crate::geom::{Aabb, Ray};

/// The smallest ray parameter at which a hit counts (`obvhs` clamps `CwBvh` node entry to this,
/// whatever the ray's `tmin`). For a unit direction it is a tenth of a millimetre.
pub const MIN_T: f32 = 1e-4;

/// How far short of its target (in metres) [`SpatialIndex::visible`] stops looking for
/// blockers, so the surface the target lies on does not hide it.
pub const VISIBLE_TARGET_EPSILON: f32 = 1e-3;

/// An exclusion that excludes nothing.
#[must_use]
pub fn exclude_none(_id: u32) -> bool {
    false
}

/// The world ray as `obvhs` takes it, if the probe can hit anything at all.
fn world_ray(ray: &Ray, t_max: f32) -> Option<(BvhRay, f32)> {
    let t_max = t_max.min(f32::MAX);
    let usable = t_max >= MIN_T
        && ray.origin.is_finite()
        && ray.direction.is_finite()
        && ray.direction != Vec3::ZERO;
    usable.then(|| {
        (
            bvh_ray(ray.origin.into(), ray.direction.into(), MIN_T, t_max),
            t_max,
        )
    })
}

impl SpatialIndex {
    /// The first surface `ray` meets with `MIN_T ≤ t ≤ t_max`, over enabled instances whose id
    /// `exclude` refuses; ties are broken by the smaller id (then slot, then triangle).
    ///
    /// The direction need not be unit length; `t` is in its units. Call [`update`](Self::update)
    /// after edits, before probing.
    #[must_use]
    pub fn first_hit(&self, ray: &Ray, t_max: f32, exclude: &dyn Fn(u32) -> bool) -> Option<Hit> {
        debug_assert!(self.is_up_to_date(), "probe before SpatialIndex::update");
        let (world, t_max) = world_ray(ray, t_max)?;
        let mut best = Closest::none(t_max);
        let mut best_leaf = None;
        let mut state = Traversal::default();
        self.top.traverse_ray(&world, t_max, |leaf, _| {
            if leaf.root != NO_ROOT && !exclude(leaf.id) {
                let local = leaf.local_ray(&world, best.t);
                self.arena.closest_hit(
                    leaf.root,
                    &local,
                    (leaf.id, leaf.slot),
                    &mut best,
                    &mut state,
                );
                if best.slot == leaf.slot {
                    best_leaf = Some(*leaf);
                }
            }
            best.t
        });
        let leaf = best_leaf.filter(|_| best.found())?;
        // Normals transform by the inverse transpose of world-from-local.
        let normal = Vec3::from(leaf.inverse_linear().transpose() * best.local_normal);
        let mut normal = normal.normalize_or_zero();
        if normal.dot(ray.direction) > 0.0 {
            normal = -normal;
        }
        Some(Hit {
            id: leaf.id,
            slot: leaf.handle(),
            t: best.t,
            point: ray.at(best.t),
            normal,
            triangle: best.triangle,
        })
    }

    /// Whether `ray` meets any surface with `MIN_T ≤ t ≤ t_max` on an enabled instance whose id
    /// `exclude` refuses. Stops at the first one found.
    #[must_use]
    pub fn any_hit(&self, ray: &Ray, t_max: f32, exclude: &dyn Fn(u32) -> bool) -> bool {
        debug_assert!(self.is_up_to_date(), "probe before SpatialIndex::update");
        let Some((world, t_max)) = world_ray(ray, t_max) else {
            return false;
        };
        let mut hit = false;
        let mut state = Traversal::default();
        self.top.traverse_ray(&world, t_max, |leaf, bound| {
            if leaf.root != NO_ROOT && !exclude(leaf.id) {
                let local = leaf.local_ray(&world, t_max);
                if self.arena.any_hit(leaf.root, &local, &mut state) {
                    hit = true;
                    return f32::NEG_INFINITY;
                }
            }
            bound
        });
        hit
    }

    /// Whether `point` can be seen from `eye`: no surface of an enabled, non-excluded instance
    /// lies strictly between them, ignoring the last [`VISIBLE_TARGET_EPSILON`] metres before
    /// the target (where the target's own surface is).
    #[must_use]
    pub fn visible(&self, eye: Vec3, point: Vec3, exclude: &dyn Fn(u32) -> bool) -> bool {
        let d = point - eye;
        let len = d.length();
        if len <= VISIBLE_TARGET_EPSILON {
            return true;
        }
        !self.any_hit(
            &Ray::new(eye, d),
            1.0 - VISIBLE_TARGET_EPSILON / len,
            exclude,
        )
    }

    /// The ids of enabled instances whose world bounds hold `point` (boundary included),
    /// smallest bounds volume first, ties by id (then slot).
    #[must_use]
    pub fn containing(&self, point: Vec3) -> Vec<u32> {
        self.containing_slots(point)
            .into_iter()
            .map(|slot| self.instances.at(slot.index).id)
            .collect()
    }

    /// The slots of [`containing`](Self::containing), in the same order.
    #[must_use]
    pub fn containing_slots(&self, point: Vec3) -> Vec<InstanceSlot> {
        debug_assert!(self.is_up_to_date(), "probe before SpatialIndex::update");
        let mut found = Vec::new();
        self.top.point_traverse(Vec3A::from(point), |slot| {
            let inst = self.instances.at(slot);
            if inst.enabled && inst.bounds.contains(point) {
                found.push((inst.bounds.volume(), inst.id, slot));
            }
        });
        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        found
            .into_iter()
            .map(|(_, _, slot)| self.instances.handle(slot))
            .collect()
    }

    /// The ids of enabled instances whose world bounds meet `query` (boundary included),
    /// ascending.
    #[must_use]
    pub fn overlapping(&self, query: &Aabb) -> Vec<u32> {
        debug_assert!(self.is_up_to_date(), "probe before SpatialIndex::update");
        let mut found = Vec::new();
        if query.is_empty() {
            return found;
        }
        self.top
            .box_traverse(Vec3A::from(query.min), Vec3A::from(query.max), |slot| {
                let inst = self.instances.at(slot);
                if inst.enabled && inst.bounds.overlaps(query, 0.0) {
                    found.push(inst.id);
                }
            });
        found.sort_unstable();
        found.dedup();
        found
    }
}
