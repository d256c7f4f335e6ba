//! `solid` (issue: collision-checked dragging; thesis §3.2.6 "a more or less accurate
//! pseudo-physical collision detection mechanism … added to the collection of association
//! procedures", §4.2.3): the manipulated object stops at contact instead of passing through
//! other objects.
//!
//! The motion the chain has made so far (grab pose → current pose) is taken as one rigid
//! motion over t ∈ [0, 1] — a rotation about the object's bounds centre and the translation of
//! that centre — and advanced conservatively (`walkedit_engine::physics::advance`) against the
//! convex pieces of every placed object whose box meets the swept box, keeping at least
//! [`CLEARANCE`]; the object takes the pose at the largest safe t. Objects it already touches
//! at grab time (within [`TOUCHING`]: what it stands on, what it leans against) are left out, so
//! it slides along them rather than jamming; what touched and the pairs' warm-start caches are
//! kept in the scratch for the manipulation, so each pair's grab-time distance is computed once. Structure is left to `stop-at-wall`; a motion that
//! changes the object's scale is not checked. Put `solid` last in a chain so it checks the
//! whole motion; the editor appends it to every manipulated object's chain while
//! `option.collision=on`.

use std::collections::BTreeMap;

use glam::{Affine3A, Vec3};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::advance::{advance_among, Obstacle, RigidMotion};
use walkedit_engine::physics::gjk::{object_distance, PairCache};

use crate::association::{Adp, Association, Links, Probe, Scratch};

/// The gap kept to what the object stops at, metres.
pub const CLEARANCE: f32 = 1e-3;
/// Objects within this distance at grab time count as touching and are not obstacles.
pub const TOUCHING: f32 = 5e-3;

/// Per manipulation, each object met: whether it touched the manipulated object at grab time,
/// and the pair's warm-start cache.
#[derive(Default)]
struct Known(BTreeMap<usize, (bool, PairCache)>);

/// The `solid` association.
#[derive(Clone, Copy, Debug, Default)]
pub struct Solid;

/// The rigid motion from `start` to `end` about the centre `c0` of the object at `start`, or
/// `None` when the map between them is not rigid (a scale changed).
fn rigid_motion(start: Affine3A, end: Affine3A, c0: Vec3) -> Option<RigidMotion> {
    let m = end * start.inverse();
    let (scale, rotation, _) = m.to_scale_rotation_translation();
    if !scale.abs_diff_eq(Vec3::ONE, 1e-4) {
        return None;
    }
    let c1 = m.transform_point3(c0);
    Some(RigidMotion {
        start,
        centre: c0,
        linear: c1 - c0,
        angular: rotation.to_scaled_axis(),
    })
}

impl Association for Solid {
    fn name(&self) -> &'static str {
        "solid"
    }

    fn associate(&self, adp: &mut Adp, probe: &Probe, scratch: &mut Scratch) -> Links {
        let start = adp.initial_placement();
        let end = adp.placement();
        if start == end {
            return Links::none();
        }
        let db = probe.db();
        let Some(instance) = db.instances.get(adp.object()) else {
            return Links::none();
        };
        let pieces = &db.classes[instance.class].physics.pieces;
        let local = adp.local_bounds();
        let c0 = start.transform_point3(local.center());
        let Some(motion) = rigid_motion(start, end, c0) else {
            return Links::none();
        };
        let swept = local.transformed(&start).union(local.transformed(&end));
        let reach =
            Aabb::from_corners(swept.min - Vec3::splat(0.05), swept.max + Vec3::splat(0.05));
        // What each object met is to this manipulation: touching at grab time or not, and the
        // warm-start cache of the pair, kept from frame to frame.
        let known = scratch.get_or_insert_with(Known::default);
        let mut in_way = Vec::new();
        for (i, other) in db.instances.iter().enumerate() {
            if probe.is_moving(i) || !other.bounds.overlaps(&reach, 0.0) || !probe.is_tangible(i) {
                continue;
            }
            let (touching, _) = known.0.entry(i).or_insert_with(|| {
                let theirs = &db.classes[other.class].physics.pieces;
                let mut cache = PairCache::new(pieces.len(), theirs.len());
                let touching =
                    object_distance(pieces, &start, theirs, &other.placement, &mut cache)
                        .is_none_or(|c| c.closest.distance < TOUCHING);
                (touching, cache)
            });
            if !*touching {
                in_way.push(i);
            }
        }
        if in_way.is_empty() {
            return Links::none();
        }
        let mut obstacles: Vec<Obstacle<'_>> = known
            .0
            .iter_mut()
            .filter(|(i, _)| in_way.binary_search(i).is_ok())
            .map(|(i, (_, cache))| Obstacle {
                pieces: &db.classes[db.instances[*i].class].physics.pieces,
                pose: db.instances[*i].placement,
                cache,
            })
            .collect();
        let contact = advance_among(pieces, &motion, &mut obstacles, 1.0, CLEARANCE);
        if contact.t < 1.0 {
            let stop = motion.pose_at(contact.t);
            adp.apply(stop * end.inverse());
        }
        Links::none()
    }
}
