//! The world's entities (DESIGN §4): one per object instance, structure piece, door and window
//! opening, elevator car, and the local user's avatar, spawned from a loaded scene when the
//! app is assembled ([`spawn_entities`]).
//!
//! # Design
//! The entities are where objects live: the world database keeps no instance table. The
//! loader's table ([`Loaded::instances`]) is consumed here, each row becoming the components of
//! one entity, and an object made during a session (a copy, a loaded object) is spawned by
//! [`add_object`] at the next row. [`ObjectEntities`] names the entity of each object by that
//! row, the id the spatial index, the visibility index and the renderer address it by (and of
//! each structure piece and car by theirs). Every object entity carries its [`CachedLinks`],
//! the association cache, from the start, so recording links never moves it between
//! archetypes. After an object is made, its [`Transform`], [`WorldBounds`] and [`CellSpan`]
//! are written by `sync_spatial` alone, draining the placement queue ([`super::sync_spatial`]).
//! An object made out of the world ([`NewObject::placed`] false) is [`Stowed`] as gone from the
//! start.

use glam::Affine3A;
use walkedit_ecs::{Entity, World};
use walkedit_engine::building::plan::OpeningKind;
use walkedit_engine::building::PieceKind;
use walkedit_engine::database::{Instance, Loaded, PartOf, ProbeTarget, WorldDb};
use walkedit_engine::scene::SourcePos;
use walkedit_engine::spatial::{ClassId, InstanceSlot};
use walkedit_engine::visibility::Visibility;

pub use crate::entity_index::ObjectEntities;

use crate::components::{
    Body, CachedLinks, CellSpan, ClassRef, DoorLeaf, Joint, Name, ObjectIndex, OpeningOrigin, Part,
    Parts, PieceIndex, PlanIndex, Platform, Presence, SpatialSlot, Statement, Stowed, Structure,
    StructureKind, Transform, UserAvatar, WorldBounds,
};

/// The user name of the avatar at this workstation.
pub const LOCAL_USER: &str = "local";

/// The components of an object's entity.
type ObjectBundle = (
    ObjectIndex,
    Name,
    ClassRef,
    Transform,
    WorldBounds,
    CellSpan,
    CachedLinks,
    SpatialSlot,
    Statement,
    Body,
);

/// The bundle of the object at `row`, from its instance record (a row of a loaded table, or an
/// object made in the session) and its class's physical data. The loader gives every instance
/// a known class and a spatial entry (it fails otherwise), and [`add_object`] checks both
/// first; a table that breaks that is a programming error, and would shift every later row
/// onto the wrong entity, so it stops here.
fn object_bundle(db: &WorldDb, row: usize, instance: Instance) -> ObjectBundle {
    let class = db
        .classes
        .get(instance.class)
        .expect("a loaded instance's class exists");
    let body = Body(class.physics.clone());
    let slot = instance
        .slot
        .expect("a loaded instance has its spatial entry");
    (
        ObjectIndex(row),
        Name(instance.name),
        ClassRef(instance.class),
        Transform(instance.placement),
        WorldBounds(instance.bounds),
        CellSpan(instance.cells),
        CachedLinks::default(),
        SpatialSlot(slot),
        Statement(instance.at),
        body,
    )
}

