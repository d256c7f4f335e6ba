//! The floor-plan minimap (`view.minimap`, M): the storey the eye is on, drawn from above —
//! its room cells (the ones the visibility system sees this frame filled lighter, the eye's
//! cell darker), its doors and windows (the plan footprints of its portals), the avatar with
//! its view direction, and the selected objects.
//!
//! **Plan editing** ("edit the plan", thesis §5.1, for those who prefer a plan as Sweet Home 3D
//! users do): the storey's walls are drawn and edited from above with the structure tools. A
//! click on a wall selects it; dragging a wall moves it across itself (on release); with the
//! wall tool, click, click draws a wall (and goes on from its end); with the door or window
//! tool, a click on a wall cuts an opening there. The minimap changes nothing itself: it
//! returns the structure commands (`structure.select`, `structure.set_wall`,
//! `structure.wall`, `structure.door_at`, `structure.window_at`) that the window sends to the
//! app, so what it does is what a session replays.
//!
//! [`MinimapView::of`] gathers what to draw from the app (plain data, so it is tested without
//! a window); [`draw`] paints it with egui into a window of the UI.

use glam::{Vec2, Vec3};
use walkedit_engine::building::{CellId, PortalKind};
use walkedit_engine::visibility::VisibleSet;

use crate::app::{App, StructureEdit, StructureTool};

/// A wall of the minimap's storey.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanWall {
    /// Its index among the storey's walls (what `structure.set_wall` names).
    pub index: usize,
    /// Its first end.
    pub a: Vec2,
    /// Its second end.
    pub b: Vec2,
    /// Its thickness, metres.
    pub thickness: f32,
}

/// What plan editing in the minimap keeps between frames (part of the UI's state).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MinimapEdit {
    /// Whether the plan is edited ("edit the plan").
    pub editing: bool,
    /// The wall dragged and the plan point it was grabbed at.
    pub drag: Option<(usize, Vec2)>,
    /// The wall tool's first click, plan metres.
    pub wall_start: Option<Vec2>,
    /// Where the map was painted last (screen points), for tests.
    pub rect: Option<egui::Rect>,
}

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
    /// The other users of a shared building: name, colour, where their eye is on the plan.
    pub peers: Vec<(String, [u8; 3], Vec2)>,
    /// The storey's walls.
    pub walls: Vec<PlanWall>,
    /// The selected wall (index), if it is on this storey.
    pub selected_wall: Option<usize>,
    /// The structure tool in use.
    pub tool: StructureTool,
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
            peers: app
                .world()
                .get_resource::<walkedit_systems::frame::Peers>()
                .map(|p| {
                    p.0.iter()
                        .map(|v| (v.user.clone(), v.colour, v.eye.truncate()))
                        .collect()
                })
                .unwrap_or_default(),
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
        if let Some(plan) = db.scene.ast.storeys.get(storey) {
            view.walls = plan
                .walls
                .iter()
                .enumerate()
                .map(|(index, w)| PlanWall {
                    index,
                    a: w.a,
                    b: w.b,
                    thickness: w.thickness,
                })
                .collect();
        }
        let edit = app.world().resource::<StructureEdit>();
        view.tool = edit.tool;
        view.selected_wall = edit.selected.and_then(|e| {
            let structure = app
                .world()
                .get::<walkedit_systems::components::Structure>(e)?;
            let index = app
                .world()
                .get::<walkedit_systems::components::PlanIndex>(e)?;
            let wall = walkedit_systems::components::StructureKind::Piece(
                walkedit_engine::building::PieceKind::Wall,
            );
            (structure.storey == storey && structure.kind == wall).then_some(index.0)
        });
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

/// How plan points map to the map's square.
#[derive(Clone, Copy, Debug)]
struct Mapping {
    rect: egui::Rect,
    min: Vec2,
    scale: f32,
    margin: Vec2,
}

impl Mapping {
    fn new(view: &MinimapView, rect: egui::Rect, size: f32) -> Self {
        let extent = (view.max - view.min).max(Vec2::splat(1.0));
        let scale = (size - 8.0) / extent.x.max(extent.y);
        // Centred in the square.
        let margin = (Vec2::splat(size) - extent * scale) * 0.5;
        Self {
            rect,
            min: view.min,
            scale,
            margin,
        }
    }

    fn to_screen(self, p: Vec2) -> egui::Pos2 {
        let q = (p - self.min) * self.scale;
        egui::pos2(
            self.rect.left() + self.margin.x + q.x,
            self.rect.bottom() - self.margin.y - q.y,
        )
    }

    fn to_plan(self, p: egui::Pos2) -> Vec2 {
        let q = Vec2::new(
            p.x - self.rect.left() - self.margin.x,
            self.rect.bottom() - self.margin.y - p.y,
        );
        self.min + q / self.scale
    }
}

