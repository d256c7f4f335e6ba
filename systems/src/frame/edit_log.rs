//! [`EditLog`]: the operation log (thesis §3.3). Each node is one atomic operation on one
//! object — [`Operation::Transform`], [`Operation::Copy`], [`Operation::Delete`] (the object
//! is stowed, never destroyed during a session), [`Operation::Restore`] (a stowed object comes
//! back, as a paste does), [`Operation::Load`] (an object loaded into the knapsack) and
//! [`Operation::Rename`] — and keeps everything needed to do and to
//! undo itself. The nodes of one gesture (a drag from grab to release, a warp, a numeric move,
//! one knapsack or delete command) are closed by one chunk mark: here a [`Chunk`] is the run of
//! nodes up to a mark, so `undo` and `redo` step one gesture at a time, undoing its nodes last
//! first.
//!
//! A chunk may also carry what the gesture did to the selection and to the knapsack (before
//! and after), so a cut puts the selection back on undo and an undone paste puts the item back
//! in the knapsack.
//!
//! A new chunk drops the undone chunks (the redo list) by default; with `option.redo=insert`
//! ([`EditLog::keep_redo`]) they are kept, so a modification can be inserted before redoing
//! them (thesis §3.3, "insert").
//!
//! Doing and undoing a chunk on the world is [`apply_chunk`]: transforms go through
//! [`place_objects`], stows and restores through [`set_presence`], copies through
//! [`append_copy`].

use crate::association::Links;
use glam::Affine3A;
use walkedit_ecs::{Entity, StateHash, StateHasher, World};

use super::copies::append_copy;
use super::entities::object_row;
use super::knapsack::Knapsack;
use super::links::with_links;
use super::placement_epoch::PlacementEpoch;
use super::restructure::{apply_plan, PlanEntities};
use super::selection::Selection;
use super::stowed::{set_presence, Presence};
use super::sync_spatial::{apply_pending, queue};
use crate::components::Name;
use walkedit_engine::building::plan::Storey;
use walkedit_engine::building::PlanEdit;

/// One object's move in a chunk: a transform node.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectEdit {
    /// The object's entity.
    pub object: Entity,
    /// Placement before.
    pub before: Affine3A,
    /// Placement after.
    pub after: Affine3A,
    /// Links before.
    pub links_before: Links,
    /// Links after.
    pub links_after: Links,
}

impl ObjectEdit {
    /// A member of a moved group: `object` from `before` to `after`, its links staying
    /// `links_before` unless it is the gesture's focal object (`focal`, with its new links).
    #[must_use]
    pub fn member(
        object: Entity,
        (before, after): (Affine3A, Affine3A),
        links_before: Links,
        focal: Option<(Entity, &Links)>,
    ) -> Self {
        let links_after = match focal {
            Some((f, links)) if f == object => links.clone(),
            _ => links_before.clone(),
        };
        Self {
            object,
            before,
            after,
            links_before,
            links_after,
        }
    }
}

/// One node of the log: an operation on one object that can do and undo itself.
#[derive(Clone, Debug, PartialEq)]
pub enum Operation {
    /// The object moved (and its links changed).
    Transform(ObjectEdit),
    /// `object` (an entity spawned bare when the node is made, given its components and its
    /// row when first done) was made as a copy of `source`, called
    /// `name`, placed at `placement`, resting on `links`.
    Copy {
        /// The object copied.
        source: Entity,
        /// The new object's entity.
        object: Entity,
        /// The new object's name.
        name: String,
        /// The new object's placement.
        placement: Affine3A,
        /// The new object's links.
        links: Links,
    },
    /// The object was stowed (deleted or cut: invisible and intangible); its links became
    /// `links_after` (only those inside what was stowed with it).
    Delete {
        /// The object.
        object: Entity,
        /// Links before.
        links_before: Links,
        /// Links after.
        links_after: Links,
    },
    /// The stowed object came back into the world (a paste).
    Restore {
        /// The object.
        object: Entity,
    },
    /// The object was loaded from a file into the knapsack (`knapsack.load`): stowed when
    /// done, gone (not part of the scene) when undone.
    Load {
        /// The object.
        object: Entity,
    },
    /// A storey's plan was edited (walls, doors, windows): see [`PlanChange`].
    Plan(Box<PlanChange>),
    /// The object was renamed.
    Rename {
        /// The object.
        object: Entity,
        /// Its name before.
        from: String,
        /// Its name after.
        to: String,
    },
}

/// A structure edit (thesis §5.1): storey `storey`'s plan and the entities of its walls and
/// openings before and after, and the plan edits that made it (what an edit script says).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanChange {
    /// The storey (index).
    pub storey: usize,
    /// The edits, in order: `after` is `before` with each applied.
    pub edits: Vec<PlanEdit>,
    /// The plan before.
    pub before: Storey,
    /// The plan after.
    pub after: Storey,
    /// The walls' and openings' entities before.
    pub entities_before: PlanEntities,
    /// And after.
    pub entities_after: PlanEntities,
}