/// Spawns the entities of the world database in `world` and of `instances`, the objects
/// loaded with it (objects, structure pieces, openings, elevator cars, the avatar), and
/// inserts [`ObjectEntities`].
pub fn spawn_entities(world: &mut World, instances: Vec<Instance>) {
    let db = world.resource::<WorldDb>();
    let part_rows: Vec<(usize, PartOf)> = instances
        .iter()
        .enumerate()
        .filter_map(|(row, i)| Some((row, i.part?)))
        .collect();
    let objects: Vec<_> = instances
        .into_iter()
        .enumerate()
        .map(|(row, instance)| object_bundle(db, row, instance))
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
    // Walls are addressed by statement too (structure editing names them so); a wall whose
    // solid came out empty has no piece, only that.
    let mut wall_index = Vec::new();
    let mut bare_walls = Vec::new();
    for (storey, plan) in db.scene.ast.storeys.iter().enumerate() {
        for (k, wall) in plan.walls.iter().enumerate() {
            let piece =
                db.structure.pieces.iter().position(|p| {
                    p.storey == storey && p.kind == PieceKind::Wall && p.at == wall.at
                });
            match piece {
                Some(i) => wall_index.push((i, k)),
                None => bare_walls.push((
                    Name(format!("{}.wall{k}", plan.name)),
                    Structure {
                        kind: StructureKind::Piece(PieceKind::Wall),
                        storey,
                    },
                    PlanIndex(k),
                )),
            }
        }
    }
    let mut openings = Vec::new();
    let mut opening_keys = Vec::new();
    for (storey, plan) in db.scene.ast.storeys.iter().enumerate() {
        for (oi, opening) in plan.openings.iter().enumerate() {
            opening_keys.push((storey, oi));
            openings.push((
                Name(opening_name(plan, oi)),
                Structure {
                    kind: opening_kind(opening),
                    storey,
                },
                // What a door leaf hangs on: the opening, where the plan put it.
                Transform(Affine3A::IDENTITY),
                PlanIndex(oi),
                OpeningOrigin {
                    a: opening.a,
                    b: opening.b,
                },
            ));
        }
    }
    let platforms: Vec<_> = db
        .platforms
        .iter()
        .enumerate()
        .map(|(i, p)| (Name(p.name.clone()), Platform(i)))
        .collect();
    let objects = world.spawn_batch(objects);
    for (row, part) in part_rows {
        attach_part(
            world,
            objects[row],
            objects[part.owner],
            objects[part.parent],
            part.index,
        );
    }
    let leaves: Vec<(usize, usize, usize, walkedit_engine::database::Joint)> = world
        .resource::<WorldDb>()
        .door_leaves
        .iter()
        .map(|l| (l.row, l.storey, l.opening, l.joint))
        .collect();
    let pieces = world.spawn_batch(pieces);
    for (i, k) in wall_index {
        let _ = world.insert_one(pieces[i], PlanIndex(k));
    }
    world.spawn_batch(bare_walls);
    let openings = world.spawn_batch(openings);
    for (leaf, (row, storey, opening, joint)) in leaves.into_iter().enumerate() {
        let Some(at) = opening_keys.iter().position(|&k| k == (storey, opening)) else {
            continue;
        };
        let (entity, hinge) = (objects[row], openings[at]);
        attach(world, entity, hinge, hinge, 0, joint);
        let _ = world.insert_one(entity, DoorLeaf(leaf));
    }
    let platforms = world.spawn_batch(platforms);
    world.spawn((
        Name(LOCAL_USER.to_owned()),
        UserAvatar {
            user: LOCAL_USER.to_owned(),
        },
    ));
    world.insert_resource(ObjectEntities::new(objects, pieces, platforms));
}

/// The name of opening `k` of `plan`: `<storey>.door<n>` or `<storey>.window<n>`, counting
/// the storey's doors and windows apart.
#[must_use]
pub fn opening_name(plan: &walkedit_engine::building::plan::Storey, k: usize) -> String {
    let Some(opening) = plan.openings.get(k) else {
        return String::new();
    };
    let kind = opening_kind(opening);
    let n = plan.openings[..k]
        .iter()
        .filter(|o| opening_kind(o) == kind)
        .count();
    let word = if kind == StructureKind::Door {
        "door"
    } else {
        "window"
    };
    format!("{}.{word}{n}", plan.name)
}

/// Whether an opening is a door or a window.
#[must_use]
pub fn opening_kind(opening: &walkedit_engine::building::plan::Opening) -> StructureKind {
    match opening.kind {
        OpeningKind::Door { .. } => StructureKind::Door,
        OpeningKind::Window { .. } => StructureKind::Window,
    }
}

/// Makes object `entity` part `index` of `owner`'s class, hanging on `parent` (the owner or an
/// enclosing part): its [`Part`] and [`Joint`], and its place in the parent's [`Parts`].
pub fn attach_part(world: &mut World, entity: Entity, owner: Entity, parent: Entity, index: usize) {
    let joint = world
        .get::<ClassRef>(owner)
        .and_then(|c| world.resource::<WorldDb>().classes.get(c.0))
        .and_then(|c| c.parts.get(index))
        .map(|p| p.joint);
    if let Some(joint) = joint {
        attach(world, entity, owner, parent, index, joint);
    }
}

