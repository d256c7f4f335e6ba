//! Transformation consolidation (thesis §3.7): a placement matrix rewritten as the shortest
//! list of `instance` operations that rebuilds it.
//!
//! Hand-written instance statements pile up rotations and moves, and a writeback that only
//! appended the edit's motion would make every statement grow with every session. Instead the
//! statement's whole placement is decomposed into at most one `mirror`, one `scale` (the
//! one-factor form when the three factors agree), the rotations about the fixed axes X, Y
//! and Z (Euler angles, written in that order and applied in that order, zero angles left out)
//! and one `translate` — the thesis's "single, orthogonal set of operations", at most ten
//! numbers however long the original line was.
//!
//! The decomposition reads the linear part `A` as `R · diag(s)` (a rotation after a scale):
//! the scale factors are the lengths of `A`'s columns, a negative determinant is a `mirror x`
//! applied first, and `R = Rz(γ) · Ry(β) · Rx(α)`. A placement outside that family — a shear,
//! which only a non-uniform scale written *after* a rotation produces — cannot be rebuilt so;
//! [`consolidate_exact`] says so by returning `None`, and writeback then keeps the statement's
//! own operations and appends the motion instead.
//!
//! Values within rounding of a shorter decimal are written as it, so that the text stays
//! readable (`rotate z 67.5`, not `rotate z 67.50001`): an angle within 1e-4° of one with at
//! most four decimals, a scale factor or a translation within 1e-6 (relative) of one with at
//! most six; a scale factor that rounds to 1 is dropped and factors that agree to 1e-6 are
//! written as one. The rebuilt matrix matches the input to about 1e-5 (relative to the size
//! of the translation for far-away objects).

use glam::{Affine3A, Mat3A, Vec3, Vec3A};

use crate::scene::ast::{Axis, TransformOp};

/// How close a rebuilt placement must be to the original for [`consolidate_exact`].
pub const CONSOLIDATE_TOLERANCE: f32 = 1e-5;

/// Scale factors within this (relative) of each other are written as one.
const SCALE_SNAP: f32 = 1e-6;
/// Angles within this many degrees of a shorter decimal are written as it.
const ANGLE_SNAP: f32 = 1e-4;
/// Most decimals an angle is rounded to.
const ANGLE_DECIMALS: i32 = 4;
/// Most decimals a scale factor or translation is rounded to.
const LENGTH_DECIMALS: i32 = 6;

/// `placement` as at most one mirror, one scale, the rotations about X, Y and Z and one
/// translation, in the order they apply (see the module docs). Exact for placements without
/// shear; for a sheared one, the nearest such list (check with [`consolidate_exact`]).
#[must_use]
pub fn consolidate(placement: &Affine3A) -> Vec<TransformOp> {
    let a = placement.matrix3;
    let mut scale = Vec3::new(a.x_axis.length(), a.y_axis.length(), a.z_axis.length());
    let mut ops = Vec::with_capacity(6);
    if !(scale.min_element() > 0.0 && scale.is_finite()) {
        // A degenerate matrix has no rotation: keep only where it puts the origin.
        if placement.translation != Vec3A::ZERO {
            ops.push(TransformOp::Translate(placement.translation.into()));
        }
        return ops;
    }
    let mirrored = a.determinant() < 0.0;
    let mut x_axis = a.x_axis / scale.x;
    if mirrored {
        ops.push(TransformOp::Mirror(Axis::X));
        x_axis = -x_axis;
    }
    let rotation = Mat3A::from_cols(x_axis, a.y_axis / scale.y, a.z_axis / scale.z);
    scale = snap_scale(scale);
    if scale != Vec3::ONE {
        ops.push(TransformOp::Scale(scale));
    }
    for (axis, degrees) in euler_xyz(&rotation) {
        let degrees = snap_angle(degrees);
        if degrees != 0.0 {
            ops.push(TransformOp::Rotate(axis, degrees));
        }
    }
    let t = Vec3::from(placement.translation);
    if t != Vec3::ZERO {
        let snap = |v: f32| snap_decimal(v, SCALE_SNAP * v.abs().max(1.0), LENGTH_DECIMALS);
        ops.push(TransformOp::Translate(Vec3::new(
            snap(t.x),
            snap(t.y),
            snap(t.z),
        )));
    }
    ops
}

/// `value` rounded to the fewest decimals (at most `decimals`) that stay within `tolerance`
/// of it; `value` itself when none does. Never `-0`.
fn snap_decimal(value: f32, tolerance: f32, decimals: i32) -> f32 {
    let v = f64::from(value);
    for k in 0..=decimals {
        let unit = 10f64.powi(k);
        #[allow(clippy::cast_possible_truncation)]
        let rounded = ((v * unit).round() / unit) as f32;
        if (rounded - value).abs() <= tolerance {
            return if rounded == 0.0 { 0.0 } else { rounded };
        }
    }
    value
}

/// [`consolidate`], or `None` when its operations do not rebuild `placement` within
/// [`CONSOLIDATE_TOLERANCE`] (a sheared or degenerate placement).
#[must_use]
pub fn consolidate_exact(placement: &Affine3A) -> Option<Vec<TransformOp>> {
    let ops = consolidate(placement);
    placements_match(&compose(&ops), placement, CONSOLIDATE_TOLERANCE).then_some(ops)
}

