//! One way to move an object (DESIGN §3): every change of an object's placement — a drag, a
//! late member joining it, a warp or numeric move, undo and redo, the knapsack, copies,
//! scripts — is pushed onto the [`PendingPlacements`] queue, naming the object by its
//! [`Entity`], and only [`apply_pending`], the body of the `sync_spatial` system, drains it.
//!
//! # Design
//! Draining writes the placement into the object's [`Transform`](crate::components::Transform),
//! its world bounds and cells, its entry in the spatial index and its filing in the visibility
//! index ([`crate::placement::place_objects`]), and counts a move on the [`PlacementEpoch`]. The
//! `sync_spatial` system drains what the frame's manipulation queued; the log's transform node
//! and the knapsack, which must see the placements they just made before their next step, drain
//! at once through the same function (an apply point, like the ECS's command apply points).

use glam::Affine3A;
use walkedit_ecs::{Entity, StateHash, StateHasher, World};
use walkedit_engine::building::CellId;

use super::placement_epoch::PlacementEpoch;
use crate::placement::place_objects;

/// The placements waiting to be applied, in the order given (resource).
///
/// Draining keeps its buffers between frames (the queue it swaps out, the entities placed and
/// a cell list), so a drag frame allocates nothing to place its group.
#[derive(Clone, Debug, Default)]
pub struct PendingPlacements {
    queue: Vec<(Entity, Affine3A)>,
    draining: Vec<(Entity, Affine3A)>,
    handles: Vec<Entity>,
    cells: Vec<CellId>,
}

impl PartialEq for PendingPlacements {
    fn eq(&self, other: &Self) -> bool {
        self.queue == other.queue
    }
}

/// Queues `object` to stand at `placement` in `world` (making the queue if the world has
/// none yet, as a hand-built test world may not).
pub fn queue(world: &mut World, object: Entity, placement: Affine3A) {
    if !world.contains_resource::<PendingPlacements>() {
        world.insert_resource(PendingPlacements::default());
    }
    world
        .resource_mut::<PendingPlacements>()
        .push(object, placement);
}

/// Queues `object` to stand at `placement` and drains the queue at once (an apply point for
/// code outside the schedule: tools and tests); returns how many objects moved.
pub fn place_now(world: &mut World, object: Entity, placement: Affine3A) -> usize {
    queue(world, object, placement);
    apply_pending(world)
}

impl PendingPlacements {
    /// Queues object `object` to stand at `placement`.
    pub fn push(&mut self, object: Entity, placement: Affine3A) {
        self.queue.push((object, placement));
    }

    /// Queues each `(object, placement)`.
    pub fn extend(&mut self, poses: impl IntoIterator<Item = (Entity, Affine3A)>) {
        self.queue.extend(poses);
    }

    /// Whether nothing waits.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }
}

impl StateHash for PendingPlacements {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.queue.len());
        for (object, placement) in &self.queue {
            hasher.add(object);
            hasher.add(&placement.to_cols_array());
        }
    }
}

/// Drains the queue: applies every placement (see the module docs); returns how many objects
/// moved (none in a world without the queue).
pub fn apply_pending(world: &mut World) -> usize {
    let Some(queue) = world.get_resource_mut::<PendingPlacements>() else {
        return 0;
    };
    if queue.queue.is_empty() {
        return 0;
    }
    let mut pending = std::mem::take(queue);
    std::mem::swap(&mut pending.queue, &mut pending.draining);
    let moved = place_objects(
        world,
        &pending.draining,
        &mut pending.handles,
        &mut pending.cells,
    );
    pending.draining.clear();
    // Placements queued while draining (none today) stay queued behind the kept buffers.
    let queue = world.resource_mut::<PendingPlacements>();
    pending.queue.append(&mut queue.queue);
    *queue = pending;
    if moved > 0 {
        if let Some(epoch) = world.get_resource_mut::<PlacementEpoch>() {
            epoch.bump();
        }
    }
    moved
}

/// The `sync_spatial` system: the frame's queued placements applied (see the module docs).
pub fn sync_spatial_system(world: &mut World) {
    apply_pending(world);
}
