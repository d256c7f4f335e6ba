//! [`View`]: many look-ups of one component type by entity, each about as cheap as indexing a
//! vector.
//!
//! # Design
//! [`World::get`] resolves the component's id, checks the running system's access and finds
//! the column in the entity's archetype on every call. A view does the first two once, when it
//! is made, and keeps the column of the last archetype it met: entities of one kind (the
//! objects of a building) share one or two archetypes, so a run of look-ups over them costs the
//! entity's location and one comparison each. It borrows the world shared, like any reader.
//!
//! The column is kept as a raw slice (pointer and length) rather than a `&'w [T]` inside the
//! `Cell`, which would make the view invariant in `'w`: a view, and any reader struct holding
//! views, can then be borrowed for less than the world's lifetime like any shared reference.

use std::cell::Cell;
use std::marker::PhantomData;

use crate::column::typed;
use crate::component::{Component, ComponentId};
use crate::entity::Entity;
use crate::world::World;

/// An archetype's index and its column of `T` as pointer and length (none when it has no
/// `T`).
type Met<T> = (u32, Option<(*const T, usize)>);

/// Repeated shared look-ups of `T` by entity (see the module docs).
pub struct View<'w, T: Component> {
    world: &'w World,
    id: Option<ComponentId>,
    /// The last archetype met.
    last: Cell<Option<Met<T>>>,
    /// The view reads `T`s of the world for `'w`.
    _reads: PhantomData<&'w [T]>,
}

impl<'w, T: Component> View<'w, T> {
    pub(crate) fn new(world: &'w World) -> Self {
        let id = world.components().get::<T>();
        if let (Some(id), Some(active)) = (id, world.active_access()) {
            active.check_component(id, false, "World::view", world.components());
        }
        Self {
            world,
            id,
            last: Cell::new(None),
            _reads: PhantomData,
        }
    }

    /// The `T` of `entity`, if it is alive and has one.
    #[must_use]
    #[inline(always)]
    pub fn get(&self, entity: Entity) -> Option<&'w T> {
        let id = self.id?;
        let location = self.world.location(entity)?;
        let column: &'w [T] = match self.last.get() {
            Some((archetype, column)) if archetype == location.archetype => {
                let (ptr, len) = column?;
                // SAFETY: `ptr` and `len` were taken from a live `&'w [T]` column of this
                // world's archetype `archetype` below; the view holds the world borrowed
                // shared for `'w`, so no archetype or column can be moved, grown or written
                // while the view exists, and the slice is the one that was borrowed.
                unsafe { std::slice::from_raw_parts(ptr, len) }
            }
            _ => {
                let archetype = self.world.archetype(location.archetype);
                let column: Option<&'w [T]> = archetype
                    .column_index(id)
                    .map(|c| typed::<T>(archetype.column(c)).as_slice());
                self.last.set(Some((
                    location.archetype,
                    column.map(|c| (c.as_ptr(), c.len())),
                )));
                column?
            }
        };
        column.get(location.row as usize)
    }
}

impl World {
    /// A [`View`] of the `T` components, for many look-ups by entity.
    #[must_use]
    pub fn view<T: Component>(&self) -> View<'_, T> {
        View::new(self)
    }
}

#[cfg(test)]
mod tests {
    use crate::world::World;

    #[derive(Debug, PartialEq)]
    struct A(u32);
    #[derive(Debug, PartialEq)]
    struct B;

    #[test]
    fn a_view_finds_what_get_finds_across_archetypes_and_never_a_dead_entity() {
        let mut world = World::new();
        let one = world.spawn((A(1),));
        let two = world.spawn((A(2), B));
        let three = world.spawn((B,));
        let gone = world.spawn((A(4),));
        world.despawn(gone).expect("alive");
        let view = world.view::<A>();
        for _ in 0..2 {
            assert_eq!(view.get(one), Some(&A(1)));
            assert_eq!(view.get(two), Some(&A(2)));
            assert_eq!(view.get(three), None);
            assert_eq!(view.get(one), Some(&A(1)), "back to the first archetype");
            assert_eq!(view.get(gone), None);
        }
        assert!(
            World::new().view::<A>().get(one).is_none(),
            "an unregistered type"
        );
    }
}
