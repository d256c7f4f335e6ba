//! The floor-plan minimap (`view.minimap`, M): the storey the eye is on, drawn from above —
//! its room cells (the ones the visibility system sees this frame filled lighter, the eye's
//! cell darker), its doors and windows (the plan footprints of its portals), the avatar with
//! its view direction, and the selected objects.
//!
//! [`MinimapView::of`] gathers what to draw from the app (plain data, so it is tested without
//! a window); [`draw`] paints it with egui into a window of the UI.

use glam::{Vec2, Vec3};
use walkedit_engine::building::{CellId, PortalKind};
use walkedit_engine::visibility::VisibleSet;

use crate::app::App;

/// How a cell is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellLook {
    /// Not seen this frame.
    Hidden,
    /// Seen this frame.
    Visible,
    /// The cell the eye is in.
    Eye,
}

/// What the minimap draws, in plan coordinates (metres).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MinimapView {
    /// The storey's name.
    pub storey: String,
    /// Each room cell of the storey: its plan triangles and how it is drawn.
    pub cells: Vec<(Vec<[Vec2; 3]>, CellLook)>,
    /// Each door or window of the storey as a plan segment.
    pub portals: Vec<[Vec2; 2]>,
    /// The avatar's plan position.
    pub eye: Vec2,
    /// The unit plan direction the avatar looks in.
    pub heading: Vec2,
    /// The plan centres of the selected objects on this storey.
    pub selection: Vec<Vec2>,
    /// The lower corner of what is drawn.
    pub min: Vec2,
    /// The upper corner of what is drawn.
    pub max: Vec2,
}

impl MinimapView {
    /// The minimap of `app`'s current frame: the eye's storey (the storey whose floor is the
    /// highest at or below the eye; the lowest storey when the eye is below them all).
    #[must_use]
    pub fn of(app: &App) -> Self {
        let db = app.db();
        let objects = app.objects();
        let pose = app.pose();
        let graph = &db.cells;
        let eye_cell = graph.cell_at(pose.eye);
        let storey = eye_cell
            .and_then(|c| graph.cells.get(c.index()))
            .map(|c| c.storey)
            .unwrap_or_else(|| storey_below(db, pose.eye));
        let visible = app.world().resource::<VisibleSet>();
        let seen = |c: CellId| visible.cells.binary_search(&c).is_ok();
        let mut view = Self {
            storey: db
                .scene
                .ast
                .storeys
                .get(storey)
                .map_or_else(String::new, |s| s.name.clone()),
            eye: pose.eye.truncate(),
            heading: Vec2::from_angle(pose.yaw_deg.to_radians()),
            ..Self::default()
        };
        let (mut min, mut max) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        for (index, cell) in graph.cells.iter().enumerate() {
            if cell.storey != storey || cell.outdoors {
                continue;
            }
            let id = CellId(index as u32);
            let look = if Some(id) == eye_cell {
                CellLook::Eye
            } else if seen(id) {
                CellLook::Visible
            } else {
                CellLook::Hidden
            };
            for t in &cell.triangles {
                for p in t {
                    min = min.min(*p);
                    max = max.max(*p);
                }
            }
            view.cells.push((cell.triangles.clone(), look));
        }
        for portal in &graph.portals {
            if !matches!(portal.kind, PortalKind::Door | PortalKind::Window) {
                continue;
            }
            let on_storey = graph
                .cells
                .get(portal.a.index())
                .is_some_and(|c| c.storey == storey);
            if !on_storey || portal.polygon.is_empty() {
                continue;
            }
            // A door or window is a vertical quad: its plan footprint is the segment between
            // its two extreme corners.
            let corners: Vec<Vec2> = portal.polygon.iter().map(|p| p.truncate()).collect();
            let (a, b) = extreme_pair(&corners);
            view.portals.push([a, b]);
        }
        for &object in &app.selection().objects {
            if let Some(bounds) = objects.bounds(object) {
                let centre = bounds.center();
                if storey_below(db, centre) == storey {
                    view.selection.push(centre.truncate());
                }
            }
        }
        if min.x > max.x {
            min = view.eye - Vec2::splat(5.0);
            max = view.eye + Vec2::splat(5.0);
        }
        view.min = min.min(view.eye);
        view.max = max.max(view.eye);
        view
    }
}

/// The storey whose floor is the highest at or below `p` (the lowest storey when `p` is
/// below them all; 0 without storeys).
fn storey_below(db: &walkedit_engine::database::WorldDb, p: Vec3) -> usize {
    let storeys = &db.scene.ast.storeys;
    let lowest = (0..storeys.len()).min_by(|&a, &b| storeys[a].z.total_cmp(&storeys[b].z));
    (0..storeys.len())
        .filter(|&i| storeys[i].z <= p.z + 1e-3)
        .max_by(|&a, &b| storeys[a].z.total_cmp(&storeys[b].z))
        .or(lowest)
        .unwrap_or(0)
}