impl Operation {
    /// The object the node operates on (none for a plan edit).
    #[must_use]
    pub fn object(&self) -> Option<Entity> {
        match self {
            Self::Transform(e) => Some(e.object),
            Self::Copy { object, .. }
            | Self::Delete { object, .. }
            | Self::Restore { object }
            | Self::Load { object }
            | Self::Rename { object, .. } => Some(*object),
            Self::Plan(_) => None,
        }
    }

    /// Whether doing the node changes anything.
    #[must_use]
    pub fn changes(&self) -> bool {
        match self {
            Self::Transform(e) => e.before != e.after || e.links_before != e.links_after,
            Self::Rename { from, to, .. } => from != to,
            Self::Plan(change) => change.before != change.after,
            _ => true,
        }
    }
}

/// One gesture's nodes, closed by a chunk mark: undone and redone as a whole.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Chunk {
    /// What the gesture was (`drag`, `warp`, `selection.offset`, `knapsack.cut`, …).
    pub label: String,
    /// Its nodes, in the order done.
    pub ops: Vec<Operation>,
    /// The selection before and after, when the gesture changed it.
    pub selection: Option<(Selection, Selection)>,
    /// The knapsack before and after, when the gesture changed it.
    pub knapsack: Option<(Knapsack, Knapsack)>,
}

impl Chunk {
    /// A chunk of transform nodes (what a drag, a warp or a numeric move makes).
    #[must_use]
    pub fn transforms(label: &str, edits: Vec<ObjectEdit>) -> Self {
        Self {
            label: label.to_owned(),
            ops: edits.into_iter().map(Operation::Transform).collect(),
            ..Self::default()
        }
    }

    /// The transform nodes of the chunk, in order.
    pub fn transform_edits(&self) -> impl Iterator<Item = &ObjectEdit> {
        self.ops.iter().filter_map(|op| match op {
            Operation::Transform(e) => Some(e),
            _ => None,
        })
    }

    /// Whether doing the chunk changes anything.
    #[must_use]
    pub fn changes(&self) -> bool {
        self.ops.iter().any(Operation::changes)
            || self.selection.as_ref().is_some_and(|(b, a)| b != a)
            || self.knapsack.as_ref().is_some_and(|(b, a)| b != a)
    }
}

/// The operation log (resource).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EditLog {
    /// Chunks done, oldest first.
    pub done: Vec<Chunk>,
    /// Chunks undone, most recently undone last.
    pub undone: Vec<Chunk>,
    /// Keep the undone chunks when a new one is closed (`option.redo=insert`).
    pub keep_redo: bool,
}

impl EditLog {
    /// Closes a chunk (one that changes nothing is dropped) and, unless
    /// [`Self::keep_redo`], forgets what was undone.
    pub fn push(&mut self, chunk: Chunk) {
        if chunk.changes() {
            self.done.push(chunk);
            if !self.keep_redo {
                self.undone.clear();
            }
        }
    }

    /// Takes the last chunk done, to undo it.
    pub fn undo(&mut self) -> Option<&Chunk> {
        let chunk = self.done.pop()?;
        self.undone.push(chunk);
        self.undone.last()
    }

    /// Takes the last chunk undone, to redo it.
    pub fn redo(&mut self) -> Option<&Chunk> {
        let chunk = self.undone.pop()?;
        self.done.push(chunk);
        self.done.last()
    }

    /// Forgets every move, stow, restore and rename of `objects` (a peer's change moved them
    /// since): undo and redo then leave them where the peer put them. Copies and loads stay
    /// (they make the object); a chunk left with nothing to do is dropped.
    pub fn forget(&mut self, objects: &[Entity]) {
        if objects.is_empty() {
            return;
        }
        let keep = |op: &Operation| match op {
            Operation::Copy { .. } | Operation::Load { .. } | Operation::Plan(_) => true,
            _ => op.object().is_none_or(|o| !objects.contains(&o)),
        };
        for chunks in [&mut self.done, &mut self.undone] {
            for chunk in chunks.iter_mut() {
                chunk.ops.retain(keep);
            }
            chunks.retain(Chunk::changes);
        }
    }

    /// The number of nodes done (every chunk's operations).
    #[must_use]
    pub fn nodes(&self) -> usize {
        self.done.iter().map(|c| c.ops.len()).sum()
    }
}

impl StateHash for EditLog {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.done.len());
        hasher.add(&self.undone.len());
        hasher.add(&self.keep_redo);
    }
}

