//! The command buffer: structural changes recorded now, applied later in recorded order.
//!
//! A system that discovers, while iterating a query, that entities must be spawned, despawned
//! or changed records the change here; the schedule applies the world's buffer at its explicit
//! apply points. A command aimed at an entity that an earlier command despawned fails with an
//! [`EcsError`] instead of panicking; the errors of one application are returned in order.

use crate::bundle::Bundle;
use crate::entity::Entity;
use crate::error::EcsError;
use crate::world::World;

type Command = Box<dyn FnOnce(&mut World) -> Result<(), EcsError> + Send + Sync>;

/// Recorded structural changes.
#[derive(Default)]
pub struct CommandBuffer {
    queue: Vec<Command>,
}

impl CommandBuffer {
    /// Records the spawn of an entity with `bundle`.
    pub fn spawn<B: Bundle>(&mut self, bundle: B) {
        self.push(move |world| {
            world.spawn(bundle);
            Ok(())
        });
    }

    /// Records the despawn of `entity`.
    pub fn despawn(&mut self, entity: Entity) {
        self.push(move |world| world.despawn(entity));
    }

    /// Records inserting `bundle` into `entity`.
    pub fn insert<B: Bundle>(&mut self, entity: Entity, bundle: B) {
        self.push(move |world| world.insert(entity, bundle));
    }

    /// Records removing the components of `B` from `entity`.
    pub fn remove<B: Bundle>(&mut self, entity: Entity) {
        self.push(move |world| world.remove::<B>(entity).map(drop));
    }

    /// Records an arbitrary change.
    pub fn push(
        &mut self,
        command: impl FnOnce(&mut World) -> Result<(), EcsError> + Send + Sync + 'static,
    ) {
        self.queue.push(Box::new(command));
    }

    /// Moves every command of `other` to the end of this buffer.
    pub fn append(&mut self, other: &mut CommandBuffer) {
        self.queue.append(&mut other.queue);
    }

    /// Number of recorded commands.
    #[must_use]
    pub fn len(&self) -> usize {
        self.queue.len()
    }

    /// Whether nothing is recorded.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }

    /// Applies every command in recorded order; returns the errors, in order.
    pub fn apply(&mut self, world: &mut World) -> Vec<EcsError> {
        self.queue
            .drain(..)
            .filter_map(|command| command(world).err())
            .collect()
    }
}
