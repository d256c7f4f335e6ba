//! [`Camera`]: the eye of a rendered frame, in the world's conventions (DESIGN §2).

use glam::{Mat4, Vec3};

/// The distance of the near clipping plane in metres. The projection is infinite and
/// reversed (depth 1 at the near plane, 0 at infinity), so there is no far plane.
pub const NEAR_PLANE: f32 = 0.05;

/// Where the eye is and where it looks: Z up, yaw 0 looks along +X (yaw 90 along +Y), pitch
/// positive upward, angles in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The eye in world coordinates (metres).
    pub eye: Vec3,
    /// The heading in degrees, counter-clockwise from +X seen from above.
    pub yaw_deg: f32,
    /// The elevation in degrees, positive upward; clamped to ±89.
    pub pitch_deg: f32,
    /// The vertical field of view in degrees.
    pub fov_y_deg: f32,
}

impl Camera {
    /// The vertical field of view used when none is given, in degrees.
    pub const DEFAULT_FOV_Y_DEG: f32 = 60.0;

    /// A camera at `eye` looking along `yaw_deg`/`pitch_deg` with the default field of view.
    #[must_use]
    pub fn new(eye: Vec3, yaw_deg: f32, pitch_deg: f32) -> Self {
        Self {
            eye,
            yaw_deg,
            pitch_deg,
            fov_y_deg: Self::DEFAULT_FOV_Y_DEG,
        }
    }

    /// The unit vector the camera looks along.
    #[must_use]
    pub fn forward(&self) -> Vec3 {
        let yaw = self.yaw_deg.to_radians();
        let pitch = self.pitch_deg.clamp(-89.0, 89.0).to_radians();
        Vec3::new(
            pitch.cos() * yaw.cos(),
            pitch.cos() * yaw.sin(),
            pitch.sin(),
        )
    }

    /// World to view space (right-handed, looking down −Z, +Y up on screen).
    #[must_use]
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_to_mat4(self.eye, self.forward(), Vec3::Z)
    }

    /// View to Vulkan clip space for an image of `aspect` = width / height: Y down, depth in
    /// 0..1, reversed and infinite (near plane at depth 1, see [`NEAR_PLANE`]).
    #[must_use]
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let fov = self.fov_y_deg.clamp(1.0, 179.0).to_radians();
        glam::camera::rh::proj::vulkan::perspective_infinite_reverse(fov, aspect, NEAR_PLANE)
    }

    /// World to clip space: `projection(aspect) * view()`.
    #[must_use]
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Normalised device coordinates of a world point.
    fn ndc(camera: &Camera, point: Vec3) -> Vec3 {
        let clip = camera.view_projection(16.0 / 9.0) * point.extend(1.0);
        clip.truncate() / clip.w
    }

    #[test]
    fn yaw_zero_looks_along_x_and_yaw_90_along_y() {
        let camera = Camera::new(Vec3::new(1.0, 2.0, 1.6), 0.0, 0.0);
        let centre = ndc(&camera, Vec3::new(6.0, 2.0, 1.6));
        assert!(centre.truncate().length() < 1e-5, "{centre}");
        let turned = Camera::new(Vec3::ZERO, 90.0, 0.0);
        assert!(ndc(&turned, Vec3::new(0.0, 5.0, 0.0)).truncate().length() < 1e-5);
    }

    #[test]
    fn up_is_the_top_of_the_image_and_left_is_left() {
        let camera = Camera::new(Vec3::ZERO, 0.0, 0.0);
        // Vulkan clip space is Y down: a point above the eye has negative y.
        assert!(ndc(&camera, Vec3::new(5.0, 0.0, 1.0)).y < -0.1);
        // Looking along +X with Z up, +Y is to the left (negative x).
        assert!(ndc(&camera, Vec3::new(5.0, 1.0, 0.0)).x < -0.1);
    }

    #[test]
    fn pitch_up_moves_the_horizon_down() {
        let camera = Camera::new(Vec3::ZERO, 0.0, 20.0);
        assert!(camera.forward().z > 0.3);
        assert!(ndc(&camera, Vec3::new(10.0, 0.0, 0.0)).y > 0.1);
    }

    #[test]
    fn depth_is_reversed_in_zero_to_one() {
        let camera = Camera::new(Vec3::ZERO, 0.0, 0.0);
        let near = ndc(&camera, Vec3::new(NEAR_PLANE, 0.0, 0.0)).z;
        let mid = ndc(&camera, Vec3::new(1.0, 0.0, 0.0)).z;
        let far = ndc(&camera, Vec3::new(1000.0, 0.0, 0.0)).z;
        assert!((near - 1.0).abs() < 1e-5, "{near}");
        assert!(mid < near && far < mid && far > 0.0, "{near} {mid} {far}");
    }
}