/// The placement `ops` give, applied in order (the first first), as `InstanceDef::placement`.
#[must_use]
pub fn compose(ops: &[TransformOp]) -> Affine3A {
    ops.iter()
        .fold(Affine3A::IDENTITY, |m, op| op.to_affine() * m)
}

/// Whether `a` and `b` agree within `tolerance`: the linear parts entry by entry relative to
/// their size (at least 1), the translations relative to their length (at least 1).
#[must_use]
pub fn placements_match(a: &Affine3A, b: &Affine3A, tolerance: f32) -> bool {
    let linear_size = a
        .matrix3
        .abs()
        .to_cols_array()
        .into_iter()
        .fold(1.0f32, f32::max);
    let linear = (a.matrix3 - b.matrix3).abs().to_cols_array();
    let move_size = a.translation.length().max(b.translation.length()).max(1.0);
    let moved = (a.translation - b.translation).abs().max_element();
    linear.iter().all(|d| *d <= tolerance * linear_size) && moved <= tolerance * move_size
}

/// Scale factors snapped: each within [`SCALE_SNAP`] of 1 becomes 1, factors that agree
/// within it become their mean, and each is rounded to a short decimal within it.
fn snap_scale(scale: Vec3) -> Vec3 {
    let near = |a: f32, b: f32| (a - b).abs() <= SCALE_SNAP * a.max(b);
    let scale = Vec3::select(
        glam::BVec3::new(near(scale.x, 1.0), near(scale.y, 1.0), near(scale.z, 1.0)),
        Vec3::ONE,
        scale,
    );
    let scale = if near(scale.x, scale.y) && near(scale.y, scale.z) && near(scale.x, scale.z) {
        Vec3::splat((scale.x + scale.y + scale.z) / 3.0)
    } else {
        scale
    };
    scale.map(|s| snap_decimal(s, SCALE_SNAP * s, LENGTH_DECIMALS))
}

/// An angle in degrees in (−180, 180], snapped to a short decimal within [`ANGLE_SNAP`].
fn snap_angle(degrees: f32) -> f32 {
    let mut d = degrees;
    if d <= -180.0 {
        d += 360.0;
    }
    if d > 180.0 {
        d -= 360.0;
    }
    snap_decimal(d, ANGLE_SNAP, ANGLE_DECIMALS)
}

/// The angles (degrees) of `r = Rz(γ) · Ry(β) · Rx(α)`, as `[(X, α), (Y, β), (Z, γ)]`.
///
/// β comes from the x column (its z entry is −sin β, the length of the rest cos β); α from the y and z columns' z entries; γ is
/// then read from what is left after undoing α and β, so that the three together rebuild `r`
/// even at and near β = ±90° (gimbal lock), where α and γ turn about the same axis.
fn euler_xyz(r: &Mat3A) -> [(Axis, f32); 3] {
    // atan2 rather than asin: well conditioned near ±90° too.
    let cos_beta = (r.x_axis.x * r.x_axis.x + r.x_axis.y * r.x_axis.y).sqrt();
    let beta = (-r.x_axis.z).atan2(cos_beta);
    // Near β = ±90° both entries are about cos β and α is noisy, but γ, read after undoing
    // α and β, absorbs the error: what is left is of the order of the noise itself.
    let alpha = r.y_axis.z.atan2(r.z_axis.z);
    let undone =
        *r * Mat3A::from_rotation_x(alpha).transpose() * Mat3A::from_rotation_y(beta).transpose();
    let gamma = undone.x_axis.y.atan2(undone.x_axis.x);
    [
        (Axis::X, alpha.to_degrees()),
        (Axis::Y, beta.to_degrees()),
        (Axis::Z, gamma.to_degrees()),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turned_moved_object_is_one_rotation_and_one_translation() {
        let p = Affine3A::from_translation(Vec3::new(2.0, -3.0, 0.5))
            * Affine3A::from_rotation_z(90f32.to_radians());
        let ops = consolidate(&p);
        assert_eq!(
            ops,
            vec![
                TransformOp::Rotate(Axis::Z, 90.0),
                TransformOp::Translate(Vec3::new(2.0, -3.0, 0.5))
            ]
        );
        assert_eq!(consolidate(&Affine3A::IDENTITY), Vec::new());
    }

    #[test]
    fn mirror_and_scale_come_first_and_uniform_scale_is_one_factor() {
        let p = Affine3A::from_rotation_y(0.3)
            * Affine3A::from_scale(Vec3::splat(2.0))
            * Affine3A::from_scale(Vec3::new(1.0, -1.0, 1.0));
        let ops = consolidate(&p);
        assert_eq!(ops[0], TransformOp::Mirror(Axis::X));
        assert!(
            matches!(ops[1], TransformOp::Scale(s) if s == Vec3::splat(2.0)),
            "{ops:?}"
        );
        assert!(placements_match(&compose(&ops), &p, 1e-5), "{ops:?}");
    }

    #[test]
    fn a_sheared_placement_is_refused_by_the_exact_form() {
        let p = Affine3A::from_scale(Vec3::new(1.0, 3.0, 1.0)) * Affine3A::from_rotation_z(0.5);
        assert!(consolidate_exact(&p).is_none());
        let gimbal = Affine3A::from_rotation_y(std::f32::consts::FRAC_PI_2)
            * Affine3A::from_rotation_x(0.7)
            * Affine3A::from_rotation_z(0.2);
        assert!(consolidate_exact(&gimbal).is_some());
    }
}
