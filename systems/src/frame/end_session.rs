//! [`end_session`]: the end of an editing session (thesis §3.3, §3.4.2) — what is still
//! deleted or in the knapsack is destroyed.
//!
//! # Design
//! During a session a deleted object is only stowed, so undo can bring it back. When the
//! session ends the undo log and the knapsack end with it, and every object still out of the
//! world (a [`Stowed`] component: stowed, or an undone copy) is despawned: its entity is gone
//! (its handle no longer resolves, so [`Presences`](super::Presences) reports it gone and
//! `World::stale_refs` would find any link still naming it), its links are dropped and every
//! link naming it is taken out of its dependents. Its row stays taken, its spatial entry
//! disabled and out of the visibility index, so the rows of the other objects keep meaning what
//! they meant.

use walkedit_ecs::{Entity, World};

use crate::components::{CachedLinks, ObjectIndex};

use super::edit_log::EditLog;
use super::knapsack::Knapsack;
use super::links::with_links;
use super::selection::Selection;
use super::stowed::Stowed;

/// Ends the session: the log and the knapsack are emptied and every object out of the world
/// is despawned (see the module docs); returns the objects despawned, ascending.
pub fn end_session(world: &mut World) -> Vec<usize> {
    let mut out: Vec<(usize, Entity)> = world
        .query_ref::<(Entity, &ObjectIndex, &Stowed)>()
        .map(|(e, i, _)| (i.0, e))
        .collect();
    out.sort_unstable_by_key(|&(i, _)| i);
    with_links(world, |links| {
        for &(_, entity) in &out {
            links.unlink(entity);
        }
    });
    *world.resource_mut::<EditLog>() = EditLog {
        keep_redo: world.resource::<EditLog>().keep_redo,
        ..EditLog::default()
    };
    *world.resource_mut::<Knapsack>() = Knapsack::default();
    let objects: Vec<usize> = out.iter().map(|&(i, _)| i).collect();
    let selection = world.resource_mut::<Selection>();
    if selection
        .objects
        .iter()
        .any(|o| out.iter().any(|&(_, e)| e == *o))
    {
        *selection = Selection::default();
    }
    for (_, entity) in out {
        // The entity was just found alive.
        let _ = world.despawn(entity);
    }
    debug_assert!(
        world.stale_refs::<CachedLinks>().is_empty(),
        "a link names a despawned object"
    );
    objects
}
