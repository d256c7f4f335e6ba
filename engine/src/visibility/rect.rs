//! [`ScreenRect`]: an axis-aligned rectangle of normalised device coordinates, and the
//! conservative screen rectangles of portal polygons and boxes seen through a view-projection.
//!
//! Points are taken to Vulkan clip space by the camera's view-projection; a point is in front
//! of the eye when its clip `w` (its depth along the view direction) is positive. A shape is
//! clipped against `w ≥ w_min` before it is projected — the part of it behind that plane
//! cannot be seen —, and the rectangle is the bounding box of the projected corners of the
//! clipped shape: the clipped shape is convex, so its projection is the convex hull of those
//! points, and the box holds every pixel ray that meets the shape. Portals are clipped just in
//! front of the eye ([`PORTAL_W_MIN`]), not at the near plane: a ray can pass a doorway closer
//! than the near plane and still meet something drawn far beyond it.

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::geom::Aabb;

/// How far in front of the eye (in metres of view depth) portal polygons are clipped.
pub const PORTAL_W_MIN: f32 = 1e-5;

/// How much every projected portal rectangle is grown on each side (in NDC units), so that
/// rounding in the projection never drops a pixel ray that grazes a portal's edge.
pub const RECT_MARGIN: f32 = 1e-4;

/// A rectangle of normalised device coordinates (Vulkan: x right, y down, both in −1..1 on
/// screen); `min > max` on an axis means empty. Closed: a rectangle of zero width that is not
/// empty still holds the points on its line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenRect {
    /// Minimum corner (left, top).
    pub min: Vec2,
    /// Maximum corner (right, bottom).
    pub max: Vec2,
}

impl ScreenRect {
    /// The whole screen.
    pub const FULL: Self = Self {
        min: Vec2::splat(-1.0),
        max: Vec2::splat(1.0),
    };

    /// The empty rectangle (grows to the first point added).
    pub const EMPTY: Self = Self {
        min: Vec2::splat(f32::INFINITY),
        max: Vec2::splat(f32::NEG_INFINITY),
    };

