//! Brute-force answers to the probes, for tests and benchmark sanity checks: every triangle of
//! every instance, moved into world space (relative to the ray's origin) and tested with
//! [`geom::ray_triangle`], with the same rules (range `[MIN_T, t_max]`, ties by id, slot,
//! triangle) as the index.
//!
//! These read the instance records directly, so they do not need
//! [`SpatialIndex::update`]; they are slow (linear in all instance triangles).

use glam::Vec3;

use super::class_bvh::Closest;
use super::{Hit, SpatialIndex, MIN_T, VISIBLE_TARGET_EPSILON};
use crate::geom::{self, Ray};

/// [`SpatialIndex::first_hit`] by testing every triangle.
#[must_use]
pub fn brute_force_first_hit(
    index: &SpatialIndex,
    ray: &Ray,
    t_max: f32,
    exclude: &dyn Fn(u32) -> bool,
) -> Option<Hit> {
    let t_max = t_max.min(f32::MAX);
    let mut best = Closest::none(t_max);
    let mut best_normal = Vec3::ZERO;
    for (slot, inst) in index.instances.iter() {
        if !inst.enabled || exclude(inst.id) {
            continue;
        }
        let class = &index.classes[inst.class.index()];
        // Corners relative to the ray origin: exact to the instance's own scale far from the
        // world origin (the same ray and triangle, shifted).
        let offset = Vec3::from(inst.placement.translation) - ray.origin;
        let shifted = Ray::new(Vec3::ZERO, ray.direction);
        for i in 0..class.triangle_count() {
            let [a, b, c] = class
                .triangle(i)
                .map(|p| inst.placement.transform_vector3(p) + offset);
            let Some(t) = geom::ray_triangle(&shifted, a, b, c) else {
                continue;
            };
            if (MIN_T..=t_max).contains(&t) && best.beaten_by(t, inst.id, slot.index, i as u32) {
                best.t = t;
                best.id = inst.id;
                best.slot = slot.index;
                best.triangle = i as u32;
                best_normal = (b - a).cross(c - a);
            }
        }
    }
    if !best.found() {
        return None;
    }
    let mut normal = best_normal.normalize_or_zero();
    if normal.dot(ray.direction) > 0.0 {
        normal = -normal;
    }
    Some(Hit {
        id: best.id,
        slot: index.instances.handle(best.slot),
        t: best.t,
        point: ray.at(best.t),
        normal,
        triangle: best.triangle,
    })
}

/// [`SpatialIndex::visible`] by testing every triangle.
#[must_use]
pub fn brute_force_visible(
    index: &SpatialIndex,
    eye: Vec3,
    point: Vec3,
    exclude: &dyn Fn(u32) -> bool,
) -> bool {
    let d = point - eye;
    let len = d.length();
    if len <= VISIBLE_TARGET_EPSILON {
        return true;
    }
    let t_max = 1.0 - VISIBLE_TARGET_EPSILON / len;
    t_max < MIN_T || brute_force_first_hit(index, &Ray::new(eye, d), t_max, exclude).is_none()
}

/// [`SpatialIndex::containing`] by testing every instance's bounds.
#[must_use]
pub fn brute_force_containing(index: &SpatialIndex, point: Vec3) -> Vec<u32> {
    let mut found: Vec<(f32, u32, u32)> = index
        .instances
        .iter()
        .filter(|(_, inst)| inst.enabled && inst.bounds.contains(point))
        .map(|(slot, inst)| (inst.bounds.volume(), inst.id, slot.index))
        .collect();
    found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    found.into_iter().map(|(_, id, _)| id).collect()
}
