//! `on-horizontal` (thesis §3.2.2): for objects that move mostly horizontally.
//!
//! Translate: the cursor ray meets the plane z = s_z through the grab selection point s at i;
//! the motion is i − s. A ray that misses the plane in front of the eye, or meets it further
//! than [`MAX_REACH`], keeps the last motion that worked (the object waits at the horizon
//! rather than jumping to infinity). Rotate: the pointer's x offset from the grab is an angle
//! ([`RADIANS_PER_PIXEL`]; rightwards turns clockwise seen from above) about the vertical
//! through the object's bounds centre.

use glam::Vec3;

use crate::association::{Adp, PointerDrag, Probe, Relocation, Scratch};

/// How far from the eye (metres) a relocation manifold point may lie.
pub const MAX_REACH: f32 = 200.0;
/// The rotation of one pixel of horizontal pointer motion, radians.
pub const RADIANS_PER_PIXEL: f32 = 0.01;

/// The `on-horizontal` relocation.
#[derive(Clone, Copy, Debug, Default)]
pub struct OnHorizontal;

/// Where `ray` meets the plane through `point` with unit normal `normal`, within reach.
#[must_use]
pub fn ray_plane(origin: Vec3, direction: Vec3, point: Vec3, normal: Vec3) -> Option<Vec3> {
    let denom = direction.dot(normal);
    if denom.abs() < 1e-6 {
        return None;
    }
    let t = (point - origin).dot(normal) / denom;
    let hit = origin + direction * t;
    (t > 0.0 && (hit - origin).length() <= MAX_REACH).then_some(hit)
}

/// Translates `adp` by where the cursor ray meets the plane through the grab selection point
/// with `normal` (exactly nothing for the grab ray; see [`super::plane_offset`]), or by the
/// last offset that worked (kept in `scratch`).
pub fn translate_on_plane(
    pointer: &PointerDrag,
    adp: &mut Adp,
    normal: Vec3,
    scratch: &mut Scratch,
) {
    let last = scratch.get_or_insert_with(|| Vec3::ZERO);
    if let Some(offset) = super::plane_offset(pointer, normal) {
        *last = offset;
    }
    if *last != Vec3::ZERO {
        adp.translate(*last);
    }
}

/// Rotates `adp` by the pointer's x offset about `axis` through its bounds centre (nothing at
/// all for no offset, so the grab pose comes back exactly).
pub fn rotate_by_pointer(pointer: &PointerDrag, adp: &mut Adp, axis: Vec3) {
    let angle = -pointer.offset().x * RADIANS_PER_PIXEL;
    if angle != 0.0 {
        adp.rotate_about(adp.world_bounds().center(), axis, angle);
    }
}

impl Relocation for OnHorizontal {
    fn name(&self) -> &'static str {
        "on-horizontal"
    }

    fn relocate(
        &self,
        pointer: &PointerDrag,
        adp: &mut Adp,
        _probe: &Probe,
        scratch: &mut Scratch,
    ) {
        super::relocate_in_plane(pointer, adp, Vec3::Z, scratch);
    }
}
