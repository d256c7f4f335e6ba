//! Component types, their dense ids and component sets.
//!
//! Any `Send + Sync + 'static` type is a [`Component`]. The first time a world meets a type it
//! gives it the next dense [`ComponentId`]; ids therefore follow first-use order, never `TypeId`
//! order, so everything keyed by them (column order, the state hash) is the same on every run of
//! the same program. A [`ComponentSet`] is a bit set over those ids.

use std::any::{type_name, TypeId};
use std::collections::HashMap;

use crate::column::Column;

/// Anything that can be stored on an entity.
pub trait Component: Send + Sync + 'static {}
impl<T: Send + Sync + 'static> Component for T {}

/// Dense id of a component type within one world.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ComponentId(pub(crate) u32);

impl ComponentId {
    /// The id as an index.
    #[must_use]
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

/// What the world knows about one component type.
pub(crate) struct ComponentInfo {
    pub name: &'static str,
    pub new_column: fn() -> Box<dyn Column>,
}

/// The registry of component types seen by a world.
#[derive(Default)]
pub struct Components {
    ids: HashMap<TypeId, ComponentId>,
    infos: Vec<ComponentInfo>,
}

impl Components {
    /// The id of `T`, registering it on first use.
    pub fn register<T: Component>(&mut self) -> ComponentId {
        if let Some(&id) = self.ids.get(&TypeId::of::<T>()) {
            return id;
        }
        let id = ComponentId(u32::try_from(self.infos.len()).expect("too many component types"));
        self.infos.push(ComponentInfo {
            name: type_name::<T>(),
            new_column: || Box::new(Vec::<T>::new()),
        });
        self.ids.insert(TypeId::of::<T>(), id);
        id
    }

    /// The id of `T` if the world has met it.
    #[must_use]
    pub fn get<T: Component>(&self) -> Option<ComponentId> {
        self.ids.get(&TypeId::of::<T>()).copied()
    }

    /// The id of the type with this `TypeId`, if registered.
    #[must_use]
    pub fn get_by_type_id(&self, type_id: TypeId) -> Option<ComponentId> {
        self.ids.get(&type_id).copied()
    }

    /// The type name of a registered component.
    #[must_use]
    pub fn name(&self, id: ComponentId) -> &'static str {
        self.infos[id.index()].name
    }

    /// Number of registered component types.
    #[must_use]
    pub fn len(&self) -> usize {
        self.infos.len()
    }

    /// Whether no component type is registered.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.infos.is_empty()
    }

    pub(crate) fn info(&self, id: ComponentId) -> &ComponentInfo {
        &self.infos[id.index()]
    }
}

/// A set of component ids (a growable bit set).
#[derive(Clone, Default, Debug, PartialEq, Eq, Hash)]
pub struct ComponentSet {
    words: Vec<u64>,
}

impl ComponentSet {
    /// Adds `id`; returns whether it was absent.
    pub fn insert(&mut self, id: ComponentId) -> bool {
        let (word, bit) = (id.index() / 64, id.index() % 64);
        if self.words.len() <= word {
            self.words.resize(word + 1, 0);
        }
        let absent = self.words[word] & (1 << bit) == 0;
        self.words[word] |= 1 << bit;
        absent
    }

    /// Whether `id` is in the set.
    #[must_use]
    pub fn contains(&self, id: ComponentId) -> bool {
        let (word, bit) = (id.index() / 64, id.index() % 64);
        self.words.get(word).is_some_and(|w| w & (1 << bit) != 0)
    }

    /// Whether every member of `other` is in `self`.
    #[must_use]
    pub fn is_superset(&self, other: &Self) -> bool {
        other
            .words
            .iter()
            .enumerate()
            .all(|(i, &w)| w & !self.words.get(i).copied().unwrap_or(0) == 0)
    }

    /// Whether the two sets share a member.
    #[must_use]
    pub fn intersects(&self, other: &Self) -> bool {
        self.words.iter().zip(&other.words).any(|(a, b)| a & b != 0)
    }

    /// The members in increasing id order.
    pub fn iter(&self) -> impl Iterator<Item = ComponentId> + '_ {
        self.words.iter().enumerate().flat_map(|(i, &w)| {
            (0..64)
                .filter(move |b| w & (1 << b) != 0)
                .map(move |b| ComponentId((i * 64 + b) as u32))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_follow_first_use() {
        let mut c = Components::default();
        let b = c.register::<u64>();
        let a = c.register::<u8>();
        assert_eq!((b.index(), a.index()), (0, 1));
        assert_eq!(c.register::<u64>(), b);
        assert_eq!(c.get::<i8>(), None);
        assert_eq!(c.name(a), "u8");
    }

    #[test]
    fn set_operations() {
        let mut a = ComponentSet::default();
        let mut b = ComponentSet::default();
        a.insert(ComponentId(3));
        a.insert(ComponentId(70));
        b.insert(ComponentId(70));
        assert!(a.is_superset(&b));
        assert!(!b.is_superset(&a));
        assert!(a.intersects(&b));
        b.insert(ComponentId(200));
        assert!(!a.is_superset(&b));
        assert_eq!(
            a.iter().map(ComponentId::index).collect::<Vec<_>>(),
            [3, 70]
        );
    }
}
