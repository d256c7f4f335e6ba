//! Edit scripts and the operation log (thesis §3.3; `docs/script-format.md`): the log written
//! as a [`Script`] by object name, and a script redone onto the world as chunks of the log.
//!
//! Writing walks the chunks done, oldest first, with every object's name as it was at that
//! point (the names now with the log's renames undone); a copy is written as `copy` then the
//! `move` to its placement, a paste as `restore` then its `move`. Objects loaded into the
//! knapsack from a file are left out (a script names only the scene's objects and their
//! copies), as are operations on them.
//!
//! Redoing checks the whole script first — every name it moves, deletes, restores or renames
//! must exist at that point, every new name must be free — and refuses it with the line of the
//! first problem, before anything changes; then it does the operations chunk by chunk, each
//! chunk one gesture of the log (so `undo` takes a redone script back a gesture at a time).

use std::collections::BTreeMap;

use walkedit_ecs::{Entity, World};
use walkedit_systems::association::Links;
use walkedit_systems::objects::Objects;

use crate::script::{Script, ScriptOp};
use crate::session::SessionError;
use walkedit_engine::building::plan::{drawn_at, Storey};
use walkedit_engine::building::{check_storey, PlanEdit};
use walkedit_engine::database::WorldDb;
use walkedit_systems::frame::{
    apply_operation, next_drawn, object_entity, object_row, plan_change, Chunk, EditLog, LinkCache,
    ObjectEdit, Operation, Presence, Presences,
};

/// The log's chunks done, as a script.
#[must_use]
pub fn script_of(world: &World, log: &EditLog) -> Script {
    script_from(world, log, 0)
}

/// The log's chunks done from chunk `first` on, as a script (what a journal holds after a
/// save: the gestures since). The log names objects by entity; `world` gives each its row.
#[must_use]
pub fn script_from(world: &World, log: &EditLog, first: usize) -> Script {
    let done = log.done.get(first..).unwrap_or(&[]);
    let mut names: Vec<String> = names_by_row(world);
    let mut loaded = vec![false; names.len()];
    let row = |e: Entity| object_row(world, e).unwrap_or(usize::MAX);
    for chunk in &log.done {
        for op in &chunk.ops {
            if let Operation::Load { object } = op {
                if let Some(l) = loaded.get_mut(row(*object)) {
                    *l = true;
                }
            }
        }
    }
    for op in done.iter().rev().flat_map(|c| c.ops.iter().rev()) {
        if let Operation::Rename { object, from, .. } = op {
            if let Some(n) = names.get_mut(row(*object)) {
                n.clone_from(from);
            }
        }
    }
    let mut ops = Vec::new();
    for chunk in done {
        let before = ops.len();
        for op in &chunk.ops {
            if op
                .object()
                .is_some_and(|o| loaded.get(row(o)).copied().unwrap_or(false))
            {
                continue;
            }
            let name = |e: Entity, names: &[String]| names.get(row(e)).cloned().unwrap_or_default();
            match op {
                Operation::Transform(e) => {
                    if e.before != e.after {
                        ops.push(ScriptOp::Move {
                            name: name(e.object, &names),
                            placement: e.after,
                        });
                    }
                }
                Operation::Copy {
                    source,
                    object,
                    name: copy,
                    placement,
                    ..
                } => {
                    if let Some(n) = names.get_mut(row(*object)) {
                        n.clone_from(copy);
                    }
                    ops.push(ScriptOp::Copy {
                        source: name(*source, &names),
                        name: copy.clone(),
                    });
                    ops.push(ScriptOp::Move {
                        name: copy.clone(),
                        placement: *placement,
                    });
                }
                Operation::Delete { object, .. } => ops.push(ScriptOp::Delete {
                    name: name(*object, &names),
                }),
                Operation::Restore { object } => ops.push(ScriptOp::Restore {
                    name: name(*object, &names),
                }),
                Operation::Load { .. } => {}
                Operation::Plan(change) => {
                    for edit in &change.edits {
                        // A drawn statement's position is the session's, not the script's.
                        let mut edit = edit.clone();
                        match &mut edit {
                            PlanEdit::AddWall(w) => w.at = drawn_at(0),
                            PlanEdit::AddOpening(o) => o.at = drawn_at(0),
                            _ => {}
                        }
                        ops.push(ScriptOp::Structure {
                            storey: change.before.name.clone(),
                            edit,
                        });
                    }
                }
                Operation::Rename { object, from, to } => {
                    ops.push(ScriptOp::Rename {
                        from: from.clone(),
                        to: to.clone(),
                    });
                    if let Some(n) = names.get_mut(row(*object)) {
                        n.clone_from(to);
                    }
                }
            }
        }
        if ops.len() > before {
            ops.push(ScriptOp::Chunk);
        }
    }
    Script { ops }
}

