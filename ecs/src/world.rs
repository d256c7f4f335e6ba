//! The world: entities, their components in archetype tables, resources, events and commands.
//!
//! Structural changes (spawn, insert, remove, despawn) move an entity's row between archetypes.
//! The archetype reached from a given archetype by inserting or removing a given bundle type is
//! cached as an edge, so repeated changes cost one table lookup plus the moves themselves.
//!
//! While a scheduled system runs, the world knows its declared access and checks every query,
//! component and resource access against it (see [`crate::access`]).

use std::any::{type_name, TypeId};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::access::ActiveAccess;
use crate::archetype::{pair_mut, Archetype};
use crate::bundle::Bundle;
use crate::column::{typed, typed_mut, Column};
use crate::commands::CommandBuffer;
use crate::component::{Component, ComponentId, Components};
use crate::entity::{Entities, Entity, Location};
use crate::error::EcsError;
use crate::events::Events;
use crate::fast_hash::FastMap;
use crate::hash::{StateHash, StateHasher};
use crate::query::QueryCache;
use crate::resources::{Resource, Resources};

/// Where a bundle type is spawned: its archetype and the column of each tuple element.
struct SpawnInfo {
    archetype: u32,
    cols: Box<[usize]>,
}

/// The archetype reached by inserting a bundle, and how columns map into it.
struct InsertEdge {
    target: u32,
    /// Target column of each bundle element.
    cols: Box<[usize]>,
    /// Target column of each source column.
    moves: Box<[usize]>,
}

/// The archetype reached by removing a bundle, and how columns map into it.
struct RemoveEdge {
    target: u32,
    /// Source column of each bundle element.
    cols: Box<[usize]>,
    /// Target column of each source column; `None` for removed ones.
    moves: Box<[Option<usize>]>,
}

type ComponentHashFn = fn(&dyn Column, usize, &mut StateHasher);
type ResourceHashFn = fn(&Resources, &mut StateHasher);

static NEXT_WORLD_ID: AtomicU64 = AtomicU64::new(1);

/// Entities, components, resources, events and the command buffer.
pub struct World {
    id: u64,
    entities: Entities,
    components: Components,
    archetypes: Vec<Archetype>,
    archetype_index: FastMap<Box<[ComponentId]>, u32>,
    spawn_info: FastMap<TypeId, SpawnInfo>,
    insert_edges: FastMap<(u32, TypeId), InsertEdge>,
    remove_edges: FastMap<(u32, TypeId), Result<RemoveEdge, &'static str>>,
    queries: QueryCache,
    resources: Resources,
    event_swaps: Vec<fn(&mut Resources)>,
    commands: CommandBuffer,
    hashed_components: Vec<(ComponentId, ComponentHashFn)>,
    hashed_resources: Vec<(TypeId, ResourceHashFn)>,
    active: Option<ActiveAccess>,
}

impl Default for World {
    fn default() -> Self {
        Self::new()
    }
}

impl World {
    /// An empty world.
    #[must_use]
    pub fn new() -> Self {
        let components = Components::default();
        let empty = Archetype::new(Box::new([]), &components);
        let mut archetype_index = FastMap::default();
        archetype_index.insert(Box::<[ComponentId]>::from([]), 0);
        Self {
            id: NEXT_WORLD_ID.fetch_add(1, Ordering::Relaxed),
            entities: Entities::default(),
            components,
            archetypes: vec![empty],
            archetype_index,
            spawn_info: FastMap::default(),
            insert_edges: FastMap::default(),
            remove_edges: FastMap::default(),
            queries: QueryCache::default(),
            resources: Resources::default(),
            event_swaps: Vec::new(),
            commands: CommandBuffer::default(),
            hashed_components: Vec::new(),
            hashed_resources: Vec::new(),
            active: None,
        }
    }

    /// A process-unique id of this world (schedules cache resolved access by it).
    #[must_use]
    pub fn id(&self) -> u64 {
        self.id
    }

    // ----- entities -------------------------------------------------------------------------

