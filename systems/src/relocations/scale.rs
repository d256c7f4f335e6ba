//! `scale` (thesis §2.3.2, fig. 2): the scaling mode — uniform scaling of the object about its
//! bottom centre by vertical pointer motion.
//!
//! The pointer's y offset from the grab (pixels, y down) gives the factor
//! `exp(−dy · SCALE_PER_PIXEL)` ([`scale_factor`]): dragging up grows the object, down
//! shrinks it, equal drags either way undo each other, and the factor stays between
//! [`MIN_SCALE`] and [`MAX_SCALE`] times the grab size. The fixed point is the centre of the
//! bottom face of the object's local bounds, placed by the grab pose ([`bottom_centre`]), so
//! an object standing on a support keeps standing on it while it grows (DESIGN §2: classes
//! have their bottom at the local −Z extreme). Both buttons scale; a zero y offset is no motion
//! at all. (The thesis's prototype scaled by x motion; vertical motion is used here so that
//! up means bigger.) Whether scaling is offered at all is an editor option, not this
//! procedure's business.

use glam::{Affine3A, Vec3};

use crate::association::{Adp, PointerDrag, Probe, Relocation, Scratch};

/// The exponent of one pixel of vertical pointer motion.
pub const SCALE_PER_PIXEL: f32 = 0.005;
/// The smallest factor a drag gives, relative to the grab size.
pub const MIN_SCALE: f32 = 0.05;
/// The largest factor a drag gives, relative to the grab size.
pub const MAX_SCALE: f32 = 20.0;

/// The `scale` relocation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Scale;

/// The scale factor for a vertical pointer offset `dy` (pixels, y down; up grows), clamped.
#[must_use]
pub fn scale_factor(dy: f32) -> f32 {
    (-dy * SCALE_PER_PIXEL).exp().clamp(MIN_SCALE, MAX_SCALE)
}

/// The centre of the bottom face of the object's local bounds, in world space at its current
/// placement.
#[must_use]
pub fn bottom_centre(adp: &Adp) -> Vec3 {
    let b = adp.local_bounds();
    let local = Vec3::new(
        0.5 * (b.min.x + b.max.x),
        0.5 * (b.min.y + b.max.y),
        b.min.z,
    );
    adp.placement().transform_point3(local)
}

impl Relocation for Scale {
    fn name(&self) -> &'static str {
        "scale"
    }

    fn relocate(
        &self,
        pointer: &PointerDrag,
        adp: &mut Adp,
        _probe: &Probe,
        _scratch: &mut Scratch,
    ) {
        let dy = pointer.offset().y;
        if dy == 0.0 || !dy.is_finite() {
            return;
        }
        let factor = scale_factor(dy);
        let c = bottom_centre(adp);
        adp.apply(
            Affine3A::from_translation(c)
                * Affine3A::from_scale(Vec3::splat(factor))
                * Affine3A::from_translation(-c),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drags_up_grow_and_the_factor_is_clamped() {
        assert_eq!(scale_factor(0.0), 1.0);
        let double = -(2.0f32.ln()) / SCALE_PER_PIXEL;
        assert!((scale_factor(double) - 2.0).abs() < 1e-5);
        assert!((scale_factor(-double) - 0.5).abs() < 1e-5);
        assert!((scale_factor(double) * scale_factor(-double) - 1.0).abs() < 1e-5);
        assert_eq!(scale_factor(-1.0e6), MAX_SCALE);
        assert_eq!(scale_factor(1.0e6), MIN_SCALE);
    }
}
