//! The `mark_selection` system (DESIGN §3, §4; after `sync_spatial`): the [`Selected`] and
//! [`Focal`] markers of the object entities follow the [`Selection`] resource.
//!
//! # Design
//! The selection resource keeps what markers cannot: the order the objects were clicked in
//! and where each was grasped. The markers are its view for queries: a plug-in system asks
//! `With<Selected>` instead of reading the resource.
//! Every system that changes the selection (`pick`, `drag`, `group`, `commit`, `undo`,
//! `knapsack`) runs before this one, so from here to the end of the frame the markers and the
//! resource agree. [`MarkedSelection`] remembers what was marked: a frame whose selection did
//! not change costs one comparison and allocates nothing, and a change moves only the entities
//! that joined or left.

use walkedit_ecs::{Entity, World};

use super::selection::Selection;
use crate::components::{Focal, Selected};

/// The entities marked [`Selected`] (in the selection's order) and [`Focal`] (resource).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MarkedSelection {
    objects: Vec<Entity>,
    focal: Option<Entity>,
}

impl MarkedSelection {
    /// The entities marked selected, in the order they were selected.
    #[must_use]
    pub fn objects(&self) -> &[Entity] {
        &self.objects
    }

    /// The entity marked focal.
    #[must_use]
    pub fn focal(&self) -> Option<Entity> {
        self.focal
    }
}

/// The `mark_selection` system (see the module docs).
pub fn mark_selection_system(world: &mut World) {
    if !world.contains_resource::<MarkedSelection>() {
        world.insert_resource(MarkedSelection::default());
    }
    let Some(selection) = world.get_resource::<Selection>() else {
        return;
    };
    let live = |o: &Entity| Some(*o).filter(|&e| world.contains(e));
    let marked = world.resource::<MarkedSelection>();
    let focal = selection.focal.as_ref().and_then(live);
    if marked.focal == focal
        && marked
            .objects
            .iter()
            .copied()
            .eq(selection.objects.iter().filter_map(live))
    {
        return;
    }
    let objects: Vec<Entity> = selection.objects.iter().filter_map(live).collect();
    let old = std::mem::take(world.resource_mut::<MarkedSelection>());
    // The entities were just found alive, and the stale ones are skipped: nothing below can
    // be refused.
    for &e in old.objects.iter().filter(|e| !objects.contains(e)) {
        if world.has::<Selected>(e) {
            let _ = world.remove_one::<Selected>(e);
        }
    }
    for &e in objects.iter().filter(|e| !old.objects.contains(e)) {
        let _ = world.insert_one(e, Selected);
    }
    if old.focal != focal {
        if let Some(e) = old.focal.filter(|&e| world.has::<Focal>(e)) {
            let _ = world.remove_one::<Focal>(e);
        }
        if let Some(e) = focal {
            let _ = world.insert_one(e, Focal);
        }
    }
    *world.resource_mut::<MarkedSelection>() = MarkedSelection { objects, focal };
}
