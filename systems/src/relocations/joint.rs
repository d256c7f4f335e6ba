//! The `joint` relocation (thesis §5.2; DESIGN §13): a part of an articulated object moves
//! along its one degree of freedom — a drawer slides, a cabinet door turns — by the 2D pointer.
//!
//! A slide follows the pointer projected onto its axis: the value is where the cursor ray
//! passes closest to the world line through the grab point along the axis. A hinge follows the
//! pointer's angle about its axis seen from the eye: the cursor ray meets the plane through the
//! grab point across the axis, and the value turns by the angle between the grab point and that
//! point about the axis. Either way the value is the grab value plus what the pointer gives,
//! held to the joint's limits: a function of the pointer alone, so there is no hysteresis, and
//! moving back restores the grab pose exactly. A ray that gives no answer (along the slide's
//! axis, or edge-on to the hinge's plane) leaves the part at the grab value. The part is placed
//! at `parent × joint motion(value)`, so it never leaves its joint.

use glam::{Affine3A, Vec3};

use crate::association::{Adp, PointerDrag, Probe, Relocation, Scratch};
use walkedit_engine::database::Joint;

/// The `joint` relocation (the default of every part's class).
#[derive(Clone, Copy, Debug, Default)]
pub struct JointRelocation;

/// Where, along the line `origin + axis·t` (unit axis), the ray passes closest; none when the
/// ray runs along the line.
fn closest_along(origin: Vec3, axis: Vec3, ray_origin: Vec3, ray_direction: Vec3) -> Option<f32> {
    let b = axis.dot(ray_direction);
    let denom = 1.0 - b * b;
    if denom < 1e-6 {
        return None;
    }
    let w = origin - ray_origin;
    Some((b * ray_direction.dot(w) - axis.dot(w)) / denom)
}

/// The change of a joint's value the pointer gives, from the grab point `grab` (world), for a
/// joint whose parent stands at `parent`.
#[must_use]
pub fn pointer_value(joint: &Joint, parent: Affine3A, pointer: &PointerDrag) -> Option<f32> {
    if pointer.ray == pointer.grab_ray {
        return Some(0.0);
    }
    let grab = pointer.selection_point;
    let (origin, direction) = (pointer.ray.origin, pointer.ray.direction);
    let world_axis = parent.transform_vector3(joint.axis);
    let scale = world_axis.length();
    let axis = world_axis.try_normalize()?;
    match joint.kind {
        walkedit_engine::scene::JointKind::Slide => {
            closest_along(grab, axis, origin, direction).map(|t| t / scale)
        }
        walkedit_engine::scene::JointKind::Hinge { pivot } => {
            let centre = parent.transform_point3(pivot);
            let along = direction.dot(axis);
            if along.abs() < 1e-4 {
                return None;
            }
            let hit = origin + direction * ((grab - origin).dot(axis) / along);
            let on_axis = centre + axis * (grab - centre).dot(axis);
            let (from, to) = (grab - on_axis, hit - on_axis);
            if from.length_squared() < 1e-10 || to.length_squared() < 1e-10 {
                return None;
            }
            let angle = axis.dot(from.cross(to)).atan2(from.dot(to)).to_degrees();
            // A mirrored parent turns the other way round its local axis.
            let handed = parent.matrix3.determinant().signum();
            Some(angle * handed)
        }
    }
}

impl Relocation for JointRelocation {
    fn name(&self) -> &'static str {
        walkedit_engine::database::JOINT_RELOCATION
    }

    fn relocate(&self, pointer: &PointerDrag, adp: &mut Adp, probe: &Probe, _: &mut Scratch) {
        let objects = probe.objects();
        let part = adp.object();
        let (Some(joint), Some(parent)) = (
            objects.joint(part),
            objects.part(part).and_then(|p| objects.placement(p.parent)),
        ) else {
            // Not a part (the relocation given to a rigid object): it stays.
            return adp.reset();
        };
        let grab_value = joint.value_of(parent.inverse() * adp.initial_placement());
        let value = joint.clamp(grab_value + pointer_value(&joint, parent, pointer).unwrap_or(0.0));
        adp.place(parent * joint.motion(value));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::association::DragMode;
    use glam::Vec2;
    use walkedit_engine::geom::Ray;
    use walkedit_engine::scene::JointKind;

    fn pointer(grab: Vec3, eye: Vec3, target: Vec3) -> PointerDrag {
        PointerDrag {
            pixel: Vec2::ONE,
            grab_pixel: Vec2::ZERO,
            viewport: Vec2::new(100.0, 100.0),
            eye,
            forward: (grab - eye).normalize(),
            ray: Ray::new(eye, (target - eye).normalize()),
            grab_ray: Ray::new(eye, (grab - eye).normalize()),
            mode: DragMode::Translate,
            selection_point: grab,
        }
    }

    #[test]
    fn a_slide_follows_the_pointer_along_its_axis() {
        let joint = Joint {
            kind: JointKind::Slide,
            axis: Vec3::NEG_Y,
            min: 0.0,
            max: 0.4,
        };
        let grab = Vec3::new(0.0, -0.4, 0.6);
        let eye = Vec3::new(1.5, -2.0, 1.6);
        // Aim at a point 0.25 m further out along −Y (and off the line: only the axis counts).
        let p = pointer(grab, eye, grab + Vec3::new(0.0, -0.25, 0.0));
        let v = pointer_value(&joint, Affine3A::IDENTITY, &p).unwrap();
        assert!((v - 0.25).abs() < 1e-4, "{v}");
        // A parent turned a quarter about Z: the axis turns with it.
        let turned = Affine3A::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let grab2 = turned.transform_point3(grab);
        let p = pointer(
            grab2,
            eye,
            grab2 + turned.transform_vector3(Vec3::NEG_Y * 0.1),
        );
        let v = pointer_value(&joint, turned, &p).unwrap();
        assert!((v - 0.1).abs() < 1e-4, "{v}");
    }

    #[test]
    fn a_hinge_follows_the_pointer_angle_about_its_axis() {
        let joint = Joint {
            kind: JointKind::Hinge { pivot: Vec3::ZERO },
            axis: Vec3::Z,
            min: 0.0,
            max: 100.0,
        };
        let grab = Vec3::new(0.5, 0.0, 0.5);
        let eye = Vec3::new(0.2, -0.3, 2.0);
        let target = Vec3::new(0.0, 0.5, 0.5);
        let v = pointer_value(&joint, Affine3A::IDENTITY, &pointer(grab, eye, target)).unwrap();
        assert!((v - 90.0).abs() < 1e-3, "{v}");
        let mirrored = Affine3A::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        let g = mirrored.transform_point3(grab);
        let t = mirrored.transform_point3(target);
        let v = pointer_value(&joint, mirrored, &pointer(g, eye, t)).unwrap();
        assert!((v - 90.0).abs() < 1e-3, "mirrored: {v}");
    }
}
