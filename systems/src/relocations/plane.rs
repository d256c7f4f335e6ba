//! The major-axis plane modes `plane-xy`, `plane-xz` and `plane-yz` (thesis §2.3.2, fig. 3).
//!
//! Translate: the cursor ray meets the world plane through the grab selection point s that is
//! parallel to the chosen major-axis plane at i, and the object moves by i − s, so the
//! selection point stays under the cursor and the translation lies in the plane. The offset's
//! component along the plane normal is set to zero, so the third coordinate stays fixed
//! exactly, not up to rounding; the grab ray gives no motion at all. A ray that misses the
//! plane in front of the eye, or meets it beyond [`MAX_REACH`](super::MAX_REACH), keeps the last offset that
//! worked, as `on-horizontal` does. Rotate: the pointer's x offset is an angle
//! ([`rotate_by_pointer`]) about the plane's normal through the object's bounds centre (none
//! at all at a zero offset).

use glam::Vec3;

use super::{ray_plane, rotate_by_pointer, translate_on_plane};
use crate::association::{Adp, DragMode, PointerDrag, Probe, Relocation, Scratch};

/// A major-axis plane relocation: translation in the plane with `normal` fixed, rotation about
/// `normal`.
#[derive(Clone, Copy, Debug)]
pub struct Plane {
    /// The stable name.
    pub name: &'static str,
    /// The plane's normal: `Vec3::X`, `Y` or `Z`.
    pub normal: Vec3,
}

/// The `plane-xy` relocation: translation with z fixed; rotation about Z.
pub const PLANE_XY: Plane = Plane {
    name: "plane-xy",
    normal: Vec3::Z,
};

/// The `plane-xz` relocation: translation with y fixed; rotation about Y.
pub const PLANE_XZ: Plane = Plane {
    name: "plane-xz",
    normal: Vec3::Y,
};

/// The `plane-yz` relocation: translation with x fixed; rotation about X.
pub const PLANE_YZ: Plane = Plane {
    name: "plane-yz",
    normal: Vec3::X,
};

/// The offset that brings the grab selection point to where the cursor ray meets the plane
/// through it with major-axis `normal` (`Vec3::X`, `Y` or `Z`), its normal component zero;
/// `None` where the ray misses the plane within reach.
#[must_use]
pub fn plane_offset(pointer: &PointerDrag, normal: Vec3) -> Option<Vec3> {
    if pointer.ray == pointer.grab_ray {
        return Some(Vec3::ZERO);
    }
    let s = pointer.selection_point;
    let i = ray_plane(pointer.ray.origin, pointer.ray.direction, s, normal)?;
    Some((i - s) * (Vec3::ONE - normal.abs()))
}

/// Moves `adp` in the major-axis plane with `normal` (translate) or turns it about `normal`
/// through its bounds centre (rotate); `scratch` keeps the last offset that worked.
pub fn relocate_in_plane(
    pointer: &PointerDrag,
    adp: &mut Adp,
    normal: Vec3,
    scratch: &mut Scratch,
) {
    match pointer.mode {
        DragMode::Translate => translate_on_plane(pointer, adp, normal, scratch),
        DragMode::Rotate => rotate_by_pointer(pointer, adp, normal),
    }
}

impl Relocation for Plane {
    fn name(&self) -> &'static str {
        self.name
    }

    fn relocate(
        &self,
        pointer: &PointerDrag,
        adp: &mut Adp,
        _probe: &Probe,
        scratch: &mut Scratch,
    ) {
        relocate_in_plane(pointer, adp, self.normal, scratch);
    }
}
