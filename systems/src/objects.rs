//! [`Objects`]: what the editing model reads about the things of the world, by entity.
//!
//! # Design
//! The probes, the association procedures, the manipulation, the grouping queries and the
//! simulation name every object, structure piece and car by its [`Entity`] and read what they
//! need of it — an object's placement, class, body, world bounds, cells and name, whether it is
//! tangible — through this one view, together with the shared tables (classes,
//! structure, cells, the spatial index) of the world database. It reads an object's components
//! through [`View`]s, and turns an entity into the row the spatial and visibility indexes know
//! it by ([`ObjectEntities`]) and back. The engine's services (the renderer, the visibility
//! index, the overlays) read the objects through the same view, as an [`ObjectTable`] by row.

use glam::Affine3A;
use std::sync::Arc;
use walkedit_ecs::{Entity, System, View, World};
use walkedit_engine::building::CellId;
use walkedit_engine::database::{Class, Instance, ObjectTable, PartOf, WorldDb};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::pieces::PolyObject;

use crate::components::{
    Body, CellSpan, ClassRef, DoorLeaf, Joint, Name, Part, Parts, SpatialSlot, Statement, Stowed,
    Transform, WorldBounds,
};

/// `system` declaring what an [`Objects`] reads: the database, the entity map and the
/// components it reads (every system that makes one declares this; the access checker holds
/// it to that).
#[must_use]
pub fn reads_objects(system: System) -> System {
    system
        .reads_resource::<WorldDb>()
        .reads_resource::<ObjectEntities>()
        .reads::<Transform>()
        .reads::<ClassRef>()
        .reads::<WorldBounds>()
        .reads::<CellSpan>()
        .reads::<Name>()
        .reads::<Stowed>()
        .reads::<Body>()
        .reads::<Part>()
        .reads::<Joint>()
        .reads::<Parts>()
        .reads::<DoorLeaf>()
}
use crate::entity_index::ObjectEntities;

/// Read-only access to the things of the world by entity, and to the shared tables.
pub struct Objects<'w> {
    db: &'w WorldDb,
    entities: &'w ObjectEntities,
    transforms: View<'w, Transform>,
    classes: View<'w, ClassRef>,
    bounds: View<'w, WorldBounds>,
    cells: View<'w, CellSpan>,
    names: View<'w, Name>,
    stowed: View<'w, Stowed>,
    bodies: View<'w, Body>,
    parts: View<'w, Part>,
    joints: View<'w, Joint>,
    children: View<'w, Parts>,
    leaves: View<'w, DoorLeaf>,
}

impl std::fmt::Debug for Objects<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Objects")
            .field("objects", &self.entities.len())
            .finish_non_exhaustive()
    }
}

impl<'w> Objects<'w> {
    /// The objects of `world`: its [`WorldDb`] and [`ObjectEntities`] resources and the
    /// components of its entities (a system that makes one reads them all:
    /// [`reads_objects`]).
    #[must_use]
    pub fn of_world(world: &'w World) -> Self {
        Self {
            db: world.resource(),
            entities: world.resource(),
            transforms: world.view(),
            classes: world.view(),
            bounds: world.view(),
            cells: world.view(),
            names: world.view(),
            stowed: world.view(),
            bodies: world.view(),
            parts: world.view(),
            joints: world.view(),
            children: world.view(),
            leaves: world.view(),
        }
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

    /// Where object `object` stands.
    #[must_use]
    #[inline]
    pub fn placement(&self, object: Entity) -> Option<Affine3A> {
        self.transforms.get(object).map(|t| t.0)
    }

    /// The index of object `object`'s class.
    #[must_use]
    #[inline]
    pub fn class_index(&self, object: Entity) -> Option<usize> {
        self.classes.get(object).map(|c| c.0)
    }

    /// Object `object`'s class.
    #[must_use]
    #[inline]
    pub fn class(&self, object: Entity) -> Option<&'w Class> {
        self.db.classes.get(self.class_index(object)?)
    }

