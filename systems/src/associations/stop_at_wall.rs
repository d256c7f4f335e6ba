//! `stop-at-wall` (thesis §3.2.1: it "forces objects being manipulated to remain within the
//! current view"; DESIGN §5): the manipulated object stays in view and does not pass through
//! structure — walls, slabs, ceilings, stairs, shafts. Other objects do not stop it: objects may
//! pass through one another (thesis §3.2), and a cup must still slide under a table.
//!
//! It adds no motion while neither rule below is broken, so a drag that stays in the room
//! behaves exactly as without it, and the grab pose (no motion at all) is never changed. Two
//! checks, in this order, on the pose the chain has made so far (S0 the selection point at grab
//! time, S now, E the eye):
//!
//! 1. **Path.** Cast a ray from S0 towards S, as far as S plus the reach of the object's world
//!    bounds beyond S in that direction. Take the first structure face F it meets whose plane
//!    the bounds cross (some corner lies behind F's plane, seen from S0); faces the bounds stay
//!    in front of are passed by. Push the object out along F's normal by how far its furthest
//!    corner lies behind the plane, so its bounds end touching F and wholly on the near side.
//!    Only the part of the motion into F is taken away: furniture pushed at a slant slides
//!    along the wall. Repeat from the new pose (at most [`MAX_PUSHES`] faces, e.g. the two
//!    walls of a corner).
//! 2. **Sight line.** If structure lies on the segment from E to S (a hair short of S, so a
//!    face S lies on does not count), S has left the view: move the object back along the
//!    straight path from S towards S0 to the last point from which S is seen. The path is
//!    sampled in [`SIGHT_SAMPLES`] steps from S0 and the first hidden step is refined by
//!    [`SIGHT_REFINEMENTS`] bisections (a few millimetres for a drag of a metre). If S0 itself
//!    is hidden (the view moved since the grab) nothing is done.
//!
//! The path check catches the common case — the cursor runs past the wall of the room the
//! object is in — without moving the object vertically; the sight line catches the rest, such
//! as an object in the next room seen through a door and dragged behind the door's jamb. The
//! probes are single rays through the selection point (as all the thesis's probes are): a wall
//! that only a corner of the object would cross, off the line of S, is not seen.
//!
//! `stop-at-wall` returns no links: the object does not rest on what stopped it. Put it first
//! in a chain (`stop-at-wall pseudo-gravity`): the later procedures then probe from the stopped
//! pose. After `pseudo-gravity` the object still ends in front of the wall, but gravity has
//! already probed from inside the wall and may have linked the object to it.

use glam::Vec3;

use super::gravity::extreme;
use crate::association::{Adp, Association, Links, Probe, ProbeHit, Scratch, TargetKind};

/// The most structure faces the path check pushes the object out of.
pub const MAX_PUSHES: usize = 4;
/// The steps the sight-line check samples the path in.
pub const SIGHT_SAMPLES: usize = 16;
/// The bisections refining the last visible sample.
pub const SIGHT_REFINEMENTS: usize = 10;
/// The most faces a probe passes by before giving up.
const MAX_PASSES: usize = 16;
/// How far past a passed face (metres) a probe starts again.
const PASS: f32 = 1e-4;
/// Crossings shallower than this (metres) are touching, not crossing.
const TOUCHING: f32 = 1e-4;
/// The sight line stops this far (metres) short of the selection point.
const SIGHT_TOLERANCE: f32 = 1e-3;

/// The `stop-at-wall` association.
#[derive(Clone, Copy, Debug, Default)]
pub struct StopAtWall;

/// The first structure face from `origin` along `direction` within `max_distance` that
/// `accept` takes, passing by objects, cars and faces it does not take; its distance is from
/// `origin`.
#[must_use]
pub fn first_structure_hit(
    probe: &Probe,
    origin: Vec3,
    direction: Vec3,
    max_distance: f32,
    accept: impl Fn(&ProbeHit) -> bool,
) -> Option<ProbeHit> {
    let direction = direction.try_normalize()?;
    let mut travelled = 0.0;
    for _ in 0..MAX_PASSES {
        if travelled >= max_distance {
            return None;
        }
        let hit = probe.first_hit(
            origin + direction * travelled,
            direction,
            max_distance - travelled,
        )?;
        let hit = ProbeHit {
            distance: travelled + hit.distance,
            ..hit
        };
        if hit.kind == TargetKind::Structure && accept(&hit) {
            return Some(hit);
        }
        travelled = hit.distance + PASS;
    }
    None
}

