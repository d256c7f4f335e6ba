//! `solid` (issue: collision-checked dragging; thesis §3.2.6 "a more or less accurate
//! pseudo-physical collision detection mechanism … added to the collection of association
//! procedures", §4.2.3): the manipulated object and its whole group stop at contact instead of
//! passing through other objects or the structure.
//!
//! # The motion
//! The motion the chain has made so far (grab pose → current pose of the focal object) is taken
//! as one rigid motion over t ∈ [0, 1]: a rotation about the focal object's bounds centre at
//! grab time and the translation of that centre. Every member of the moving group makes the
//! same rigid motion from its own grab pose (the group's poses are always `motion × grab`), so
//! each member is swept from its grab pose and the group stops at the first contact of any
//! member: the largest t at which no member has entered anything. A member's grab pose is its
//! pose when `solid` first sees it moving (the first frame, or the frame after a late member
//! joined — before the group's motion is applied to it).
//!
//! # What is in the way
//! Per member, the box its pieces sweep (for a rotation, the box of the swept bounding sphere)
//! is asked of the spatial index ([`walkedit_engine::spatial::SpatialIndex::overlapping`]) for
//! the objects whose bounds meet it — not moving, not stowed — and of the structure's grid
//! ([`walkedit_engine::physics::structure::ConvexStructure::meeting`]) for the convex pieces
//! of walls, slabs, stairs and shafts. The obstacles' placed pieces are built once per
//! manipulation and kept in the scratch.
//!
//! # Touching is allowed, entering is not
//! Each pair of pieces is tested by the swept separating-axis test
//! ([`walkedit_engine::physics::sweep::first_penetration`]): the pair may touch, and may
//! overlap by at most [`DEPTH`] (or by what it already overlapped at grab, if more), but never
//! more. This is what replaces the old rule "leave out what touches at grab time": a crate
//! standing on the floor slides along it and lifts off it freely (on the floor's normal the
//! overlap never grows), but a crate pushed sideways into the block it leans on stops at once,
//! and a crate slid from one slab triangle onto the next (touching the new one only when it
//! reaches it) carries on. Conservative advancement with a separation ε
//! ([`walkedit_engine::physics::advance`]) would jam at every resting contact; the swept test
//! needs no ε.
//!
//! Every frame re-plans the motion from the grab pose, so each pair of pieces starts from the
//! same place frame after frame: for a translation (or a small turn) the pair's candidate axes
//! and both projections on them ([`PairAxes`]) are built when the pair first comes within
//! reach and kept for the manipulation, and a frame costs one dot product per axis (the thesis
//! keeps the closest features of every linked pair for the same reason, §4.2.2).
//!
//! A motion that changes the object's scale is not checked; elevator cars are not obstacles.
//! `stop-at-wall` is independent of this. Put `solid` last in a chain so it checks the whole
//! motion; the editor appends it to every manipulated object's chain while
//! `option.collision=on`.

use std::collections::BTreeMap;

use glam::{Affine3A, Vec3};
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::advance::RigidMotion;
pub use walkedit_engine::physics::sweep::DEPTH;
use walkedit_engine::physics::sweep::{first_penetration_cached, PairAxes, PlacedPiece};

use crate::association::{Adp, Association, Links, Probe, Scratch};

/// Per manipulation: the placed pieces of each group member at its grab pose and of each
/// obstacle met (objects and structure pieces), built once.
#[derive(Default)]
struct Known {
    members: BTreeMap<usize, Vec<PlacedPiece>>,
    objects: BTreeMap<usize, Vec<PlacedPiece>>,
    structure: BTreeMap<usize, PlacedPiece>,
    axes: BTreeMap<PairKey, Vec<Option<PairAxes>>>,
}

/// A member and an obstacle: (member, obstacle kind — 0 object, 1 structure piece —, obstacle);
/// its axes are kept per pair of their pieces, the member's piece major.
type PairKey = (usize, u8, usize);

/// The `solid` association.
#[derive(Clone, Copy, Debug, Default)]
pub struct Solid;

