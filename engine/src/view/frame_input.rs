//! What the caller decides per frame beyond the camera: the visible set, the selection, the
//! hovered object and how the selection is shown. The systems fill it; the renderer reads it.

use super::overlay::OverlayLines;

/// Opacity of a selection shown [`SelectionDisplay::Transparent`].
pub const TRANSPARENT_ALPHA: f32 = 0.35;

/// How the selected objects are shown (thesis §2.3.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SelectionDisplay {
    /// Drawn like every other object (the selection box overlay marks them).
    #[default]
    Solid,
    /// Drawn after the opaque meshes, alpha blended, so what lies behind shows through.
    Transparent,
    /// Drawn as the edges of their triangles (falls back to solid on a device without
    /// `fillModeNonSolid`).
    Wireframe,
    /// Not drawn as meshes: only their box (an overlay) shows them.
    Box,
}

/// What the caller decides per frame, beyond the camera. `Default` draws everything the
/// frustum does not cull, with nothing selected or hovered.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameInput<'a> {
    /// The instances to draw (object rows, ascending), as the
    /// visibility system found them; `None` frustum-culls all instances.
    pub visible_instances: Option<&'a [u32]>,
    /// The structure pieces to draw (indices into `WorldDb::structure.pieces`, ascending);
    /// `None` frustum-culls all pieces.
    pub visible_pieces: Option<&'a [u32]>,
    /// The selected instances (indices, any order).
    pub selected: &'a [u32],
    /// The instance under the pointer.
    pub hovered: Option<u32>,
    /// The focal object of the selection.
    pub focal: Option<u32>,
    /// How the selection is shown.
    pub selection_display: SelectionDisplay,
    /// The floor height of each elevator car (`WorldDb::platforms`, in order); `None` puts
    /// every car at its lowest stop. Cars are drawn when the frustum keeps them, visible set
    /// or not (the visibility system files objects, not cars).
    pub platform_heights: Option<&'a [f32]>,
    /// Lines drawn over the meshes (hover and selection boxes, octahedron, hint lines,
    /// portal debug); `None` draws none.
    pub overlays: Option<&'a OverlayLines>,
}
