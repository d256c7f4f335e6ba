//! `pseudo-gravity` and `anti-gravity` (thesis §3.2.3, §3.2.6; figs. 10, 12, 13, 18–20).
//!
//! Pseudo-gravity, as the thesis's pseudo-code, with S the selection point of object O:
//!
//! 1. While O changed height in the last iteration (at most [`MAX_ITERATIONS`]):
//!    a. cast a ray from S straight down to the first face F of some object A;
//!    b. find the smallest bounds B holding S;
//!    c. if there is no B, or B is A, or S is visible from the eye, drop the bottom of O onto
//!    F; else lift the bottom of O to the top of B's bounds.
//! 2. O now rests on A (or on B when lifted).
//!
//! Dropping onto F also turns O so its local −Z axis meets F's normal (a box on a ramp lies
//! flat on the slope, fig. 12): the rotation is about the point where the ray met F, and only
//! for faces within [`MAX_SLOPE_DEG`] of horizontal (a steeper face is a side, not a support).
//! The bottom then touches F's plane: O moves along the ray until the lowest corner of its
//! local bounds lies on that plane. A ray that meets nothing leaves O where it is, resting on
//! nothing. The ray starts [`PROBE_BACKOFF`] behind S, so an S lying on its support finds it
//! again on the next iteration. Anti-gravity is the same with up and down exchanged: rays go up, O's top (local
//! +Z) meets the ceiling, and a hidden S is pushed down to the bottom of B.

use glam::{Quat, Vec3};
use walkedit_engine::geom::Aabb;

use crate::association::{Adp, Association, Links, Probe, Scratch};

/// The most iterations of the pseudo-code's loop.
pub const MAX_ITERATIONS: usize = 8;
/// Supports steeper than this (degrees from horizontal) do not turn the object.
pub const MAX_SLOPE_DEG: f32 = 50.0;
/// Height changes below this (metres) end the loop.
const SETTLED: f32 = 1e-5;
/// How far a probe ray reaches (metres).
const REACH: f32 = 1.0e4;
/// How far behind the selection point (against the fall, metres) the probe ray starts, so a
/// selection point lying on its support (a cup grasped at its foot, a lamp settled against
/// the ceiling) still meets that support instead of the surface beyond it.
pub const PROBE_BACKOFF: f32 = 1e-3;

/// Pseudo-gravity (`down`) or anti-gravity (up).
#[derive(Clone, Copy, Debug)]
pub struct Gravity {
    /// Unit direction things fall: −Z for pseudo-gravity, +Z for anti-gravity.
    pub fall: Vec3,
}

/// The `pseudo-gravity` association.
pub const PSEUDO_GRAVITY: Gravity = Gravity { fall: Vec3::NEG_Z };
/// The `anti-gravity` association.
pub const ANTI_GRAVITY: Gravity = Gravity { fall: Vec3::Z };

/// The corner of `bounds` furthest along `direction`, as a distance along it.
pub(crate) fn extreme(bounds: &Aabb, direction: Vec3) -> f32 {
    bounds
        .corners()
        .iter()
        .map(|c| c.dot(direction))
        .fold(f32::NEG_INFINITY, f32::max)
}

impl Gravity {
    /// The leading side of O's local bounds: the local axis that faces the fall.
    fn local_leading_axis(&self) -> Vec3 {
        self.fall
    }

    /// Turns `adp` so its leading local axis opposes `normal` (a support face's normal facing
    /// back along the ray), about `pivot`, when the face is a support at all.
    fn align(&self, adp: &mut Adp, pivot: Vec3, normal: Vec3) {
        let slope_cos = (-normal).dot(self.fall);
        if slope_cos < MAX_SLOPE_DEG.to_radians().cos() {
            return;
        }
        let leading = adp.world_axis(self.local_leading_axis());
        let turn = Quat::from_rotation_arc(leading, -normal);
        if turn.angle_between(Quat::IDENTITY) > 1e-5 {
            adp.rotate_by(pivot, turn);
        }
    }

    /// Moves `adp` along the fall until its leading side lies on the plane through `point`
    /// with `normal`; returns the height change.
    pub(crate) fn settle_on_plane(&self, adp: &mut Adp, point: Vec3, normal: Vec3) -> f32 {
        let placement = adp.placement();
        let lead = adp
            .local_bounds()
            .corners()
            .iter()
            .map(|c| (placement.transform_point3(*c) - point).dot(-normal))
            .fold(f32::NEG_INFINITY, f32::max);
        // `lead` is how far the leading corner lies beyond the plane (into the support); move
        // back along the fall by that distance measured along the normal.
        let along = (-normal).dot(self.fall);
        if along.abs() < 1e-4 {
            return 0.0;
        }
        let step = self.fall * (-lead / along);
        adp.translate(step);
        step.z
    }

    /// Moves `adp` so its leading side is at the far side of `bounds` (on top of B for
    /// pseudo-gravity, under it for anti-gravity); returns the height change.
    fn lift_out_of(&self, adp: &mut Adp, bounds: &Aabb) -> f32 {
        let lead = extreme(&adp.world_bounds(), self.fall);
        let far = -extreme(bounds, -self.fall);
        let step = self.fall * (far - lead);
        adp.translate(step);
        step.z
    }
}

impl Association for Gravity {
    fn name(&self) -> &'static str {
        if self.fall.z < 0.0 {
            "pseudo-gravity"
        } else {
            "anti-gravity"
        }
    }

    fn associate(&self, adp: &mut Adp, probe: &Probe, _scratch: &mut Scratch) -> Links {
        let mut rests_on = None;
        for _ in 0..MAX_ITERATIONS {
            let s = adp.point();
            let from = s - self.fall * PROBE_BACKOFF;
            let Some(hit) = probe.first_hit(from, self.fall, REACH) else {
                break;
            };
            let inside = probe.containing(s).into_iter().next();
            let change = match inside {
                Some((b, bounds)) if b != hit.target && !probe.visible(s) => {
                    rests_on = Some(b);
                    self.lift_out_of(adp, &bounds)
                }
                _ => {
                    rests_on = Some(hit.target);
                    self.align(adp, hit.point, hit.normal);
                    self.settle_on_plane(adp, hit.point, hit.normal)
                }
            };
            if change.abs() < SETTLED {
                break;
            }
        }
        rests_on.map_or_else(Links::none, Links::on)
    }
}
