//! `in-corner` (thesis §3.2.6, "Limitations of the Object Associations Paradigm"): furniture
//! pushed into a corner. "This procedure probes in all 4 directions, finds the two closest
//! objects, and then does on-wall alignments in two directions, trying to satisfy them both at
//! the same time."
//!
//! 1. Probe the four local horizontal axes from the selection point exactly as `on-wall` does
//!    ([`probe_walls`]: vertical surfaces within [`WALL_REACH`](super::WALL_REACH)).
//! 2. The closest is the first wall. The second is the closest of the others that is not
//!    parallel to it: their horizontal normals are more than [`MIN_CORNER_DEG`] apart (so two
//!    sides of a corridor never make a corner).
//! 3. On-wall alignment against the first: turn flush about its hit point, fall against it
//!    along the probed axis.
//! 4. Fall against the second along the local axis now pointing most nearly into it
//!    ([`facing_axis`]). That axis is perpendicular to the first one, which lies along the
//!    first wall's normal, so the move slides along the first wall and keeps it touching: both
//!    alignments hold at once. (For walls meeting at other angles the object's corner touches
//!    the second wall.)
//! 5. The links name both walls, the first first.
//!
//! With a single wall in reach this is `on-wall`; with none it leaves the object alone.

use crate::association::{Adp, Association, Links, Probe, Scratch};

use super::on_wall::{align_to_wall, facing_axis, fall_against, horizontal, probe_walls};

/// Two walls make a corner when their normals are more than this many degrees apart.
pub const MIN_CORNER_DEG: f32 = 60.0;

/// The `in-corner` association.
#[derive(Clone, Copy, Debug, Default)]
pub struct InCorner;

impl Association for InCorner {
    fn name(&self) -> &'static str {
        "in-corner"
    }

    fn associate(&self, adp: &mut Adp, probe: &Probe, _scratch: &mut Scratch) -> Links {
        let walls = probe_walls(adp, probe);
        let Some(first) = walls.first().copied() else {
            return Links::none();
        };
        let parallel_cos = MIN_CORNER_DEG.to_radians().cos();
        let first_normal = horizontal(first.hit.normal);
        let second = walls.iter().skip(1).copied().find(|w| {
            match (first_normal, horizontal(w.hit.normal)) {
                (Some(a), Some(b)) => a.dot(b).abs() < parallel_cos,
                _ => false,
            }
        });
        align_to_wall(adp, &first);
        let mut links = Links::on(first.hit.target);
        if let Some(second) = second {
            if let Some(axis) = facing_axis(adp, second.hit.normal) {
                if fall_against(adp, axis, second.hit.point, second.hit.normal) {
                    links.merge(Links::on(second.hit.target));
                }
            }
        }
        links
    }
}

#[cfg(test)]
mod tests {
    use glam::{Affine3A, Vec3};
    use walkedit_engine::geom::Aabb;

    use super::super::on_wall::facing_axis;
    use crate::association::Adp;

    #[test]
    fn the_facing_axis_is_the_one_pointing_into_the_wall() {
        let bounds = Aabb::from_corners(Vec3::new(-0.5, -0.5, 0.0), Vec3::new(0.5, 0.5, 1.0));
        let turned = Affine3A::from_rotation_z(std::f32::consts::PI);
        let object = walkedit_ecs::World::new().spawn(());
        let adp = Adp::new(object, turned, bounds, Vec3::ZERO, Vec::new());
        // A wall to the east faces west; the turned object's local −X points east.
        assert_eq!(facing_axis(&adp, Vec3::NEG_X), Some(Vec3::NEG_X));
        assert_eq!(facing_axis(&adp, Vec3::Y), Some(Vec3::Y));
        assert_eq!(facing_axis(&adp, Vec3::Z), None);
    }
}
