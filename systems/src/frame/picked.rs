//! [`Picked`]: what a pick found, the object and the point on it. The `pick` system picks each
//! press once and leaves the hit on its [`super::input_frame::Click`], so `drag` and `group`
//! read the same hit instead of casting the ray again.

use glam::Vec3;
use walkedit_ecs::Entity;

/// What a pick found: the object and the point on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Picked {
    /// The object.
    pub object: Entity,
    /// Where the ray met it (its face, or its box when picking by boxes).
    pub point: Vec3,
}
