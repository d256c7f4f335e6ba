//! The answer to a ray probe.

use glam::Vec3;

use super::InstanceSlot;

/// The first surface a ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// The caller's id of the instance hit.
    pub id: u32,
    /// The slot of the instance hit.
    pub slot: InstanceSlot,
    /// The ray parameter of the hit: the point is `origin + t * direction` (world space; `t` is a
    /// distance only when the direction has unit length).
    pub t: f32,
    /// The hit point in world space.
    pub point: Vec3,
    /// The unit normal of the triangle hit, in world space, turned to face the ray's origin.
    pub normal: Vec3,
    /// The index of the triangle hit in its class mesh (`MeshData::triangle(i)`).
    pub triangle: u32,
}