    /// Object `object`'s body: its convex pieces and mass properties in its own frame.
    #[must_use]
    #[inline]
    pub fn body(&self, object: Entity) -> Option<&'w Arc<PolyObject>> {
        self.bodies.get(object).map(|b| &b.0)
    }

    /// Object `object`'s world bounds.
    #[must_use]
    #[inline]
    pub fn bounds(&self, object: Entity) -> Option<Aabb> {
        self.bounds.get(object).map(|b| b.0)
    }

    /// The cells object `object`'s bounds touch, ascending (none for an unknown object).
    #[must_use]
    #[inline]
    pub fn cells(&self, object: Entity) -> &'w [CellId] {
        self.cells.get(object).map_or(&[], |c| c.0.as_slice())
    }

    /// Whether object `object` is in the world for probes: an object that is not stowed
    /// (the knapsack and deletion also disable it in the spatial index). Anything that is not
    /// an object is not.
    #[must_use]
    #[inline]
    pub fn is_tangible(&self, object: Entity) -> bool {
        self.classes.get(object).is_some() && self.stowed.get(object).is_none()
    }

    /// The name of the object, structure piece or elevator car `thing` (empty if it is none).
    #[must_use]
    pub fn name(&self, thing: Entity) -> &'w str {
        self.names.get(thing).map_or("", |n| n.0.as_str())
    }

    /// How many rows there are (objects ever made this session, despawned ones included).
    #[must_use]
    pub fn len(&self) -> usize {
        self.entities.len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entities.is_empty()
    }

    /// Every object that exists (placed, stowed or gone, not despawned), in row order.
    pub fn iter(&self) -> impl Iterator<Item = Entity> + '_ {
        let (entities, classes) = (self.entities, &self.classes);
        (0..entities.len())
            .filter_map(move |row| entities.of(row))
            .filter(move |&e| classes.get(e).is_some())
    }

    /// What part `object` is of what (none for an object that is no part).
    #[must_use]
    #[inline]
    pub fn part(&self, object: Entity) -> Option<Part> {
        self.parts.get(object).copied()
    }

    /// Part `object`'s joint.
    #[must_use]
    #[inline]
    pub fn joint(&self, object: Entity) -> Option<walkedit_engine::database::Joint> {
        self.joints.get(object).map(|j| j.0)
    }

    /// The parts hanging directly on `object` (an object or a part), in part order.
    #[must_use]
    #[inline]
    pub fn parts(&self, object: Entity) -> &'w [Entity] {
        self.children.get(object).map_or(&[], |p| p.0.as_slice())
    }

    /// `object`'s parts and theirs, depth first (none for a rigid object).
    #[must_use]
    pub fn all_parts(&self, object: Entity) -> Vec<Entity> {
        let mut out = Vec::new();
        let mut stack: Vec<Entity> = self.parts(object).iter().rev().copied().collect();
        while let Some(p) = stack.pop() {
            out.push(p);
            stack.extend(self.parts(p).iter().rev());
        }
        out
    }

    /// Which of the database's door leaves `object` is (none for anything else).
    #[must_use]
    #[inline]
    pub fn door_leaf(&self, object: Entity) -> Option<usize> {
        self.leaves.get(object).map(|l| l.0)
    }

    /// The whole object `object` is a part of (itself when it is no part).
    #[must_use]
    #[inline]
    pub fn whole(&self, object: Entity) -> Entity {
        self.part(object).map_or(object, |p| p.owner)
    }

    /// Part `object`'s joint value, read back from its placement and its parent's.
    #[must_use]
    pub fn joint_value(&self, object: Entity) -> Option<f32> {
        let joint = self.joint(object)?;
        let parent = self.placement(self.part(object)?.parent)?;
        Some(joint.value_of(parent.inverse() * self.placement(object)?))
    }

    /// The name of part `object` in its owner's class (`drawer`), as `joint` names it.
    #[must_use]
    pub fn part_name(&self, object: Entity) -> Option<&'w str> {
        let part = self.part(object)?;
        let class = self.class(part.owner)?;
        class.parts.get(part.index).map(|p| p.name.as_str())
    }

    /// The joint values of `object`'s parts (name, value), in its class's part order.
    #[must_use]
    pub fn joint_values(&self, object: Entity) -> Vec<(String, f32)> {
        let mut parts = self.all_parts(object);
        parts.sort_by_key(|&p| self.part(p).map(|p| p.index));
        parts
            .into_iter()
            .filter_map(|p| Some((self.part_name(p)?.to_owned(), self.joint_value(p)?)))
            .collect()
    }

    /// The first object that exists called `name`.
    #[must_use]
    pub fn named(&self, name: &str) -> Option<Entity> {
        self.iter().find(|&o| self.name(o) == name)
    }
}

impl ObjectTable for Objects<'_> {
    fn rows(&self) -> usize {
        self.entities.len()
    }

    #[inline]
    fn class_of(&self, row: usize) -> Option<usize> {
        self.class_index(self.entities.of(row)?)
    }

    #[inline]
    fn placement_of(&self, row: usize) -> Option<Affine3A> {
        self.placement(self.entities.of(row)?)
    }

    #[inline]
    fn bounds_of(&self, row: usize) -> Option<Aabb> {
        self.bounds(self.entities.of(row)?)
    }

    fn cells_of(&self, row: usize) -> &[CellId] {
        self.entities.of(row).map_or(&[], |e| self.cells(e))
    }
}

/// The object at `row` of `world` as an engine instance record (a snapshot; none for a
/// vacant row): what writeback and tools that read objects as a table take.
#[must_use]
pub fn instance_record(world: &World, row: usize) -> Option<Instance> {
    let objects = Objects::of_world(world);
    record(world, &objects, objects.entity(row)?)
}

/// `object`'s record, read through `objects` (of `world`).
fn record(world: &World, objects: &Objects<'_>, object: Entity) -> Option<Instance> {
    Some(Instance {
        name: objects.name(object).to_owned(),
        class: objects.class_index(object)?,
        placement: objects.placement(object)?,
        bounds: objects.bounds(object)?,
        cells: objects.cells(object).to_vec(),
        slot: world.get::<SpatialSlot>(object).map(|s| s.0),
        at: world.get::<Statement>(object)?.0,
        part: objects.part(object).and_then(|p| {
            Some(PartOf {
                owner: objects.row(p.owner)?,
                parent: objects.row(p.parent)?,
                index: p.index,
            })
        }),
        joints: objects.joint_values(object),
    })
}

/// A snapshot of the objects in `world` (neither stowed nor gone) as engine instance records,
/// in row order: what writeback takes. Door leaves are structure, written with their `door`
/// statements ([`door_leaf_values`]), not here.
#[must_use]
pub fn placed_instances(world: &World) -> Vec<Instance> {
    let objects = Objects::of_world(world);
    objects
        .iter()
        .filter(|&o| objects.is_tangible(o) && objects.door_leaf(o).is_none())
        .filter_map(|o| record(world, &objects, o))
        .collect()
}

/// How far each door leaf of `world` stands open, degrees, by leaf (index into the database's
/// door leaves; none for a leaf whose entity is gone).
#[must_use]
pub fn door_leaf_values(world: &World) -> Vec<Option<f32>> {
    let objects = Objects::of_world(world);
    objects
        .db()
        .door_leaves
        .iter()
        .map(|l| {
            let placement = objects.placement(objects.entity(l.row)?)?;
            Some(l.value_at(placement))
        })
        .collect()
}