/// How far the furthest corner of `adp`'s world bounds lies behind the plane of `hit` (seen
/// from the side its normal faces); negative when the bounds are wholly in front.
#[must_use]
pub fn crossing(adp: &Adp, hit: &ProbeHit) -> f32 {
    extreme(&adp.world_bounds(), -hit.normal) + hit.point.dot(hit.normal)
}

/// Whether structure hides `point` from the eye.
#[must_use]
pub fn hidden_by_structure(probe: &Probe, point: Vec3) -> bool {
    let eye = probe.eye();
    let reach = (point - eye).length() - SIGHT_TOLERANCE;
    reach > 0.0 && first_structure_hit(probe, eye, point - eye, reach, |_| true).is_some()
}

/// Check 1: pushes `adp` out of the structure faces its path from the grab crosses.
pub fn stop_on_path(adp: &mut Adp, probe: &Probe) {
    for _ in 0..MAX_PUSHES {
        let start = adp.initial_point();
        let path = adp.point() - start;
        let Some(along) = path.try_normalize() else {
            return;
        };
        let ahead = (extreme(&adp.world_bounds(), along) - adp.point().dot(along)).max(0.0);
        let Some(hit) = first_structure_hit(probe, start, along, path.length() + ahead, |h| {
            crossing(adp, h) > TOUCHING
        }) else {
            return;
        };
        adp.translate(hit.normal * crossing(adp, &hit));
    }
}

/// Check 2: moves `adp` back along its path to the last point where structure does not hide
/// the selection point.
pub fn stay_in_view(adp: &mut Adp, probe: &Probe) {
    let start = adp.initial_point();
    let end = adp.point();
    if !hidden_by_structure(probe, end) || hidden_by_structure(probe, start) {
        return;
    }
    let at = |f: f32| start + (end - start) * f;
    let (mut seen, mut hidden) = (0.0_f32, 1.0_f32);
    for i in 1..=SIGHT_SAMPLES {
        let f = i as f32 / SIGHT_SAMPLES as f32;
        if hidden_by_structure(probe, at(f)) {
            hidden = f;
            break;
        }
        seen = f;
    }
    for _ in 0..SIGHT_REFINEMENTS {
        let mid = 0.5 * (seen + hidden);
        if hidden_by_structure(probe, at(mid)) {
            hidden = mid;
        } else {
            seen = mid;
        }
    }
    adp.translate(at(seen) - end);
}

impl Association for StopAtWall {
    fn name(&self) -> &'static str {
        "stop-at-wall"
    }

    fn associate(&self, adp: &mut Adp, probe: &Probe, _scratch: &mut Scratch) -> Links {
        stop_on_path(adp, probe);
        stay_in_view(adp, probe);
        Links::none()
    }
}

#[cfg(test)]
mod tests {
    use glam::{Affine3A, Vec3};
    use walkedit_ecs::World;
    use walkedit_engine::geom::Aabb;

    use super::crossing;
    use crate::association::{Adp, ProbeHit, TargetKind};

    #[test]
    fn crossing_is_how_far_the_bounds_reach_behind_the_plane() {
        let bounds = Aabb::from_corners(Vec3::new(-0.5, -0.25, 0.0), Vec3::new(0.5, 0.25, 1.0));
        let at = Affine3A::from_translation(Vec3::new(0.0, 5.8, 0.0));
        let mut world = World::new();
        let (object, wall) = (world.spawn(()), world.spawn(()));
        let adp = Adp::new(object, at, bounds, Vec3::ZERO, Vec::new());
        let wall = |y: f32| ProbeHit {
            target: wall,
            kind: TargetKind::Structure,
            distance: 1.0,
            point: Vec3::new(3.0, y, 1.0),
            normal: Vec3::NEG_Y,
            bounds: Aabb::EMPTY,
        };
        // The bounds reach y = 6.05: 0.15 behind a wall face at 5.9, 0.25 in front of one at 6.3.
        assert!((crossing(&adp, &wall(5.9)) - 0.15).abs() < 1e-5);
        assert!((crossing(&adp, &wall(6.3)) + 0.25).abs() < 1e-5);
    }
}