/// What an object is at a point of a dry run.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Seen {
    Placed,
    Stowed,
}

/// Checks `script` against the world's objects without changing anything: the first problem
/// with its line (`lines[i]` is the line of `script.ops[i]`).
fn check(world: &World, script: &Script, lines: &[u32], file: &str) -> Result<(), SessionError> {
    let stowed = Presences::of_world(world);
    let mut objects: BTreeMap<String, Seen> = BTreeMap::new();
    let taken = names_by_row(world);
    for (i, name) in taken.iter().enumerate() {
        match stowed.of(i) {
            Presence::Placed => objects.insert(name.clone(), Seen::Placed),
            Presence::Stowed => objects.insert(name.clone(), Seen::Stowed),
            Presence::Gone => None,
        };
    }
    let taken: Vec<&str> = taken.iter().map(String::as_str).collect();
    let mut plans: Option<Vec<Storey>> = None;
    for (index, op) in script.ops.iter().enumerate() {
        let line = lines.get(index).copied().unwrap_or(1);
        let fail = |message: String| Err(SessionError::in_file(file, line, 1, message));
        let need = |name: &str, objects: &BTreeMap<String, Seen>| objects.get(name).copied();
        match op {
            ScriptOp::Move { name, .. } => {
                if need(name, &objects).is_none() {
                    return fail(format!("no object called `{name}` to move"));
                }
            }
            ScriptOp::Copy { source, name } => {
                if need(source, &objects) != Some(Seen::Placed) {
                    return fail(format!("no object called `{source}` in the world to copy"));
                }
                if objects.contains_key(name) || taken.contains(&name.as_str()) {
                    return fail(format!("the name `{name}` is taken"));
                }
                objects.insert(name.clone(), Seen::Placed);
            }
            ScriptOp::Delete { name } => {
                if need(name, &objects) != Some(Seen::Placed) {
                    return fail(format!("no object called `{name}` in the world to delete"));
                }
                objects.insert(name.clone(), Seen::Stowed);
            }
            ScriptOp::Restore { name } => {
                if need(name, &objects) != Some(Seen::Stowed) {
                    return fail(format!("no deleted object called `{name}` to restore"));
                }
                objects.insert(name.clone(), Seen::Placed);
            }
            ScriptOp::Rename { from, to } => {
                let Some(seen) = need(from, &objects) else {
                    return fail(format!("no object called `{from}` to rename"));
                };
                if objects.contains_key(to) {
                    return fail(format!("the name `{to}` is taken"));
                }
                objects.remove(from);
                objects.insert(to.clone(), seen);
            }
            ScriptOp::Structure { storey, edit } => {
                let plans = plans
                    .get_or_insert_with(|| world.resource::<WorldDb>().scene.ast.storeys.clone());
                let Some(s) = plans.iter().position(|p| p.name == *storey) else {
                    return fail(format!("the building has no storey `{storey}`"));
                };
                plans[s] = edit.apply(&plans[s]);
                if let Err(e) = check_storey(plans, s) {
                    return fail(format!("the structure edit cannot be built: {}", e.message));
                }
            }
            ScriptOp::Chunk => {}
        }
    }
    Ok(())
}

