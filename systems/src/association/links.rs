//! [`Links`]: the association cache (thesis §3.2.3, §3.2.5) — what an object rests on (its
//! references). Dependents are the reverse: the objects whose links name it.

use walkedit_ecs::Entity;

/// The references an association found: the objects or structure the object rests on.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Links {
    /// References, in the order found, without repeats.
    pub rests_on: Vec<Entity>,
}

impl Links {
    /// No references.
    #[must_use]
    pub fn none() -> Self {
        Self::default()
    }

    /// One reference.
    #[must_use]
    pub fn on(target: Entity) -> Self {
        Self {
            rests_on: vec![target],
        }
    }

    /// Adds the references of `other` not yet present, keeping order.
    pub fn merge(&mut self, other: Links) {
        for target in other.rests_on {
            if !self.rests_on.contains(&target) {
                self.rests_on.push(target);
            }
        }
    }

    /// Whether it names no reference.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.rests_on.is_empty()
    }
}
