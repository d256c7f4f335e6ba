//! [`Drag`]: the manipulation in progress (resource), its own resource so that the systems of a
//! drag share it without importing one another, in one direction through a frame: `drag`
//! begins it and marks its release, `relocate` and `associate` step it (the release frame like
//! any other), `group` reads it and publishes the late members its gathering finds, and
//! `commit` joins them and, on a release, closes the undo chunk.

use glam::Vec2;
use walkedit_ecs::{StateHash, StateHasher};
use walkedit_engine::geom::Ray;

use super::avatar::{Avatar, Viewport};
use super::events::Button;
use super::projection::pixel_ray;
use crate::association::{Adp, Links, Manipulation, PointerDrag};

/// The manipulation in progress and this frame's moves (resource).
#[derive(Debug, Default)]
pub struct Drag {
    /// The manipulation, while a button holds one.
    pub(super) active: Option<Active>,
    /// This frame's pointer, once the pointer or the eye has left the grab.
    pub(super) pointer: Option<PointerDrag>,
    /// The packet `relocate` made this frame, for `associate`.
    pub(super) adp: Option<Adp>,
    /// The release event of this frame: the button holding the manipulation came up after
    /// the pointer left the grab, so `commit` closes it once the frame has stepped it.
    pub(super) releasing: bool,
}

/// A manipulation in progress: what it moves and where it was grabbed.
#[derive(Debug)]
pub(super) struct Active {
    /// The focal object, its group and its chain from the grab pose.
    pub(super) manipulation: Manipulation,
    /// The button that holds it.
    pub(super) button: Button,
    /// Where the pointer grabbed.
    pub(super) grab_pixel: Vec2,
    /// The eye's ray through the grab.
    pub(super) grab_ray: Ray,
    /// The focal object's links at the grab.
    pub(super) links_before: Links,
    /// The pointer or the eye has left the grab: the gesture is a drag, not a click.
    pub(super) moved: bool,
    /// The chain has run at least once.
    pub(super) stepped: bool,
}

impl Drag {
    /// The manipulation in progress, if any.
    #[must_use]
    pub fn manipulation(&self) -> Option<&Manipulation> {
        self.active.as_ref().map(|a| &a.manipulation)
    }

    /// Whether a manipulation is in progress.
    #[must_use]
    pub fn is_active(&self) -> bool {
        self.active.is_some()
    }

    /// Whether the manipulation in progress is released this frame.
    #[must_use]
    pub fn is_releasing(&self) -> bool {
        self.releasing && self.active.is_some()
    }
}

impl StateHash for Drag {
    fn state_hash(&self, hasher: &mut StateHasher) {
        match &self.active {
            None => hasher.add(&0u8),
            Some(a) => {
                let m = &a.manipulation;
                hasher.add(&1u8);
                hasher.add(&m.focal());
                hasher.add(m.group());
                hasher.add(&m.point().to_array());
                hasher.add(&m.motion().to_cols_array());
                hasher.add(&a.grab_pixel.to_array());
            }
        }
    }
}

/// The pointer of a drag frame at `pixel`.
pub(super) fn pointer_drag(
    active: &Active,
    avatar: &Avatar,
    viewport: Viewport,
    pixel: [f32; 2],
) -> Option<PointerDrag> {
    let camera = avatar.camera();
    let ray = pixel_ray(&camera, viewport, pixel)?;
    Some(PointerDrag {
        pixel: Vec2::from(pixel),
        grab_pixel: active.grab_pixel,
        viewport: Vec2::new(viewport.width as f32, viewport.height as f32),
        eye: camera.eye,
        forward: camera.forward(),
        ray,
        grab_ray: active.grab_ray,
        mode: active.manipulation.mode(),
        selection_point: active.manipulation.point(),
    })
}