/// Does one node (`undo`: undoes it) on the world; the [`PlacementEpoch`] goes up. A node
/// naming an entity that is not an object (despawned) does nothing.
pub fn apply_operation(world: &mut World, op: &Operation, undo: bool) {
    if let Some(epoch) = world.get_resource_mut::<PlacementEpoch>() {
        epoch.bump();
    }
    if let Operation::Copy {
        source,
        object,
        name,
        placement,
        links,
    } = op
    {
        match (object_row(world, *object), undo) {
            (None, false) => {
                if let Some(source) = object_row(world, *source) {
                    append_copy(world, source, *object, name, *placement, links.clone());
                }
            }
            (None, true) => {}
            (Some(row), true) => {
                set_presence(world, row, Presence::Gone);
                with_links(world, |c| c.set(*object, Vec::new()));
            }
            (Some(row), false) => {
                set_presence(world, row, Presence::Placed);
                with_links(world, |c| c.set_links(*object, links));
            }
        }
        return;
    }
    if let Operation::Plan(change) = op {
        let (plan, entities) = if undo {
            (&change.before, &change.entities_before)
        } else {
            (&change.after, &change.entities_after)
        };
        // The plan was built before (it is the log's): it builds again.
        let built = apply_plan(world, change.storey, plan.clone(), entities);
        debug_assert!(built.is_ok(), "a logged plan rebuilds: {built:?}");
        return;
    }
    let Some(entity) = op.object() else {
        return;
    };
    let Some(object) = object_row(world, entity) else {
        return;
    };
    match op {
        Operation::Transform(e) => {
            let (pose, links) = if undo {
                (e.before, &e.links_before)
            } else {
                (e.after, &e.links_after)
            };
            // A stowed object moved stays out of the visible sets (`Visibility::update_instance`
            // leaves a removed object removed).
            queue(world, entity, pose);
            apply_pending(world);
            with_links(world, |c| c.set_links(entity, links));
        }
        Operation::Copy { .. } | Operation::Plan(_) => {}
        Operation::Delete {
            links_before,
            links_after,
            ..
        } => {
            let (presence, links) = if undo {
                (Presence::Placed, links_before)
            } else {
                (Presence::Stowed, links_after)
            };
            set_presence(world, object, presence);
            with_links(world, |c| c.set_links(entity, links));
        }
        Operation::Restore { .. } => {
            let presence = if undo {
                Presence::Stowed
            } else {
                Presence::Placed
            };
            set_presence(world, object, presence);
        }
        Operation::Load { .. } => {
            let presence = if undo {
                Presence::Gone
            } else {
                Presence::Stowed
            };
            set_presence(world, object, presence);
        }
        Operation::Rename { from, to, .. } => {
            let name = if undo { from } else { to };
            if let Some(n) = world.get_mut::<Name>(entity) {
                n.0.clone_from(name);
            }
        }
    }
}

/// Does a chunk (its nodes in order, then its selection and knapsack afters), or undoes it
/// (its nodes last first, then the befores).
pub fn apply_chunk(world: &mut World, chunk: &Chunk, undo: bool) {
    if undo {
        for op in chunk.ops.iter().rev() {
            apply_operation(world, op, true);
        }
    } else {
        for op in &chunk.ops {
            apply_operation(world, op, false);
        }
        // A copy may rest on a copy made after it in the same chunk: its links are set again
        // once every copy has its entity.
        let copies: Vec<(Entity, &Links)> = chunk
            .ops
            .iter()
            .filter_map(|op| match op {
                Operation::Copy { object, links, .. } => {
                    object_row(world, *object).map(|_| (*object, links))
                }
                _ => None,
            })
            .collect();
        if !copies.is_empty() {
            with_links(world, |c| {
                for (object, links) in copies {
                    c.set_links(object, links);
                }
            });
        }
    }
    if let Some((before, after)) = &chunk.selection {
        *world.resource_mut::<Selection>() = if undo { before } else { after }.clone();
    }
    if let Some((before, after)) = &chunk.knapsack {
        *world.resource_mut::<Knapsack>() = if undo { before } else { after }.clone();
    }
}

/// Undoes the last chunk done; `false` when there is none.
pub fn undo(world: &mut World) -> bool {
    let Some(chunk) = world.resource_mut::<EditLog>().undo().cloned() else {
        return false;
    };
    apply_chunk(world, &chunk, true);
    true
}

/// Redoes the last chunk undone; `false` when there is none.
pub fn redo(world: &mut World) -> bool {
    let Some(chunk) = world.resource_mut::<EditLog>().redo().cloned() else {
        return false;
    };
    apply_chunk(world, &chunk, false);
    true
}

/// Does a new chunk on the world and closes it in the log.
pub fn commit(world: &mut World, chunk: Chunk) {
    apply_chunk(world, &chunk, false);
    world.resource_mut::<EditLog>().push(chunk);
}
