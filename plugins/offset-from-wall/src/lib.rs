//! `offset-from-wall`: an example WalkEdit plug-in, the worked example of `docs/plugins.md`.
//!
//! The association keeps an object a set distance (by default [`DEFAULT_DISTANCE`], 0.5 m)
//! out from the nearest wall — a chair that keeps clear of the wall behind it, a stand that
//! leaves room for the radiator (the thesis's example of §3.2.5, "a procedure that pushes
//! objects a specified distance out from a wall").
//!
//! # Design
//! Like `on-wall` (thesis §3.2.3, fig. 11) it finds its reference with ray probes, but it never
//! turns the object:
//!
//! 1. From the selection point S cast a horizontal ray, at most [`REACH`] metres long, along
//!    each of the object's four local horizontal axes (±X, ±Y, through [`Adp::world_axis`],
//!    flattened) and along the four world axes ([`probe_directions`]).
//! 2. Of the faces hit, keep the *walls*: those whose normal lies within [`MAX_TILT_DEG`] of
//!    horizontal ([`is_wall_normal`]). The wall is the vertical plane through the hit point
//!    facing along the normal's horizontal part; the nearest wall is the one whose plane lies
//!    closest to S (the first in probe order on a tie) — [`nearest_wall`].
//! 3. Move the object along that plane's normal, horizontally, until the nearest point of its
//!    world bounds is exactly the distance out from the plane ([`clearance`]): a chair pushed
//!    into the wall is pushed back out, one left a little further out is pulled in.
//! 4. The object now keeps its distance from that wall: the link is [`Links::on`] the wall.
//!
//! With no wall within reach the association adds no motion and finds no link, so an object
//! dragged out into the room follows the pointer. Each frame starts again from the grab pose
//! (the framework's rule), so the result depends only on the ADP and the probe: no hysteresis.
//! Put it after `pseudo-gravity` in a chain (`behave chair on-horizontal pseudo-gravity
//! offset-from-wall`): gravity sets the height, this the distance from the wall, and neither
//! undoes the other's work on a level floor.
//!
//! # The one-cell assumption
//! The dynamic gathering of implicit grouping (thesis §3.2.5) assumes that two associated
//! objects share at least one cell. This association breaks it: the object keeps a gap from its
//! reference, so the wall — or a partition, bookcase or any other object with a vertical side —
//! that it keeps its distance from can lie in another cell than the object itself (across a
//! cell boundary of the coarse grid, or on the far side of a portal). A gathering that starts
//! from the reference and looks only in the reference's cells does not find the object.
//!
//! # A system of its own
//! The plug-in also adds a per-frame system, [`door_clearance`]: after `sync_spatial` it warns
//! about objects standing in a door's clear way (the opening's width, 0.9 m deep on either
//! side of the wall), recomputing only when something moved.

pub mod door_clearance;

use glam::Vec3;
use walkedit_systems::association::{
    Adp, Association, Links, Plugin, Probe, ProbeHit, Registry, RegistryError, Scratch,
};
use walkedit_systems::plugin::PluginSystems;

/// The association's stable name (scene `behave` lines, sessions, the behaviour panel).
pub const NAME: &str = "offset-from-wall";
/// The distance the registered association keeps, metres.
pub const DEFAULT_DISTANCE: f32 = 0.5;
/// How far the probe rays reach from the selection point, metres.
pub const REACH: f32 = 3.0;
/// How far (degrees) a face's normal may tilt from horizontal for the face to count as a wall.
pub const MAX_TILT_DEG: f32 = 30.0;

/// The `offset-from-wall` association: keeps the object [`distance`](Self::distance) metres
/// out from the nearest wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OffsetFromWall {
    distance: f32,
}

impl OffsetFromWall {
    /// An association keeping `distance` metres from the wall; a negative distance is taken as
    /// 0 and one that is not finite as [`DEFAULT_DISTANCE`].
    #[must_use]
    pub fn new(distance: f32) -> Self {
        let distance = if distance.is_finite() {
            distance.max(0.0)
        } else {
            DEFAULT_DISTANCE
        };
        Self { distance }
    }

    /// The distance kept from the wall, metres.
    #[must_use]
    pub fn distance(&self) -> f32 {
        self.distance
    }
}

impl Default for OffsetFromWall {
    fn default() -> Self {
        Self::new(DEFAULT_DISTANCE)
    }
}