/// The rigid motion from `start` to `end` about the centre `c0` of the object at `start`, or
/// `None` when the map between them is not rigid (a scale changed).
fn rigid_motion(start: Affine3A, end: Affine3A, c0: Vec3) -> Option<RigidMotion> {
    let m = end * start.inverse();
    let (scale, rotation, _) = m.to_scale_rotation_translation();
    if !scale.abs_diff_eq(Vec3::ONE, 1e-4) || !m.is_finite() {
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

/// The placed pieces of instance `object` at `pose`.
fn placed(db: &WorldDb, object: usize, pose: &Affine3A) -> Vec<PlacedPiece> {
    db.instances.get(object).map_or_else(Vec::new, |inst| {
        db.classes[inst.class]
            .physics
            .pieces
            .iter()
            .map(|p| PlacedPiece::new(p, pose))
            .collect()
    })
}

/// The farthest vertex of `piece` from `centre`.
fn radius(piece: &PlacedPiece, centre: Vec3) -> f32 {
    piece
        .vertices
        .iter()
        .map(|v| v.distance(centre))
        .fold(0.0, f32::max)
}

/// The box `piece` sweeps along `motion` over [0, `t`] (for a rotation, that of its swept
/// bounding sphere about the motion's centre).
fn swept_box(piece: &PlacedPiece, motion: &RigidMotion, radius: f32, t: f32) -> Aabb {
    if motion.angular == Vec3::ZERO {
        let moved = Aabb::from_corners(
            piece.bounds.min + motion.linear * t,
            piece.bounds.max + motion.linear * t,
        );
        piece.bounds.union(moved)
    } else {
        let (c0, c1) = (motion.centre, motion.centre + motion.linear * t);
        Aabb::from_corners(
            c0.min(c1) - Vec3::splat(radius),
            c0.max(c1) + Vec3::splat(radius),
        )
    }
}

/// The first time in `[0, t_max]` at which a member of the group, each moving along `motion`
/// from its grab pose (`members`, its placed pieces), enters an obstacle: an object that is
/// not moving (placed pieces cached in `objects`) or a structure piece (in `structure`).
fn first_contact<'m>(
    probe: &Probe,
    members: impl Iterator<Item = (usize, &'m Vec<PlacedPiece>)>,
    objects: &mut BTreeMap<usize, Vec<PlacedPiece>>,
    structure: &mut BTreeMap<usize, PlacedPiece>,
    axes: &mut BTreeMap<PairKey, Vec<Option<PairAxes>>>,
    motion: &RigidMotion,
    t_max: f32,
) -> f32 {
    let db = probe.db();
    let mut t = t_max;
    for (m, pieces) in members {
        if t <= 0.0 {
            return 0.0;
        }
        let radii: Vec<f32> = pieces.iter().map(|p| radius(p, motion.centre)).collect();
        let reach = pieces.iter().zip(&radii).fold(Aabb::EMPTY, |b, (p, &r)| {
            b.union(swept_box(p, motion, r, t))
        });
        for id in db.spatial.overlapping(&reach) {
            let ProbeTarget::Object(o) = ProbeTarget::from_id(id) else {
                continue;
            };
            if probe.is_moving(o) || !probe.is_tangible(o) {
                continue;
            }
            let theirs = objects
                .entry(o)
                .or_insert_with(|| placed(db, o, &db.instances[o].placement));
            let n = theirs.len();
            let pairs = axes.entry((m, 0, o)).or_default();
            pairs.resize(pieces.len() * n, None);
            for (i, piece) in pieces.iter().enumerate() {
                for (j, b) in theirs.iter().enumerate() {
                    let pair = &mut pairs[i * n + j];
                    t = first_penetration_cached(piece, motion, radii[i], b, t, pair).t;
                }
            }
        }
        for s in db.convex_structure.meeting(&reach, 0.0) {
            let b = structure.entry(s).or_insert_with(|| {
                PlacedPiece::new(&db.convex_structure.solids[s].piece, &Affine3A::IDENTITY)
            });
            let pairs = axes.entry((m, 1, s)).or_default();
            pairs.resize(pieces.len(), None);
            for (i, piece) in pieces.iter().enumerate() {
                t = first_penetration_cached(piece, motion, radii[i], b, t, &mut pairs[i]).t;
            }
        }
    }
    t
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
        let focal = adp.object();
        if focal >= db.instances.len() {
            return Links::none();
        }
        let local = adp.local_bounds();
        let c0 = start.transform_point3(local.center());
        let Some(motion) = rigid_motion(start, end, c0) else {
            return Links::none();
        };
        let known = scratch.get_or_insert_with(Known::default);
        known
            .members
            .entry(focal)
            .or_insert_with(|| placed(db, focal, &start));
        for &m in probe.moving() {
            if m < db.instances.len() {
                known
                    .members
                    .entry(m)
                    .or_insert_with(|| placed(db, m, &db.instances[m].placement));
            }
        }
        let Known {
            members,
            objects,
            structure,
            axes,
        } = known;
        // Members that left the group (none do today) are not checked.
        let moving = members
            .iter()
            .filter(|(m, _)| **m == focal || probe.is_moving(**m))
            .map(|(m, p)| (*m, p));
        let t = first_contact(probe, moving, objects, structure, axes, &motion, 1.0);
        if t < 1.0 {
            let stop = motion.pose_at(t);
            adp.apply(stop * end.inverse());
        }
        Links::none()
    }
}
