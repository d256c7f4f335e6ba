//! [`Stowed`]: whether each object is in the world, stowed, or gone (thesis §3.3, §3.4.2).
//!
//! Deleting or cutting an object never removes it from `WorldDb::instances` during a session
//! (indices stay stable, so the log's nodes and every per-object table keep meaning the same
//! object): it is *stowed* — tagged invisible (taken out of the visibility index, so it is in
//! no visible set and not drawn) and intangible (disabled in the spatial index, so no probe,
//! pick or association sees it). Undo restores it. An undone copy is *gone*: stowed the same
//! way and, besides, not part of the scene (the state document leaves it out) until a redo
//! brings it back.

use walkedit_ecs::{StateHash, StateHasher, World};
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::Visibility;

/// Where an object is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Presence {
    /// In the world: visible and tangible.
    #[default]
    Placed,
    /// Deleted or in the knapsack: invisible and intangible, kept until the session ends.
    Stowed,
    /// An undone copy: invisible, intangible and not part of the scene.
    Gone,
}

/// Each object's [`Presence`] (resource), indexed like `WorldDb::instances`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Stowed(pub Vec<Presence>);

impl Stowed {
    /// Every one of `objects` objects placed.
    #[must_use]
    pub fn new(objects: usize) -> Self {
        Self(vec![Presence::Placed; objects])
    }

    /// Where `object` is (placed for an unknown index).
    #[must_use]
    pub fn of(&self, object: usize) -> Presence {
        self.0.get(object).copied().unwrap_or_default()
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

    /// Sets where `object` is (the table grows as needed).
    pub fn set(&mut self, object: usize, presence: Presence) {
        if self.0.len() <= object {
            self.0.resize(object + 1, Presence::Placed);
        }
        self.0[object] = presence;
    }
}

impl StateHash for Stowed {
    fn state_hash(&self, hasher: &mut StateHasher) {
        let bytes: Vec<u8> = self.0.iter().map(|p| *p as u8).collect();
        hasher.add(&bytes);
    }
}

/// Puts `object` in the world or takes it out: its spatial entry enabled or disabled (the
/// index brought up to date), its visibility filing added or removed, its [`Stowed`] entry
/// set. An unknown object is ignored.
pub fn set_presence(world: &mut World, object: usize, presence: Presence) {
    if object >= world.resource::<WorldDb>().instances.len() {
        return;
    }
    let placed = presence == Presence::Placed;
    world.resource_scope(|world, visibility: &mut Visibility| {
        let db = world.resource_mut::<WorldDb>();
        if let Some(slot) = db.instances[object].slot {
            // The slot is the instance's own: the index cannot refuse it.
            let _ = db.spatial.set_enabled(slot, placed);
            db.spatial.update();
        }
        if placed {
            visibility.add_instance(object, &db.instances[object]);
        } else {
            visibility.remove_instance(object);
        }
    });
    world.resource_mut::<Stowed>().set(object, presence);
}
