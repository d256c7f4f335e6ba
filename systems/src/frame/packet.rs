//! [`FramePacket`] and the `render` system (DESIGN §3 step 12): everything the host (the
//! offscreen renderer or the window) needs to draw the frame, as plain data — the camera, the
//! visible instances and pieces, the selection, the hover, the display style, the overlay
//! lines and the elevator cars' heights. [`FramePacket::frame_input`] lends it to the renderer as a [`FrameInput`].
//!
//! Only existing objects reach the packet (unknown indices are dropped, so the renderer never
//! refuses a frame). The hover box is shown only while shift or alt is held.

use walkedit_ecs::{Entity, World};
use walkedit_engine::database::WorldDb;
use walkedit_engine::view::{
    overlays_for, push_visibility_debug, Camera, FrameInput, OverlayLines, OverlayOptions,
    SelectionDisplay,
};
use walkedit_engine::visibility::{VisibilityStats, VisibleSet};

use super::avatar::{Avatar, Viewport};
use super::gravity::Elevators;
use super::input_frame::InputFrame;
use super::options::ViewOptions;
use super::selection::{Hover, Selection};
use crate::objects::Objects;

/// What one frame draws (resource, filled by the `render` system).
#[derive(Clone, Debug)]
pub struct FramePacket {
    /// Whether a frame has filled it (before the first, the renderer culls by itself).
    pub filled: bool,
    /// The camera.
    pub camera: Camera,
    /// The frame size in pixels.
    pub viewport: Viewport,
    /// The visible instances, ascending.
    pub visible_instances: Vec<u32>,
    /// The visible structure pieces, ascending.
    pub visible_pieces: Vec<u32>,
    /// The selected instances.
    pub selected: Vec<u32>,
    /// The instance whose hover box shows (only while shift or alt is held).
    pub hovered: Option<u32>,
    /// The focal object.
    pub focal: Option<u32>,
    /// How the selection is drawn.
    pub selection_display: SelectionDisplay,
    /// The overlay lines: hover and selection boxes, octahedron, hint lines, portal debug.
    pub overlays: OverlayLines,
    /// The floor height of each elevator car (`WorldDb::platforms`, in order).
    pub platform_heights: Vec<f32>,
}

impl FramePacket {
    /// An empty packet for `camera` and `viewport`.
    #[must_use]
    pub fn new(camera: Camera, viewport: Viewport) -> Self {
        Self {
            filled: false,
            camera,
            viewport,
            visible_instances: Vec::new(),
            visible_pieces: Vec::new(),
            selected: Vec::new(),
            hovered: None,
            focal: None,
            selection_display: SelectionDisplay::Solid,
            overlays: OverlayLines::new(),
            platform_heights: Vec::new(),
        }
    }

    /// The packet as the renderer takes it.
    #[must_use]
    pub fn frame_input(&self) -> FrameInput<'_> {
        FrameInput {
            visible_instances: self.filled.then_some(self.visible_instances.as_slice()),
            visible_pieces: self.filled.then_some(self.visible_pieces.as_slice()),
            selected: &self.selected,
            hovered: self.hovered,
            focal: self.focal,
            selection_display: self.selection_display,
            platform_heights: self.filled.then_some(self.platform_heights.as_slice()),
            overlays: Some(&self.overlays),
        }
    }
}

/// The row of `object` as the renderer names it, if it is an object that exists.
fn existing(objects: &Objects<'_>, object: Entity) -> Option<u32> {
    objects.class_index(object)?;
    u32::try_from(objects.row(object)?).ok()
}

/// Fills `packet` from the frame's resources.
pub fn fill_packet(world: &World, packet: &mut FramePacket) {
    let db = world.resource::<WorldDb>();
    let objects = Objects::of_world(world);
    let camera = world.resource::<Avatar>().camera();
    let viewport = *world.resource::<Viewport>();
    let set = world.resource::<VisibleSet>();
    let selection = world.resource::<Selection>();
    let view = world.resource::<ViewOptions>();
    let mods = world.resource::<InputFrame>().mods;
    let shown_hover = world
        .resource::<Hover>()
        .0
        .filter(|_| mods.shift || mods.alt)
        .and_then(|h| existing(&objects, h));
    packet.filled = true;
    packet.camera = camera;
    packet.viewport = viewport;
    packet.visible_instances.clone_from(&set.instances);
    packet.visible_pieces.clone_from(&set.pieces);
    packet.selected.clear();
    packet.selected.extend(
        selection
            .objects
            .iter()
            .filter_map(|&o| existing(&objects, o)),
    );
    packet.hovered = shown_hover;
    packet.focal = selection.focal.and_then(|f| existing(&objects, f));
    packet.selection_display = view.selection_display;
    let heights = world.resource::<Elevators>().heights();
    packet.platform_heights = if heights.len() == db.platforms.len() {
        heights
    } else {
        let lowest = |p: &walkedit_engine::building::Platform| p.stops.first().copied();
        db.platforms
            .iter()
            .map(|p| lowest(p).unwrap_or(0.0))
            .collect()
    };
    let selected: Vec<usize> = packet.selected.iter().map(|&i| i as usize).collect();
    let mut options = OverlayOptions::new(camera.eye, camera.fov_y_deg, viewport.height);
    options.hint_lines = view.hint_lines;
    let point = selection.point.filter(|_| packet.focal.is_some());
    let hovered = shown_hover.map(|h| h as usize);
    packet.overlays = overlays_for(db, &objects, hovered, &selected, point, &options);
    if view.portals {
        let eye_cell = world.resource::<VisibilityStats>().eye_cell;
        push_visibility_debug(&mut packet.overlays, db, set, eye_cell);
    }
}

/// The `render` system: fills the [`FramePacket`].
pub fn render_system(world: &mut World) {
    world.resource_scope::<FramePacket, _>(|world, packet| fill_packet(world, packet));
}
