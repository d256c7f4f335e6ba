//! Articulated classes (thesis §5.2, §5.3; DESIGN §4 `Part` + `Joint`): a class whose mesh has
//! named groups that `joint` statements turn into *parts*, each moving on one degree of freedom
//! against what it hangs on — a drawer sliding out of a desk, a cabinet door turning about its
//! hinge, a handle riding on its drawer.
//!
//! # Design
//! A part is a class of its own (`<class>:<part>`, appended after the scene's classes) holding
//! the part's triangles in the owning class's local coordinates; the owning class keeps the
//! rest of the mesh, its *body*. Each instance of an articulated class gets one more object row
//! per part (`<instance>:<part>`), placed at `parent placement × joint motion`, so the
//! renderer, the spatial and visibility indexes, the probes and the collision pieces treat a
//! part as any object, at its joint pose. Its [`PartOf`] names the row it hangs on (the owner
//! or, for a nested part, the enclosing part) and its joint; the joint's value is not stored
//! but read back from the two placements ([`Joint::value_of`]), so whatever moves a part —
//! a drag, undo, a script — keeps its value true.
//!
//! Parts nest by name: an OBJ group `drawer.handle` belongs to the part `drawer` (or is a
//! part of its own, hanging on `drawer`, when a joint names it); a group that no joint's part
//! prefixes is body.

use glam::{Affine3A, Quat, Vec3};

use crate::scene::{JointKind, SourcePos};

/// How a part moves against its parent, in the owning class's local coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Slide, or hinge about a pivot.
    pub kind: JointKind,
    /// The unit axis of the slide or of the hinge.
    pub axis: Vec3,
    /// The least value (metres for a slide, degrees for a hinge).
    pub min: f32,
    /// The greatest value.
    pub max: f32,
}

impl Joint {
    /// `value` held to the joint's limits.
    #[must_use]
    pub fn clamp(&self, value: f32) -> f32 {
        value.clamp(self.min, self.max)
    }

    /// The part's motion at `value`, in its parent's local frame.
    #[must_use]
    pub fn motion(&self, value: f32) -> Affine3A {
        match self.kind {
            JointKind::Slide => Affine3A::from_translation(self.axis * value),
            JointKind::Hinge { pivot } => {
                Affine3A::from_translation(pivot)
                    * Affine3A::from_quat(Quat::from_axis_angle(self.axis, value.to_radians()))
                    * Affine3A::from_translation(-pivot)
            }
        }
    }

    /// The value whose motion is `relative` (the parent's placement inverted times the
    /// part's): the slide's offset along the axis, or the hinge's signed angle about it.
    #[must_use]
    pub fn value_of(&self, relative: Affine3A) -> f32 {
        match self.kind {
            JointKind::Slide => Vec3::from(relative.translation).dot(self.axis),
            JointKind::Hinge { .. } => {
                let across = self.axis.any_orthonormal_vector();
                let turned = relative.transform_vector3(across);
                let sin = self.axis.dot(across.cross(turned));
                sin.atan2(across.dot(turned)).to_degrees()
            }
        }
    }

    /// Whether values are angles (a hinge).
    #[must_use]
    pub fn is_hinge(&self) -> bool {
        matches!(self.kind, JointKind::Hinge { .. })
    }
}

/// One part of an articulated class.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassPart {
    /// The part's name (its OBJ group).
    pub name: String,
    /// The part's own class (index into the database's classes).
    pub class: usize,
    /// The part it hangs on (index into the owning class's parts); none: the body.
    pub parent: Option<usize>,
    /// How it moves.
    pub joint: Joint,
    /// The `joint` statement.
    pub at: SourcePos,
}

/// What an object row that is a part hangs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PartOf {
    /// The row of the whole object (the instance of the articulated class).
    pub owner: usize,
    /// The row it hangs on: the owner, or the enclosing part's.
    pub parent: usize,
    /// Which of the owner class's parts it is.
    pub index: usize,
}

/// The name of part `part` of class or instance `whole`.
#[must_use]
pub fn part_name(whole: &str, part: &str) -> String {
    format!("{whole}:{part}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_read_back_from_their_motion() {
        let slide = Joint {
            kind: JointKind::Slide,
            axis: Vec3::NEG_Y,
            min: 0.0,
            max: 0.4,
        };
        assert!((slide.value_of(slide.motion(0.3)) - 0.3).abs() < 1e-6);
        let hinge = Joint {
            kind: JointKind::Hinge {
                pivot: Vec3::new(0.4, -0.3, 0.0),
            },
            axis: Vec3::Z,
            min: -100.0,
            max: 100.0,
        };
        for deg in [-90.0, -10.0, 0.0, 45.0, 100.0] {
            assert!(
                (hinge.value_of(hinge.motion(deg)) - deg).abs() < 1e-3,
                "{deg}"
            );
        }
        // The pivot stays where it is.
        let p = hinge
            .motion(60.0)
            .transform_point3(Vec3::new(0.4, -0.3, 0.5));
        assert!((p - Vec3::new(0.4, -0.3, 0.5)).length() < 1e-6);
        assert_eq!(slide.clamp(0.9), 0.4);
        assert_eq!(slide.clamp(-0.2), 0.0);
    }
}
