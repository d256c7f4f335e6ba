//! [`Peers`]: the other users of a shared building as this client sees them (resource; set by
//! the editor from the collaboration client's presence each frame). The `render` system draws
//! each one's figure at their eye and their selection's boxes in their colour; the window adds
//! their names and the minimap their positions.

use glam::{Affine3A, Quat, Vec3};
use walkedit_engine::geom::Aabb;
use walkedit_engine::view::OverlayLines;

use crate::objects::Objects;

/// One other user.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerView {
    /// The user's name.
    pub user: String,
    /// The user's colour (sRGB bytes).
    pub colour: [u8; 3],
    /// Where the user's eye is.
    pub eye: Vec3,
    /// Which way the user looks (degrees).
    pub yaw_deg: f32,
    /// The names of the objects the user has selected.
    pub selection: Vec<String>,
}

impl PeerView {
    /// The colour as the overlays take it.
    #[must_use]
    pub fn rgba(&self) -> [f32; 4] {
        let [r, g, b] = self.colour;
        [
            f32::from(r) / 255.0,
            f32::from(g) / 255.0,
            f32::from(b) / 255.0,
            1.0,
        ]
    }
}

/// The other users present (resource).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Peers(pub Vec<PeerView>);

/// How tall a user's figure is below the eye, and how wide (metres).
const FIGURE_HEIGHT: f32 = 1.55;
const FIGURE_WIDTH: f32 = 0.45;

/// Pushes every peer's figure (a body box below the eye, turned their way, a head, a line
/// where they look) and their selection's boxes, in their colour.
pub fn push_peers(overlays: &mut OverlayLines, peers: &Peers, objects: &Objects<'_>) {
    for peer in &peers.0 {
        let colour = peer.rgba();
        let turn = Affine3A::from_rotation_translation(
            Quat::from_rotation_z(peer.yaw_deg.to_radians()),
            peer.eye,
        );
        let half = FIGURE_WIDTH * 0.5;
        let body = Aabb::from_corners(
            Vec3::new(-half * 0.6, -half, -FIGURE_HEIGHT),
            Vec3::new(half * 0.6, half, -0.25),
        );
        overlays.push_oriented_box(&body, &turn, colour);
        overlays.see_through.push_octahedron(peer.eye, 0.14, colour);
        let ahead = turn.transform_point3(Vec3::new(0.6, 0.0, 0.0));
        overlays.push_line(peer.eye, ahead, colour);
        for name in &peer.selection {
            if let Some(bounds) = objects.named(name).and_then(|e| objects.bounds(e)) {
                overlays.see_through.push_box(&bounds, colour);
            }
        }
    }
}