/// Gives `entity` its [`Part`] and [`Joint`] and files it in `parent`'s [`Parts`].
fn attach(
    world: &mut World,
    entity: Entity,
    owner: Entity,
    parent: Entity,
    index: usize,
    joint: walkedit_engine::database::Joint,
) {
    let part = Part {
        owner,
        parent,
        index,
    };
    if world.insert(entity, (part, Joint(joint))).is_err() {
        return;
    }
    let index_of = |w: &World, e: Entity| w.get::<Part>(e).map_or(usize::MAX, |p| p.index);
    let mut siblings = world
        .get::<Parts>(parent)
        .map_or_else(Vec::new, |p| p.0.clone());
    if !siblings.contains(&entity) {
        siblings.push(entity);
    }
    siblings.sort_by_key(|&e| index_of(world, e));
    let _ = world.insert_one(parent, Parts(siblings));
}

/// A world holding `loaded`'s database and the entities spawned from it (for models driven
/// without the app's schedule: tests, benchmarks, tools), with its visibility index.
#[must_use]
pub fn world_of(loaded: Loaded) -> World {
    let Loaded { db, instances } = loaded;
    let mut world = World::new();
    world.insert_resource(Visibility::new(&db, &instances));
    world.insert_resource(db);
    spawn_entities(&mut world, instances);
    world
}

/// An object made during a session: a copy, or an object loaded from another scene.
#[derive(Clone, Debug)]
pub struct NewObject {
    /// Its unique name.
    pub name: String,
    /// Its class (index into `WorldDb::classes`).
    pub class: usize,
    /// Its class's geometry in the spatial index.
    pub spatial_class: ClassId,
    /// Where it stands.
    pub placement: Affine3A,
    /// The statement writeback replaces ([`Statement`]).
    pub statement: SourcePos,
    /// Whether it enters the world placed: tangible in the spatial index and filed in the
    /// visibility index (a loaded object enters stowed, and is neither).
    pub placed: bool,
}

/// Adds `object` at the next row: its entry in the spatial index and, when placed, its filing
/// in the visibility index, and its entity — `entity` when given (spawned bare when a copy's
/// log node was made) and alive, else a new one. Returns its row and entity; `None`, and
/// nothing done, for an unknown class or a placement the spatial index refuses.
pub fn add_object(
    world: &mut World,
    object: NewObject,
    entity: Option<Entity>,
) -> Option<(usize, Entity)> {
    let row = world.resource::<ObjectEntities>().len();
    let db = world.resource_mut::<WorldDb>();
    let bounds = db
        .classes
        .get(object.class)?
        .bounds
        .transformed(&object.placement);
    let slot: InstanceSlot = db
        .spatial
        .add_instance(
            ProbeTarget::Object(row).id(),
            object.spatial_class,
            object.placement,
        )
        .ok()?;
    if !object.placed {
        let _ = db.spatial.set_enabled(slot, false);
    }
    db.spatial.update();
    let cells = db.cells.cells_touching(&bounds);
    if object.placed {
        if let Some(visibility) = world.get_resource_mut::<Visibility>() {
            visibility.add_instance(row, &cells, bounds);
        }
    }
    let instance = Instance {
        name: object.name,
        class: object.class,
        placement: object.placement,
        bounds,
        cells,
        slot: Some(slot),
        at: object.statement,
        part: None,
        joints: Vec::new(),
    };
    let bundle = object_bundle(world.resource::<WorldDb>(), row, instance);
    let entity = match entity.filter(|&e| world.contains(e)) {
        Some(entity) => {
            world
                .insert(entity, bundle)
                .expect("an entity alive a moment ago takes the bundle");
            entity
        }
        None => world.spawn(bundle),
    };
    if !object.placed {
        world
            .insert_one(entity, Stowed(Presence::Gone))
            .expect("the entity was just made");
    }
    world
        .resource_mut::<ObjectEntities>()
        .extend_objects([entity]);
    Some((row, entity))
}

/// The row of object `entity` (none for a copy's entity not yet given its row, or a despawned
/// object).
#[must_use]
pub fn object_row(world: &World, entity: Entity) -> Option<usize> {
    world.get::<ObjectIndex>(entity).map(|i| i.0)
}

/// The entity of the object at `row`, if the world has entities.
#[must_use]
pub fn object_entity(world: &World, row: usize) -> Option<Entity> {
    world.get_resource::<ObjectEntities>()?.of(row)
}
