//! [`OverlayLines`]: the lines drawn over a frame (DESIGN §8, thesis §2.3.1–2.3.3), built on the
//! CPU without Vulkan.
//!
//! The overlay set of the editor: holding shift shows the box of the object under the cursor
//! in **white** (the hover box); selected objects get a **black** box; the selection point is
//! marked by a small **octahedron** that keeps about the same size on screen; optional **axis
//! hint lines** run through the selection point along world X, Y and Z (red, green, blue); and
//! a **portal debug view** outlines each visible portal, the eye cell's floor, and the screen
//! rectangle each portal was seen through.
//!
//! Lines live in three layers, drawn in this order by the line pipeline
//! (`overlay_pipeline.rs`):
//! - [`OverlayLines::world`]: depth tested against the frame (walls hide them), no depth write;
//! - [`OverlayLines::see_through`]: drawn depth tested like the world layer, then once more
//!   without the depth test at [`SEE_THROUGH_ALPHA`], so what is hidden behind a wall still
//!   shows, faded. The selection box and the octahedron go here: the user keeps seeing what
//!   is selected while walking past occluders, and can still tell which edges are hidden;
//! - [`OverlayLines::screen`]: positions in Vulkan normalised device coordinates (x right,
//!   y down, both in −1..1; z ignored), drawn without depth test.
//!
//! Each line is two [`LineVertex`]es (a line list). Boxes are pushed grown by
//! [`BOX_MARGIN`] so that their edges lie just outside the object's faces and are not lost to
//! the depth test against the object itself.

use glam::{Affine3A, Vec2, Vec3};

use crate::building::CellId;
use crate::database::{ObjectTable, WorldDb};
use crate::geom::Aabb;
use crate::visibility::VisibleSet;

/// White: the hover box.
pub const HOVER_COLOR: [f32; 4] = [1.0, 1.0, 1.0, 1.0];

/// Black: the selection box and the selection-point octahedron.
pub const SELECTION_COLOR: [f32; 4] = [0.0, 0.0, 0.0, 1.0];

/// The hint line along world X.
pub const HINT_X_COLOR: [f32; 4] = [1.0, 0.0, 0.0, 1.0];

/// The hint line along world Y.
pub const HINT_Y_COLOR: [f32; 4] = [0.0, 1.0, 0.0, 1.0];

/// The hint line along world Z.
pub const HINT_Z_COLOR: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

/// Portal outlines in the debug view (yellow).
pub const PORTAL_COLOR: [f32; 4] = [1.0, 0.85, 0.0, 1.0];

/// The colour of the line a dragged wall snaps to.
pub const GUIDE_COLOR: [f32; 4] = [1.0, 0.45, 0.0, 1.0];

/// The screen rectangle each portal was seen through, in the debug view (magenta).
pub const PORTAL_RECT_COLOR: [f32; 4] = [1.0, 0.0, 1.0, 1.0];

/// The eye cell's floor outline in the debug view (cyan).
pub const CELL_COLOR: [f32; 4] = [0.0, 0.9, 1.0, 1.0];

/// The opacity factor of the second, depth-test-free pass of the see-through layer.
pub const SEE_THROUGH_ALPHA: f32 = 0.35;

/// How far boxes are grown on every side, in metres, so their edges stay in front of the
/// faces they wrap.
pub const BOX_MARGIN: f32 = 0.01;

/// How far the eye cell's outline is lifted above its floor, in metres.
pub const CELL_OUTLINE_LIFT: f32 = 0.01;

/// One end of a line: a position (world, or NDC in the screen layer) and a linear RGBA colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineVertex {
    /// Where the vertex is.
    pub position: Vec3,
    /// Its colour, linear RGBA (alpha blends over the frame).
    pub color: [f32; 4],
}

/// One visible portal for the debug view: its polygon (world space) and the screen
/// rectangle it was seen through (NDC minimum and maximum corners), where there is one.
pub type PortalDebug = (Vec<Vec3>, Option<(Vec2, Vec2)>);

/// Floats per [`LineVertex`] in the vertex buffer: position (3) and colour (4).
pub const LINE_VERTEX_FLOATS: usize = 7;

/// A list of lines (two vertices each) with builders for the shapes the editor draws.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LineSet {
    /// The vertices, two per line.
    pub vertices: Vec<LineVertex>,
}

impl LineSet {
    /// Removes every line.
    pub fn clear(&mut self) {
        self.vertices.clear();
    }

