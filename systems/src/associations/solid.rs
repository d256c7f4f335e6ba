//! `solid` (issue: collision-checked dragging; thesis §3.2.6 "a more or less accurate
//! pseudo-physical collision detection mechanism … added to the collection of association
//! procedures", §4.2.3): the manipulated object and its whole group stop at contact instead of
//! passing through other objects or the structure.
//!
//! # The motion
//! The motion the chain has made so far (grab pose → current pose of the focal object) is taken
//! as one rigid motion over t ∈ [0, 1]: a rotation about the focal object's bounds centre at
//! grab time (a part on a hinge: about its hinge, so it sweeps its true arc and stops on its
//! joint) and the translation of that centre. Every member of the moving group makes the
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
//! The depth of a pair never grows from drag to drag: a stop at the start is the grab pose
//! itself (the motion exactly the identity), a later stop is placed as the sweep's pose, and
//! the poses the manipulation will commit (`motion × grab`, composed in `f32`) are measured
//! against each obstacle met; if rounding left any pair deeper than its allowance
//! ([`walkedit_engine::physics::sweep::allowance`] of its depth at grab) the group stays at its
//! grab poses this frame.
//!
//! Every frame re-plans the motion from the grab pose, so each pair of pieces starts from the
//! same place frame after frame: for a translation (or a small turn) the pair's candidate axes
//! and both projections on them ([`PairAxes`]) are built when the pair first comes within
//! reach and kept for the manipulation, and a frame costs one dot product per axis (the thesis
//! keeps the closest features of every linked pair for the same reason, §4.2.2).
//!
//! A motion that changes the object's scale is not checked; elevator cars are not obstacles,
//! nor are an articulated object's own body and parts to a part of it (or to it).
//! `stop-at-wall` is independent of this. Put `solid` last in a chain so it checks the whole
//! motion; the editor appends it to every manipulated object's chain while
//! `option.collision=on`.

use std::collections::btree_map::Entry;
use std::collections::BTreeMap;
use std::sync::Arc;

use glam::{Affine3A, Vec3};
use walkedit_ecs::Entity;
use walkedit_engine::database::ProbeTarget;
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::advance::RigidMotion;
use walkedit_engine::physics::pieces::PolyObject;
pub use walkedit_engine::physics::sweep::DEPTH;
use walkedit_engine::physics::sweep::{
    allowance, deeper_than, depth, first_penetration_cached, PairAxes, PlacedPiece,
};

use crate::association::{Adp, Association, Links, Probe, Scratch};
use crate::objects::Objects;

/// A member of the moving group: its grab pose and its placed pieces there.
struct Member {
    grab: Affine3A,
    /// Its body, for its local pieces.
    body: Option<Arc<PolyObject>>,
    pieces: Vec<PlacedPiece>,
}

impl Member {
    /// Object `object` grabbed at `grab`.
    fn new(objects: &Objects<'_>, object: Entity, grab: Affine3A) -> Self {
        Self {
            grab,
            body: objects.body(object).cloned(),
            pieces: placed(objects, object, &grab),
        }
    }
}

/// Per manipulation: each group member at its grab pose and the placed pieces of each
/// obstacle met (objects and structure pieces), built once.
#[derive(Default)]
struct Known {
    members: BTreeMap<Entity, Member>,
    objects: BTreeMap<Entity, Vec<PlacedPiece>>,
    structure: BTreeMap<usize, PlacedPiece>,
    axes: BTreeMap<PairKey, Vec<Option<PairAxes>>>,
    /// The last committed motion checked, with how many members moved, and the verdict: the
    /// same group held at the same stop frame after frame is not measured again (nothing else
    /// moves during a manipulation).
    checked: Option<(Affine3A, usize, bool)>,
}

/// What a member's sweep meets: an object or a structure piece (by its convex solid).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Obstacle {
    Object(Entity),
    Structure(usize),
}

/// A member and an obstacle; its axes are kept per pair of their pieces, the member's piece
/// major.
type PairKey = (Entity, Obstacle);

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

