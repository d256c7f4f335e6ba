//! The `shared_publish` system (after `sync_spatial`): each gesture the user commits — a
//! drag's release, a warp, a numeric move, a knapsack command, a rename, an undo or a redo —
//! becomes one list of changes in [`SharedSync::outbox`], which the collaboration client
//! sends as one Yjs transaction.
//!
//! # Design
//! Whenever the operation log's [`LogMark`] moves and no drag is in progress, the objects of
//! the chunks done, undone or redone since are compared with the document's records as this
//! client last knew them ([`SharedSync::baseline`]) — only those: what a client learns about
//! other objects (references found by its own association cache) is not a gesture, and must
//! not overwrite a peer's concurrent edit. A record that differs is set; an object whose name changed has
//! its old key removed and its new one set with `renamed_from`; an object new to the document
//! (a copy) is set with `copy_of`, the object its log node copied. Placements within
//! [`SAME_POSE`](super::shared::SAME_POSE) of the record's are no change (the children of a
//! moved table keep their records). Then every object is put on the bits the records give
//! ([`world_poses`]), as every other client places it.

use std::collections::{BTreeMap, BTreeSet};

use walkedit_ecs::{Entity, World};

use super::edit_log::{EditLog, Operation};
use super::manipulation::Drag;
use super::shared::{shared_objects, world_poses, LogMark, SharedChange, SharedSync};
use super::sync_spatial::queue;
use crate::objects::Objects;

/// The `shared_publish` system (see the module docs).
pub fn shared_publish_system(world: &mut World) {
    let Some(sync) = world.get_resource::<SharedSync>() else {
        return;
    };
    let mark = LogMark::of(world);
    let Some(before) = sync.mark else {
        // The first frame joined: the world holds the document; nothing was done yet. Every
        // object's name is noted, so a later rename is known as one.
        let names = shared_objects(world)
            .into_iter()
            .map(|(row, name, _)| (row, name))
            .collect();
        let sync = world.resource_mut::<SharedSync>();
        sync.names = names;
        sync.mark = Some(mark);
        return;
    };
    if world.get_resource::<Drag>().is_some_and(Drag::is_active) {
        return;
    }
    // A behaviour edit is no chunk of the log: it changes the selected objects' records.
    let behaviour = world
        .get_resource::<super::input_frame::InputFrame>()
        .is_some_and(|i| {
            i.commands
                .iter()
                .any(|c| matches!(c, super::command::Command::Behavior(_)))
        });
    if before == mark && !behaviour {
        return;
    }
    let mut touched = touched_objects(world, before, mark);
    if behaviour {
        let objects = Objects::of_world(world);
        if let Some(selection) = world.get_resource::<super::selection::Selection>() {
            touched.extend(selection.objects.iter().map(|&e| objects.whole(e)));
        }
    }
    let changes = publish_changes(world, &touched);
    world.resource_mut::<SharedSync>().mark = Some(mark);
    if changes.is_empty() {
        return;
    }
    world.resource_mut::<SharedSync>().outbox.push(changes);
    canonical_places(world, &touched);
}

/// The chunks added to a list that went from `was` to `is` chunks: those past `was`, or, for a
/// list that shrank and grew again in one frame, its last one.
fn grown(list: &[super::edit_log::Chunk], was: usize, is: usize) -> &[super::edit_log::Chunk] {
    let from = if is > was { was } else { is.saturating_sub(1) };
    &list[from.min(list.len())..]
}

/// The objects (wholes) of the chunks done, undone or redone between marks `before` and
/// `now`: the chunks added at the end of the done list, and those added to the undone list.
fn touched_objects(world: &World, before: LogMark, now: LogMark) -> BTreeSet<Entity> {
    let objects = Objects::of_world(world);
    let Some(log) = world.get_resource::<EditLog>() else {
        return BTreeSet::new();
    };
    let mut chunks: Vec<&super::edit_log::Chunk> = Vec::new();
    if (now.0, now.2) != (before.0, before.2) {
        chunks.extend(grown(&log.done, before.0, now.0));
    }
    if now.1 > before.1 {
        chunks.extend(grown(&log.undone, before.1, now.1));
    }
    chunks
        .into_iter()
        .flat_map(|c| &c.ops)
        .filter_map(Operation::object)
        .map(|e| objects.whole(e))
        .collect()
}