    /// The number of lines.
    #[must_use]
    pub fn line_count(&self) -> usize {
        self.vertices.len() / 2
    }

    /// Whether there is no line.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// A line from `a` to `b`. Lines with a non-finite end are left out.
    pub fn push_line(&mut self, a: Vec3, b: Vec3, color: [f32; 4]) {
        if a.is_finite() && b.is_finite() {
            self.vertices.push(LineVertex { position: a, color });
            self.vertices.push(LineVertex { position: b, color });
        }
    }

    /// The twelve edges of `bounds` grown by [`BOX_MARGIN`]; nothing for an empty box.
    pub fn push_box(&mut self, bounds: &Aabb, color: [f32; 4]) {
        self.push_oriented_box(bounds, &Affine3A::IDENTITY, color);
    }

    /// The twelve edges of the local box `bounds` (grown by [`BOX_MARGIN`]) under
    /// `placement`: the selection box of a rotated object turns with it. The margin is in
    /// world metres whatever the placement's scale. Nothing for an empty box.
    pub fn push_oriented_box(&mut self, bounds: &Aabb, placement: &Affine3A, color: [f32; 4]) {
        if bounds.is_empty() || !bounds.min.is_finite() || !bounds.max.is_finite() {
            return;
        }
        let corners = bounds.corners().map(|c| placement.transform_point3(c));
        let centre = placement.transform_point3(bounds.center());
        // Grow along the box's own axes: each corner moves outwards by the margin per axis.
        let axes = [
            placement.transform_vector3(Vec3::X),
            placement.transform_vector3(Vec3::Y),
            placement.transform_vector3(Vec3::Z),
        ];
        let grown = corners.map(|corner| {
            let mut out = corner;
            for axis in axes {
                let len = axis.length();
                if len > f32::MIN_POSITIVE {
                    let unit = axis / len;
                    out += unit * BOX_MARGIN * (corner - centre).dot(unit).signum();
                }
            }
            out
        });
        for (a, b) in Aabb::EDGES {
            self.push_line(grown[a], grown[b], color);
        }
    }

    /// A regular octahedron of `radius` around `centre`: its twelve edges.
    pub fn push_octahedron(&mut self, centre: Vec3, radius: f32, color: [f32; 4]) {
        let tips = [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ]
        .map(|d| centre + d * radius);
        // The four equator tips form a loop; each joins both poles.
        let equator = [tips[0], tips[2], tips[1], tips[3]];
        for i in 0..4 {
            self.push_line(equator[i], equator[(i + 1) % 4], color);
            self.push_line(equator[i], tips[4], color);
            self.push_line(equator[i], tips[5], color);
        }
    }

    /// The three axis hint lines through `point`, `length` metres each way along world X
    /// (red), Y (green) and Z (blue).
    pub fn push_hint_lines(&mut self, point: Vec3, length: f32) {
        for (axis, color) in [
            (Vec3::X, HINT_X_COLOR),
            (Vec3::Y, HINT_Y_COLOR),
            (Vec3::Z, HINT_Z_COLOR),
        ] {
            self.push_line(point - axis * length, point + axis * length, color);
        }
    }

    /// The closed loop through `points` (nothing for fewer than two points).
    pub fn push_polygon(&mut self, points: &[Vec3], color: [f32; 4]) {
        if points.len() < 2 {
            return;
        }
        for (i, &a) in points.iter().enumerate() {
            let b = points[(i + 1) % points.len()];
            if points.len() > 2 || i == 0 {
                self.push_line(a, b, color);
            }
        }
    }
}

/// The lines of one frame's overlay, in three layers (see the module docs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OverlayLines {
    /// Depth-tested world-space lines (hover box, hint lines, portal debug).
    pub world: LineSet,
    /// World-space lines that stay faintly visible behind occluders (selection boxes, the
    /// selection-point octahedron).
    pub see_through: LineSet,
    /// Lines in normalised device coordinates, drawn over everything.
    pub screen: LineSet,
}

impl OverlayLines {
    /// No lines.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Removes every line of every layer.
    pub fn clear(&mut self) {
        self.world.clear();
        self.see_through.clear();
        self.screen.clear();
    }