    /// Whether the rectangle holds no point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y)
    }

    /// The common part of both.
    #[must_use]
    pub fn intersection(&self, other: &Self) -> Self {
        Self {
            min: self.min.max(other.min),
            max: self.max.min(other.max),
        }
    }

    /// The smallest rectangle holding both (an empty one adds nothing).
    #[must_use]
    pub fn union(&self, other: &Self) -> Self {
        if other.is_empty() {
            return *self;
        }
        if self.is_empty() {
            return *other;
        }
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// Whether every point of `other` is in this rectangle (the empty one is in every one).
    #[must_use]
    pub fn contains(&self, other: &Self) -> bool {
        other.is_empty() || (self.min.cmple(other.min).all() && self.max.cmpge(other.max).all())
    }

    /// Whether the two share a point.
    #[must_use]
    pub fn intersects(&self, other: &Self) -> bool {
        !self.intersection(other).is_empty()
    }

    /// Whether the NDC point lies inside or on the boundary.
    #[must_use]
    pub fn contains_point(&self, p: Vec2) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// This rectangle grown by `by` on every side (an empty one stays empty).
    #[must_use]
    pub fn grown(&self, by: f32) -> Self {
        if self.is_empty() {
            return *self;
        }
        Self {
            min: self.min - by,
            max: self.max + by,
        }
    }

    /// This rectangle grown to hold the clip-space point `c` (its `w` must be positive).
    #[must_use]
    fn including_clip(self, c: Vec4) -> Self {
        let p = Vec2::new(c.x, c.y) / c.w;
        Self {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }
}

/// The point where the clip-space segment `a`–`b` crosses `w = w_min` (one end on each side).
fn crossing(a: Vec4, b: Vec4, w_min: f32) -> Vec4 {
    let t = (w_min - a.w) / (b.w - a.w);
    let mut c = a + (b - a) * t;
    c.w = w_min;
    c
}

/// The screen rectangle of the convex planar `polygon` (world coordinates) after clipping it
/// against `w ≥ w_min`; empty when none of it is in front of that plane.
#[must_use]
pub fn project_polygon(view_proj: &Mat4, polygon: &[Vec3], w_min: f32) -> ScreenRect {
    let mut rect = ScreenRect::EMPTY;
    let Some(&last) = polygon.last() else {
        return rect;
    };
    let mut a = *view_proj * last.extend(1.0);
    for &p in polygon {
        let b = *view_proj * p.extend(1.0);
        // Sutherland–Hodgman against one plane, keeping only the box of the output.
        if b.w >= w_min {
            rect = rect.including_clip(b);
        }
        if (a.w >= w_min) != (b.w >= w_min) {
            rect = rect.including_clip(crossing(a, b, w_min));
        }
        a = b;
    }
    rect
}

/// The screen rectangle of `bounds` after clipping the box against `w ≥ w_min`; empty when
/// none of it is in front of that plane (or the box is empty).
#[must_use]
pub fn project_aabb(view_proj: &Mat4, bounds: &Aabb, w_min: f32) -> ScreenRect {
    if bounds.is_empty() {
        return ScreenRect::EMPTY;
    }
    // Clip coordinates are affine in the world point: corner = base + x·dx + y·dy + z·dz.
    let size = bounds.size();
    let base = *view_proj * bounds.min.extend(1.0);
    let dx = view_proj.col(0) * size.x;
    let dy = view_proj.col(1) * size.y;
    let dz = view_proj.col(2) * size.z;
    let corners = [
        base,
        base + dx,
        base + dy,
        base + dx + dy,
        base + dz,
        base + dx + dz,
        base + dy + dz,
        base + dx + dy + dz,
    ];
    let mut rect = ScreenRect::EMPTY;
    let mut all_in_front = true;
    for c in corners {
        if c.w >= w_min {
            rect = rect.including_clip(c);
        } else {
            all_in_front = false;
        }
    }
    if !all_in_front {
        for (i, j) in Aabb::EDGES {
            let (a, b) = (corners[i], corners[j]);
            if (a.w >= w_min) != (b.w >= w_min) {
                rect = rect.including_clip(crossing(a, b, w_min));
            }
        }
    }
    rect
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::{Camera, NEAR_PLANE};

    fn vp() -> Mat4 {
        Camera::new(Vec3::ZERO, 0.0, 0.0).view_projection(1.0)
    }

    #[test]
    fn rectangles_intersect_unite_and_contain() {
        let a = ScreenRect {
            min: Vec2::new(-0.5, -0.5),
            max: Vec2::new(0.5, 0.5),
        };
        let b = ScreenRect {
            min: Vec2::new(0.0, 0.0),
            max: Vec2::new(2.0, 2.0),
        };
        let i = a.intersection(&b);
        assert_eq!(i.min, Vec2::ZERO);
        assert_eq!(i.max, Vec2::splat(0.5));
        assert!(a.union(&b).contains(&a) && a.union(&b).contains(&b));
        assert!(!a.contains(&b));
        assert!(ScreenRect::EMPTY.is_empty());
        assert!(a.contains(&ScreenRect::EMPTY));
        assert_eq!(ScreenRect::EMPTY.union(&a), a);
        let far = ScreenRect {
            min: Vec2::splat(3.0),
            max: Vec2::splat(4.0),
        };
        assert!(a.intersection(&far).is_empty());
        // A line is not empty.
        let line = ScreenRect {
            min: Vec2::new(0.2, -1.0),
            max: Vec2::new(0.2, 1.0),
        };
        assert!(!line.is_empty() && a.intersects(&line));
    }

    #[test]
    fn a_square_ahead_projects_to_the_centre() {
        // A 2 × 2 m square 10 m ahead, facing the eye: with a 60° field of view its half
        // size in NDC is 1 / (10 · tan 30°).
        let quad = [
            Vec3::new(10.0, -1.0, -1.0),
            Vec3::new(10.0, 1.0, -1.0),
            Vec3::new(10.0, 1.0, 1.0),
            Vec3::new(10.0, -1.0, 1.0),
        ];
        let r = project_polygon(&vp(), &quad, PORTAL_W_MIN);
        let half = 1.0 / (10.0 * 30f32.to_radians().tan());
        assert!(
            (r.max - Vec2::splat(half)).abs().max_element() < 1e-4,
            "{r:?}"
        );
        assert!(
            (r.min + Vec2::splat(half)).abs().max_element() < 1e-4,
            "{r:?}"
        );
        // Behind the eye: nothing.
        let behind: Vec<Vec3> = quad.iter().map(|p| Vec3::new(-p.x, p.y, p.z)).collect();
        assert!(project_polygon(&vp(), &behind, PORTAL_W_MIN).is_empty());
    }

    #[test]
    fn a_doorway_the_eye_stands_in_covers_the_screen() {
        // A door 1 m wide, 2 m high, crossing the view 1 cm ahead: clipped just in front of
        // the eye it reaches far beyond the screen on every side.
        let door = [
            Vec3::new(0.01, -0.5, -1.6),
            Vec3::new(0.01, 0.5, -1.6),
            Vec3::new(0.01, 0.5, 0.4),
            Vec3::new(0.01, -0.5, 0.4),
        ];
        let r = project_polygon(&vp(), &door, PORTAL_W_MIN);
        assert!(r.contains(&ScreenRect::FULL), "{r:?}");
        // A side wall of a corridor, running from behind the eye to far ahead, on the left.
        let side = [
            Vec3::new(-5.0, 1.0, -1.0),
            Vec3::new(20.0, 1.0, -1.0),
            Vec3::new(20.0, 1.0, 1.0),
            Vec3::new(-5.0, 1.0, 1.0),
        ];
        let r = project_polygon(&vp(), &side, PORTAL_W_MIN);
        assert!(r.min.x < -1.0 && r.max.x < 0.0, "{r:?}");
        assert!(r.min.y < -1.0 && r.max.y > 1.0, "{r:?}");
    }

    #[test]
    fn boxes_are_clipped_at_the_near_plane() {
        let ahead = Aabb::from_corners(Vec3::new(4.0, -0.5, -0.5), Vec3::new(5.0, 0.5, 0.5));
        let r = project_aabb(&vp(), &ahead, NEAR_PLANE);
        assert!(r.contains_point(Vec2::ZERO) && r.max.x < 0.5, "{r:?}");
        let behind = Aabb::from_corners(Vec3::new(-5.0, -0.5, -0.5), Vec3::new(-4.0, 0.5, 0.5));
        assert!(project_aabb(&vp(), &behind, NEAR_PLANE).is_empty());
        // Around the eye: the clipped box fills the screen.
        let around = Aabb::from_corners(Vec3::splat(-1.0), Vec3::splat(1.0));
        assert!(project_aabb(&vp(), &around, NEAR_PLANE).contains(&ScreenRect::FULL));
        assert!(project_aabb(&vp(), &Aabb::EMPTY, NEAR_PLANE).is_empty());
    }
}
