//! `on-wall` (thesis §3.2.3, fig. 11): pictures, white boards, wall clocks, bookcases — objects
//! that hang on or stand against a vertical surface.
//!
//! The thesis assumes a wall object's back faces one of its local major horizontal axes
//! (DESIGN §2: local ±X/±Y), so the procedure does not need to know which one:
//!
//! 1. From the selection point S cast a ray along each of the object's four local horizontal
//!    axes ([`LOCAL_HORIZONTAL_AXES`], taken in world space and flattened to the horizontal, so
//!    an object tilted on a ramp still probes level). Each ray keeps the first *vertical*
//!    surface it meets within [`WALL_REACH`] metres of S — a face whose normal lies within
//!    [`MAX_WALL_TILT_DEG`] of horizontal; a floor or table top grazed on the way is stepped
//!    over (at most [`MAX_SKIPS`] times).
//! 2. The closest of those surfaces is the wall (ties go to the earlier axis, −Y first: the
//!    side a `box` calls its back).
//! 3. Pseudo-gravity runs sideways along that axis: the object turns about the vertical line
//!    through the point the ray hit until the axis points straight into the wall (its side
//!    flush; turning about the vertical only keeps an upright object upright, and a tilt that
//!    `pseudo-gravity` gave it on a ramp is kept), and then moves along the axis until the
//!    extreme corner of its local bounds on that side touches the wall's plane — the same
//!    "bounding box extreme touches the support" rule as gravity's (fig. 12, the code is
//!    [`Gravity`]'s, with the axis as the fall), with the wall as the support.
//! 4. The object now rests on the wall: the links name it.
//!
//! One pass is enough: afterwards the probe from S along the axis meets the same wall at the
//! same depth, so gravity's loop would stop at once. Gravity's other branch — lifting a hidden
//! S out of the bounds it is inside — is not run sideways: it would push the object out of the
//! far side of whatever it is inside, towards or into the wall.
//!
//! Turning about the hit point H keeps S in front of H: S was at H − r·d (d the probe
//! direction), afterwards it is at H + r·n̂ (n̂ the wall's horizontal normal). With no vertical
//! surface within reach the object is left as it is and rests on nothing.
//!
//! The helpers are public: `in-corner` does two of these alignments, and a plug-in may reuse
//! them.

use glam::Vec3;

use super::gravity::Gravity;
use crate::association::{Adp, Association, Links, Probe, ProbeHit, Scratch};

/// How far from the selection point (metres) a wall is found.
pub const WALL_REACH: f32 = 2.0;
/// Surfaces whose normal is at most this far (degrees) from horizontal are walls.
pub const MAX_WALL_TILT_DEG: f32 = 30.0;
/// The local axes probed for a wall, in tie-break order (−Y, the back of a `box`, first).
pub const LOCAL_HORIZONTAL_AXES: [Vec3; 4] = [Vec3::NEG_Y, Vec3::X, Vec3::Y, Vec3::NEG_X];
/// The most non-vertical faces a wall probe steps over.
pub const MAX_SKIPS: usize = 4;
/// How far past a stepped-over face (metres) a wall probe starts again.
const SKIP: f32 = 1e-3;
/// An axis meeting a wall at less than this cosine (about 60°) does not fall against it.
const MIN_APPROACH_COS: f32 = 0.5;
/// Turns below this (radians) are not made.
const MIN_TURN: f32 = 1e-6;

/// The `on-wall` association.
#[derive(Clone, Copy, Debug, Default)]
pub struct OnWall;

/// A vertical surface found along one of the object's local horizontal axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallHit {
    /// The local axis probed (one of [`LOCAL_HORIZONTAL_AXES`]).
    pub axis: Vec3,
    /// What the probe met; `distance` is from the selection point.
    pub hit: ProbeHit,
}

/// The horizontal part of `v`, unit length, or `None` for a vertical or zero vector.
#[must_use]
pub fn horizontal(v: Vec3) -> Option<Vec3> {
    Vec3::new(v.x, v.y, 0.0).try_normalize()
}

/// Whether a face with this unit normal is a wall (within [`MAX_WALL_TILT_DEG`] of horizontal).
#[must_use]
pub fn is_vertical(normal: Vec3) -> bool {
    normal.z.abs() <= MAX_WALL_TILT_DEG.to_radians().sin()
}

