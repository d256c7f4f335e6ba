//! The `door-clearance` check: a per-frame system that warns about objects standing in a
//! door's clear way — the example of a plug-in's own system (`docs/plugins.md`).
//!
//! # Design
//! A door's **clear way** is a box: in plan, the opening's width along the wall and
//! [`CLEAR_DEPTH`] (0.9 m) deep out from either face of the wall (half the host wall's
//! thickness plus 0.9 m from the centre line); in height, from the storey's floor to the door
//! head. Doors are named after their storey like the structure, `<storey>.door<i>` for the
//! `i`-th `door` statement of the storey (0-based). An object stands in the clear way when its
//! world bounds overlap the box with some volume (touching does not count): in plan by the
//! separating-axis test of its bounds against the box, which may lie at any angle, and in
//! height between the floor and the head — so only objects on that storey matter. Stowed
//! objects are skipped.
//!
//! The system ([`door_clearance_system`], inserted after `sync_spatial` so it sees this
//! frame's placements) recomputes only when the [`PlacementEpoch`] changed since it last
//! looked — when something moved, was undone, deleted, pasted — and once at start-up. It
//! replaces its own entries of the [`Warnings`] (`{object, message}`, message
//! `stands in the clear way of door ground.door2`), sorted by object, then door.

use glam::Vec2;
use walkedit_ecs::{System, World};
use walkedit_engine::building::plan::OpeningKind;
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::geom::Aabb;
use walkedit_systems::frame::{PlacementEpoch, Warnings};
use walkedit_systems::objects::{reads_objects, Objects};

/// The system's (and the check's) name.
pub const CHECK: &str = "door_clearance";
/// How deep the clear way reaches out from each face of the wall, metres.
pub const CLEAR_DEPTH: f32 = 0.9;
/// How far bounds must reach into the clear way to count, metres (touching is not standing in).
const OVERLAP: f32 = 1e-4;

/// One door's clear way.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearWay {
    /// The door's name, `<storey>.door<i>`.
    pub door: String,
    /// The centre of the box in plan.
    pub centre: Vec2,
    /// Unit vector along the opening (from its first end to its second).
    pub along: Vec2,
    /// Unit vector across the wall.
    pub across: Vec2,
    /// Half the opening's width.
    pub half_width: f32,
    /// Half the box's depth across the wall: half the wall's thickness plus [`CLEAR_DEPTH`].
    pub half_depth: f32,
    /// The storey's floor height.
    pub floor: f32,
    /// The door head's height.
    pub head: f32,
}

impl ClearWay {
    /// Whether `bounds` reach into the clear way (by more than touching).
    #[must_use]
    pub fn holds(&self, bounds: &Aabb) -> bool {
        if bounds.min.z >= self.head - OVERLAP || bounds.max.z <= self.floor + OVERLAP {
            return false;
        }
        let centre = Vec2::new(
            0.5 * (bounds.min.x + bounds.max.x),
            0.5 * (bounds.min.y + bounds.max.y),
        );
        let half = Vec2::new(
            0.5 * (bounds.max.x - bounds.min.x),
            0.5 * (bounds.max.y - bounds.min.y),
        );
        let offset = centre - self.centre;
        [Vec2::X, Vec2::Y, self.along, self.across]
            .iter()
            .all(|&axis| {
                let box_reach = half.x * axis.x.abs() + half.y * axis.y.abs();
                let way_reach = self.half_width * self.along.dot(axis).abs()
                    + self.half_depth * self.across.dot(axis).abs();
                offset.dot(axis).abs() < box_reach + way_reach - OVERLAP
            })
    }

    /// The world box around the clear way: what the objects standing in it meet.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        let reach = Vec2::new(
            self.half_width * self.along.x.abs() + self.half_depth * self.across.x.abs(),
            self.half_width * self.along.y.abs() + self.half_depth * self.across.y.abs(),
        );
        Aabb::from_corners(
            (self.centre - reach).extend(self.floor),
            (self.centre + reach).extend(self.head),
        )
    }
}

/// Every door's clear way, storey by storey, doors in statement order.
#[must_use]
pub fn clear_ways(db: &WorldDb) -> Vec<ClearWay> {
    let mut ways = Vec::new();
    for storey in &db.scene.ast.storeys {
        let doors = storey.openings.iter().filter_map(|o| match o.kind {
            OpeningKind::Door { head } => Some((o, head)),
            OpeningKind::Window { .. } => None,
        });
        for (i, (opening, head)) in doors.enumerate() {
            let Some(along) = (opening.b - opening.a).try_normalize() else {
                continue;
            };
            ways.push(ClearWay {
                door: format!("{}.door{i}", storey.name),
                centre: 0.5 * (opening.a + opening.b),
                along,
                across: along.perp(),
                half_width: 0.5 * (opening.b - opening.a).length(),
                half_depth: 0.5 * storey.host_thickness(opening.a, opening.b) + CLEAR_DEPTH,
                floor: storey.z,
                head: storey.z + head,
            });
        }
    }
    ways
}

