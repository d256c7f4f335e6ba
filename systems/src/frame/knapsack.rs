//! [`Knapsack`] (thesis §3.4): the inventory the user carries objects in while walking. An item
//! is a focal object and its group (the selection and, with grouping on, what rests on it),
//! in the order stowed; only the focal object's name shows in the list. Objects in the
//! knapsack keep their placement and the links among them, but are stowed: invisible and
//! intangible ([`super::stowed`]). The commands that fill and empty it are the `knapsack`
//! system's ([`super::knapsack_commands`]).

use walkedit_ecs::{StateHash, StateHasher};

/// One item of the knapsack: a focal object and its group.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Item {
    /// The object whose name the list shows.
    pub focal: usize,
    /// The objects stowed with it (the focal one included), ascending.
    pub group: Vec<usize>,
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
