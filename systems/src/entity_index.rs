//! [`ObjectEntities`]: the entity of each thing the world database addresses by index.
//!
//! # Design
//! The spatial index, the visibility index, the probes and the renderer still address objects
//! by their row of `WorldDb::instances`, structure pieces by their row of the structure's
//! pieces and elevator cars by their row of the platforms, which is how a probe names what it
//! hit ([`ProbeTarget`]). Components that name other entities (the association cache's links)
//! hold [`Entity`] handles instead; this resource turns a probe's target into its entity. It
//! lives outside `frame` and `grouping` so both can read it without importing each other.

use walkedit_ecs::{Entity, StateHash, StateHasher};
use walkedit_engine::database::ProbeTarget;

/// The entity of every object, structure piece and elevator car, by the index the world
/// database gives it (resource).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ObjectEntities {
    objects: Vec<Entity>,
    pieces: Vec<Entity>,
    platforms: Vec<Entity>,
}

impl ObjectEntities {
    /// The entities of the objects, the structure pieces and the cars, each in index order.
    #[must_use]
    pub fn new(objects: Vec<Entity>, pieces: Vec<Entity>, platforms: Vec<Entity>) -> Self {
        Self {
            objects,
            pieces,
            platforms,
        }
    }

    /// The entity of object `index`.
    #[must_use]
    pub fn of(&self, index: usize) -> Option<Entity> {
        self.objects.get(index).copied()
    }

    /// The entity of what a probe hit.
    #[must_use]
    pub fn of_target(&self, target: ProbeTarget) -> Option<Entity> {
        match target {
            ProbeTarget::Object(i) => self.objects.get(i),
            ProbeTarget::Structure(i) => self.pieces.get(i),
            ProbeTarget::Platform(i) => self.platforms.get(i),
        }
        .copied()
    }

    /// How many objects have an entity.
    #[must_use]
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    /// Whether no object has one.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// Adds the entities of objects appended to the instance table (copies, loads).
    pub fn extend_objects(&mut self, spawned: impl IntoIterator<Item = Entity>) {
        self.objects.extend(spawned);
    }
}

impl StateHash for ObjectEntities {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.objects.len());
    }
}
