//! [`Stowed`]: the component of an object out of the world — stowed or gone (thesis §3.3,
//! §3.4.2) — and [`Presences`], where each object is.
//!
//! Deleting or cutting an object never despawns it during a session (rows stay stable, and the
//! log's nodes keep naming the same entity): its entity gets the
//! [`Stowed`] component — tagged invisible (taken out of the visibility index, so it is in no
//! visible set and not drawn) and intangible (disabled in the spatial index, so no probe, pick
//! or association sees it). Undo takes the component off again. An undone copy is *gone*:
//! stowed the same way and, besides, not part of the scene (the state document leaves it out)
//! until a redo brings it back. An object in the world has no [`Stowed`] component. At the end
//! of a session the objects still stowed are despawned ([`super::end_session`]).

use walkedit_ecs::World;
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::Visibility;

use super::entities::object_entity;
use crate::components::{CellSpan, SpatialSlot, WorldBounds};
pub use crate::components::{Presence, Stowed};

/// Where each object is, read from the [`Stowed`] components of the world's object entities.
#[derive(Clone, Copy)]
pub struct Presences<'w> {
    world: &'w World,
}

impl<'w> Presences<'w> {
    /// The presences of `world`'s objects.
    #[must_use]
    pub fn of_world(world: &'w World) -> Self {
        Self { world }
    }

    /// Where `object` is: placed for an object without an entity (a world without them),
    /// gone for one whose entity was despawned at the end of a session.
    #[must_use]
    pub fn of(&self, object: usize) -> Presence {
        match object_entity(self.world, object) {
            None => Presence::Placed,
            Some(e) if !self.world.contains(e) => Presence::Gone,
            Some(e) => self
                .world
                .get::<Stowed>(e)
                .map_or(Presence::Placed, |s| s.0),
        }
    }

    /// Whether `object` is in the world.
    #[must_use]
    pub fn is_placed(&self, object: usize) -> bool {
        self.of(object) == Presence::Placed
    }

    /// Whether `object` is stowed (deleted or in the knapsack), as the state writes it.
    #[must_use]
    pub fn is_stowed(&self, object: usize) -> bool {
        self.of(object) == Presence::Stowed
    }

    /// Whether `object` is part of the scene (placed or stowed, not an undone copy).
    #[must_use]
    pub fn exists(&self, object: usize) -> bool {
        self.of(object) != Presence::Gone
    }
}

/// Sets where `object` is on its entity alone: the [`Stowed`] component put on, changed or
/// taken off (the indexes are left as they are; see [`set_presence`]).
pub fn mark_presence(world: &mut World, object: usize, presence: Presence) {
    let Some(entity) = object_entity(world, object) else {
        return;
    };
    let result = match presence {
        Presence::Placed if world.has::<Stowed>(entity) => {
            world.remove_one::<Stowed>(entity).map(|_| ())
        }
        Presence::Placed => Ok(()),
        out => match world.get_mut::<Stowed>(entity) {
            Some(s) => {
                s.0 = out;
                Ok(())
            }
            None => world.insert_one(entity, Stowed(out)),
        },
    };
    // The entity is the object's own and alive: neither can be refused.
    debug_assert!(result.is_ok(), "the object's entity is alive");
}

/// Puts `object` in the world or takes it out: its spatial entry enabled or disabled (the
/// index brought up to date), its visibility filing added or removed, its [`Stowed`]
/// component set ([`mark_presence`]). An unknown object is ignored.
pub fn set_presence(world: &mut World, object: usize, presence: Presence) {
    let Some(entity) = object_entity(world, object) else {
        return;
    };
    let (Some(slot), Some(bounds), Some(cells)) = (
        world.get::<SpatialSlot>(entity).copied(),
        world.get::<WorldBounds>(entity).map(|b| b.0),
        world.get::<CellSpan>(entity).map(|c| c.0.clone()),
    ) else {
        return;
    };
    let placed = presence == Presence::Placed;
    let db = world.resource_mut::<WorldDb>();
    // The slot is the object's own: the index cannot refuse it.
    let _ = db.spatial.set_enabled(slot.0, placed);
    db.spatial.update();
    let visibility = world.resource_mut::<Visibility>();
    if placed {
        visibility.add_instance(object, &cells, bounds);
    } else {
        visibility.remove_instance(object);
    }
    mark_presence(world, object, presence);
}