    /// Spawns an entity with the components of `bundle`.
    ///
    /// Panics when the bundle names one component type twice.
    pub fn spawn<B: Bundle>(&mut self, bundle: B) -> Entity {
        self.ensure_spawn_info::<B>();
        let info = &self.spawn_info[&TypeId::of::<B>()];
        let entity = self.entities.alloc();
        let archetype = &mut self.archetypes[info.archetype as usize];
        let row = archetype.len();
        bundle.put(archetype.columns_mut(), &info.cols, row);
        let row = archetype.push_entity(entity);
        self.entities.set_location(
            entity,
            Location {
                archetype: info.archetype,
                row,
            },
        );
        entity
    }

    /// Spawns one entity per bundle, column by column; returns them in order.
    pub fn spawn_batch<B: Bundle, I: IntoIterator<Item = B>>(&mut self, bundles: I) -> Vec<Entity> {
        self.ensure_spawn_info::<B>();
        let info = &self.spawn_info[&TypeId::of::<B>()];
        let iter = bundles.into_iter();
        let (lower, _) = iter.size_hint();
        let mut spawned = Vec::with_capacity(lower);
        let entities = &mut self.entities;
        entities.reserve(lower);
        let archetype_index = info.archetype;
        let archetype = &mut self.archetypes[archetype_index as usize];
        let (columns, rows) = archetype.columns_and_entities_mut();
        rows.reserve(lower);
        B::put_batch(iter, columns, &info.cols, || {
            let entity = entities.alloc();
            let row = rows.len() as u32;
            rows.push(entity);
            entities.set_location(
                entity,
                Location {
                    archetype: archetype_index,
                    row,
                },
            );
            spawned.push(entity);
        });
        spawned
    }

    /// Despawns `entity`, dropping its components.
    pub fn despawn(&mut self, entity: Entity) -> Result<(), EcsError> {
        let location = self
            .entities
            .free(entity)
            .ok_or(EcsError::NoSuchEntity(entity))?;
        let archetype = &mut self.archetypes[location.archetype as usize];
        if let Some(moved) = archetype.swap_remove_drop(location.row as usize) {
            self.entities.set_row(moved.index(), location.row);
        }
        Ok(())
    }

    /// Whether `entity` is alive. A handle whose slot was reused is not.
    #[must_use]
    #[inline]
    pub fn contains(&self, entity: Entity) -> bool {
        self.entities.contains(entity)
    }

    /// Number of live entities.
    #[must_use]
    pub fn len(&self) -> usize {
        self.entities.len()
    }

