//! Stale links (thesis §3.2.5: associations "are not permanently maintained constraints"): a
//! cached link `dependent → reference` no longer holds when the reference was deleted or
//! stowed, or moved away without its dependent (with grouping off, say) so their bounds no
//! longer touch. Every built-in association brings an object into contact with what it rests
//! on, so touching bounds are the test; a link found stale is dropped when met.

use walkedit_ecs::Entity;
use walkedit_engine::geom::Aabb;

use crate::objects::Objects;

/// How far apart (metres) the bounds of a dependent and its reference may be and still touch.
pub const CONTACT: f32 = 0.01;

/// Whether the cached link `dependent → reference` (both objects) no longer holds: either is
/// no object, the reference is stowed, or their bounds no longer touch.
#[must_use]
pub fn is_stale(objects: &Objects<'_>, dependent: Entity, reference: Entity) -> bool {
    is_stale_at(
        objects.bounds(dependent),
        &Reference::of(objects, reference),
    )
}

/// What the stale check reads of a reference, read once for all its dependents.
#[derive(Clone, Copy, Debug)]
pub struct Reference {
    /// Its world bounds, when it is a tangible object (none when it is stowed or no object).
    pub bounds: Option<Aabb>,
}

impl Reference {
    /// The reference `reference` as the stale check sees it.
    #[must_use]
    #[inline]
    pub fn of(objects: &Objects<'_>, reference: Entity) -> Self {
        Self {
            bounds: objects
                .bounds(reference)
                .filter(|_| objects.is_tangible(reference)),
        }
    }
}

/// [`is_stale`] for a dependent with world bounds `dependent` (none: no object) and a
/// reference read as `reference`.
#[must_use]
#[inline]
pub fn is_stale_at(dependent: Option<Aabb>, reference: &Reference) -> bool {
    match (dependent, reference.bounds) {
        (Some(d), Some(r)) => !d.overlaps(&r, -CONTACT),
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use glam::{Affine3A, Vec3};
    use walkedit_ecs::World;
    use walkedit_engine::database::{load_text, ProbeTarget};

    use super::*;
    use crate::components::{Presence, Stowed};
    use crate::frame::{place_now, world_of};

    #[test]
    fn a_link_is_stale_once_its_reference_moved_away_or_was_stowed() {
        let mut world = world_of(
            load_text(
                Path::new("stale.walk"),
                "storey ground 0 3\nslab 0 0 10 10\nbox table 1.2 0.8 0.75\nbox cup 0.08 0.08 0.1\n\
                 instance table1 table translate 5 5 0\ninstance cup1 cup translate 5 5 0.75\n",
            )
            .expect("scene loads"),
        );
        let (table, cup, slab) = {
            let objects = Objects::of_world(&world);
            let slab = objects.entities().of_target(ProbeTarget::Structure(0));
            (
                objects.entity(0).expect("table"),
                objects.entity(1).expect("cup"),
                slab.expect("the slab's entity"),
            )
        };
        let stale = |world: &World| is_stale(&Objects::of_world(world), cup, table);
        assert!(!stale(&world), "the cup stands on the table");
        let objects = Objects::of_world(&world);
        assert!(is_stale(&objects, cup, slab), "no object to rest on");
        let place = |world: &mut World, pose| {
            place_now(world, table, pose);
        };
        let at = objects.placement(table).expect("the table stands");
        place(
            &mut world,
            Affine3A::from_translation(Vec3::new(0.5, 0.0, 0.0)) * at,
        );
        assert!(
            !stale(&world),
            "the table moved under the cup: still touching"
        );
        place(
            &mut world,
            Affine3A::from_translation(Vec3::new(3.0, 0.0, 0.0)) * at,
        );
        assert!(stale(&world), "the table moved away without the cup");
        place(&mut world, at);
        world
            .insert_one(table, Stowed(Presence::Stowed))
            .expect("the table is alive");
        assert!(stale(&world), "the table was stowed");
    }
}
