//! The world's entities (DESIGN §4): one per object instance, structure piece, door and window
//! opening, elevator car, and the local user's avatar, spawned from the world database when
//! the app is assembled ([`spawn_entities`]).
//!
//! # Design
//! [`ObjectEntities`] names the entity of each object by its index in the instance table, the
//! index the spatial index, the visibility index and the renderer address objects by (and of
//! each structure piece and car by theirs). Every object entity carries its [`CachedLinks`],
//! the association cache, from the start, so recording links never moves it between
//! archetypes. The components of an object ([`Transform`], [`WorldBounds`], [`CellSpan`],
//! [`Name`]) are written in one place each: placements by `sync_spatial` draining the placement
//! queue ([`super::sync_spatial`]), names by the log's rename node, and the entities of objects
//! made during a session (copies, loads) by [`spawn_new_objects`] as they are made.

use walkedit_ecs::{Entity, World};
use walkedit_engine::building::plan::OpeningKind;
use walkedit_engine::database::WorldDb;

pub use crate::entity_index::ObjectEntities;

use crate::components::{
    CachedLinks, CellSpan, ClassRef, Name, ObjectIndex, PieceIndex, Platform, Structure,
    StructureKind, Transform, UserAvatar, WorldBounds,
};

/// The user name of the avatar at this workstation.
pub const LOCAL_USER: &str = "local";

/// The bundle of an object's entity, from its row of the instance table.
fn object_bundle(
    db: &WorldDb,
    index: usize,
) -> (
    ObjectIndex,
    Name,
    ClassRef,
    Transform,
    WorldBounds,
    CellSpan,
    CachedLinks,
) {
    let instance = &db.instances[index];
    (
        ObjectIndex(index),
        Name(instance.name.clone()),
        ClassRef(instance.class),
        Transform(instance.placement),
        WorldBounds(instance.bounds),
        CellSpan(instance.cells.clone()),
        CachedLinks::default(),
    )
}

/// Spawns the entities of the world database in `world` (objects, structure pieces,
/// openings, elevator cars, the avatar) and inserts [`ObjectEntities`].
pub fn spawn_entities(world: &mut World) {
    let db = world.resource::<WorldDb>();
    let objects: Vec<_> = (0..db.instances.len())
        .map(|i| object_bundle(db, i))
        .collect();
    let pieces: Vec<_> = db
        .structure
        .pieces
        .iter()
        .enumerate()
        .map(|(i, p)| {
            (
                PieceIndex(i),
                Name(p.name.clone()),
                Structure {
                    kind: StructureKind::Piece(p.kind),
                    storey: p.storey,
                },
                WorldBounds(p.mesh.bounds()),
            )
        })
        .collect();
    let mut openings = Vec::new();
    for (storey, plan) in db.scene.ast.storeys.iter().enumerate() {
        let (mut doors, mut windows) = (0, 0);
        for opening in &plan.openings {
            let (kind, word, count) = match opening.kind {
                OpeningKind::Door { .. } => (StructureKind::Door, "door", &mut doors),
                OpeningKind::Window { .. } => (StructureKind::Window, "window", &mut windows),
            };
            openings.push((
                Name(format!("{}.{word}{count}", plan.name)),
                Structure { kind, storey },
            ));
            *count += 1;
        }
    }
    let platforms: Vec<_> = db
        .platforms
        .iter()
        .enumerate()
        .map(|(i, p)| (Name(p.name.clone()), Platform(i)))
        .collect();
    let objects = world.spawn_batch(objects);
    let pieces = world.spawn_batch(pieces);
    world.spawn_batch(openings);
    let platforms = world.spawn_batch(platforms);
    world.spawn((
        Name(LOCAL_USER.to_owned()),
        UserAvatar {
            user: LOCAL_USER.to_owned(),
        },
    ));
    world.insert_resource(ObjectEntities::new(objects, pieces, platforms));
}

