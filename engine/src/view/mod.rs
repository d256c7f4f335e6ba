//! What a frame is seen from and what it shows, without Vulkan: the [`Camera`] and its
//! [`Frustum`], the overlay line geometry ([`OverlayLines`], [`overlays_for`]) and the
//! [`FrameInput`] that the systems hand the renderer.
//!
//! # Design
//! The visibility system and the editing systems need the camera, the frustum and the overlay
//! geometry, but none of them should see a Vulkan handle (DESIGN §1). This module holds those
//! plain types so that `render` is only the Vulkan wrapper: it takes a camera and a frame
//! input from here and draws them.

mod camera;
mod frame_input;
mod frustum;
mod overlay;

pub use camera::{Camera, NEAR_PLANE};
pub use frame_input::{FrameInput, SelectionDisplay, TRANSPARENT_ALPHA};
pub use frustum::Frustum;
pub use overlay::{
    octahedron_radius, overlays_for, push_visibility_debug, LineSet, LineVertex, OverlayLines,
    OverlayOptions, PortalDebug, BOX_MARGIN, CELL_COLOR, CELL_OUTLINE_LIFT, GUIDE_COLOR,
    HINT_X_COLOR, HINT_Y_COLOR, HINT_Z_COLOR, HOVER_COLOR, LINE_VERTEX_FLOATS, PORTAL_COLOR,
    PORTAL_RECT_COLOR, SEE_THROUGH_ALPHA, SELECTION_COLOR,
};