    /// The number of vertices over all layers.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.world.vertices.len() + self.see_through.vertices.len() + self.screen.vertices.len()
    }

    /// Whether no layer has a line.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.vertex_count() == 0
    }

    /// A depth-tested world line from `a` to `b`.
    pub fn push_line(&mut self, a: Vec3, b: Vec3, color: [f32; 4]) {
        self.world.push_line(a, b, color);
    }

    /// The depth-tested edges of the world box `bounds`.
    pub fn push_box(&mut self, bounds: &Aabb, color: [f32; 4]) {
        self.world.push_box(bounds, color);
    }

    /// The depth-tested edges of the local box `bounds` under `placement`.
    pub fn push_oriented_box(&mut self, bounds: &Aabb, placement: &Affine3A, color: [f32; 4]) {
        self.world.push_oriented_box(bounds, placement, color);
    }

    /// A depth-tested octahedron of `radius` around `centre`.
    pub fn push_octahedron(&mut self, centre: Vec3, radius: f32, color: [f32; 4]) {
        self.world.push_octahedron(centre, radius, color);
    }

    /// The depth-tested axis hint lines through `point`, `length` metres each way.
    pub fn push_hint_lines(&mut self, point: Vec3, length: f32) {
        self.world.push_hint_lines(point, length);
    }

    /// The depth-tested closed loop through `points`.
    pub fn push_polygon(&mut self, points: &[Vec3], color: [f32; 4]) {
        self.world.push_polygon(points, color);
    }

    /// The outline of the rectangle `min`..`max` in normalised device coordinates (x right,
    /// y down, −1..1), drawn over everything.
    pub fn push_screen_rect(&mut self, min: Vec2, max: Vec2, color: [f32; 4]) {
        let corner = |x: f32, y: f32| Vec3::new(x, y, 0.0);
        let points = [
            corner(min.x, min.y),
            corner(max.x, min.y),
            corner(max.x, max.y),
            corner(min.x, max.y),
        ];
        self.screen.push_polygon(&points, color);
    }

    /// The portal/cell debug view: each visible portal's `polygon` outlined, with the screen
    /// rectangle (NDC `min`, `max`) it was seen through where there is one, and the eye cell's
    /// floor outline lifted by [`CELL_OUTLINE_LIFT`].
    pub fn push_portal_debug(&mut self, portals: &[PortalDebug], eye_cell_outline: &[Vec3]) {
        for (polygon, rect) in portals {
            self.world.push_polygon(polygon, PORTAL_COLOR);
            if let Some((min, max)) = rect {
                self.push_screen_rect(*min, *max, PORTAL_RECT_COLOR);
            }
        }
        let lifted: Vec<Vec3> = eye_cell_outline
            .iter()
            .map(|p| *p + Vec3::Z * CELL_OUTLINE_LIFT)
            .collect();
        self.world.push_polygon(&lifted, CELL_COLOR);
    }
}

/// What [`overlays_for`] needs to know about the view and which extras to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OverlayOptions {
    /// The eye in world coordinates (sizes the octahedron).
    pub eye: Vec3,
    /// The camera's vertical field of view in degrees.
    pub fov_y_deg: f32,
    /// The frame's height in pixels.
    pub viewport_height: u32,
    /// The octahedron's size on screen (tip to tip), in pixels.
    pub octahedron_pixels: f32,
    /// Whether to draw the axis hint lines through the selection point.
    pub hint_lines: bool,
    /// How far the hint lines reach each way from the selection point, in metres.
    pub hint_length: f32,
}

impl OverlayOptions {
    /// Options for a view from `eye` with `fov_y_deg` into a frame `viewport_height` pixels
    /// high: a 10-pixel octahedron, no hint lines (±50 m when turned on).
    #[must_use]
    pub fn new(eye: Vec3, fov_y_deg: f32, viewport_height: u32) -> Self {
        Self {
            eye,
            fov_y_deg,
            viewport_height,
            octahedron_pixels: 10.0,
            hint_lines: false,
            hint_length: 50.0,
        }
    }
}

/// The radius that makes an octahedron at `point` about `pixels` tall (tip to tip) on screen,
/// seen from `eye` with a vertical field of view of `fov_y_deg` in a frame `viewport_height`
/// pixels high. Measured along the line of sight, so it is a little large off-centre.
#[must_use]
pub fn octahedron_radius(
    eye: Vec3,
    point: Vec3,
    fov_y_deg: f32,
    viewport_height: u32,
    pixels: f32,
) -> f32 {
    let distance = eye.distance(point).max(f32::EPSILON);
    let fov = fov_y_deg.clamp(1.0, 179.0).to_radians();
    // At `distance` the frame's height spans 2·d·tan(fov/2) metres.
    let metres_per_pixel = 2.0 * distance * (fov * 0.5).tan() / viewport_height.max(1) as f32;
    0.5 * pixels * metres_per_pixel
}

