//! [`Knapsack`] (thesis §3.4): the inventory the user carries objects in while walking. An item
//! is a focal object and its group (the selection and, with grouping on, what rests on it),
//! in the order stowed; only the focal object's name shows in the list. Objects in the
//! knapsack keep their placement and the links among them, but are stowed: invisible and
//! intangible ([`super::stowed`]). The commands that fill and empty it are the `knapsack`
//! system's ([`super::knapsack_commands`]).
//!
//! An item names its objects by their [`Entity`] handles; [`Item::of_objects`] and
//! [`Item::objects`] turn instance indices into handles and back at the knapsack's edges. The
//! knapsack ends with the session ([`super::end_session`]), so its handles never outlive
//! their objects.

use walkedit_ecs::{Entity, StateHash, StateHasher, World};

use super::entities::object_entity;
use crate::components::ObjectIndex;

/// One item of the knapsack: a focal object and its group.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Item {
    /// The object whose name the list shows.
    pub focal: Entity,
    /// The objects stowed with it (the focal one included), in ascending instance order.
    pub group: Vec<Entity>,
}

impl Item {
    /// The item of object `focal` and its `group` (instance indices, ascending); `None` when
    /// one of them has no entity.
    #[must_use]
    pub fn of_objects(world: &World, focal: usize, group: &[usize]) -> Option<Self> {
        Some(Self {
            focal: object_entity(world, focal)?,
            group: group
                .iter()
                .map(|&o| object_entity(world, o))
                .collect::<Option<_>>()?,
        })
    }

    /// The instance indices of the focal object and of the group; `None` when one of the
    /// objects was despawned.
    #[must_use]
    pub fn objects(&self, world: &World) -> Option<(usize, Vec<usize>)> {
        let index = |e: Entity| world.get::<ObjectIndex>(e).map(|i| i.0);
        Some((
            index(self.focal)?,
            self.group
                .iter()
                .map(|&e| index(e))
                .collect::<Option<_>>()?,
        ))
    }
}

/// The knapsack (resource): its items in the order stowed and the one picked.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Knapsack {
    /// The items, oldest first.
    pub items: Vec<Item>,
    /// The item the commands act on (`None`: the last).
    pub selected: Option<usize>,
}

impl Knapsack {
    /// The index of the item the commands act on: the selected one, else the last.
    #[must_use]
    pub fn current(&self) -> Option<usize> {
        match self.selected {
            Some(i) if i < self.items.len() => Some(i),
            _ => self.items.len().checked_sub(1),
        }
    }
}

impl StateHash for Knapsack {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.items.len());
        for item in &self.items {
            hasher.add(&item.focal);
            hasher.add(&item.group);
        }
        hasher.add(&self.selected);
    }
}
