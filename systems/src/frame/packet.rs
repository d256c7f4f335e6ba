//! [`FramePacket`] and the `render` system (DESIGN §3 step 12): everything the host (the
//! offscreen renderer or the window) needs to draw the frame, as plain data — the camera, the
//! visible instances and pieces, the selection, the hover, the display style, the overlay
//! lines and the elevator cars' heights. [`FramePacket::frame_input`] lends it to the renderer as a [`FrameInput`].
//!
//! Only existing objects reach the packet (unknown indices are dropped, so the renderer never
//! refuses a frame). The hover box is shown only while shift or alt is held.

use glam::{Affine3A, Quat, Vec3};
use walkedit_ecs::{Entity, World};
use walkedit_engine::building::plan::OpeningKind;
use walkedit_engine::building::PieceKind;
use walkedit_engine::database::WorldDb;
use walkedit_engine::geom::Aabb;
use walkedit_engine::view::{
    overlays_for, push_visibility_debug, Camera, FrameInput, OverlayLines, OverlayOptions,
    SelectionDisplay, GUIDE_COLOR, HOVER_COLOR, SELECTION_COLOR,
};
use walkedit_engine::visibility::{VisibilityStats, VisibleSet};

use super::avatar::{Avatar, Viewport};
use super::gravity::Elevators;
use super::input_frame::InputFrame;
use super::options::ViewOptions;
use super::peers::{push_peers, Peers};
use super::selection::{Hover, Selection};
use super::structure_edit::StructureEdit;
use crate::components::{PieceIndex, PlanIndex, Structure, StructureKind};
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
    if let Some(edit) = world.get_resource::<StructureEdit>() {
        if let Some(h) = edit
            .hover
            .filter(|_| mods.shift && edit.selected != edit.hover)
        {
            push_structure(&mut packet.overlays, world, h, HOVER_COLOR);
        }
        if let Some(selected) = edit.selected {
            push_structure(&mut packet.overlays, world, selected, SELECTION_COLOR);
        }
        if let Some([a, b]) = edit.guide {
            packet.overlays.push_line(a, b, GUIDE_COLOR);
        }
    }
    if let Some(peers) = world.get_resource::<Peers>() {
        push_peers(&mut packet.overlays, peers, &objects);
    }
}

/// Pushes the outline of the wall, opening or stairs `entity`: a box along a wall's centre
/// line through its thickness and height, an opening's cut through its wall, a piece's box.
fn push_structure(overlays: &mut OverlayLines, world: &World, entity: Entity, color: [f32; 4]) {
    let db = world.resource::<WorldDb>();
    let (Some(s), index) = (
        world.get::<Structure>(entity),
        world.get::<PlanIndex>(entity),
    ) else {
        return;
    };
    let Some(plan) = db.scene.ast.storeys.get(s.storey) else {
        return;
    };
    let top = plan.height - walkedit_engine::building::slabs::SLAB_THICKNESS;
    let segment = match (s.kind, index) {
        (StructureKind::Piece(PieceKind::Wall), Some(k)) => plan
            .walls
            .get(k.0)
            .map(|w| (w.a, w.b, w.thickness, 0.0, top)),
        (StructureKind::Door | StructureKind::Window, Some(k)) => plan.openings.get(k.0).map(|o| {
            let (z0, z1) = match o.kind {
                OpeningKind::Door { head } => (0.0, head),
                OpeningKind::Window { sill, head } => (sill, head),
            };
            (o.a, o.b, plan.host_thickness(o.a, o.b), z0, z1.min(top))
        }),
        _ => None,
    };
    if let Some((a, b, thickness, z0, z1)) = segment {
        let d = b - a;
        let local = Aabb::from_corners(
            Vec3::new(0.0, -thickness * 0.5, z0),
            Vec3::new(d.length(), thickness * 0.5, z1),
        );
        let placement = Affine3A::from_rotation_translation(
            Quat::from_rotation_z(d.to_angle()),
            a.extend(plan.z),
        );
        overlays.push_oriented_box(&local, &placement, color);
    } else if let Some(piece) = world
        .get::<PieceIndex>(entity)
        .and_then(|i| db.structure.pieces.get(i.0))
    {
        overlays.push_box(&piece.mesh.bounds(), color);
    }
}

/// The `render` system: fills the [`FramePacket`].
pub fn render_system(world: &mut World) {
    world.resource_scope::<FramePacket, _>(|world, packet| fill_packet(world, packet));
}
