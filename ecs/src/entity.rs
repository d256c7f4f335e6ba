//! Entity handles and their allocator.
//!
//! An [`Entity`] is an index into the allocator's slot table plus the generation that slot had
//! when the entity was spawned. Despawning bumps the slot's generation, so an old handle kept in
//! a component (an association link, say) no longer matches and is detected as stale instead of
//! silently naming whatever was spawned into the slot later. A slot whose generation would wrap
//! is retired for good. Freed slots are reused last-freed-first, so the same sequence of spawns
//! and despawns always yields the same handles.

use std::fmt;
use std::num::NonZeroU32;

/// A handle to an entity: slot index plus generation.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Entity {
    index: u32,
    generation: NonZeroU32,
}

impl Entity {
    /// The slot index of this entity.
    #[must_use]
    pub const fn index(self) -> u32 {
        self.index
    }

    /// The generation of the slot when this entity was spawned.
    #[must_use]
    pub const fn generation(self) -> u32 {
        self.generation.get()
    }

    /// Packs the handle into 64 bits (generation high, index low).
    #[must_use]
    pub const fn to_bits(self) -> u64 {
        ((self.generation.get() as u64) << 32) | self.index as u64
    }

    /// Unpacks a handle made by [`Entity::to_bits`]; `None` when the generation is zero.
    #[must_use]
    pub const fn from_bits(bits: u64) -> Option<Self> {
        match NonZeroU32::new((bits >> 32) as u32) {
            Some(generation) => Some(Self {
                index: bits as u32,
                generation,
            }),
            None => None,
        }
    }
}

impl fmt::Debug for Entity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}v{}", self.index, self.generation)
    }
}

impl fmt::Display for Entity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// Where an entity's components live: archetype and row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Location {
    pub archetype: u32,
    pub row: u32,
}

#[derive(Clone, Copy, Debug)]
struct Slot {
    generation: NonZeroU32,
    location: Option<Location>,
}

/// The slot table: generations, locations and the free list.
#[derive(Default, Debug)]
pub(crate) struct Entities {
    slots: Vec<Slot>,
    free: Vec<u32>,
    alive: usize,
}

impl Entities {
    /// Allocates a handle; the caller must [`Entities::set_location`] it.
    pub fn alloc(&mut self) -> Entity {
        self.alive += 1;
        if let Some(index) = self.free.pop() {
            let slot = &self.slots[index as usize];
            return Entity {
                index,
                generation: slot.generation,
            };
        }
        let index = u32::try_from(self.slots.len()).expect("more than u32::MAX entities");
        self.slots.push(Slot {
            generation: NonZeroU32::MIN,
            location: None,
        });
        Entity {
            index,
            generation: NonZeroU32::MIN,
        }
    }

    /// Reserves room for `additional` more handles.
    pub fn reserve(&mut self, additional: usize) {
        self.slots
            .reserve(additional.saturating_sub(self.free.len()));
    }

    /// Frees a live handle and returns where its components were.
    pub fn free(&mut self, entity: Entity) -> Option<Location> {
        let slot = self.slot_mut(entity)?;
        let location = slot.location.take();
        // A slot whose generation would wrap is retired: no stale handle can match it again.
        if let Some(next) = slot.generation.checked_add(1) {
            slot.generation = next;
            self.free.push(entity.index);
        }
        self.alive -= 1;
        location
    }

    /// Whether `entity` is live (its generation matches the slot's).
    pub fn contains(&self, entity: Entity) -> bool {
        self.slots
            .get(entity.index as usize)
            .is_some_and(|s| s.generation == entity.generation && s.location.is_some())
    }

    /// The location of a live entity.
    #[inline]
    pub fn location(&self, entity: Entity) -> Option<Location> {
        let slot = self.slots.get(entity.index as usize)?;
        (slot.generation == entity.generation)
            .then_some(slot.location)
            .flatten()
    }

    /// Records where a live entity's components are.
    pub fn set_location(&mut self, entity: Entity, location: Location) {
        let slot = &mut self.slots[entity.index as usize];
        debug_assert_eq!(slot.generation, entity.generation, "stale handle {entity}");
        slot.location = Some(location);
    }

    /// Updates the row of the entity held in `index` (after a swap-remove moved it).
    pub fn set_row(&mut self, index: u32, row: u32) {
        if let Some(location) = &mut self.slots[index as usize].location {
            location.row = row;
        }
    }

    /// Number of live entities.
    pub fn len(&self) -> usize {
        self.alive
    }

    /// Live entities in slot order.
    pub fn iter(&self) -> impl Iterator<Item = Entity> + '_ {
        self.slots.iter().enumerate().filter_map(|(i, s)| {
            s.location.map(|_| Entity {
                index: i as u32,
                generation: s.generation,
            })
        })
    }

    fn slot_mut(&mut self, entity: Entity) -> Option<&mut Slot> {
        self.slots
            .get_mut(entity.index as usize)
            .filter(|s| s.generation == entity.generation && s.location.is_some())
    }

    /// Test hook: pretend the slot of `entity` has lived through many generations.
    #[cfg(test)]
    pub fn force_generation(&mut self, index: u32, generation: NonZeroU32) {
        self.slots[index as usize].generation = generation;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spawned(entities: &mut Entities) -> Entity {
        let e = entities.alloc();
        entities.set_location(
            e,
            Location {
                archetype: 0,
                row: 0,
            },
        );
        e
    }

    #[test]
    fn freed_slot_is_reused_with_a_new_generation() {
        let mut entities = Entities::default();
        let a = spawned(&mut entities);
        entities.free(a);
        let b = spawned(&mut entities);
        assert_eq!(a.index(), b.index());
        assert_ne!(a, b);
        assert!(!entities.contains(a));
        assert!(entities.contains(b));
    }

    #[test]
    fn a_slot_whose_generation_would_wrap_is_retired() {
        let mut entities = Entities::default();
        let a = spawned(&mut entities);
        entities.force_generation(a.index(), NonZeroU32::MAX);
        let old = Entity::from_bits(u64::from(u32::MAX) << 32).unwrap();
        assert!(entities.contains(old));
        entities.free(old);
        let b = spawned(&mut entities);
        assert_ne!(
            b.index(),
            old.index(),
            "the retired slot must not be reused"
        );
        assert!(!entities.contains(old));
    }

    #[test]
    fn bits_round_trip() {
        let mut entities = Entities::default();
        let a = spawned(&mut entities);
        assert_eq!(Entity::from_bits(a.to_bits()), Some(a));
        assert_eq!(Entity::from_bits(7), None);
    }
}