/// The object each copy node of the log made, and the name of what it copied.
fn copy_sources(world: &World) -> BTreeMap<Entity, String> {
    let objects = Objects::of_world(world);
    let Some(log) = world.get_resource::<EditLog>() else {
        return BTreeMap::new();
    };
    log.done
        .iter()
        .chain(&log.undone)
        .flat_map(|chunk| &chunk.ops)
        .filter_map(|op| match op {
            Operation::Copy { source, object, .. } => {
                Some((*object, objects.name(objects.whole(*source)).to_owned()))
            }
            _ => None,
        })
        .collect()
}

/// The changes that bring the document to the world for the `touched` objects, `baseline`
/// and `names` brought along.
pub fn publish_changes(world: &mut World, touched: &BTreeSet<Entity>) -> Vec<SharedChange> {
    let objects = Objects::of_world(world);
    let current: Vec<_> = shared_objects(world)
        .into_iter()
        .filter(|(row, _, _)| objects.entity(*row).is_some_and(|e| touched.contains(&e)))
        .collect();
    let sources = copy_sources(world);
    let entity_of: Vec<Option<Entity>> = current
        .iter()
        .map(|(row, _, _)| objects.entity(*row))
        .collect();
    let sync = world.resource_mut::<SharedSync>();
    let mut changes = Vec::new();
    for ((row, name, record), entity) in current.into_iter().zip(entity_of) {
        let old = sync.names.get(&row).cloned();
        match old {
            Some(old) if old != name => {
                sync.baseline.remove(&old);
                changes.push(SharedChange {
                    name: old.clone(),
                    record: None,
                    renamed_from: None,
                    copy_of: None,
                });
                changes.push(SharedChange {
                    name: name.clone(),
                    record: Some(record.clone()),
                    renamed_from: Some(old),
                    copy_of: None,
                });
            }
            _ => {
                if sync
                    .baseline
                    .get(&name)
                    .is_some_and(|known| known.same(&record))
                {
                    sync.names.insert(row, name);
                    continue;
                }
                let copy_of = if sync.baseline.contains_key(&name) {
                    None
                } else {
                    entity.and_then(|e| sources.get(&e).cloned())
                };
                changes.push(SharedChange {
                    name: name.clone(),
                    record: Some(record.clone()),
                    renamed_from: None,
                    copy_of,
                });
            }
        }
        sync.baseline.insert(name.clone(), record);
        sync.names.insert(row, name);
    }
    changes
}

/// Puts every object whose placement is not the bits its record gives on them (queued), of
/// `touched` and what rests on them.
fn canonical_places(world: &mut World, touched: &BTreeSet<Entity>) {
    let poses = world_poses(&world.resource::<SharedSync>().baseline);
    let objects = Objects::of_world(world);
    let links = super::links::LinkCache::new(world);
    let mut near: BTreeSet<Entity> = touched.clone();
    let mut stack: Vec<Entity> = touched.iter().copied().collect();
    while let Some(e) = stack.pop() {
        for d in links.dependents(e) {
            if near.insert(d) {
                stack.push(d);
            }
        }
    }
    let off: Vec<(Entity, glam::Affine3A)> = near
        .into_iter()
        .filter(|&e| objects.part(e).is_none())
        .filter_map(|e| {
            let pose = *poses.get(objects.name(e))?;
            (objects.placement(e) != Some(pose)).then_some((e, pose))
        })
        .collect();
    for (entity, pose) in off {
        queue(world, entity, pose);
    }
}