/// The standard overlay set of a frame: the white box of the `hovered` object (left out when
/// it is selected: its black box marks it already), the black box of each selected object
/// (rows of `objects`; its class's local box under its placement), the
/// octahedron at `selection_point` and, when `options` ask for them, the hint lines through
/// it. Indices outside the world are ignored.
#[must_use]
pub fn overlays_for(
    db: &WorldDb,
    objects: &dyn ObjectTable,
    hovered: Option<usize>,
    selection: &[usize],
    selection_point: Option<Vec3>,
    options: &OverlayOptions,
) -> OverlayLines {
    let mut lines = OverlayLines::new();
    let local_box = |index: usize| {
        let class = db.classes.get(objects.class_of(index)?)?;
        Some((class.bounds, objects.placement_of(index)?))
    };
    if let Some(index) = hovered.filter(|h| !selection.contains(h)) {
        if let Some((bounds, placement)) = local_box(index) {
            lines.push_oriented_box(&bounds, &placement, HOVER_COLOR);
        }
    }
    for &index in selection {
        if let Some((bounds, placement)) = local_box(index) {
            lines
                .see_through
                .push_oriented_box(&bounds, &placement, SELECTION_COLOR);
        }
    }
    if let Some(point) = selection_point {
        let radius = octahedron_radius(
            options.eye,
            point,
            options.fov_y_deg,
            options.viewport_height,
            options.octahedron_pixels,
        );
        lines
            .see_through
            .push_octahedron(point, radius, SELECTION_COLOR);
        if options.hint_lines {
            lines.push_hint_lines(point, options.hint_length);
        }
    }
    lines
}

/// A plan edge by the bit patterns of its endpoints, smaller first.
type EdgeKey = ((u32, u32), (u32, u32));

