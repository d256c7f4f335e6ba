//! [`Frustum`]: the view volume of a camera as planes, for culling bounding boxes.
//!
//! The renderer culls instances whose world bounds lie outside the view volume. This is the
//! stopgap until the visibility system (portal traversal, DESIGN §7) hands the renderer the
//! visible set; it never removes anything that could colour a pixel.

use glam::{Mat4, Vec4};

use crate::geom::Aabb;

/// The side planes and the near plane of a view-projection; the projection is infinite, so
/// there is no far plane. A point `p` is inside when `plane.dot(p.extend(1)) >= 0` for all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frustum {
    /// Left, right, top, bottom, near.
    planes: [Vec4; 5],
}

impl Frustum {
    /// The planes of Vulkan clip space (`-w <= x, y <= w`, `z <= w`) pulled back through
    /// `view_proj` (Gribb and Hartmann).
    #[must_use]
    pub fn from_view_projection(view_proj: &Mat4) -> Self {
        let [r0, r1, r2, r3] = [0, 1, 2, 3].map(|i| view_proj.row(i));
        Self {
            planes: [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 - r2],
        }
    }

    /// Whether any part of `bounds` may lie inside (conservative: boxes near a corner of the
    /// frustum may be reported inside though they are not). Empty boxes are outside.
    #[must_use]
    pub fn intersects(&self, bounds: &Aabb) -> bool {
        if bounds.is_empty() {
            return false;
        }
        self.planes.iter().all(|plane| {
            let normal = plane.truncate();
            // The corner furthest along the plane's normal.
            let corner = glam::Vec3::select(normal.cmpge(glam::Vec3::ZERO), bounds.max, bounds.min);
            normal.dot(corner) + plane.w >= 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::view::Camera;

    fn cube(centre: Vec3, half: f32) -> Aabb {
        Aabb::from_corners(centre - Vec3::splat(half), centre + Vec3::splat(half))
    }

    #[test]
    fn boxes_in_front_are_in_and_behind_or_beside_are_out() {
        let camera = Camera::new(Vec3::ZERO, 0.0, 0.0);
        let frustum = Frustum::from_view_projection(&camera.view_projection(16.0 / 9.0));
        assert!(frustum.intersects(&cube(Vec3::new(10.0, 0.0, 0.0), 0.5)));
        assert!(
            frustum.intersects(&cube(Vec3::new(1e5, 0.0, 0.0), 0.5)),
            "no far plane"
        );
        assert!(
            !frustum.intersects(&cube(Vec3::new(-10.0, 0.0, 0.0), 0.5)),
            "behind"
        );
        assert!(
            !frustum.intersects(&cube(Vec3::new(1.0, 10.0, 0.0), 0.5)),
            "left"
        );
        assert!(
            !frustum.intersects(&cube(Vec3::new(1.0, -10.0, 0.0), 0.5)),
            "right"
        );
        assert!(
            !frustum.intersects(&cube(Vec3::new(1.0, 0.0, 10.0), 0.5)),
            "above"
        );
        assert!(
            !frustum.intersects(&cube(Vec3::new(1.0, 0.0, -10.0), 0.5)),
            "below"
        );
        // A box around the eye reaches into the view.
        assert!(frustum.intersects(&cube(Vec3::ZERO, 1.0)));
        // A box straddling the left plane is in.
        assert!(frustum.intersects(&cube(Vec3::new(5.0, 7.0, 0.0), 2.5)));
        assert!(!frustum.intersects(&Aabb::EMPTY));
    }
}
