//! [`PointerDrag`]: what a relocation procedure gets each frame (thesis §3.2.7) — the pointer
//! on the screen now and at grab time, the eye, the cursor rays, the button and the selection
//! point.

use glam::{Vec2, Vec3};
use walkedit_engine::geom::Ray;

/// Which motion the held button asks for (thesis §3.2.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DragMode {
    /// Left button: translate along the relocation manifold.
    Translate,
    /// Middle button: rotate about the manifold normal through the bounds centre.
    Rotate,
}

/// The pointer of one drag frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointerDrag {
    /// The pointer now, pixels from the top left.
    pub pixel: Vec2,
    /// The pointer at grab time.
    pub grab_pixel: Vec2,
    /// The viewport size in pixels.
    pub viewport: Vec2,
    /// The eye.
    pub eye: Vec3,
    /// The unit view direction (the camera's forward axis).
    pub forward: Vec3,
    /// The cursor ray now (from the eye, unit direction).
    pub ray: Ray,
    /// The cursor ray at grab time.
    pub grab_ray: Ray,
    /// Translate or rotate.
    pub mode: DragMode,
    /// The selection point at grab time.
    pub selection_point: Vec3,
}

impl PointerDrag {
    /// A translate drag without a screen (batch mode, scripts, tests): grasped through `grab`
    /// and aimed through `target`, both seen from `eye`; the pixels are zero (no pointer
    /// offset) and the viewport empty.
    #[must_use]
    pub fn aimed(eye: Vec3, grab: Vec3, target: Vec3) -> Self {
        let grab_ray = Ray::new(eye, (grab - eye).normalize());
        Self {
            pixel: Vec2::ZERO,
            grab_pixel: Vec2::ZERO,
            viewport: Vec2::ZERO,
            eye,
            forward: grab_ray.direction,
            ray: Ray::new(eye, (target - eye).normalize()),
            grab_ray,
            mode: DragMode::Translate,
            selection_point: grab,
        }
    }

    /// The pointer's offset from where it grabbed, pixels (x right, y down).
    #[must_use]
    pub fn offset(&self) -> Vec2 {
        self.pixel - self.grab_pixel
    }
}