/// Pushes the portal/cell debug view of a visible set onto `lines`: each portal the
/// visibility walk passed with the screen rectangle it was seen through, and the floor
/// outline of `eye_cell` (the edges of its plan triangles that no other of its triangles
/// shares), at its storey's floor height.
pub fn push_visibility_debug(
    lines: &mut OverlayLines,
    db: &WorldDb,
    set: &VisibleSet,
    eye_cell: Option<CellId>,
) {
    let portals: Vec<PortalDebug> = set
        .portals
        .iter()
        .filter_map(|(id, rect)| {
            let portal = db.cells.portals.get(id.index())?;
            Some((portal.polygon.clone(), Some((rect.min, rect.max))))
        })
        .collect();
    lines.push_portal_debug(&portals, &[]);
    let Some(cell) = eye_cell.and_then(|c| db.cells.cells.get(c.index())) else {
        return;
    };
    let z = cell.bounds.min.z + CELL_OUTLINE_LIFT;
    // Edges keyed by their endpoints' bit patterns, smaller first: an edge two triangles share
    // appears twice and is inside the cell.
    let key = |a: Vec2, b: Vec2| {
        let (a, b) = (
            (a.x.to_bits(), a.y.to_bits()),
            (b.x.to_bits(), b.y.to_bits()),
        );
        if a <= b {
            (a, b)
        } else {
            (b, a)
        }
    };
    let mut edges: Vec<(EdgeKey, Vec2, Vec2)> = cell
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .map(|(a, b)| (key(a, b), a, b))
        .collect();
    edges.sort_by_key(|(k, _, _)| *k);
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j].0 == edges[i].0 {
            j += 1;
        }
        if j - i == 1 {
            let (_, a, b) = edges[i];
            lines.world.push_line(a.extend(z), b.extend(z), CELL_COLOR);
        }
        i = j;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RED: [f32; 4] = [1.0, 0.0, 0.0, 1.0];

    fn unit_box() -> Aabb {
        Aabb::from_corners(Vec3::ZERO, Vec3::ONE)
    }

    #[test]
    fn shapes_have_their_vertex_counts() {
        let mut set = LineSet::default();
        set.push_box(&unit_box(), RED);
        assert_eq!(set.vertices.len(), 24, "box");
        set.clear();
        set.push_octahedron(Vec3::ZERO, 1.0, RED);
        assert_eq!(set.vertices.len(), 24, "octahedron");
        set.clear();
        set.push_hint_lines(Vec3::ZERO, 50.0);
        assert_eq!(set.vertices.len(), 6, "hint lines");
        set.clear();
        set.push_polygon(&[Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ONE], RED);
        assert_eq!(set.line_count(), 4, "closed quadrilateral");
        set.clear();
        set.push_polygon(&[Vec3::ZERO, Vec3::X], RED);
        assert_eq!(set.line_count(), 1, "a two-point polygon is one line");
        set.push_polygon(&[Vec3::ZERO], RED);
        assert_eq!(set.line_count(), 1, "a point draws nothing");
        let mut overlay = OverlayLines::new();
        overlay.push_screen_rect(Vec2::splat(-0.5), Vec2::splat(0.5), RED);
        assert_eq!(
            (overlay.screen.vertices.len(), overlay.world.vertices.len()),
            (8, 0)
        );
        overlay.clear();
        assert!(overlay.is_empty());
    }

    #[test]
    fn box_edges_are_axis_aligned_and_have_the_box_lengths() {
        let mut set = LineSet::default();
        let bounds = Aabb::from_corners(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0));
        set.push_box(&bounds, RED);
        let mut lengths: Vec<f32> = set
            .vertices
            .chunks_exact(2)
            .map(|l| {
                let d = l[1].position - l[0].position;
                // One axis only.
                assert_eq!((d.abs().cmpgt(Vec3::splat(1e-6))).bitmask().count_ones(), 1);
                d.length()
            })
            .collect();
        lengths.sort_by(f32::total_cmp);
        let m = 2.0 * BOX_MARGIN;
        for (i, expected) in [1.0 + m, 2.0 + m, 3.0 + m].iter().enumerate() {
            for l in &lengths[i * 4..i * 4 + 4] {
                assert!((l - expected).abs() < 1e-5, "{l} vs {expected}");
            }
        }
        // Every corner lies just outside the box.
        for v in &set.vertices {
            assert!(!bounds.contains(v.position));
            let grown = Aabb::from_corners(
                bounds.min - Vec3::splat(BOX_MARGIN * 1.001),
                bounds.max + Vec3::splat(BOX_MARGIN * 1.001),
            );
            assert!(grown.contains(v.position));
        }
    }

    #[test]
    fn an_oriented_box_turns_with_its_placement() {
        let bounds = Aabb::from_corners(Vec3::new(-1.0, -0.1, 0.0), Vec3::new(1.0, 0.1, 1.0));
        let placement = Affine3A::from_rotation_translation(
            glam::Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),
            Vec3::new(5.0, 0.0, 0.0),
        );
        let mut set = LineSet::default();
        set.push_oriented_box(&bounds, &placement, RED);
        assert_eq!(set.vertices.len(), 24);
        // Turned a quarter round Z: long along world Y, thin along X.
        let span = Aabb::from_points(set.vertices.iter().map(|v| v.position));
        let size = span.size();
        assert!((size.y - (2.0 + 2.0 * BOX_MARGIN)).abs() < 1e-4, "{size}");
        assert!((size.x - (0.2 + 2.0 * BOX_MARGIN)).abs() < 1e-4, "{size}");
        assert!((span.center() - Vec3::new(5.0, 0.0, 0.5)).length() < 1e-4);
        // Not merely the world box of the rotated box: rotated by 45°, edges are diagonal.
        let diagonal = Affine3A::from_rotation_z(std::f32::consts::FRAC_PI_4);
        set.clear();
        set.push_oriented_box(&bounds, &diagonal, RED);
        let d = set.vertices[1].position - set.vertices[0].position;
        assert!(d.x.abs() > 0.5 && d.y.abs() > 0.5, "{d}");
    }

    #[test]
    fn the_octahedron_has_six_tips_at_the_radius() {
        let mut set = LineSet::default();
        let centre = Vec3::new(1.0, 2.0, 3.0);
        set.push_octahedron(centre, 0.5, RED);
        let mut tips: Vec<[i32; 3]> = set
            .vertices
            .iter()
            .map(|v| {
                assert!((v.position.distance(centre) - 0.5).abs() < 1e-6);
                ((v.position - centre) * 2.0).round().as_ivec3().to_array()
            })
            .collect();
        tips.sort_unstable();
        tips.dedup();
        assert_eq!(tips.len(), 6);
        // No edge joins opposite tips (those would pass through the centre).
        for l in set.vertices.chunks_exact(2) {
            assert!(((l[0].position + l[1].position) * 0.5).distance(centre) > 0.1);
        }
    }

    #[test]
    fn hint_lines_run_along_the_axes_in_red_green_blue() {
        let mut set = LineSet::default();
        let p = Vec3::new(1.0, 2.0, 3.0);
        set.push_hint_lines(p, 50.0);
        let lines: Vec<_> = set.vertices.chunks_exact(2).collect();
        for (line, (axis, color)) in lines.iter().zip([
            (Vec3::X, HINT_X_COLOR),
            (Vec3::Y, HINT_Y_COLOR),
            (Vec3::Z, HINT_Z_COLOR),
        ]) {
            assert_eq!(line[0].color, color);
            assert!((line[1].position - line[0].position - axis * 100.0).length() < 1e-4);
            assert!(((line[0].position + line[1].position) * 0.5 - p).length() < 1e-4);
        }
    }

    #[test]
    fn non_finite_input_draws_nothing() {
        let mut set = LineSet::default();
        set.push_line(Vec3::ZERO, Vec3::splat(f32::NAN), RED);
        set.push_box(&Aabb::EMPTY, RED);
        set.push_octahedron(Vec3::splat(f32::INFINITY), 1.0, RED);
        assert!(set.is_empty());
    }

    #[test]
    fn the_octahedron_keeps_its_size_on_screen() {
        let eye = Vec3::ZERO;
        let near = octahedron_radius(eye, Vec3::X * 2.0, 60.0, 720, 10.0);
        let far = octahedron_radius(eye, Vec3::X * 20.0, 60.0, 720, 10.0);
        assert!((far / near - 10.0).abs() < 1e-4, "grows with distance");
        // 10 pixels of 720 at 60°: 2·tan(30°)·d·10/720 tall, half that as radius.
        let expected = (30f32.to_radians().tan() * 2.0 * 2.0 * 10.0 / 720.0) * 0.5;
        assert!((near - expected).abs() < 1e-6, "{near} vs {expected}");
        assert!(octahedron_radius(eye, eye, 60.0, 0, 10.0).is_finite());
    }

    fn room() -> crate::database::Loaded {
        crate::database::load_generated(
            &crate::generate::generate(crate::generate::Preset::Room, 1),
            &mut crate::progress::Silent,
        )
        .expect("the room preset loads")
        .0
    }

    #[test]
    fn overlays_for_builds_the_standard_set() {
        let db = room();
        let eye = Vec3::new(1.0, 1.0, 1.6);
        let mut options = OverlayOptions::new(eye, 60.0, 720);
        let point = Vec3::new(2.0, 2.0, 1.0);
        let lines = overlays_for(&db, &db.instances, Some(0), &[1, 2], Some(point), &options);
        assert_eq!(lines.world.vertices.len(), 24, "the hover box");
        assert!(lines.world.vertices.iter().all(|v| v.color == HOVER_COLOR));
        assert_eq!(
            lines.see_through.vertices.len(),
            2 * 24 + 24,
            "two boxes, an octahedron"
        );
        assert!(lines
            .see_through
            .vertices
            .iter()
            .all(|v| v.color == SELECTION_COLOR));
        assert!(lines.screen.is_empty());
        // The octahedron comes last, sized for 10 pixels.
        let radius = octahedron_radius(eye, point, 60.0, 720, 10.0);
        assert!(lines.see_through.vertices[48..]
            .iter()
            .all(|v| (v.position.distance(point) - radius).abs() < 1e-5));
        options.hint_lines = true;
        let with_hints = overlays_for(&db, &db.instances, None, &[], Some(point), &options);
        assert_eq!(with_hints.world.vertices.len(), 6);
        assert_eq!(with_hints.see_through.vertices.len(), 24);
        // Indices outside the world are ignored; no point, no octahedron.
        let none = overlays_for(
            &db,
            &db.instances,
            Some(usize::MAX),
            &[db.instances.len()],
            None,
            &options,
        );
        assert!(none.is_empty());
    }

    #[test]
    fn the_selection_box_is_the_local_box_under_the_placement() {
        let mut db = room();
        let index = 0;
        let class = db.instances[index].class;
        // Turn the object 30° about Z: its box turns too (not the world box of the turn).
        let turn = Affine3A::from_rotation_z(30f32.to_radians());
        db.instances[index].placement = turn * db.instances[index].placement;
        let options = OverlayOptions::new(Vec3::ZERO, 60.0, 720);
        let lines = overlays_for(&db, &db.instances, None, &[index], None, &options);
        let mut expected = LineSet::default();
        expected.push_oriented_box(
            &db.classes[class].bounds,
            &db.instances[index].placement,
            SELECTION_COLOR,
        );
        assert_eq!(lines.see_through, expected);
        let world_box = db.classes[class]
            .bounds
            .transformed(&db.instances[index].placement);
        let span = Aabb::from_points(lines.see_through.vertices.iter().map(|v| v.position));
        // The oriented box's corners lie within (about) its world box, touching it.
        assert!((span.min - world_box.min).abs().max_element() < 2.0 * BOX_MARGIN);
    }

    #[test]
    fn portal_debug_outlines_portals_rects_and_the_eye_cell() {
        let mut lines = OverlayLines::new();
        let quad = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, 2.0), Vec3::Z * 2.0];
        lines.push_portal_debug(
            &[
                (quad.clone(), Some((Vec2::splat(-0.2), Vec2::splat(0.3)))),
                (quad, None),
            ],
            &[Vec3::ZERO, Vec3::X, Vec3::ONE],
        );
        assert_eq!(lines.world.line_count(), 4 + 4 + 3);
        assert_eq!(lines.screen.line_count(), 4);
        assert!(lines
            .screen
            .vertices
            .iter()
            .all(|v| v.color == PORTAL_RECT_COLOR));
        let cell: Vec<_> = lines
            .world
            .vertices
            .iter()
            .filter(|v| v.color == CELL_COLOR)
            .collect();
        assert_eq!(cell.len(), 6);
        assert!(cell
            .iter()
            .all(|v| (v.position.z - CELL_OUTLINE_LIFT).abs() < 1e-6
                || (v.position.z - 1.0 - CELL_OUTLINE_LIFT).abs() < 1e-6));
    }

    #[test]
    fn visibility_debug_outlines_the_eye_cell_and_the_portals_passed() {
        use crate::database::load_generated;
        use crate::generate::{generate, Preset};
        use crate::progress::Silent;
        use crate::view::Camera;
        use crate::visibility::{Visibility, VisibleSet};

        let (db, _) = load_generated(&generate(Preset::Room, 1), &mut Silent).unwrap();
        let camera = Camera::new(Vec3::new(2.0, 3.0, 1.6), -90.0, 0.0);
        let mut set = VisibleSet::new();
        let stats = Visibility::new(&db, &db.instances).compute(&db, &camera, 16.0 / 9.0, &mut set);
        let cell = stats.eye_cell.expect("the eye is in the office");
        let mut lines = OverlayLines::new();
        push_visibility_debug(&mut lines, &db, &set, Some(cell));
        // Looking south at the door: it is passed, outlined and its rectangle drawn.
        assert!(!set.portals.is_empty(), "the door is seen");
        assert_eq!(lines.screen.line_count(), 4 * set.portals.len());
        // The office is a rectangle: every outline edge lies on its box's border, and the
        // outline closes (each corner of the box is met).
        let b = db.cells.cells[cell.index()].bounds;
        let cell_lines: Vec<_> = lines
            .world
            .vertices
            .chunks_exact(2)
            .filter(|l| l[0].color == CELL_COLOR)
            .collect();
        assert!(cell_lines.len() >= 4, "{} outline edges", cell_lines.len());
        let on_border = |p: Vec3| {
            (p.x - b.min.x).abs() < 1e-4
                || (p.x - b.max.x).abs() < 1e-4
                || (p.y - b.min.y).abs() < 1e-4
                || (p.y - b.max.y).abs() < 1e-4
        };
        for l in &cell_lines {
            assert!(
                on_border(l[0].position) && on_border(l[1].position),
                "{l:?}"
            );
            assert!((l[0].position.z - b.min.z - CELL_OUTLINE_LIFT).abs() < 1e-5);
        }
        let length: f32 = cell_lines
            .iter()
            .map(|l| l[0].position.distance(l[1].position))
            .sum();
        let perimeter = 2.0 * (b.max.x - b.min.x + b.max.y - b.min.y);
        assert!((length - perimeter).abs() < 1e-3, "{length} vs {perimeter}");
    }
}
