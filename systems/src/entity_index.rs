//! [`ObjectEntities`]: the entity of each thing the world database addresses by index, and the
//! index of each such entity.
//!
//! # Design
//! The spatial index, the visibility index and the renderer address objects by their row (the
//! `ObjectIndex` component, given in order as objects are made), structure pieces by their row
//! of the structure's pieces and elevator cars by their row of the platforms; the spatial index
//! reports a hit as that address ([`ProbeTarget`]). Everything above it — probes, the ADP, links, the gathering, the undo
//! log — names things by [`Entity`]; this resource turns an address into its entity
//! ([`of_target`](ObjectEntities::of_target), one array read) and an entity back into its
//! address ([`target_of`](ObjectEntities::target_of), one array read by the entity's slot,
//! checked against the handle). It lives outside `frame`, `grouping` and `association` so all
//! can read it without importing each other.

use walkedit_ecs::{Entity, StateHash, StateHasher};
use walkedit_engine::database::ProbeTarget;

/// No address (a reverse-table slot of an entity that is not an object, piece or car).
const NONE: u32 = u32::MAX;

/// The entity of every object, structure piece and elevator car, by the index the world
/// database gives it, and back (resource).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ObjectEntities {
    objects: Vec<Entity>,
    pieces: Vec<Entity>,
    platforms: Vec<Entity>,
    /// The spatial-index id ([`ProbeTarget::id`]) of each entity by its slot index.
    ids: Vec<u32>,
}

impl ObjectEntities {
    /// The entities of the objects, the structure pieces and the cars, each in index order.
    #[must_use]
    pub fn new(objects: Vec<Entity>, pieces: Vec<Entity>, platforms: Vec<Entity>) -> Self {
        let mut entities = Self::default();
        for (i, &e) in pieces.iter().enumerate() {
            entities.set_id(e, ProbeTarget::Structure(i));
        }
        for (i, &e) in platforms.iter().enumerate() {
            entities.set_id(e, ProbeTarget::Platform(i));
        }
        entities.pieces = pieces;
        entities.platforms = platforms;
        entities.extend_objects(objects);
        entities
    }

    fn set_id(&mut self, entity: Entity, target: ProbeTarget) {
        let slot = entity.index() as usize;
        if self.ids.len() <= slot {
            self.ids.resize(slot + 1, NONE);
        }
        self.ids[slot] = target.id();
    }

    /// The entity of each structure piece, by piece index.
    #[must_use]
    pub fn pieces(&self) -> &[Entity] {
        &self.pieces
    }

    /// Names the structure pieces anew (after structure editing renumbered them): `pieces[i]`
    /// is piece `i`'s entity; entities that are no longer pieces lose their address.
    pub fn set_pieces(&mut self, pieces: Vec<Entity>) {
        for e in std::mem::take(&mut self.pieces) {
            if let Some(id) = self.ids.get_mut(e.index() as usize) {
                *id = NONE;
            }
        }
        for (i, &e) in pieces.iter().enumerate() {
            self.set_id(e, ProbeTarget::Structure(i));
        }
        self.pieces = pieces;
    }

    /// The entity of object `index`.
    #[must_use]
    #[inline]
    pub fn of(&self, index: usize) -> Option<Entity> {
        self.objects.get(index).copied()
    }

    /// The entity of what a probe hit.
    #[must_use]
    #[inline]
    pub fn of_target(&self, target: ProbeTarget) -> Option<Entity> {
        match target {
            ProbeTarget::Object(i) => self.objects.get(i),
            ProbeTarget::Structure(i) => self.pieces.get(i),
            ProbeTarget::Platform(i) => self.platforms.get(i),
        }
        .copied()
    }

    /// The address of the object, piece or car whose entity `entity` was (whether it is still
    /// alive is the world's to say).
    #[must_use]
    #[inline]
    pub fn target_of(&self, entity: Entity) -> Option<ProbeTarget> {
        let id = *self.ids.get(entity.index() as usize)?;
        if id == NONE {
            return None;
        }
        let target = ProbeTarget::from_id(id);
        (self.of_target(target) == Some(entity)).then_some(target)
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

    /// The row of the object whose entity `entity` was (none for a piece, a car or anything
    /// else).
    #[must_use]
    #[inline]
    pub fn row_of(&self, entity: Entity) -> Option<usize> {
        // An object's id is its row; a piece's, a car's and no address have kind bits set.
        let id = *self.ids.get(entity.index() as usize)?;
        match ProbeTarget::from_id(id) {
            ProbeTarget::Object(row) if self.objects.get(row) == Some(&entity) => Some(row),
            _ => None,
        }
    }

    /// The entities of the objects in `rows`, ascending (a row without one is left out).
    #[must_use]
    pub fn of_rows(&self, rows: &[usize]) -> Vec<Entity> {
        let mut out: Vec<Entity> = rows.iter().filter_map(|&r| self.of(r)).collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Adds the entities of objects made at the next rows (copies, loads).
    pub fn extend_objects(&mut self, spawned: impl IntoIterator<Item = Entity>) {
        for entity in spawned {
            self.set_id(entity, ProbeTarget::Object(self.objects.len()));
            self.objects.push(entity);
        }
    }
}

impl StateHash for ObjectEntities {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.objects.len());
    }
}