/// Every object's name by row (empty for a despawned object's row).
fn names_by_row(world: &World) -> Vec<String> {
    let objects = Objects::of_world(world);
    (0..objects.len())
        .map(|row| {
            objects
                .entity(row)
                .map_or("", |e| objects.name(e))
                .to_owned()
        })
        .collect()
}

/// The index and entity of the live (not gone) object called `name`.
fn find(world: &World, name: &str) -> Option<(usize, Entity)> {
    let stowed = Presences::of_world(world);
    let objects = Objects::of_world(world);
    let index = (0..objects.len()).find(|&row| {
        stowed.exists(row) && objects.entity(row).is_some_and(|e| objects.name(e) == name)
    })?;
    Some((index, object_entity(world, index)?))
}

/// The log node a script operation stands for, at this point of the world (a copy's entity is
/// spawned bare for its node).
fn operation(world: &mut World, op: &ScriptOp) -> Option<Operation> {
    if let ScriptOp::Copy { source, name } = op {
        let (_, source) = find(world, source)?;
        let placement = Objects::of_world(world).placement(source)?;
        return Some(Operation::Copy {
            source,
            object: world.spawn(()),
            name: name.clone(),
            placement,
            links: Links::none(),
        });
    }
    if let ScriptOp::Structure { storey, edit } = op {
        let s = world
            .resource::<WorldDb>()
            .scene
            .ast
            .storeys
            .iter()
            .position(|p| p.name == *storey)?;
        let mut edit = edit.clone();
        match &mut edit {
            PlanEdit::AddWall(w) => w.at = next_drawn(world),
            PlanEdit::AddOpening(o) => o.at = next_drawn(world),
            _ => {}
        }
        return plan_change(world, s, vec![edit]).map(|c| Operation::Plan(Box::new(c)));
    }
    let objects = Objects::of_world(world);
    let links = LinkCache::new(world);
    Some(match op {
        ScriptOp::Move { name, placement } => {
            let (_, object) = find(world, name)?;
            let current = links.links(object);
            Operation::Transform(ObjectEdit {
                object,
                before: objects.placement(object)?,
                after: *placement,
                links_before: current.clone(),
                links_after: current,
            })
        }
        ScriptOp::Delete { name } => {
            let (_, object) = find(world, name)?;
            Operation::Delete {
                object,
                links_before: links.links(object),
                links_after: Links::none(),
            }
        }
        ScriptOp::Restore { name } => Operation::Restore {
            object: find(world, name)?.1,
        },
        ScriptOp::Rename { from, to } => Operation::Rename {
            object: find(world, from)?.1,
            from: from.clone(),
            to: to.clone(),
        },
        ScriptOp::Copy { .. } | ScriptOp::Structure { .. } | ScriptOp::Chunk => return None,
    })
}

/// Redoes `script` onto the world as chunks of the log (see the module docs); returns the
/// number of chunks. `lines` and `file` locate errors.
pub fn redo_script(
    world: &mut World,
    script: &Script,
    lines: &[u32],
    file: &str,
) -> Result<usize, SessionError> {
    check(world, script, lines, file)?;
    let mut chunk = Chunk {
        label: "script".to_owned(),
        ..Chunk::default()
    };
    let mut chunks = 0;
    for op in &script.ops {
        if *op == ScriptOp::Chunk {
            if !chunk.ops.is_empty() {
                world
                    .resource_mut::<EditLog>()
                    .push(std::mem::take(&mut chunk));
                chunk.label = "script".to_owned();
                chunks += 1;
            }
            continue;
        }
        if let Some(node) = operation(world, op) {
            apply_operation(world, &node, false);
            chunk.ops.push(node);
        }
    }
    if !chunk.ops.is_empty() {
        world.resource_mut::<EditLog>().push(chunk);
        chunks += 1;
    }
    Ok(chunks)
}
