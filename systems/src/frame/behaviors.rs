//! [`ObjectBehaviors`]: each object's behaviour in the app — the [`Behavior`] component of its
//! entity where the instance overrides its class, else its class's from [`ClassBehaviors`].
//!
//! # Design
//! Behaviours are per class by default (the `behave` lines); a behaviour edit puts a
//! [`Behavior`] component on the entities of the objects it changes ([`set_behavior`]), a copy
//! takes its source's override, and an object loaded into the knapsack gets its loaded class's
//! behaviour as one. Systems that read behaviours declare the `Behavior` and `ClassRef`
//! components and the `ClassBehaviors` resource.

use walkedit_ecs::{Entity, World};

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
    pub fn of(&self, object: Entity) -> Behavior {
        match self.own(object) {
            Some(b) => b.clone(),
            None => self.class_default(object),
        }
    }

    /// The behaviour of `object`'s class (the default for no object).
    fn class_default(&self, object: Entity) -> Behavior {
        let class = self.world.get::<crate::components::ClassRef>(object);
        match (self.world.get_resource::<ClassBehaviors>(), class) {
            (Some(behaviors), Some(class)) => behaviors.of_class(class.0),
            _ => Behavior::default(),
        }
    }

    /// The override of `object`, if it has one.
    #[must_use]
    pub fn own(&self, object: Entity) -> Option<&'w Behavior> {
        self.world.get::<Behavior>(object)
    }
}

impl BehaviorOf for ObjectBehaviors<'_> {
    fn behavior_of(&self, _: &Objects<'_>, object: Entity) -> Behavior {
        self.of(object)
    }
}

/// Gives `object` its own `behavior` (a [`Behavior`] component on its entity).
pub fn set_behavior(world: &mut World, entity: Entity, behavior: Behavior) {
    match world.get_mut::<Behavior>(entity) {
        Some(b) => *b = behavior,
        None => {
            // The entity is the object's own and alive: the insert cannot be refused.
            let _ = world.insert_one(entity, behavior);
        }
    }
}
