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
    /// The row of each object by its entity's slot index (`u32::MAX` for none).
    rows: Vec<u32>,
    pieces: Vec<Entity>,
    platforms: Vec<Entity>,
}

impl ObjectEntities {
    /// The entities of the objects, the structure pieces and the cars, each in index order.
    #[must_use]
    pub fn new(objects: Vec<Entity>, pieces: Vec<Entity>, platforms: Vec<Entity>) -> Self {
        let mut entities = Self {
            objects: Vec::new(),
            rows: Vec::new(),
            pieces,
            platforms,
        };
        entities.extend_objects(objects);
        entities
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

    /// The row of the object whose entity `entity` was (whether it is still alive is the
    /// world's to say).
    #[must_use]
    pub fn row_of(&self, entity: Entity) -> Option<usize> {
        let row = *self.rows.get(entity.index() as usize)? as usize;
        (self.objects.get(row) == Some(&entity)).then_some(row)
    }

    /// Adds the entities of objects appended to the instance table (copies, loads).
    pub fn extend_objects(&mut self, spawned: impl IntoIterator<Item = Entity>) {
        for entity in spawned {
            let slot = entity.index() as usize;
            if self.rows.len() <= slot {
                self.rows.resize(slot + 1, u32::MAX);
            }
            self.rows[slot] = u32::try_from(self.objects.len()).unwrap_or(u32::MAX);
            self.objects.push(entity);
        }
    }
}

impl StateHash for ObjectEntities {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.objects.len());
    }
}
