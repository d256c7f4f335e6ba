//! `on-surface` (thesis §3.2.2, figs. 5, 8, 9): for objects attached to a support surface that
//! need not be horizontal — pictures, whiteboards, wall clocks.
//!
//! # The manifold
//! The manifold is made of plane pieces standing in front of the visible surfaces of the scene
//! (fig. 8): the faces the cursor ray can reach are exactly the ones the user sees. At grab
//! time the grab ray — which passes through the object itself, since probes never see the
//! moving group — meets the surface behind the selection point s at g with normal n_g; the
//! offset d = (s − g)·n_g is how far s stands out in front of that surface (for a picture
//! grasped on its front face, its depth). Each frame the cursor ray meets the first surface at
//! i with normal n; the manifold piece there is the plane at distance d in front of that face,
//! and the cursor ray meets it at p. At the grab ray that plane is the one through s, so the
//! selection point keeps its distance from whatever surface it is slid over.
//!
//! # The motion
//! The relocation returns a translation and a rotation (fig. 9): the rotation `R` taking n_g
//! to n ([`turn_between`]: about the vertical when both normals are horizontal, so a picture
//! never tips over, not even when it turns back to front), applied about s so the object's
//! back keeps facing the surface; then the translation p − s. A picture slid along a wall is
//! therefore only translated; slid round an outside or an inside corner it turns to face the
//! new wall, at the same distance out. The grab ray itself gives no motion at all (exactly,
//! not up to rounding), so moving the pointer back restores the grab pose (thesis §3.2.6).
//!
//! A cursor ray that meets nothing, or meets it further than [`MAX_REACH`], keeps the last
//! motion that worked, as `on-horizontal` does. A grab ray that met nothing leaves no grab
//! surface: the offset is then 0 and the object is translated without turning.
//!
//! # Rotate mode
//! The pointer's x offset from the grab is an angle ([`rotate_by_pointer`]) about the grab
//! surface's normal through the object's bounds centre — a picture spins on its wall. Without
//! a grab surface the axis is the grab ray, pointing back at the eye.

use glam::{Quat, Vec3};

use super::{ray_plane, rotate_by_pointer, MAX_REACH};
use crate::association::{Adp, DragMode, PointerDrag, Probe, ProbeHit, Relocation, Scratch};

/// Normals closer than this (cosine of the angle between them) count as the same direction:
/// sliding over one face, or over coplanar faces, never turns the object.
const SAME_NORMAL: f32 = 1.0 - 1e-6;
/// A normal whose vertical component is below this counts as horizontal (a wall's).
const HORIZONTAL: f32 = 1e-4;

/// The `on-surface` relocation.
#[derive(Clone, Copy, Debug, Default)]
pub struct OnSurface;

/// The surface behind the selection point at grab time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrabSurface {
    /// Its unit normal, turned towards the eye (n_g).
    pub normal: Vec3,
    /// How far the selection point stands in front of it along the normal (d), metres.
    pub offset: f32,
}

/// One frame's on-surface motion: a turn about the grab selection point, then where that
/// point goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceMotion {
    /// The rotation about the grab selection point (identity on the grab surface's plane).
    pub turn: Quat,
    /// Where the selection point goes: the cursor ray on the manifold (p).
    pub target: Vec3,
}

/// What the relocation keeps for one manipulation.
#[derive(Clone, Copy, Debug)]
struct State {
    grab: Option<GrabSurface>,
    last: Option<SurfaceMotion>,
}

/// The surface the grab ray meets behind the (invisible to the probe) object, within reach,
/// with the selection point's offset in front of it.
#[must_use]
pub fn grab_surface(pointer: &PointerDrag, probe: &Probe) -> Option<GrabSurface> {
    let hit = probe
        .under_cursor(&pointer.grab_ray)
        .filter(|h| h.distance <= MAX_REACH)?;
    Some(GrabSurface {
        normal: hit.normal,
        offset: (pointer.selection_point - hit.point).dot(hit.normal),
    })
}

