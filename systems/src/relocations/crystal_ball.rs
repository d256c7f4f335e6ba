//! `crystal-ball` (thesis §2.3.2, fig. 2): rotation of the object as if it sat inside a ball
//! rolled under the pointer — a virtual trackball about the object's bounds centre.
//!
//! The view's right and up axes come from the camera's forward axis and the world's up
//! ([`view_axes`]). The pointer's offset (dx, dy) from the grab, in pixels with y down, is a
//! drag D = dx·right − dy·up in the view plane; the rotation is about the axis in the view
//! plane perpendicular to D, D × forward, by |D|·[`RADIANS_PER_PIXEL`], so the side of the ball
//! facing the eye rolls the way the pointer moves: a drag right turns the object about the
//! view's up axis, a drag up about its left axis ([`trackball_rotation`]). Like every
//! relocation it works from the grab pose, so the rotation depends on the offset alone and a
//! zero offset is no motion at all (the thesis's ARCBALL remark on hysteresis, §1).
//!
//! The middle button spins the object about the view axis instead: the pointer's x offset is
//! an angle, rightwards turning clockwise as the user sees it.

use glam::{Quat, Vec2, Vec3};

use super::{rotate_by_pointer, RADIANS_PER_PIXEL};
use crate::association::{Adp, DragMode, PointerDrag, Probe, Relocation, Scratch};

/// The `crystal-ball` relocation.
#[derive(Clone, Copy, Debug, Default)]
pub struct CrystalBall;

/// The view's unit right and up axes for the unit `forward` axis and world up (+Z); looking
/// straight up or down, right is +X.
#[must_use]
pub fn view_axes(forward: Vec3) -> (Vec3, Vec3) {
    let forward = forward.normalize_or(Vec3::Y);
    let right = forward.cross(Vec3::Z).try_normalize().unwrap_or(Vec3::X);
    let up = right.cross(forward).normalize_or(Vec3::Z);
    (right, up)
}

/// The trackball rotation for a pointer `offset` (pixels, y down) seen along `forward`.
#[must_use]
pub fn trackball_rotation(offset: Vec2, forward: Vec3) -> Quat {
    let (right, up) = view_axes(forward);
    let drag = right * offset.x - up * offset.y;
    let Some(axis) = drag.cross(forward.normalize_or(Vec3::Y)).try_normalize() else {
        return Quat::IDENTITY;
    };
    Quat::from_axis_angle(axis, offset.length() * RADIANS_PER_PIXEL)
}

impl Relocation for CrystalBall {
    fn name(&self) -> &'static str {
        "crystal-ball"
    }

    fn relocate(
        &self,
        pointer: &PointerDrag,
        adp: &mut Adp,
        _probe: &Probe,
        _scratch: &mut Scratch,
    ) {
        match pointer.mode {
            DragMode::Translate => {
                let turn = trackball_rotation(pointer.offset(), pointer.forward);
                if turn != Quat::IDENTITY {
                    adp.rotate_by(adp.world_bounds().center(), turn);
                }
            }
            DragMode::Rotate => {
                if pointer.offset().x != 0.0 {
                    rotate_by_pointer(pointer, adp, -pointer.forward);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn the_ball_rolls_the_way_the_pointer_moves() {
        let forward = Vec3::Y;
        assert_eq!(trackball_rotation(Vec2::ZERO, forward), Quat::IDENTITY);
        // The front of the ball (towards the eye) follows the pointer.
        let front = -forward;
        let right = trackball_rotation(Vec2::new(50.0, 0.0), forward);
        assert!((right * front).x > 0.0);
        assert!(close(right * Vec3::Z, Vec3::Z), "about the up axis");
        let up = trackball_rotation(Vec2::new(0.0, -50.0), forward);
        assert!((up * front).z > 0.0);
        assert!(close(up * Vec3::X, Vec3::X), "about the right axis");
        let angle = up.angle_between(Quat::IDENTITY);
        assert!((angle - 50.0 * RADIANS_PER_PIXEL).abs() < 1e-5);
        // Looking straight down still gives a rotation about an axis in the view plane.
        let (r, u) = view_axes(Vec3::NEG_Z);
        assert!(close(r, Vec3::X) && close(u, Vec3::Y), "{r} {u}");
    }
}