/// The first vertical surface from `origin` along the unit `direction` within `reach`, stepping
/// over up to [`MAX_SKIPS`] other faces; its distance is from `origin`.
#[must_use]
pub fn first_wall(probe: &Probe, origin: Vec3, direction: Vec3, reach: f32) -> Option<ProbeHit> {
    let mut travelled = 0.0;
    for _ in 0..=MAX_SKIPS {
        let hit = probe.first_hit(origin + direction * travelled, direction, reach - travelled)?;
        let distance = travelled + hit.distance;
        if is_vertical(hit.normal) {
            return Some(ProbeHit { distance, ..hit });
        }
        travelled = distance + SKIP;
        if travelled >= reach {
            return None;
        }
    }
    None
}

/// The walls found from the selection point along each local horizontal axis, closest first
/// (ties in [`LOCAL_HORIZONTAL_AXES`] order).
#[must_use]
pub fn probe_walls(adp: &Adp, probe: &Probe) -> Vec<WallHit> {
    let s = adp.point();
    let mut walls: Vec<WallHit> = LOCAL_HORIZONTAL_AXES
        .iter()
        .filter_map(|&axis| {
            let direction = horizontal(adp.world_axis(axis))?;
            first_wall(probe, s, direction, WALL_REACH).map(|hit| WallHit { axis, hit })
        })
        .collect();
    // A stable sort: equal distances keep the axis order.
    walls.sort_by(|a, b| a.hit.distance.total_cmp(&b.hit.distance));
    walls
}

/// Turns `adp` about the vertical through the wall's hit point until the wall's local axis
/// points straight into the wall (horizontally anti-parallel to its normal).
pub fn turn_flush(adp: &mut Adp, wall: &WallHit) {
    let (Some(d), Some(into)) = (
        horizontal(adp.world_axis(wall.axis)),
        horizontal(-wall.hit.normal),
    ) else {
        return;
    };
    let angle = d.cross(into).z.atan2(d.dot(into));
    if angle.abs() > MIN_TURN {
        adp.rotate_about(wall.hit.point, Vec3::Z, angle);
    }
}

/// Moves `adp` along its local `axis` (flattened to the horizontal) until the extreme corner
/// of its bounds on that side touches the plane through `point` with unit `normal` (facing the
/// object); `false`, and no motion, when the axis meets the plane at more than about 60°.
pub fn fall_against(adp: &mut Adp, axis: Vec3, point: Vec3, normal: Vec3) -> bool {
    let Some(fall) = horizontal(adp.world_axis(axis)) else {
        return false;
    };
    if (-normal).dot(fall) < MIN_APPROACH_COS {
        return false;
    }
    Gravity { fall }.settle_on_plane(adp, point, normal);
    true
}

/// The local horizontal axis of `adp` that points most nearly into a wall with unit `normal`.
#[must_use]
pub fn facing_axis(adp: &Adp, normal: Vec3) -> Option<Vec3> {
    let into = horizontal(-normal)?;
    LOCAL_HORIZONTAL_AXES
        .iter()
        .filter_map(|&axis| horizontal(adp.world_axis(axis)).map(|d| (axis, d.dot(into))))
        .fold(None, |best: Option<(Vec3, f32)>, (axis, cos)| match best {
            Some((_, c)) if c >= cos => best,
            _ => Some((axis, cos)),
        })
        .map(|(axis, _)| axis)
}

/// One on-wall alignment: turn flush to `wall`, then fall against it.
pub fn align_to_wall(adp: &mut Adp, wall: &WallHit) {
    turn_flush(adp, wall);
    fall_against(adp, wall.axis, wall.hit.point, wall.hit.normal);
}

impl Association for OnWall {
    fn name(&self) -> &'static str {
        "on-wall"
    }

    fn associate(&self, adp: &mut Adp, probe: &Probe, _scratch: &mut Scratch) -> Links {
        let Some(wall) = probe_walls(adp, probe).into_iter().next() else {
            return Links::none();
        };
        align_to_wall(adp, &wall);
        Links::on(wall.hit.target)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walls_are_the_faces_near_vertical() {
        assert!(is_vertical(Vec3::X));
        assert!(is_vertical(Vec3::new(1.0, 0.0, 0.4).normalize()));
        assert!(!is_vertical(Vec3::Z));
        assert!(!is_vertical(Vec3::new(1.0, 0.0, 0.7).normalize()));
        assert_eq!(horizontal(Vec3::Z), None);
        let h = horizontal(Vec3::new(3.0, 4.0, 9.0)).unwrap();
        assert!((h - Vec3::new(0.6, 0.8, 0.0)).length() < 1e-6);
    }
}