/// The rotation taking unit normal `from` to unit normal `to`: identity when they agree, about
/// the vertical when both are horizontal (also for opposite normals), else the shortest arc.
#[must_use]
pub fn turn_between(from: Vec3, to: Vec3) -> Quat {
    if from.dot(to) >= SAME_NORMAL {
        return Quat::IDENTITY;
    }
    if from.z.abs() < HORIZONTAL && to.z.abs() < HORIZONTAL {
        let angle = to.y.atan2(to.x) - from.y.atan2(from.x);
        return Quat::from_rotation_z(angle);
    }
    Quat::from_rotation_arc(from, to)
}

/// The motion that puts the selection point where the cursor ray meets the manifold piece in
/// front of `hit`, turning the object from the `grab` surface's normal to the hit's.
#[must_use]
pub fn surface_motion(
    pointer: &PointerDrag,
    grab: Option<GrabSurface>,
    hit: &ProbeHit,
) -> SurfaceMotion {
    let offset = grab.map_or(0.0, |g| g.offset);
    let on_plane = hit.point + hit.normal * offset;
    let target = ray_plane(
        pointer.ray.origin,
        pointer.ray.direction,
        on_plane,
        hit.normal,
    )
    .unwrap_or(on_plane);
    let turn = grab.map_or(Quat::IDENTITY, |g| turn_between(g.normal, hit.normal));
    SurfaceMotion { turn, target }
}

/// Applies `motion` to `adp`: the turn about the grab selection point `s`, then `s` to the
/// target. Identity parts are skipped, so no motion leaves the pose bit for bit.
fn apply(adp: &mut Adp, s: Vec3, motion: SurfaceMotion) {
    if motion.turn != Quat::IDENTITY {
        adp.rotate_by(s, motion.turn);
    }
    if motion.target != s {
        adp.translate(motion.target - s);
    }
}

impl Relocation for OnSurface {
    fn name(&self) -> &'static str {
        "on-surface"
    }

    fn relocate(&self, pointer: &PointerDrag, adp: &mut Adp, probe: &Probe, scratch: &mut Scratch) {
        let state = scratch.get_or_insert_with(|| State {
            grab: grab_surface(pointer, probe),
            last: None,
        });
        match pointer.mode {
            DragMode::Translate => {
                if pointer.ray == pointer.grab_ray {
                    // The grab ray meets the manifold at s by construction.
                    state.last = None;
                } else if let Some(hit) = probe
                    .under_cursor(&pointer.ray)
                    .filter(|h| h.distance <= MAX_REACH)
                {
                    state.last = Some(surface_motion(pointer, state.grab, &hit));
                }
                if let Some(motion) = state.last {
                    apply(adp, pointer.selection_point, motion);
                }
            }
            DragMode::Rotate if pointer.offset().x != 0.0 => {
                let axis = state.grab.map_or(-pointer.grab_ray.direction, |g| g.normal);
                rotate_by_pointer(pointer, adp, axis);
            }
            DragMode::Rotate => {}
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
    fn turns_take_one_wall_normal_to_another_about_the_vertical() {
        assert_eq!(turn_between(Vec3::NEG_Y, Vec3::NEG_Y), Quat::IDENTITY);
        let outside = turn_between(Vec3::NEG_Y, Vec3::X);
        assert!(close(outside * Vec3::NEG_Y, Vec3::X));
        assert!(close(outside * Vec3::Z, Vec3::Z));
        let inside = turn_between(Vec3::NEG_Y, Vec3::NEG_X);
        assert!(close(inside * Vec3::NEG_Y, Vec3::NEG_X));
        // Back to front: still about the vertical, so the top stays up.
        let about = turn_between(Vec3::NEG_Y, Vec3::Y);
        assert!(close(about * Vec3::NEG_Y, Vec3::Y));
        assert!(close(about * Vec3::Z, Vec3::Z), "{}", about * Vec3::Z);
        // From a wall onto the floor: the shortest arc.
        let down = turn_between(Vec3::NEG_Y, Vec3::Z);
        assert!(close(down * Vec3::NEG_Y, Vec3::Z));
        assert!(close(down * Vec3::X, Vec3::X));
    }
}