    /// Whether no entity is alive.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entities.len() == 0
    }

    /// The live entities in slot order.
    pub fn entities(&self) -> impl Iterator<Item = Entity> + '_ {
        self.entities.iter()
    }

    /// Number of archetypes (the empty one included).
    #[must_use]
    pub fn archetype_count(&self) -> usize {
        self.archetypes.len()
    }

    /// The component registry.
    #[must_use]
    pub fn components(&self) -> &Components {
        &self.components
    }

    /// Registers component `T` (ids follow first use) and returns its id.
    pub fn register<T: Component>(&mut self) -> ComponentId {
        self.components.register::<T>()
    }

    // ----- components -----------------------------------------------------------------------

    /// Adds the components of `bundle` to `entity`, replacing those it already has.
    pub fn insert<B: Bundle>(&mut self, entity: Entity, bundle: B) -> Result<(), EcsError> {
        let location = self
            .location(entity)
            .ok_or(EcsError::NoSuchEntity(entity))?;
        self.check_bundle_write::<B>("World::insert");
        let key = (location.archetype, TypeId::of::<B>());
        if !self.insert_edges.contains_key(&key) {
            let edge = self.insert_edge::<B>(location.archetype);
            self.insert_edges.insert(key, edge);
        }
        let edge = &self.insert_edges[&key];
        let row = location.row as usize;
        if edge.target == location.archetype {
            let archetype = &mut self.archetypes[row_archetype(location)];
            bundle.put(archetype.columns_mut(), &edge.cols, row);
            return Ok(());
        }
        let (source, target) = pair_mut(
            &mut self.archetypes,
            row_archetype(location),
            edge.target as usize,
        );
        for (from, &to) in edge.moves.iter().enumerate() {
            source
                .column_mut(from)
                .swap_remove_into(row, target.column_mut(to));
        }
        let new_row = target.len();
        bundle.put(target.columns_mut(), &edge.cols, new_row);
        finish_move(
            &mut self.entities,
            source,
            target,
            edge.target,
            entity,
            location,
        );
        Ok(())
    }

    /// Adds one component to `entity`, replacing it if present.
    pub fn insert_one<T: Component>(
        &mut self,
        entity: Entity,
        component: T,
    ) -> Result<(), EcsError> {
        self.insert(entity, (component,))
    }

    /// Removes the components of `B` from `entity` and returns them.
    ///
    /// Fails, changing nothing, when the entity lacks any of them.
    pub fn remove<B: Bundle>(&mut self, entity: Entity) -> Result<B, EcsError> {
        let location = self
            .location(entity)
            .ok_or(EcsError::NoSuchEntity(entity))?;
        self.check_bundle_write::<B>("World::remove");
        let key = (location.archetype, TypeId::of::<B>());
        if !self.remove_edges.contains_key(&key) {
            let edge = self.remove_edge::<B>(location.archetype);
            self.remove_edges.insert(key, edge);
        }
        let edge = match &self.remove_edges[&key] {
            Ok(edge) => edge,
            Err(component) => return Err(EcsError::MissingComponent { entity, component }),
        };
        let row = location.row as usize;
        if edge.target == location.archetype {
            // Only the empty bundle leaves the archetype unchanged.
            return Ok(B::take(&mut [], &[], row));
        }
        let (source, target) = pair_mut(
            &mut self.archetypes,
            row_archetype(location),
            edge.target as usize,
        );
        let removed = B::take(source.columns_mut(), &edge.cols, row);
        for (from, to) in edge.moves.iter().enumerate() {
            if let Some(to) = *to {
                source
                    .column_mut(from)
                    .swap_remove_into(row, target.column_mut(to));
            }
        }
        finish_move(
            &mut self.entities,
            source,
            target,
            edge.target,
            entity,
            location,
        );
        Ok(removed)
    }

    /// Removes one component from `entity` and returns it.
    pub fn remove_one<T: Component>(&mut self, entity: Entity) -> Result<T, EcsError> {
        self.remove::<(T,)>(entity).map(|(t,)| t)
    }

    /// The component `T` of `entity`.
    #[must_use]
    pub fn get<T: Component>(&self, entity: Entity) -> Option<&T> {
        let id = self.components.get::<T>()?;
        if let Some(active) = &self.active {
            active.check_component(id, false, "World::get", &self.components);
        }
        let location = self.location(entity)?;
        let archetype = &self.archetypes[row_archetype(location)];
        let column = archetype.column_index(id)?;
        Some(&typed::<T>(archetype.column(column))[location.row as usize])
    }

    /// The component `T` of `entity`, mutably.
    pub fn get_mut<T: Component>(&mut self, entity: Entity) -> Option<&mut T> {
        let id = self.components.get::<T>()?;
        if let Some(active) = &self.active {
            active.check_component(id, true, "World::get_mut", &self.components);
        }
        let location = self.location(entity)?;
        let archetype = &mut self.archetypes[row_archetype(location)];
        let column = archetype.column_index(id)?;
        Some(&mut typed_mut::<T>(archetype.column_mut(column))[location.row as usize])
    }

    /// Whether `entity` is alive and has `T`.
    #[must_use]
    pub fn has<T: Component>(&self, entity: Entity) -> bool {
        let (Some(id), Some(location)) = (self.components.get::<T>(), self.location(entity)) else {
            return false;
        };
        self.archetypes[row_archetype(location)].set().contains(id)
    }

    // ----- resources ------------------------------------------------------------------------

    /// Stores a resource, returning the one it replaces.
    pub fn insert_resource<R: Resource>(&mut self, value: R) -> Option<R> {
        self.check_resource::<R>(true);
        self.resources.insert(value)
    }

    /// Removes a resource and returns it.
    pub fn remove_resource<R: Resource>(&mut self) -> Option<R> {
        self.check_resource::<R>(true);
        self.resources.remove()
    }

    /// Whether the resource is present.
    #[must_use]
    pub fn contains_resource<R: Resource>(&self) -> bool {
        self.resources.contains::<R>()
    }

    /// Whether a resource of the type with this id is present (for checking a system's
    /// declared access, [`crate::SystemAccess::resources`], before it runs).
    #[must_use]
    pub fn contains_resource_id(&self, type_id: std::any::TypeId) -> bool {
        self.resources.contains_id(type_id)
    }

    /// The resource, if present.
    #[must_use]
    pub fn get_resource<R: Resource>(&self) -> Option<&R> {
        self.check_resource::<R>(false);
        self.resources.get()
    }

    /// The resource, mutably, if present.
    pub fn get_resource_mut<R: Resource>(&mut self) -> Option<&mut R> {
        self.check_resource::<R>(true);
        self.resources.get_mut()
    }

    /// The resource; panics, naming it, when it is missing.
    #[must_use]
    pub fn resource<R: Resource>(&self) -> &R {
        self.get_resource()
            .unwrap_or_else(|| missing_resource::<R>())
    }

    /// The resource, mutably; panics, naming it, when it is missing.
    pub fn resource_mut<R: Resource>(&mut self) -> &mut R {
        self.get_resource_mut()
            .unwrap_or_else(|| missing_resource::<R>())
    }

    /// Runs `f` with the resource taken out of the world, so `f` may use the world freely.
    ///
    /// Panics when the resource is missing.
    ///
    /// The value stays in its box while it is out (nothing is copied or allocated), so a scope
    /// costs two map operations whatever the resource's size.
    pub fn resource_scope<R: Resource, T>(&mut self, f: impl FnOnce(&mut World, &mut R) -> T) -> T {
        self.check_resource::<R>(true);
        let mut boxed = self
            .resources
            .take_boxed::<R>()
            .unwrap_or_else(|| missing_resource::<R>());
        let value = boxed
            .downcast_mut::<R>()
            .expect("resource keyed by its own type");
        let result = f(self, value);
        self.resources.put_boxed::<R>(boxed);
        result
    }

    // ----- events ---------------------------------------------------------------------------

    /// Registers event type `T` (its double buffer is swapped by [`World::swap_events`]).
    pub fn add_event<T: Resource>(&mut self) {
        if !self.resources.contains::<Events<T>>() {
            self.resources.insert(Events::<T>::default());
            self.event_swaps.push(|resources| {
                if let Some(events) = resources.get_mut::<Events<T>>() {
                    events.swap();
                }
            });
        }
    }

    /// Sends an event, readable by every system during the next frame.
    ///
    /// Panics when the event type was not added.
    pub fn send_event<T: Resource>(&mut self, event: T) {
        match self.get_resource_mut::<Events<T>>() {
            Some(events) => events.send(event),
            None => missing_event::<T>(),
        }
    }

    /// The events of type `T` sent during the previous frame.
    ///
    /// Panics when the event type was not added.
    #[must_use]
    pub fn read_events<T: Resource>(&self) -> &[T] {
        match self.get_resource::<Events<T>>() {
            Some(events) => events.read(),
            None => missing_event::<T>(),
        }
    }

    /// Swaps every event type's buffers, in registration order (once per frame).
    pub fn swap_events(&mut self) {
        for swap in &self.event_swaps {
            swap(&mut self.resources);
        }
    }

    // ----- commands -------------------------------------------------------------------------

    /// The world's command buffer, applied at the schedule's apply points.
    pub fn commands(&mut self) -> &mut CommandBuffer {
        &mut self.commands
    }

    /// Applies the world's command buffer in recorded order; returns the errors in order.
    ///
    /// Commands recorded while applying wait for the next apply point.
    pub fn apply_commands(&mut self) -> Vec<EcsError> {
        let mut commands = std::mem::take(&mut self.commands);
        commands.apply(self)
    }

    // ----- state hash -----------------------------------------------------------------------

    /// Makes component `T` part of the state hash (in registration order).
    pub fn hash_component<T: Component + StateHash>(&mut self) {
        let id = self.components.register::<T>();
        if self.hashed_components.iter().all(|(known, _)| *known != id) {
            self.hashed_components.push((id, |column, row, hasher| {
                typed::<T>(column)[row].state_hash(hasher)
            }));
        }
    }

    /// Makes resource `R` part of the state hash (in registration order).
    pub fn hash_resource<R: Resource + StateHash>(&mut self) {
        let type_id = TypeId::of::<R>();
        if self
            .hashed_resources
            .iter()
            .all(|(known, _)| *known != type_id)
        {
            self.hashed_resources.push((type_id, |resources, hasher| {
                hasher.add(&resources.get::<R>());
            }));
        }
    }

    /// A digest of every live entity (slot order) with its hashed components, then the hashed
    /// resources. Stable across runs and machines for the same world contents.
    #[must_use]
    pub fn state_hash(&self) -> u64 {
        let mut hasher = StateHasher::default();
        hasher.add(&self.entities.len());
        for entity in self.entities.iter() {
            hasher.add(&entity);
            let location = self.location(entity).expect("live entity has a location");
            let archetype = &self.archetypes[row_archetype(location)];
            for (id, hash) in &self.hashed_components {
                match archetype.column_index(*id) {
                    Some(column) => {
                        hasher.add(&1u8);
                        hash(archetype.column(column), location.row as usize, &mut hasher);
                    }
                    None => hasher.add(&0u8),
                }
            }
        }
        for (_, hash) in &self.hashed_resources {
            hash(&self.resources, &mut hasher);
        }
        hasher.finish()
    }

    /// Whether every archetype has one value per column per entity and every location is right.
    #[must_use]
    pub fn is_consistent(&self) -> bool {
        self.archetypes.iter().all(Archetype::is_consistent)
            && self.archetypes.iter().enumerate().all(|(a, archetype)| {
                archetype.entities().iter().enumerate().all(|(row, &e)| {
                    self.location(e)
                        == Some(Location {
                            archetype: a as u32,
                            row: row as u32,
                        })
                })
            })
    }

    // ----- crate internals ------------------------------------------------------------------

    #[inline]
    pub(crate) fn location(&self, entity: Entity) -> Option<Location> {
        self.entities.location(entity)
    }

    /// The archetype at `index` of the table.
    #[inline]
    pub(crate) fn archetype(&self, index: u32) -> &Archetype {
        &self.archetypes[index as usize]
    }

    /// The parts a query borrows apart: component table, archetypes, query cache, the running
    /// system's access and the entity table (for queries that look entities up as they go).
    pub(crate) fn query_parts(
        &mut self,
    ) -> (
        &mut Components,
        &mut Vec<Archetype>,
        &mut QueryCache,
        Option<&ActiveAccess>,
        &Entities,
    ) {
        (
            &mut self.components,
            &mut self.archetypes,
            &mut self.queries,
            self.active.as_ref(),
            &self.entities,
        )
    }

    pub(crate) fn query_parts_ref(&self) -> (&Components, &[Archetype], &QueryCache) {
        (&self.components, &self.archetypes, &self.queries)
    }

    pub(crate) fn active_access(&self) -> Option<&ActiveAccess> {
        self.active.as_ref()
    }

    pub(crate) fn components_mut(&mut self) -> &mut Components {
        &mut self.components
    }

    /// Sets the running system's declared access; returns the previous one.
    pub(crate) fn set_active(&mut self, active: Option<ActiveAccess>) -> Option<ActiveAccess> {
        std::mem::replace(&mut self.active, active)
    }

    fn check_resource<R: 'static>(&self, write: bool) {
        if let Some(active) = &self.active {
            active.check_resource(TypeId::of::<R>(), type_name::<R>(), write);
        }
    }

    fn check_bundle_write<B: Bundle>(&mut self, what: &str) {
        if let Some(active) = &self.active {
            let mut ids = Vec::new();
            B::register(&mut self.components, &mut ids);
            for id in ids {
                active.check_component(id, true, what, &self.components);
            }
        }
    }

    /// The ids of `B` in tuple order; panics when a type repeats.
    fn bundle_ids<B: Bundle>(&mut self) -> Vec<ComponentId> {
        let mut ids = Vec::new();
        B::register(&mut self.components, &mut ids);
        let mut sorted = ids.clone();
        sorted.sort_unstable();
        if let Some(pair) = sorted.windows(2).find(|w| w[0] == w[1]) {
            panic!(
                "bundle `{}` names component `{}` twice",
                type_name::<B>(),
                self.components.name(pair[0])
            );
        }
        ids
    }

    /// The archetype of exactly the sorted `ids`, made on first use.
    fn archetype_for(&mut self, ids: Vec<ComponentId>) -> u32 {
        if let Some(&index) = self.archetype_index.get(ids.as_slice()) {
            return index;
        }
        let index = u32::try_from(self.archetypes.len()).expect("too many archetypes");
        let ids: Box<[ComponentId]> = ids.into();
        self.archetypes
            .push(Archetype::new(ids.clone(), &self.components));
        self.archetype_index.insert(ids, index);
        index
    }

    fn ensure_spawn_info<B: Bundle>(&mut self) {
        if self.spawn_info.contains_key(&TypeId::of::<B>()) {
            return;
        }
        let ids = self.bundle_ids::<B>();
        let mut sorted = ids.clone();
        sorted.sort_unstable();
        let archetype = self.archetype_for(sorted);
        let target = &self.archetypes[archetype as usize];
        let cols = ids.iter().map(|&id| column(target, id)).collect();
        self.spawn_info
            .insert(TypeId::of::<B>(), SpawnInfo { archetype, cols });
    }

    fn insert_edge<B: Bundle>(&mut self, source: u32) -> InsertEdge {
        let ids = self.bundle_ids::<B>();
        let mut union: Vec<ComponentId> = self.archetypes[source as usize].ids().to_vec();
        union.extend(&ids);
        union.sort_unstable();
        union.dedup();
        let target = self.archetype_for(union);
        let (from, to) = (
            &self.archetypes[source as usize],
            &self.archetypes[target as usize],
        );
        InsertEdge {
            target,
            cols: ids.iter().map(|&id| column(to, id)).collect(),
            moves: from.ids().iter().map(|&id| column(to, id)).collect(),
        }
    }

    fn remove_edge<B: Bundle>(&mut self, source: u32) -> Result<RemoveEdge, &'static str> {
        let ids = self.bundle_ids::<B>();
        let from = &self.archetypes[source as usize];
        if let Some(&missing) = ids.iter().find(|&&id| from.column_index(id).is_none()) {
            return Err(self.components.name(missing));
        }
        let cols = ids.iter().map(|&id| column(from, id)).collect();
        let rest: Vec<ComponentId> = from
            .ids()
            .iter()
            .copied()
            .filter(|id| !ids.contains(id))
            .collect();
        let target = self.archetype_for(rest);
        let (from, to) = (
            &self.archetypes[source as usize],
            &self.archetypes[target as usize],
        );
        Ok(RemoveEdge {
            target,
            cols,
            moves: from.ids().iter().map(|&id| to.column_index(id)).collect(),
        })
    }
}

/// Completes moving `entity`'s components from `source` (at `from`) into `target`: appends its
/// row there, closes the gap in `source`, and records both changed locations.
fn finish_move(
    entities: &mut Entities,
    source: &mut Archetype,
    target: &mut Archetype,
    target_index: u32,
    entity: Entity,
    from: Location,
) {
    let row = target.push_entity(entity);
    if let Some(moved) = source.swap_remove_entity(from.row as usize) {
        entities.set_row(moved.index(), from.row);
    }
    entities.set_location(
        entity,
        Location {
            archetype: target_index,
            row,
        },
    );
}

fn row_archetype(location: Location) -> usize {
    location.archetype as usize
}

fn column(archetype: &Archetype, id: ComponentId) -> usize {
    archetype
        .column_index(id)
        .expect("the archetype was built with this component")
}

fn missing_resource<R>() -> ! {
    panic!(
        "resource `{}` is missing; insert it with World::insert_resource",
        type_name::<R>()
    )
}

fn missing_event<T>() -> ! {
    panic!(
        "event type `{}` was not added; call World::add_event::<{}>() first",
        type_name::<T>(),
        crate::access::short_name(type_name::<T>())
    )
}
