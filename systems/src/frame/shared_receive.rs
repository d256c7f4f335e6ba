//! The `shared_receive` system (after `knapsack`, before `sync_spatial`): remote changes of
//! the shared document enter the world, as undo's do, through the [`PendingPlacements`] queue.
//!
//! # Design
//! A remote change never lands mid-way through a local drag of the same object: while a drag
//! moves an object (or its group) that a change names, the change waits in
//! [`SharedSync::deferred`]. At the release it is dropped when the drag committed a gesture —
//! the local gesture wins, and `shared_publish` writes it over the remote one — and applied
//! when the drag changed nothing. Changes naming other objects go in at once.
//!
//! Applying a change sets the object's name (a rename), presence, own behaviour and links,
//! makes a copy a peer made (from the object it copies), and places the object and everything
//! whose frame it is ([`world_poses`]), parts from their joint values. Every object a remote
//! change moved leaves the local undo log ([`EditLog::forget`]): undo undoes the user's own
//! gestures only, and never pulls a peer's edit back.

use std::collections::{BTreeMap, BTreeSet};

use glam::Affine3A;
use walkedit_ecs::{Entity, World};

use super::behaviors::set_behavior;
use super::copies::append_copy;
use super::edit_log::EditLog;
use super::entities::object_row;
use super::links::with_links;
use super::manipulation::Drag;
use super::shared::{world_poses, LogMark, SharedChange, SharedObject, SharedSync};
use super::stowed::{set_presence, Presences};
use super::sync_spatial::queue;
use crate::association::{Behavior, Links};
use crate::components::Name;
use crate::entity_index::ObjectEntities;
use crate::objects::Objects;

/// The `shared_receive` system (see the module docs).
pub fn shared_receive_system(world: &mut World) {
    let Some(sync) = world.get_resource_mut::<SharedSync>() else {
        return;
    };
    if sync.inbox.is_empty() && sync.deferred.is_empty() {
        // The common frame: nothing arrived and nothing waits.
        return;
    }
    let inbox = std::mem::take(&mut sync.inbox);
    let dragged = dragged_names(world);
    let mark = LogMark::of(world);
    let sync = world.resource_mut::<SharedSync>();
    let mut ready = Vec::new();
    if dragged.is_empty() && !sync.deferred.is_empty() {
        // The drag is over: a committed gesture wins over what waited for it.
        let committed = sync.deferred_mark != Some(mark);
        let sync = world.resource_mut::<SharedSync>();
        let waited = std::mem::take(&mut sync.deferred);
        sync.deferred_mark = None;
        if !committed {
            ready.extend(waited);
        }
    }
    let sync = world.resource_mut::<SharedSync>();
    for change in inbox {
        // The document holds the remote record whatever happens to the world.
        match &change.record {
            Some(record) => {
                sync.baseline.insert(change.name.clone(), record.clone());
            }
            None => {
                sync.baseline.remove(&change.name);
            }
        }
        let touches = |n: &str| dragged.contains(n);
        if touches(&change.name) || change.renamed_from.as_deref().is_some_and(touches) {
            sync.deferred.push(change);
        } else {
            ready.push(change);
        }
    }
    if !sync.deferred.is_empty() && sync.deferred_mark.is_none() {
        sync.deferred_mark = Some(mark);
    }
    if !ready.is_empty() {
        apply_changes(world, &ready);
    }
}

/// The names of the objects (wholes) a local drag is moving.
fn dragged_names(world: &World) -> BTreeSet<String> {
    let Some(m) = world.get_resource::<Drag>().and_then(Drag::manipulation) else {
        return BTreeSet::new();
    };
    let objects = Objects::of_world(world);
    m.group()
        .iter()
        .map(|&e| objects.name(objects.whole(e)).to_owned())
        .collect()
}

/// The entity of every object by name (wholes and parts).
fn entities_by_name(world: &World) -> BTreeMap<String, Entity> {
    let objects = Objects::of_world(world);
    objects
        .iter()
        .map(|e| (objects.name(e).to_owned(), e))
        .collect()
}

/// Applies remote changes to the world (see the module docs); `SharedSync::baseline` already
/// holds their records.
pub fn apply_changes(world: &mut World, changes: &[SharedChange]) {
    let mut by_name = entities_by_name(world);
    let mut touched: BTreeSet<String> = BTreeSet::new();
    for change in changes {
        let Some(record) = &change.record else {
            continue;
        };
        if !by_name.contains_key(&change.name) {
            if let Some(old) = change.renamed_from.as_deref() {
                if let Some(&entity) = by_name.get(old) {
                    if let Some(n) = world.get_mut::<Name>(entity) {
                        n.0.clone_from(&change.name);
                    }
                    by_name.remove(old);
                    by_name.insert(change.name.clone(), entity);
                }
            }
        }
        if !by_name.contains_key(&change.name) {
            match make_copy(world, change, record, &by_name) {
                Ok(entity) => {
                    by_name.insert(change.name.clone(), entity);
                }
                Err(why) => {
                    world.resource_mut::<SharedSync>().warnings.push(why);
                    continue;
                }
            }
        }
        let entity = by_name[&change.name];
        set_record_state(world, entity, record, &by_name);
        touched.insert(change.name.clone());
    }
    place_touched(world, &touched, &by_name);
}

