//! [`Objects`]: what the editing model reads about the things of the world, by entity.
//!
//! # Design
//! The probes, the association procedures, the manipulation, the grouping queries and the
//! simulation name every object, structure piece and car by its [`Entity`] and read what they
//! need of it — an object's placement, class, world bounds, cells and name, whether it is
//! tangible — through this one copyable view, together with the shared tables (classes,
//! structure, cells, the spatial index) of the world database. The view turns an entity into
//! the address the database and its indexes know it by ([`ObjectEntities`]) and reads the
//! record there; a procedure never indexes the database's instance table itself, so where an
//! object's data is kept is this module's business alone.

use glam::Affine3A;
use walkedit_ecs::{Entity, World};
use walkedit_engine::building::CellId;
use walkedit_engine::database::{Class, Instance, ProbeTarget, WorldDb};
use walkedit_engine::geom::Aabb;

use crate::entity_index::ObjectEntities;

/// Read-only access to the things of the world by entity, and to the shared tables.
#[derive(Clone, Copy)]
pub struct Objects<'w> {
    db: &'w WorldDb,
    entities: &'w ObjectEntities,
}

impl std::fmt::Debug for Objects<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Objects")
            .field("objects", &self.entities.len())
            .finish_non_exhaustive()
    }
}

impl<'w> Objects<'w> {
    /// The objects of `db`, whose things have the entities `entities`.
    #[must_use]
    pub fn new(db: &'w WorldDb, entities: &'w ObjectEntities) -> Self {
        Self { db, entities }
    }

    /// The objects of `world` (its [`WorldDb`] and [`ObjectEntities`] resources).
    #[must_use]
    pub fn of_world(world: &'w World) -> Self {
        Self::new(world.resource(), world.resource())
    }

    /// The world database: classes, structure, cells, the spatial index.
    #[must_use]
    pub fn db(&self) -> &'w WorldDb {
        self.db
    }

    /// The entity of each thing the database addresses, and back.
    #[must_use]
    pub fn entities(&self) -> &'w ObjectEntities {
        self.entities
    }

    /// The address of object `object` in the spatial and visibility indexes (none for
    /// anything else).
    #[must_use]
    #[inline]
    pub fn row(&self, object: Entity) -> Option<usize> {
        self.entities.row_of(object)
    }

    /// The entity of the object at address `row`.
    #[must_use]
    #[inline]
    pub fn entity(&self, row: usize) -> Option<Entity> {
        self.entities.of(row)
    }

    #[inline]
    fn record(&self, object: Entity) -> Option<&'w Instance> {
        self.db.instances.get(self.row(object)?)
    }

    /// Where object `object` stands.
    #[must_use]
    #[inline]
    pub fn placement(&self, object: Entity) -> Option<Affine3A> {
        self.record(object).map(|i| i.placement)
    }

    /// The index of object `object`'s class.
    #[must_use]
    #[inline]
    pub fn class_index(&self, object: Entity) -> Option<usize> {
        self.record(object).map(|i| i.class)
    }

    /// Object `object`'s class.
    #[must_use]
    #[inline]
    pub fn class(&self, object: Entity) -> Option<&'w Class> {
        self.db.classes.get(self.class_index(object)?)
    }

    /// Object `object`'s world bounds.
    #[must_use]
    #[inline]
    pub fn bounds(&self, object: Entity) -> Option<Aabb> {
        self.record(object).map(|i| i.bounds)
    }

    /// The cells object `object`'s bounds touch, ascending (none for an unknown object).
    #[must_use]
    #[inline]
    pub fn cells(&self, object: Entity) -> &'w [CellId] {
        self.record(object).map_or(&[], |i| i.cells.as_slice())
    }

    /// Whether object `object` is in the world for probes: not stowed (disabled in the
    /// spatial index). An object without an index entry counts as tangible; anything that is
    /// not an object does not.
    #[must_use]
    pub fn is_tangible(&self, object: Entity) -> bool {
        self.record(object).is_some_and(|inst| {
            inst.slot.and_then(|s| self.db.spatial.is_enabled(s)) != Some(false)
        })
    }

    /// The name of the object, structure piece or elevator car `thing` (empty if it is none).
    #[must_use]
    pub fn name(&self, thing: Entity) -> &'w str {
        self.entities
            .target_of(thing)
            .map_or("", |target| target_name(self.db, target))
    }

    /// How many objects there are.
    #[must_use]
    pub fn len(&self) -> usize {
        self.entities.len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entities.is_empty()
    }

    /// Every object, in address order.
    pub fn iter(&self) -> impl Iterator<Item = Entity> + 'w {
        let entities = self.entities;
        (0..entities.len()).filter_map(move |row| entities.of(row))
    }
}

/// The name of a database address: the instance, structure piece or elevator car's name.
#[must_use]
pub fn target_name(db: &WorldDb, target: ProbeTarget) -> &str {
    match target {
        ProbeTarget::Object(i) => db.instances.get(i).map_or("", |o| o.name.as_str()),
        ProbeTarget::Structure(i) => db.structure.pieces.get(i).map_or("", |p| p.name.as_str()),
        ProbeTarget::Platform(i) => db.platforms.get(i).map_or("", |p| p.name.as_str()),
    }
}
