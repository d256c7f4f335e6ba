//! [`ObjectBehaviors`]: each object's behaviour in the app — the [`Behavior`] component of its
//! entity where the instance overrides its class, else its class's from [`ClassBehaviors`].
//!
//! # Design
//! Behaviours are per class by default (the `behave` lines); a behaviour edit puts a
//! [`Behavior`] component on the entities of the objects it changes ([`set_behavior`]), a copy
//! takes its source's override, and an object loaded into the knapsack gets its loaded class's
//! behaviour as one. Systems that read behaviours declare the `Behavior` component and the
//! `ClassBehaviors` and `ObjectEntities` resources.

use walkedit_ecs::{Entity, World};

use super::entities::object_entity;
use crate::association::{Behavior, BehaviorOf, ClassBehaviors};
use crate::objects::Objects;

/// Each object's behaviour, read from the world (see the module docs).
#[derive(Clone, Copy)]
pub struct ObjectBehaviors<'w> {
    world: &'w World,
}

impl<'w> ObjectBehaviors<'w> {
    /// The behaviours of `world`'s objects.
    #[must_use]
    pub fn of_world(world: &'w World) -> Self {
        Self { world }
    }

    /// The behaviour of `object`: its override, else its class's, else the default.
    #[must_use]
    pub fn of(&self, object: usize) -> Behavior {
        match self.own(object) {
            Some(b) => b.clone(),
            None => self.class_default(object_entity(self.world, object)),
        }
    }

    /// The behaviour of `object`'s class (the default for no object).
    fn class_default(&self, object: Option<Entity>) -> Behavior {
        let class = object.and_then(|e| self.world.get::<crate::components::ClassRef>(e));
        match (self.world.get_resource::<ClassBehaviors>(), class) {
            (Some(behaviors), Some(class)) => behaviors.of_class(class.0),
            _ => Behavior::default(),
        }
    }

    /// The override of `object`, if it has one.
    #[must_use]
    pub fn own(&self, object: usize) -> Option<&'w Behavior> {
        object_entity(self.world, object).and_then(|e| self.world.get::<Behavior>(e))
    }
}

impl BehaviorOf for ObjectBehaviors<'_> {
    fn behavior_of(&self, objects: &Objects<'_>, object: Entity) -> Behavior {
        match self.world.get::<Behavior>(object) {
            Some(b) => b.clone(),
            None => self
                .world
                .get_resource::<ClassBehaviors>()
                .map(|c| c.behavior_of(objects, object))
                .unwrap_or_default(),
        }
    }
}

/// Gives `object` its own `behavior` (a [`Behavior`] component on its entity).
pub fn set_behavior(world: &mut World, object: usize, behavior: Behavior) {
    let Some(entity) = object_entity(world, object) else {
        return;
    };
    match world.get_mut::<Behavior>(entity) {
        Some(b) => *b = behavior,
        None => {
            // The entity is the object's own and alive: the insert cannot be refused.
            let _ = world.insert_one(entity, behavior);
        }
    }
}