/// The placed pieces of object `object` at `pose`.
fn placed(objects: &Objects<'_>, object: Entity, pose: &Affine3A) -> Vec<PlacedPiece> {
    objects.body(object).map_or_else(Vec::new, |body| {
        body.pieces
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

/// Where the hinge of part `object` is in the world (none for an object on no hinge).
fn hinge_pivot(objects: &Objects<'_>, object: Entity) -> Option<Vec3> {
    let walkedit_engine::scene::JointKind::Hinge { pivot } = objects.joint(object)?.kind else {
        return None;
    };
    let parent = objects.placement(objects.part(object)?.parent)?;
    Some(parent.transform_point3(pivot))
}

/// The objects whose boxes meet `reach` that the group may hit: tangible (the spatial index
/// reports only enabled instances, and a stowed object is disabled there) and not moving.
fn obstacles_meeting<'p>(probe: &'p Probe, reach: &Aabb) -> impl Iterator<Item = Entity> + 'p {
    let entities = probe.entities();
    probe
        .db()
        .spatial
        .overlapping(reach)
        .into_iter()
        .filter_map(move |id| match ProbeTarget::from_id(id) {
            ProbeTarget::Object(o) => entities.of(o),
            _ => None,
        })
        .filter(|&o| !probe.is_moving(o))
}

/// What one member's sweep met: the obstacle objects and the structure pieces whose boxes
/// meet its swept box.
#[derive(Debug, Default)]
struct Met {
    member: Option<Entity>,
    objects: Vec<Entity>,
    structure: Vec<usize>,
}

/// The first time in `[0, t_max]` at which a member of the group, each moving along `motion`
/// from its grab pose (`members`, its placed pieces), enters an obstacle: an object that is
/// not moving (placed pieces cached in `objects`) or a structure piece (in `structure`); with
/// what each member's swept box met, in the order swept.
fn first_contact<'m>(
    probe: &Probe,
    members: impl Iterator<Item = (Entity, &'m Vec<PlacedPiece>)>,
    objects: &mut BTreeMap<Entity, Vec<PlacedPiece>>,
    structure: &mut BTreeMap<usize, PlacedPiece>,
    axes: &mut BTreeMap<PairKey, Vec<Option<PairAxes>>>,
    motion: &RigidMotion,
    t_max: f32,
) -> (f32, Vec<Met>) {
    let db = probe.db();
    let all = probe.objects();
    let mut t = t_max;
    let mut met = Vec::new();
    for (m, pieces) in members {
        if t <= 0.0 {
            return (0.0, met);
        }
        let radii: Vec<f32> = pieces.iter().map(|p| radius(p, motion.centre)).collect();
        let reach = pieces.iter().zip(&radii).fold(Aabb::EMPTY, |b, (p, &r)| {
            b.union(swept_box(p, motion, r, t))
        });
        let mut found = Met {
            member: Some(m),
            ..Met::default()
        };
        // The parts of one object do not collide with it or with each other: a drawer runs in
        // its own carcass.
        let whole = all.whole(m);
        for o in obstacles_meeting(probe, &reach).filter(|&o| all.whole(o) != whole) {
            found.objects.push(o);
            let theirs = objects.entry(o).or_insert_with(|| {
                all.placement(o)
                    .map_or_else(Vec::new, |pose| placed(all, o, &pose))
            });
            let n = theirs.len();
            let pairs = axes.entry((m, Obstacle::Object(o))).or_default();
            pairs.resize(pieces.len() * n, None);
            for (i, piece) in pieces.iter().enumerate() {
                for (j, b) in theirs.iter().enumerate() {
                    let pair = &mut pairs[i * n + j];
                    t = first_penetration_cached(piece, motion, radii[i], b, t, pair).t;
                }
            }
        }
        for s in db.convex_structure.meeting(&reach, 0.0) {
            found.structure.push(s);
            let b = structure.entry(s).or_insert_with(|| {
                PlacedPiece::new(&db.convex_structure.solids[s].piece, &Affine3A::IDENTITY)
            });
            let pairs = axes.entry((m, Obstacle::Structure(s))).or_default();
            pairs.resize(pieces.len(), None);
            for (i, piece) in pieces.iter().enumerate() {
                t = first_penetration_cached(piece, motion, radii[i], b, t, &mut pairs[i]).t;
            }
        }
        met.push(found);
    }
    (t, met)
}

/// Whether every member of the group, at `motion × grab` (its pose as the manipulation commits
/// it), overlaps each obstacle met (`objects`, `structure`) by at most the [`allowance`] of
/// their overlap at grab — measured as the next motion will measure its start. The candidates
/// of each member are what its sweep met this frame (`met`): its committed pose lies inside
/// its swept box, so an obstacle the sweep never met cannot be reached, and no index is asked
/// again. A member the sweep did not reach is not committed (the motion stopped before it).
fn committed_within_allowance<'m>(
    members: impl Iterator<Item = (&'m Entity, &'m Member)>,
    objects: &BTreeMap<Entity, Vec<PlacedPiece>>,
    structure: &BTreeMap<usize, PlacedPiece>,
    met: &[Met],
    motion: Affine3A,
) -> bool {
    for (&m, member) in members {
        let Some(found) = met.iter().find(|f| f.member == Some(m)) else {
            continue;
        };
        if found.objects.is_empty() && found.structure.is_empty() {
            continue;
        }
        let pose = motion * member.grab;
        let Some(body) = &member.body else {
            continue;
        };
        let local = &body.pieces;
        let reaches: Vec<Aabb> = member
            .pieces
            .iter()
            .map(|p| p.bounds.transformed(&motion))
            .collect();
        let reach = reaches.iter().fold(Aabb::EMPTY, |b, r| b.union(*r));
        let near: Vec<&PlacedPiece> = found
            .objects
            .iter()
            .filter_map(|o| objects.get(o))
            .flatten()
            .chain(found.structure.iter().filter_map(|s| structure.get(s)))
            .filter(|b| reach.overlaps(&b.bounds, DEPTH))
            .collect();
        if near.is_empty() {
            continue;
        }
        for ((grabbed, piece), reach) in member.pieces.iter().zip(local).zip(&reaches) {
            let mut end = None;
            for b in near.iter().filter(|b| reach.overlaps(&b.bounds, DEPTH)) {
                let end = end.get_or_insert_with(|| PlacedPiece::new(piece, &pose));
                // Every allowance is at least DEPTH: only a pair deeper than that needs its
                // grab depth.
                if deeper_than(end, b, DEPTH) && deeper_than(end, b, allowance(depth(grabbed, b))) {
                    return false;
                }
            }
        }
    }
    true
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
        let objects = probe.objects();
        let focal = adp.object();
        if objects.class(focal).is_none() {
            return Links::none();
        }
        let local = adp.local_bounds();
        // A part on a hinge turns about its hinge, so the sweep follows the door's arc.
        let c0 =
            hinge_pivot(objects, focal).unwrap_or_else(|| start.transform_point3(local.center()));
        let Some(motion) = rigid_motion(start, end, c0) else {
            return Links::none();
        };
        let known = scratch.get_or_insert_with(Known::default);
        known
            .members
            .entry(focal)
            .or_insert_with(|| Member::new(objects, focal, start));
        for &m in probe.moving() {
            if let Entry::Vacant(member) = known.members.entry(m) {
                if let Some(pose) = objects.placement(m) {
                    member.insert(Member::new(objects, m, pose));
                }
            }
        }
        let Known {
            members,
            objects,
            structure,
            axes,
            checked,
        } = known;
        // Members that left the group (none do today) are not checked.
        let moving = || {
            members
                .iter()
                .filter(|(m, _)| **m == focal || probe.is_moving(**m))
        };
        let swept = moving().map(|(m, member)| (*m, &member.pieces));
        let (t, met) = first_contact(probe, swept, objects, structure, axes, &motion, 1.0);
        // The stop is placed exactly (a stop at the start is the grab pose itself), and the
        // poses the manipulation will commit are checked as they are: f32 rounding of
        // `motion × grab` must not leave a pair deeper than the sweep allowed.
        if t <= 0.0 {
            adp.reset();
        } else if t < 1.0 {
            adp.place(motion.pose_at(t));
        }
        if adp.placement() != start {
            let committed = adp.motion();
            let count = moving().count();
            let within = match *checked {
                Some((motion, n, within)) if motion == committed && n == count => within,
                _ => committed_within_allowance(moving(), objects, structure, &met, committed),
            };
            *checked = Some((committed, count, within));
            if !within {
                adp.reset();
            }
        }
        Links::none()
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use glam::{Affine3A, Quat, Vec3};
    use walkedit_engine::database::load_text;
    use walkedit_engine::generate::rng::Rng;
    use walkedit_engine::physics::sweep::depth;

    use super::{placed, DEPTH};
    use crate::association::{Behavior, DragMode, Manipulation, PointerDrag, Registry};
    use crate::frame::{apply_pending, queue, world_of};
    use crate::objects::Objects;
    use walkedit_ecs::{Entity, World};
    use walkedit_engine::database::ObjectTable;

    /// A plank and a crate far from the origin (where `f32` rounds coordinates to about a
    /// micrometre), both turned by the same odd angle.
    const SCENE: &str = "\
storey ground 0 3
slab 0 0 12 12
box plank 1.2 0.3 0.4
box crate 0.4 0.4 0.4
instance plank1 plank rotate z 73 translate 8.6 3.9 0
instance crate1 crate rotate z 73 translate 2 2 0
";

    /// The deepest overlap of a piece of `a` with a piece of `b` where they stand.
    fn pair_depth(world: &World, a: usize, b: usize) -> f32 {
        let objects = Objects::of_world(world);
        let piece = |o| {
            let e = objects.entity(o).expect("an entity");
            placed(&objects, e, &objects.placement(e).expect("placed"))
        };
        let (pa, pb) = (piece(a), piece(b));
        pa.iter()
            .flat_map(|x| pb.iter().map(move |y| depth(x, y)))
            .fold(f32::NEG_INFINITY, f32::max)
    }

    /// Places objects as `sync_spatial` does: the entities and the indexes.
    fn place(world: &mut World, poses: Vec<(Entity, Affine3A)>) {
        for (object, pose) in poses {
            queue(world, object, pose);
        }
        apply_pending(world);
    }

    #[test]
    fn a_pair_deeper_than_the_allowance_never_ends_a_drag_deeper() {
        let mut world = world_of(load_text(Path::new("depth.walk"), SCENE).expect("scene loads"));
        let objects = Objects::of_world(&world);
        let row = |name: &str| {
            (0..objects.len()).find(|&r| objects.entity(r).is_some_and(|e| objects.name(e) == name))
        };
        let (plank, crate_) = (row("plank1").unwrap_or(1), row("crate1").unwrap_or(0));
        let crate_entity = objects.entity(crate_).expect("an entity");
        // The crate against the plank's east end, 3 allowances deep along the plank.
        let turn = Quat::from_rotation_z(73f32.to_radians());
        let along = turn * Vec3::X;
        let across = turn * Vec3::Y;
        let start = objects.placement_of(plank).expect("placed")
            * Affine3A::from_translation(Vec3::new(0.8 - 3.0 * DEPTH, 0.05, 0.0));
        place(&mut world, vec![(crate_entity, start)]);
        let first = pair_depth(&world, crate_, plank);
        assert!(first > 2.0 * DEPTH, "{first}");
        let registry = Registry::with_builtins();
        let behavior = Behavior {
            relocation: "on-horizontal".into(),
            associations: vec!["solid".into()],
        };
        let mut rng = Rng::new(0xdee9);
        let (mut slid_deep, mut stayed_deep) = (0, 0);
        for drag in 0..300 {
            let objects = Objects::of_world(&world);
            let before = objects.placement_of(crate_).expect("placed");
            let d0 = pair_depth(&world, crate_, plank);
            let grab = before.transform_point3(Vec3::new(0.0, 0.0, 0.4));
            let eye = grab + Vec3::new(0.0, 0.0, 3.0);
            // Where the crate is across the plank's end; slides keep it on the end face.
            let center = |row| objects.bounds_of(row).expect("placed").center();
            let off = (center(crate_) - center(plank)).dot(across);
            let mut manipulation = Manipulation::alone(
                &objects,
                objects.entity(crate_).expect("an entity"),
                grab,
                behavior.clone(),
                DragMode::Translate,
            )
            .expect("a manipulation");
            // Pushed into the plank, slid along its end, now and then pulled a hair away.
            for _ in 0..3 {
                let push = -along * rng.range(0.0, 0.3) * f32::from(rng.chance(0.5));
                let slide = across * (rng.range(-0.1, 0.1) - off);
                let away = along * rng.range(0.0, DEPTH) * f32::from(rng.chance(0.01));
                let target = grab + push + slide + away;
                manipulation.step(&objects, &registry, &PointerDrag::aimed(eye, grab, target));
            }
            let (poses, _) = manipulation.release();
            place(&mut world, poses);
            let d1 = pair_depth(&world, crate_, plank);
            if d0 > DEPTH {
                if Objects::of_world(&world).placement_of(crate_) == Some(before) {
                    stayed_deep += 1;
                } else {
                    slid_deep += 1;
                }
            }
            assert!(d1 <= d0.max(DEPTH), "drag {drag}: {d0:e} -> {d1:e}");
            assert!(d1 <= first, "drag {drag}: {first:e} -> {d1:e}");
        }
        eprintln!("deep: slid {slid_deep}, stayed {stayed_deep}");
        // Still deep at the end: the pair was pushed and slid deep all along.
        assert!(pair_depth(&world, crate_, plank) > DEPTH);
        assert!(
            slid_deep >= 5 && stayed_deep >= 5,
            "deep: slid {slid_deep}, stayed {stayed_deep}"
        );
    }
}