/// A world holding `db` and the entities spawned from it (for models driven without the
/// app's schedule: tests, benchmarks, tools).
#[must_use]
pub fn world_of(db: WorldDb) -> World {
    let mut world = World::new();
    world.insert_resource(db);
    spawn_entities(&mut world);
    world
}

/// Spawns the entities of the objects added to the instance table since the last spawn
/// (copies, loads); returns how many.
pub fn spawn_new_objects(world: &mut World) -> usize {
    let Some(known) = world
        .get_resource::<ObjectEntities>()
        .map(ObjectEntities::len)
    else {
        return 0;
    };
    let db = world.resource::<WorldDb>();
    let bundles: Vec<_> = (known..db.instances.len())
        .map(|i| object_bundle(db, i))
        .collect();
    let spawned = world.spawn_batch(bundles);
    let count = spawned.len();
    world
        .resource_mut::<ObjectEntities>()
        .extend_objects(spawned);
    count
}

/// Gives object `index`, the next row of the instance table without an entity, the entity
/// `entity` spawned bare for it (a copy's, made when its log node was); false, and nothing
/// done, when `index` is not that row or `entity` is not alive.
pub fn give_entity(world: &mut World, index: usize, entity: Entity) -> bool {
    let Some(known) = world
        .get_resource::<ObjectEntities>()
        .map(ObjectEntities::len)
    else {
        return false;
    };
    let db = world.resource::<WorldDb>();
    if known != index || index >= db.instances.len() {
        return false;
    }
    let bundle = object_bundle(db, index);
    if world.insert(entity, bundle).is_err() {
        return false;
    }
    world
        .resource_mut::<ObjectEntities>()
        .extend_objects([entity]);
    true
}

/// The row of the instance table that `entity` is (none for a copy's entity not yet given its
/// row, or a despawned object).
#[must_use]
pub fn object_row(world: &World, entity: Entity) -> Option<usize> {
    world.get::<ObjectIndex>(entity).map(|i| i.0)
}

/// The entity of object `index`, if the world has entities.
#[must_use]
pub fn object_entity(world: &World, index: usize) -> Option<Entity> {
    world.get_resource::<ObjectEntities>()?.of(index)
}

/// Writes the placement, bounds and cells of each object of `objects` from the instance table
/// into its entity (what `sync_spatial` does for the objects it moved): one query over all of
/// them ([`World::query_each`]), and the cells copied only when they changed.
pub fn sync_objects(world: &mut World, objects: &[usize]) {
    sync_objects_with(world, objects, &mut (Vec::new(), Vec::new()));
}

/// [`sync_objects`] with buffers kept by the caller for the objects that have entities and
/// those entities, so a caller that syncs every frame allocates nothing.
pub(crate) fn sync_objects_with(
    world: &mut World,
    objects: &[usize],
    (indices, handles): &mut (Vec<usize>, Vec<Entity>),
) {
    let Some(entities) = world.get_resource::<ObjectEntities>() else {
        return;
    };
    indices.clear();
    handles.clear();
    for &index in objects {
        if let Some(entity) = entities.of(index) {
            indices.push(index);
            handles.push(entity);
        }
    }
    world.resource_scope(|world, db: &mut WorldDb| {
        world.query_each::<(&mut Transform, &mut WorldBounds, &mut CellSpan)>(
            handles,
            |at, (t, b, c)| {
                let Some(instance) = db.instances.get(indices[at]) else {
                    return;
                };
                t.0 = instance.placement;
                b.0 = instance.bounds;
                if c.0 != instance.cells {
                    c.0.clone_from(&instance.cells);
                }
            },
        );
    });
}

/// Writes object `index`'s name from the instance table into its entity.
pub fn sync_name(world: &mut World, index: usize) {
    let Some(entity) = object_entity(world, index) else {
        return;
    };
    let Some(name) = world
        .resource::<WorldDb>()
        .instances
        .get(index)
        .map(|i| i.name.clone())
    else {
        return;
    };
    if let Some(n) = world.get_mut::<Name>(entity) {
        n.0 = name;
    }
}
