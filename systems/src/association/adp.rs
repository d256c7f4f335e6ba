//! The association data packet (thesis §3.2.7): the pose of the manipulated object and of its
//! selection point at grab time and now, and the two ways a procedure moves it.
//!
//! Every drag frame starts a fresh [`Adp`] at the grab pose; the relocation and then each
//! association add motion to it, so the final pose depends only on the grab pose and this
//! frame's pointer — moving the pointer back restores the grab pose exactly (thesis §3.2.6).

use glam::{Affine3A, Quat, Vec3};
use walkedit_ecs::Entity;
use walkedit_engine::building::CellId;
use walkedit_engine::geom::Aabb;

/// The association data packet: initial and current pose of an object and its selection point.
#[derive(Clone, Debug, PartialEq)]
pub struct Adp {
    object: Entity,
    initial: Affine3A,
    current: Affine3A,
    initial_point: Vec3,
    point: Vec3,
    local_bounds: Aabb,
    cells: Vec<CellId>,
}

impl Adp {
    /// A packet for `object` at `placement`, its class's
    /// `local_bounds`, grasped at `point`, in `cells`.
    #[must_use]
    pub fn new(
        object: Entity,
        placement: Affine3A,
        local_bounds: Aabb,
        point: Vec3,
        cells: Vec<CellId>,
    ) -> Self {
        Self {
            object,
            initial: placement,
            current: placement,
            initial_point: point,
            point,
            local_bounds,
            cells,
        }
    }

    /// The object this packet moves.
    #[must_use]
    pub fn object(&self) -> Entity {
        self.object
    }

    /// The placement at grab time.
    #[must_use]
    pub fn initial_placement(&self) -> Affine3A {
        self.initial
    }

    /// The placement now.
    #[must_use]
    pub fn placement(&self) -> Affine3A {
        self.current
    }

    /// The selection point at grab time.
    #[must_use]
    pub fn initial_point(&self) -> Vec3 {
        self.initial_point
    }

    /// The selection point now.
    #[must_use]
    pub fn point(&self) -> Vec3 {
        self.point
    }

    /// The class's bounds in local coordinates (bottom at the local −Z extreme).
    #[must_use]
    pub fn local_bounds(&self) -> Aabb {
        self.local_bounds
    }

    /// The world bounds at the current placement.
    #[must_use]
    pub fn world_bounds(&self) -> Aabb {
        self.local_bounds.transformed(&self.current)
    }

    /// The cells the object was in at grab time.
    #[must_use]
    pub fn cells(&self) -> &[CellId] {
        &self.cells
    }

    /// The motion from the grab pose to now: `placement = motion * initial_placement` (exactly
    /// the identity while the object is at its grab pose, so its group stays where it was).
    #[must_use]
    pub fn motion(&self) -> Affine3A {
        if self.current == self.initial {
            Affine3A::IDENTITY
        } else {
            self.current * self.initial.inverse()
        }
    }

    /// A local axis of the object (`Vec3::X`, `-Vec3::Z`, …) in world space now, unit length.
    #[must_use]
    pub fn world_axis(&self, local: Vec3) -> Vec3 {
        self.current.transform_vector3(local).normalize_or_zero()
    }

    /// Moves the object and its selection point by `offset`.
    pub fn translate(&mut self, offset: Vec3) {
        self.apply(Affine3A::from_translation(offset));
    }

    /// Rotates the object and its selection point by `angle` radians about the line through
    /// `point` along `axis` (right-handed; a zero axis does nothing).
    pub fn rotate_about(&mut self, point: Vec3, axis: Vec3, angle: f32) {
        let Some(axis) = axis.try_normalize() else {
            return;
        };
        self.rotate_by(point, Quat::from_axis_angle(axis, angle));
    }

    /// Rotates the object and its selection point by `rotation` about `point`.
    pub fn rotate_by(&mut self, point: Vec3, rotation: Quat) {
        self.apply(
            Affine3A::from_translation(point)
                * Affine3A::from_quat(rotation)
                * Affine3A::from_translation(-point),
        );
    }

    /// Applies any affine map `m` (world to world) to the object and its selection point; used
    /// by scaling. Rigid procedures use [`translate`](Self::translate) and
    /// [`rotate_about`](Self::rotate_about).
    pub fn apply(&mut self, m: Affine3A) {
        self.current = m * self.current;
        self.point = m.transform_point3(self.point);
    }

    /// Moves the object to exactly `pose` (no composed rounding), its selection point with it.
    pub fn place(&mut self, pose: Affine3A) {
        self.point = (pose * self.current.inverse()).transform_point3(self.point);
        self.current = pose;
    }

    /// Back to the grab pose.
    pub fn reset(&mut self) {
        self.current = self.initial;
        self.point = self.initial_point;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Aabb {
        Aabb::from_corners(Vec3::new(-0.5, -0.5, 0.0), Vec3::new(0.5, 0.5, 1.0))
    }

    #[test]
    fn motions_compose_and_move_the_selection_point_with_the_object() {
        let start = Affine3A::from_translation(Vec3::new(1.0, 0.0, 0.0));
        let object = walkedit_ecs::World::new().spawn(());
        let mut adp = Adp::new(
            object,
            start,
            unit_box(),
            Vec3::new(1.0, 0.5, 0.5),
            Vec::new(),
        );
        adp.translate(Vec3::new(0.0, 2.0, 0.0));
        adp.rotate_about(
            Vec3::new(1.0, 2.0, 0.0),
            Vec3::Z,
            std::f32::consts::FRAC_PI_2,
        );
        let p = adp.point();
        assert!((p - Vec3::new(0.5, 2.0, 0.5)).length() < 1e-5, "{p}");
        let origin = adp.placement().transform_point3(Vec3::ZERO);
        assert!((origin - Vec3::new(1.0, 2.0, 0.0)).length() < 1e-5);
        let via_motion = adp.motion() * adp.initial_placement();
        assert!(via_motion.abs_diff_eq(adp.placement(), 1e-5));
        assert!((adp.world_axis(Vec3::X) - Vec3::Y).length() < 1e-5);
        adp.reset();
        assert_eq!(adp.placement(), start);
        assert_eq!(adp.point(), adp.initial_point());
    }
}
