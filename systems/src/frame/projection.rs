//! Between pixels and the world: where a world point appears on the screen, and the ray from
//! the eye through a pixel (what the pointer picks).

use glam::{Vec3, Vec4};
use walkedit_engine::geom::Ray;
use walkedit_engine::view::Camera;

use super::avatar::Viewport;

/// The pixel (origin top left, x right, y down; continuous, so a pixel's centre is at +0.5)
/// where `point` appears through `camera`; `None` when it lies behind the eye or the input is
/// not finite.
#[must_use]
pub fn world_to_pixel(camera: &Camera, viewport: Viewport, point: Vec3) -> Option<[f32; 2]> {
    let clip = camera.view_projection(viewport.aspect()) * point.extend(1.0);
    if !clip.is_finite() || clip.w <= 1e-6 {
        return None;
    }
    let ndc = clip.truncate() / clip.w;
    let x = (ndc.x + 1.0) * 0.5 * viewport.width as f32;
    let y = (ndc.y + 1.0) * 0.5 * viewport.height as f32;
    (x.is_finite() && y.is_finite()).then_some([x, y])
}

/// The ray from `camera`'s eye through `pixel` (as [`world_to_pixel`] gives it), with a unit
/// direction so that ray parameters are metres; `None` for a non-finite pixel or camera.
#[must_use]
pub fn pixel_ray(camera: &Camera, viewport: Viewport, pixel: [f32; 2]) -> Option<Ray> {
    let inverse = camera.view_projection(viewport.aspect()).inverse();
    let ndc_x = pixel[0] / viewport.width as f32 * 2.0 - 1.0;
    let ndc_y = pixel[1] / viewport.height as f32 * 2.0 - 1.0;
    let point = inverse * Vec4::new(ndc_x, ndc_y, 0.5, 1.0);
    let direction = (point.truncate() / point.w - camera.eye).normalize_or_zero();
    (direction != Vec3::ZERO && direction.is_finite() && camera.eye.is_finite())
        .then(|| Ray::new(camera.eye, direction))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_projects_to_a_pixel_whose_ray_passes_through_it() {
        let camera = Camera::new(Vec3::new(1.0, 2.0, 1.6), 30.0, -10.0);
        let viewport = Viewport::new(320, 180);
        let point = Vec3::new(3.0, 3.5, 0.7);
        let pixel = world_to_pixel(&camera, viewport, point).expect("in front of the eye");
        let ray = pixel_ray(&camera, viewport, pixel).expect("a ray");
        let t = (point - ray.origin).dot(ray.direction);
        assert!(ray.at(t).distance(point) < 1e-4, "{:?}", ray.at(t));
        // The centre of the view is the centre of the frame.
        let ahead = camera.eye + camera.forward() * 5.0;
        let centre = world_to_pixel(&camera, viewport, ahead).unwrap();
        assert!((centre[0] - 160.0).abs() < 1e-3 && (centre[1] - 90.0).abs() < 1e-3);
        // Behind the eye: no pixel.
        assert!(world_to_pixel(&camera, viewport, camera.eye - camera.forward()).is_none());
        assert!(pixel_ray(&camera, viewport, [f32::NAN, 0.0]).is_none());
    }
}