/// Makes the copy a peer made: of the object `change.copy_of`, called `change.name`.
fn make_copy(
    world: &mut World,
    change: &SharedChange,
    record: &SharedObject,
    by_name: &BTreeMap<String, Entity>,
) -> Result<Entity, String> {
    let why = |what: &str| format!("{}: a peer's object {what}; it is left out", change.name);
    let source = change
        .copy_of
        .as_deref()
        .ok_or_else(|| why(&format!("of class {} is not in this scene", record.class)))?;
    let source_row = by_name
        .get(source)
        .and_then(|&e| object_row(world, e))
        .ok_or_else(|| why(&format!("copies {source}, which is not in this scene")))?;
    let entity = world.spawn(());
    append_copy(
        world,
        source_row,
        entity,
        &change.name,
        record.affine(),
        Links::none(),
    )
    .ok_or_else(|| why("could not be placed"))?;
    Ok(entity)
}

/// Sets what a record says of `entity` besides its placement: presence, behaviour, links.
fn set_record_state(
    world: &mut World,
    entity: Entity,
    record: &SharedObject,
    by_name: &BTreeMap<String, Entity>,
) {
    if let Some(row) = object_row(world, entity) {
        if Presences::of_world(world).of(row) != record.presence {
            set_presence(world, row, record.presence);
        }
    }
    match &record.behavior {
        Some(names) => {
            if let Some((relocation, associations)) = names.split_first() {
                set_behavior(
                    world,
                    entity,
                    Behavior {
                        relocation: relocation.clone(),
                        associations: associations.to_vec(),
                    },
                );
            }
        }
        None => {
            if world.get::<Behavior>(entity).is_some() {
                let _ = world.remove::<(Behavior,)>(entity);
            }
        }
    }
    let structure = structure_by_name(world, &record.on, by_name);
    let rests_on: Vec<Entity> = record
        .on
        .iter()
        .filter_map(|n| by_name.get(n).or_else(|| structure.get(n)).copied())
        .collect();
    with_links(world, |c| c.set_links(entity, &Links { rests_on }));
}

/// The structure pieces among `names` that are not objects, by name.
fn structure_by_name(
    world: &World,
    names: &[String],
    objects: &BTreeMap<String, Entity>,
) -> BTreeMap<String, Entity> {
    let wanted: BTreeSet<&str> = names
        .iter()
        .map(String::as_str)
        .filter(|n| !objects.contains_key(*n))
        .collect();
    if wanted.is_empty() {
        return BTreeMap::new();
    }
    let Some(entities) = world.get_resource::<ObjectEntities>() else {
        return BTreeMap::new();
    };
    entities
        .pieces()
        .iter()
        .filter_map(|&e| {
            let name = world.get::<Name>(e)?;
            wanted
                .contains(name.0.as_str())
                .then(|| (name.0.clone(), e))
        })
        .collect()
}

/// Places the touched objects and every object whose frame chain reaches one of them where
/// the records put them, parts from their joint values; each leaves the local undo log.
fn place_touched(
    world: &mut World,
    touched: &BTreeSet<String>,
    by_name: &BTreeMap<String, Entity>,
) {
    if touched.is_empty() {
        return;
    }
    // What moves, read from the records without copying them all.
    let placed: Vec<(String, Affine3A, SharedObject)> = {
        let records = &world.resource::<SharedSync>().baseline;
        let poses = world_poses(records);
        // Everything whose frame chain meets a touched record moves with it.
        let mut moved: BTreeSet<&str> = touched.iter().map(String::as_str).collect();
        loop {
            let before = moved.len();
            for (name, record) in records {
                if !moved.contains(name.as_str())
                    && record.on.iter().any(|n| moved.contains(n.as_str()))
                {
                    moved.insert(name);
                }
            }
            if moved.len() == before {
                break;
            }
        }
        moved
            .into_iter()
            .filter_map(|name| {
                Some((
                    name.to_owned(),
                    *poses.get(name)?,
                    records.get(name)?.clone(),
                ))
            })
            .collect()
    };
    let mut forget = Vec::new();
    for (name, pose, record) in &placed {
        let Some(&entity) = by_name.get(name) else {
            continue;
        };
        let unmoved = Objects::of_world(world).placement(entity) == Some(*pose);
        if unmoved && !touched.contains(name) {
            continue;
        }
        forget.push(entity);
        place_with_parts(world, entity, *pose, record, &mut forget);
    }
    if let Some(log) = world.get_resource_mut::<EditLog>() {
        log.forget(&forget);
    }
}

/// Queues `entity` at `pose` and its parts at their joint values (`record.joints`).
pub fn place_with_parts(
    world: &mut World,
    entity: Entity,
    pose: Affine3A,
    record: &SharedObject,
    parts_placed: &mut Vec<Entity>,
) {
    queue(world, entity, pose);
    let objects = Objects::of_world(world);
    let mut parts = objects.all_parts(entity);
    parts.sort_by_key(|&p| objects.part(p).map(|p| p.index));
    let mut placed: BTreeMap<Entity, Affine3A> = BTreeMap::new();
    placed.insert(entity, pose);
    let mut poses = Vec::new();
    for part in parts {
        let (Some(info), Some(joint), Some(name)) = (
            objects.part(part),
            objects.joint(part),
            objects.part_name(part),
        ) else {
            continue;
        };
        let Some(parent) = placed
            .get(&info.parent)
            .copied()
            .or_else(|| objects.placement(info.parent))
        else {
            continue;
        };
        let value = record
            .joints
            .iter()
            .find(|(n, _)| n == name)
            .map_or_else(|| objects.joint_value(part).unwrap_or(0.0), |(_, v)| *v);
        let at = parent * joint.motion(joint.clamp(value));
        placed.insert(part, at);
        poses.push((part, at));
    }
    for (part, at) in poses {
        queue(world, part, at);
        parts_placed.push(part);
    }
}