/// The wall an object keeps its distance from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    /// What the probe ray hit.
    pub hit: ProbeHit,
    /// The wall plane's unit normal: horizontal, facing the selection point.
    pub normal: Vec3,
    /// How far the selection point lies from the wall plane, metres.
    pub gap: f32,
}

/// Whether a face with unit `normal` is a wall: within [`MAX_TILT_DEG`] of horizontal.
#[must_use]
pub fn is_wall_normal(normal: Vec3) -> bool {
    normal.z.abs() <= MAX_TILT_DEG.to_radians().sin()
}

/// The eight probe directions: the object's local +X, −X, +Y, −Y now, flattened onto the
/// horizontal, then world +X, −X, +Y, −Y. A local axis that stands vertical gives zero (and is
/// not probed).
#[must_use]
pub fn probe_directions(adp: &Adp) -> [Vec3; 8] {
    let flat = |local: Vec3| {
        let v = adp.world_axis(local);
        Vec3::new(v.x, v.y, 0.0).normalize_or_zero()
    };
    [
        flat(Vec3::X),
        flat(Vec3::NEG_X),
        flat(Vec3::Y),
        flat(Vec3::NEG_Y),
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
    ]
}

/// The nearest wall within `reach` of the selection point along the [`probe_directions`]: the
/// one whose plane lies closest to it, the first found on a tie.
#[must_use]
pub fn nearest_wall(adp: &Adp, probe: &Probe, reach: f32) -> Option<Wall> {
    let s = adp.point();
    let mut nearest: Option<Wall> = None;
    for direction in probe_directions(adp) {
        if direction == Vec3::ZERO {
            continue;
        }
        let Some(hit) = probe.first_hit(s, direction, reach) else {
            continue;
        };
        if !is_wall_normal(hit.normal) {
            continue;
        }
        let Some(normal) = Vec3::new(hit.normal.x, hit.normal.y, 0.0).try_normalize() else {
            continue;
        };
        let gap = (s - hit.point).dot(normal);
        if nearest.is_none_or(|n| gap < n.gap) {
            nearest = Some(Wall { hit, normal, gap });
        }
    }
    nearest
}

/// How far the nearest point of the object's world bounds lies out from `wall`'s plane,
/// metres (negative when the bounds reach through it).
#[must_use]
pub fn clearance(adp: &Adp, wall: &Wall) -> f32 {
    adp.world_bounds()
        .corners()
        .iter()
        .map(|c| (*c - wall.hit.point).dot(wall.normal))
        .fold(f32::INFINITY, f32::min)
}

impl Association for OffsetFromWall {
    fn name(&self) -> &'static str {
        NAME
    }

    fn associate(&self, adp: &mut Adp, probe: &Probe, _scratch: &mut Scratch) -> Links {
        let Some(wall) = nearest_wall(adp, probe, REACH) else {
            return Links::none();
        };
        let step = self.distance - clearance(adp, &wall);
        if step.is_finite() {
            adp.translate(wall.normal * step);
        }
        Links::on(wall.hit.target)
    }
}

/// The plug-in: registers [`OffsetFromWall::default`] as `offset-from-wall`, and adds the
/// [`door_clearance`] system after `sync_spatial`.
#[derive(Clone, Copy, Debug, Default)]
pub struct OffsetFromWallPlugin;

impl Plugin for OffsetFromWallPlugin {
    fn name(&self) -> &'static str {
        "offset-from-wall"
    }

    fn register(&self, registry: &mut Registry) -> Result<(), RegistryError> {
        registry.add_association(OffsetFromWall::default())
    }

    fn systems(&self, systems: &mut PluginSystems) {
        systems
            .insert_resource(door_clearance::DoorClearance::default())
            .after("sync_spatial", door_clearance::door_clearance());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_distances_are_made_safe() {
        assert_eq!(OffsetFromWall::new(0.25).distance(), 0.25);
        assert_eq!(OffsetFromWall::new(-1.0).distance(), 0.0);
        assert_eq!(OffsetFromWall::new(f32::NAN).distance(), DEFAULT_DISTANCE);
        assert_eq!(OffsetFromWall::default().distance(), DEFAULT_DISTANCE);
    }

    #[test]
    fn walls_are_faces_within_thirty_degrees_of_vertical() {
        assert!(is_wall_normal(Vec3::X));
        assert!(is_wall_normal(Vec3::new(0.0, 0.87, 0.49).normalize()));
        assert!(!is_wall_normal(Vec3::new(0.0, 0.8, 0.6)));
        assert!(!is_wall_normal(Vec3::Z));
        assert!(!is_wall_normal(Vec3::NEG_Z));
    }
}