/// The warnings for `db` as it stands: `(object, message)` for each placed object in each
/// door's clear way, sorted by object, then message.
#[must_use]
pub fn door_warnings(objects: &Objects<'_>) -> Vec<(String, String)> {
    let db = objects.db();
    let mut found = Vec::new();
    // Each door asks the spatial index for the objects whose boxes meet its clear way's box
    // (what is in the world: stowed objects are not in the index's answers).
    for way in clear_ways(db) {
        for id in db.spatial.overlapping(&way.bounds()) {
            let ProbeTarget::Object(row) = ProbeTarget::from_id(id) else {
                continue;
            };
            let Some(object) = objects.entity(row) else {
                continue;
            };
            let Some(bounds) = objects.bounds(object) else {
                continue;
            };
            if objects.is_tangible(object) && is_finite(&bounds) && way.holds(&bounds) {
                found.push((
                    objects.name(object).to_owned(),
                    format!("stands in the clear way of door {}", way.door),
                ));
            }
        }
    }
    found.sort();
    found
}

fn is_finite(bounds: &Aabb) -> bool {
    bounds.min.is_finite() && bounds.max.is_finite() && bounds.min.cmple(bounds.max).all()
}

/// The epoch the check last looked at (resource the plug-in inserts).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DoorClearance {
    seen: Option<u64>,
}

/// The `door_clearance` system: recomputes the door warnings when objects moved since it
/// last looked (and on its first frame).
pub fn door_clearance_system(world: &mut World) {
    let epoch = *world.resource::<PlacementEpoch>();
    if !epoch.changed_since(world.resource::<DoorClearance>().seen) {
        return;
    }
    let found = door_warnings(&Objects::of_world(world));
    world.resource_mut::<Warnings>().replace(CHECK, found);
    world.resource_mut::<DoorClearance>().seen = Some(epoch.get());
}

/// The system's schedule entry with its declared access.
#[must_use]
pub fn door_clearance() -> System {
    reads_objects(System::new(CHECK, door_clearance_system))
        .reads_resource::<PlacementEpoch>()
        .writes_resource::<DoorClearance>()
        .writes_resource::<Warnings>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn way() -> ClearWay {
        // A door 1 m wide in a wall along x at y = 0, 0.2 m thick.
        ClearWay {
            door: "ground.door0".into(),
            centre: Vec2::new(0.5, 0.0),
            along: Vec2::X,
            across: Vec2::Y,
            half_width: 0.5,
            half_depth: 0.1 + CLEAR_DEPTH,
            floor: 0.0,
            head: 2.1,
        }
    }

    fn cube(centre: Vec3, half: f32) -> Aabb {
        Aabb {
            min: centre - Vec3::splat(half),
            max: centre + Vec3::splat(half),
        }
    }

    #[test]
    fn bounds_in_front_of_the_door_are_in_its_clear_way() {
        let way = way();
        assert!(way.holds(&cube(Vec3::new(0.5, 0.8, 0.4), 0.2)));
        assert!(
            way.holds(&cube(Vec3::new(0.5, -0.8, 0.4), 0.2)),
            "either side"
        );
        // Beside the opening, beyond the depth, touching, above the head, below the floor.
        assert!(!way.holds(&cube(Vec3::new(1.5, 0.5, 0.4), 0.2)));
        assert!(!way.holds(&cube(Vec3::new(0.5, 1.5, 0.4), 0.2)));
        assert!(!way.holds(&cube(Vec3::new(0.5, 1.2, 0.4), 0.2)), "touching");
        assert!(!way.holds(&cube(Vec3::new(0.5, 0.5, 2.5), 0.3)));
        assert!(!way.holds(&cube(Vec3::new(0.5, 0.5, -0.5), 0.4)));
    }

    #[test]
    fn a_door_at_an_angle_is_tested_along_its_own_axes() {
        let along = Vec2::new(1.0, 1.0).normalize();
        let way = ClearWay {
            along,
            across: along.perp(),
            centre: Vec2::ZERO,
            ..way()
        };
        // Its axis-aligned bounds would reach the corner; the rotated box does not.
        assert!(!way.holds(&cube(Vec3::new(1.05, -1.05, 0.5), 0.2)));
        assert!(way.holds(&cube(Vec3::new(0.3, -0.3, 0.5), 0.2)));
    }
}
