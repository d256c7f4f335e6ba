//! Typed resources: one value per type, owned by the world (the camera, the undo log, ...).

use std::any::{Any, TypeId};

use crate::fast_hash::FastMap;

/// A value stored as a resource.
pub trait Resource: Send + Sync + 'static {}
impl<T: Send + Sync + 'static> Resource for T {}

/// The resource table, keyed by type.
#[derive(Default)]
pub(crate) struct Resources {
    map: FastMap<TypeId, Box<dyn Any + Send + Sync>>,
}

impl Resources {
    /// Stores `value`, returning the previous one.
    pub fn insert<R: Resource>(&mut self, value: R) -> Option<R> {
        self.map
            .insert(TypeId::of::<R>(), Box::new(value))
            .map(|old| *old.downcast::<R>().expect("resource keyed by its own type"))
    }

    /// Removes and returns the resource.
    pub fn remove<R: Resource>(&mut self) -> Option<R> {
        self.map
            .remove(&TypeId::of::<R>())
            .map(|old| *old.downcast::<R>().expect("resource keyed by its own type"))
    }

    /// Takes the resource out still in its box (no copy of the value, no allocation), for
    /// [`Self::put_boxed`] to put back.
    pub fn take_boxed<R: Resource>(&mut self) -> Option<Box<dyn Any + Send + Sync>> {
        self.map.remove(&TypeId::of::<R>())
    }

    /// Puts back a box [`Self::take_boxed`] took out.
    pub fn put_boxed<R: Resource>(&mut self, boxed: Box<dyn Any + Send + Sync>) {
        self.map.insert(TypeId::of::<R>(), boxed);
    }

    /// The resource, if present.
    pub fn get<R: Resource>(&self) -> Option<&R> {
        self.map.get(&TypeId::of::<R>()).map(|r| {
            r.downcast_ref::<R>()
                .expect("resource keyed by its own type")
        })
    }

    /// The resource, mutably, if present.
    pub fn get_mut<R: Resource>(&mut self) -> Option<&mut R> {
        self.map.get_mut(&TypeId::of::<R>()).map(|r| {
            r.downcast_mut::<R>()
                .expect("resource keyed by its own type")
        })
    }

    /// Whether a resource of the type with this id is present.
    pub fn contains_id(&self, type_id: TypeId) -> bool {
        self.map.contains_key(&type_id)
    }

    /// Whether the resource is present.
    pub fn contains<R: Resource>(&self) -> bool {
        self.map.contains_key(&TypeId::of::<R>())
    }
}
