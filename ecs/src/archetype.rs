//! Archetypes: every entity with the same set of component types lives in one table.
//!
//! An archetype holds one column per component type, sorted by [`ComponentId`], and the entity
//! of every row. Rows are dense: removing a row swaps the last row into its place, and the caller
//! fixes the moved entity's location. Archetypes are created on demand and never destroyed, so
//! an archetype index stays valid for the life of the world and query caches only ever grow.

use crate::column::Column;
use crate::component::{ComponentId, ComponentSet, Components};
use crate::entity::Entity;

/// One table of entities sharing a component set.
pub struct Archetype {
    ids: Box<[ComponentId]>,
    set: ComponentSet,
    columns: Box<[Box<dyn Column>]>,
    entities: Vec<Entity>,
}

impl Archetype {
    /// An empty archetype for the sorted, duplicate-free `ids`.
    pub(crate) fn new(ids: Box<[ComponentId]>, components: &Components) -> Self {
        debug_assert!(
            ids.windows(2).all(|w| w[0] < w[1]),
            "ids must be sorted and unique"
        );
        let mut set = ComponentSet::default();
        for &id in &ids {
            set.insert(id);
        }
        let columns = ids
            .iter()
            .map(|&id| (components.info(id).new_column)())
            .collect();
        Self {
            ids,
            set,
            columns,
            entities: Vec::new(),
        }
    }

    /// The component ids of this archetype, sorted.
    #[must_use]
    pub fn ids(&self) -> &[ComponentId] {
        &self.ids
    }

    /// The component set of this archetype.
    #[must_use]
    pub fn set(&self) -> &ComponentSet {
        &self.set
    }

    /// Number of entities (rows).
    #[must_use]
    pub fn len(&self) -> usize {
        self.entities.len()
    }

    /// Whether the archetype has no rows.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entities.is_empty()
    }

    /// The entity of every row.
    #[must_use]
    pub fn entities(&self) -> &[Entity] {
        &self.entities
    }

    /// The column index of `id`, if this archetype has it.
    #[must_use]
    pub fn column_index(&self, id: ComponentId) -> Option<usize> {
        self.ids.binary_search(&id).ok()
    }

    /// The column at `index`.
    pub(crate) fn column(&self, index: usize) -> &dyn Column {
        &*self.columns[index]
    }

    /// The column at `index`, mutably.
    pub(crate) fn column_mut(&mut self, index: usize) -> &mut dyn Column {
        &mut *self.columns[index]
    }

    /// All columns, mutably (for taking several disjoint ones at once).
    pub(crate) fn columns_mut(&mut self) -> &mut [Box<dyn Column>] {
        &mut self.columns
    }

    /// All columns and the entity list, mutably, for batch spawns.
    pub(crate) fn columns_and_entities_mut(
        &mut self,
    ) -> (&mut [Box<dyn Column>], &mut Vec<Entity>) {
        (&mut self.columns, &mut self.entities)
    }

    /// Appends an entity row; its components must be pushed onto every column.
    pub(crate) fn push_entity(&mut self, entity: Entity) -> u32 {
        let row = u32::try_from(self.entities.len()).expect("more than u32::MAX rows");
        self.entities.push(entity);
        row
    }

    /// Drops the components of `row` and removes it; returns the entity moved into `row`.
    pub(crate) fn swap_remove_drop(&mut self, row: usize) -> Option<Entity> {
        for column in &mut *self.columns {
            column.swap_remove_drop(row);
        }
        self.swap_remove_entity(row)
    }

    /// Removes the entity of `row` after its columns were removed; returns the entity moved in.
    pub(crate) fn swap_remove_entity(&mut self, row: usize) -> Option<Entity> {
        self.entities.swap_remove(row);
        self.entities.get(row).copied()
    }

    /// Whether every column has exactly one value per entity (the table invariant).
    pub(crate) fn is_consistent(&self) -> bool {
        self.columns.iter().all(|c| c.len() == self.entities.len())
    }
}

/// Two distinct archetypes, both mutably.
pub(crate) fn pair_mut(
    archetypes: &mut [Archetype],
    a: usize,
    b: usize,
) -> (&mut Archetype, &mut Archetype) {
    assert_ne!(a, b, "an archetype cannot be paired with itself");
    if a < b {
        let (lo, hi) = archetypes.split_at_mut(b);
        (&mut lo[a], &mut hi[0])
    } else {
        let (lo, hi) = archetypes.split_at_mut(a);
        (&mut hi[0], &mut lo[b])
    }
}