/// The wall of `view` under plan point `p` (within its thickness and `slack` metres more).
fn wall_under(view: &MinimapView, p: Vec2, slack: f32) -> Option<PlanWall> {
    view.walls
        .iter()
        .filter_map(|w| {
            let dist = (walkedit_engine::building::edit::closest(p, w.a, w.b).1 - p).length();
            (dist <= w.thickness * 0.5 + slack).then_some((*w, dist))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(w, _)| w)
}

/// Rounds plan metres to 1 cm.
fn cm(v: f32) -> f32 {
    (v * 100.0).round() / 100.0
}

/// `v` written as the commands take it (1 cm).
fn num(v: f32) -> String {
    format!("{}", cm(v))
}

/// Paints `view` into `ui` at `size` points square (north up, east right), with the "edit the
/// plan" switch; returns the structure commands the plan editing asks for (see the module
/// docs).
pub fn draw(
    ui: &mut egui::Ui,
    view: &MinimapView,
    size: f32,
    edit: &mut MinimapEdit,
) -> Vec<String> {
    let mut commands = Vec::new();
    ui.checkbox(&mut edit.editing, "edit the plan");
    let sense = if edit.editing {
        egui::Sense::click_and_drag()
    } else {
        egui::Sense::hover()
    };
    let (response, painter) = ui.allocate_painter(egui::vec2(size, size), sense);
    let rect = response.rect;
    edit.rect = Some(rect);
    let map = Mapping::new(view, rect, size);
    let to_screen = |p: Vec2| map.to_screen(p);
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
    if edit.editing {
        if view.tool != StructureTool::Wall {
            edit.wall_start = None;
        }
        let slack = 4.0 / map.scale;
        let pointer = response.interact_pointer_pos().or(response.hover_pos());
        let at = pointer.map(|p| map.to_plan(p));
        let hovered = at.and_then(|p| wall_under(view, p, slack));
        let shift = match (edit.drag, at) {
            (Some((k, from)), Some(p)) => view.walls.iter().find(|w| w.index == k).map(|w| {
                let n = (w.b - w.a).perp().normalize_or_zero();
                (k, n * cm((p - from).dot(n)))
            }),
            _ => None,
        };
        for w in &view.walls {
            let colour = if Some(w.index) == view.selected_wall {
                egui::Color32::from_rgb(250, 250, 250)
            } else if hovered.is_some_and(|h| h.index == w.index) {
                egui::Color32::from_rgb(200, 200, 240)
            } else {
                egui::Color32::from_gray(160)
            };
            let width = (w.thickness * map.scale).max(2.0);
            painter.line_segment(
                [to_screen(w.a), to_screen(w.b)],
                egui::Stroke::new(width, colour),
            );
            if let Some((k, d)) = shift.filter(|(k, _)| *k == w.index) {
                let _ = k;
                painter.line_segment(
                    [to_screen(w.a + d), to_screen(w.b + d)],
                    egui::Stroke::new(width, egui::Color32::from_rgb(255, 140, 0)),
                );
            }
        }
        if let (Some(start), Some(p)) = (edit.wall_start, at) {
            painter.line_segment(
                [to_screen(start), to_screen(p)],
                egui::Stroke::new(2.0, egui::Color32::from_rgb(255, 140, 0)),
            );
        }
        if response.drag_started() && view.tool == StructureTool::Select {
            // The wall under where the press began (the pointer has moved off it by now).
            let origin = ui
                .input(|i| i.pointer.press_origin())
                .map(|p| map.to_plan(p));
            if let Some(p) = origin {
                if let Some(w) = wall_under(view, p, slack) {
                    edit.drag = Some((w.index, p));
                    commands.push(format!("structure.select={}", w.index));
                }
            }
        }
        if response.drag_stopped() {
            if let Some((k, d)) = shift.filter(|(_, d)| d.length() >= 0.01) {
                if let Some(w) = view.walls.iter().find(|w| w.index == k) {
                    let (a, b) = (w.a + d, w.b + d);
                    commands.push(format!(
                        "structure.set_wall={k},{},{},{},{}",
                        num(a.x),
                        num(a.y),
                        num(b.x),
                        num(b.y)
                    ));
                }
            }
            edit.drag = None;
        }
        if response.clicked() {
            if let Some(p) = at {
                match view.tool {
                    StructureTool::Select => {
                        if let Some(w) = hovered {
                            commands.push(format!("structure.select={}", w.index));
                        }
                    }
                    StructureTool::Wall => {
                        let p = Vec2::new(cm(p.x), cm(p.y));
                        if let Some(start) = edit.wall_start.replace(p) {
                            commands.push(format!(
                                "structure.wall={},{},{},{}",
                                num(start.x),
                                num(start.y),
                                num(p.x),
                                num(p.y)
                            ));
                        }
                    }
                    StructureTool::Door | StructureTool::Window => {
                        let word = if view.tool == StructureTool::Door {
                            "door"
                        } else {
                            "window"
                        };
                        commands.push(format!("structure.{word}_at={},{}", num(p.x), num(p.y)));
                    }
                }
            }
        }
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
    for (user, [r, g, b], at) in &view.peers {
        let colour = egui::Color32::from_rgb(*r, *g, *b);
        painter.circle_filled(to_screen(*at), 4.0, colour);
        painter.text(
            to_screen(*at) + egui::vec2(6.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
            user,
            egui::FontId::proportional(11.0),
            colour,
        );
    }
    let eye = to_screen(view.eye);
    // The view direction, 12 points long whatever the scale.
    let ahead = to_screen(view.eye + view.heading * (12.0 / map.scale));
    let red = egui::Color32::from_rgb(220, 50, 40);
    painter.line_segment([eye, ahead], egui::Stroke::new(2.0, red));
    painter.circle_filled(eye, 4.0, red);
    commands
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
        let mut edit = MinimapEdit::default();
        let mut output = ctx.run_ui(input, |ui| {
            draw(ui, &view, 240.0, &mut edit);
        });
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

    /// Runs `draw` for one frame of `events` and returns its commands.
    fn frame(
        ctx: &egui::Context,
        view: &MinimapView,
        edit: &mut MinimapEdit,
        events: Vec<egui::Event>,
    ) -> Vec<String> {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(400.0, 400.0),
            )),
            events,
            ..egui::RawInput::default()
        };
        let mut commands = Vec::new();
        let mut output = ctx.run_ui(input, |ui| commands = draw(ui, view, 240.0, edit));
        output.textures_delta.clear();
        commands
    }

    fn button(pos: egui::Pos2, pressed: bool) -> egui::Event {
        egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        }
    }

    #[test]
    fn editing_the_plan_drags_a_wall_and_draws_one_with_the_wall_tool() {
        let app = app(Vec3::new(0.6, 0.6, 1.7), 30.0);
        let mut view = MinimapView::of(&app);
        assert!(!view.walls.is_empty(), "the storey's walls");
        let ctx = egui::Context::default();
        let mut edit = MinimapEdit {
            editing: true,
            ..MinimapEdit::default()
        };
        frame(&ctx, &view, &mut edit, Vec::new());
        let map = Mapping::new(&view, edit.rect.expect("painted"), 240.0);
        // Drag the first wall 1 m across itself.
        let w = view.walls[0];
        let n = (w.b - w.a).perp().normalize();
        let from = map.to_screen((w.a + w.b) * 0.5);
        let to = map.to_screen((w.a + w.b) * 0.5 + n);
        let mut said = Vec::new();
        said.extend(frame(
            &ctx,
            &view,
            &mut edit,
            vec![egui::Event::PointerMoved(from)],
        ));
        said.extend(frame(&ctx, &view, &mut edit, vec![button(from, true)]));
        for k in 1..=5 {
            let p = from + (to - from) * (k as f32 / 5.0);
            said.extend(frame(
                &ctx,
                &view,
                &mut edit,
                vec![egui::Event::PointerMoved(p)],
            ));
        }
        said.extend(frame(&ctx, &view, &mut edit, vec![button(to, false)]));
        assert!(said.contains(&"structure.select=0".to_owned()), "{said:?}");
        let set = said
            .iter()
            .find(|c| c.starts_with("structure.set_wall=0,"))
            .unwrap_or_else(|| panic!("no move in {said:?}"));
        let v: Vec<f32> = set["structure.set_wall=0,".len()..]
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        let moved = Vec2::new(v[0], v[1]);
        assert!(
            (moved - (w.a + n)).length() < 0.05,
            "{set} for {:?}",
            w.a + n
        );
        assert!(crate::app::check_command(set).is_ok());
        // The wall tool: click, click.
        view.tool = StructureTool::Wall;
        let (p, q) = (view.min + Vec2::splat(1.0), view.min + Vec2::new(3.0, 1.0));
        let mut said = Vec::new();
        for point in [p, q] {
            let at = map.to_screen(point);
            said.extend(frame(
                &ctx,
                &view,
                &mut edit,
                vec![egui::Event::PointerMoved(at)],
            ));
            said.extend(frame(&ctx, &view, &mut edit, vec![button(at, true)]));
            said.extend(frame(&ctx, &view, &mut edit, vec![button(at, false)]));
        }
        let wall = said
            .iter()
            .find(|c| c.starts_with("structure.wall="))
            .unwrap_or_else(|| panic!("no wall in {said:?}"));
        assert!(crate::app::check_command(wall).is_ok(), "{wall}");
        // Not editing, the map asks for nothing.
        edit.editing = false;
        let at = map.to_screen(p);
        let mut said = frame(&ctx, &view, &mut edit, vec![button(at, true)]);
        said.extend(frame(&ctx, &view, &mut edit, vec![button(at, false)]));
        assert!(said.is_empty(), "{said:?}");
    }
}