/// The two points of `points` farthest apart (the first two when there are fewer).
fn extreme_pair(points: &[Vec2]) -> (Vec2, Vec2) {
    let mut best = (points[0], points[points.len().min(2) - 1], -1.0);
    for (i, a) in points.iter().enumerate() {
        for b in &points[i + 1..] {
            let d = a.distance_squared(*b);
            if d > best.2 {
                best = (*a, *b, d);
            }
        }
    }
    (best.0, best.1)
}

/// Paints `view` into `ui` at `size` points square (north up, east right).
pub fn draw(ui: &mut egui::Ui, view: &MinimapView, size: f32) {
    let (response, painter) = ui.allocate_painter(egui::vec2(size, size), egui::Sense::hover());
    let rect = response.rect;
    let extent = (view.max - view.min).max(Vec2::splat(1.0));
    let scale = (size - 8.0) / extent.x.max(extent.y);
    // Centred in the square.
    let margin = (Vec2::splat(size) - extent * scale) * 0.5;
    let to_screen = |p: Vec2| {
        let q = (p - view.min) * scale;
        egui::pos2(rect.left() + margin.x + q.x, rect.bottom() - margin.y - q.y)
    };
    painter.rect_filled(rect, 0.0, egui::Color32::from_gray(30));
    for (triangles, look) in &view.cells {
        let fill = match look {
            CellLook::Hidden => egui::Color32::from_gray(90),
            CellLook::Visible => egui::Color32::from_rgb(120, 170, 120),
            CellLook::Eye => egui::Color32::from_rgb(70, 130, 70),
        };
        // One mesh per cell: separate polygons would be feathered at every shared edge.
        let mut mesh = egui::Mesh::default();
        for t in triangles {
            let first = mesh.vertices.len() as u32;
            for p in t {
                mesh.colored_vertex(to_screen(*p), fill);
            }
            mesh.add_triangle(first, first + 1, first + 2);
        }
        painter.add(egui::Shape::mesh(mesh));
    }
    let portal = egui::Stroke::new(2.0, egui::Color32::from_rgb(230, 200, 60));
    for [a, b] in &view.portals {
        painter.line_segment([to_screen(*a), to_screen(*b)], portal);
    }
    let selection = egui::Color32::from_rgb(20, 20, 20);
    for p in &view.selection {
        painter.circle(
            to_screen(*p),
            3.5,
            selection,
            egui::Stroke::new(1.0, egui::Color32::WHITE),
        );
    }
    let eye = to_screen(view.eye);
    // The view direction, 12 points long whatever the scale.
    let ahead = to_screen(view.eye + view.heading * (12.0 / scale));
    let red = egui::Color32::from_rgb(220, 50, 40);
    painter.line_segment([eye, ahead], egui::Stroke::new(2.0, red));
    painter.circle_filled(eye, 4.0, red);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{CameraMode, CameraPose};
    use walkedit_engine::database::load_generated;
    use walkedit_engine::generate::{generate, Preset};
    use walkedit_engine::progress::Silent;

    fn app(eye: Vec3, yaw: f32) -> App {
        let (db, _) = load_generated(&generate(Preset::Storeys, 1), &mut Silent).unwrap();
        let pose = CameraPose {
            eye,
            yaw_deg: yaw,
            pitch_deg: 0.0,
            fov_y_deg: 60.0,
            mode: CameraMode::Walk,
        };
        let mut app = App::new(db, (320, 180), pose);
        app.step(&[]);
        app
    }

    #[test]
    fn the_eye_storey_its_rooms_doors_and_the_avatar() {
        let ground = app(Vec3::new(0.6, 0.6, 1.7), 30.0);
        let view = MinimapView::of(&ground);
        assert_eq!(view.storey, "ground");
        assert!(!view.cells.is_empty());
        assert_eq!(
            view.cells
                .iter()
                .filter(|(_, l)| *l == CellLook::Eye)
                .count(),
            1,
            "one eye cell"
        );
        assert!(view.cells.iter().any(|(_, l)| *l == CellLook::Visible));
        assert!(!view.portals.is_empty(), "the storey's doors");
        assert!((view.heading - Vec2::from_angle(30f32.to_radians())).length() < 1e-5);
        assert!(view.min.cmple(view.eye).all() && view.max.cmpge(view.eye).all());
        // One storey up, the first floor's plan.
        let first = app(Vec3::new(0.6, 0.6, 4.7), 30.0);
        assert_eq!(MinimapView::of(&first).storey, "first");
    }

    #[test]
    fn it_paints_without_a_window() {
        let app = app(Vec3::new(0.6, 0.6, 1.7), 30.0);
        let view = MinimapView::of(&app);
        let ctx = egui::Context::default();
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(400.0, 400.0),
            )),
            ..egui::RawInput::default()
        };
        let mut output = ctx.run_ui(input, |ui| draw(ui, &view, 240.0));
        output.textures_delta.clear();
        // The background, a mesh per cell, a line per portal, the avatar's dot and line.
        let shapes = output.shapes.len();
        let expected = 1 + view.cells.len() + view.portals.len() + 2;
        assert!(
            shapes >= expected,
            "{shapes} shapes for {} cells and {} portals",
            view.cells.len(),
            view.portals.len()
        );
    }
}
