//! The `structure` system (thesis §5.1; DESIGN §3, after `drag`): live structure editing —
//! selecting walls, doors, windows and stairs, dragging a wall across the plan, drawing walls
//! and cutting doors and windows, and deleting them, each an undoable gesture.
//!
//! # Gestures
//! - **Select**: shift-click on a wall, a door or window opening or a flight of stairs selects
//!   it ([`StructureEdit::selected`]; the object selection is cleared by `pick`), while shift is
//!   held the one under the pointer is the hover ([`StructureEdit::hover`]); shift-click on an
//!   object or on nothing lets go of it.
//! - **Move a wall**: shift-drag on a wall moves it across itself, on the plan, in the
//!   horizontal plane of the point grabbed. The walls joined to its ends stretch, its openings
//!   (and their door leaves) and what hangs on it go with it ([`PlanEdit::MoveWall`]); the
//!   objects standing on the floor stay. The offset snaps to 1 cm, and to the lines and ends of
//!   the storey's other walls within [`SNAP`] (the line snapped to is shown,
//!   [`StructureEdit::guide`]). Every frame the storey is rebuilt ([`apply_plan`]). A pose the
//!   plan checks refuse (a wall into a stairwell, across another wall) is not taken: the wall
//!   stops at the last valid pose found on the way, and the [`Notice`] says why; with
//!   `option.collision=on` it stops at furniture too. The release commits the plan edit and the
//!   moves of what went with the wall as one chunk.
//! - **Draw**: `structure.wall=<x1>,<y1>,<x2>,<y2>` draws a wall on the eye's storey,
//!   `structure.door=…` and `structure.window=…` cut an opening into the wall under that line
//!   (its ends are put on the wall's centre line; default heights).
//! - **Delete**: `delete` with a wall, door or window selected deletes it (a wall with its
//!   openings; a door's leaf is stowed with it).

use glam::{Vec2, Vec3};
use walkedit_ecs::{Entity, StateHash, StateHasher, World};
use walkedit_engine::building::edit::openings_of;
use walkedit_engine::building::{PieceKind, PlanEdit, PortalKind};
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::geom::Ray;
use walkedit_engine::spatial::exclude_none;

use super::avatar::{Avatar, Viewport};
use super::command::{Command, StructureItem, StructureTool};
use super::edit_log::Operation;
use super::entities::ObjectEntities;
use super::events::{Button, Mods};
use super::input_frame::InputFrame;
use super::notice::Notice;
use super::projection::pixel_ray;
use super::restructure::{commit_plan, plan_entities};
use super::structure_drag::{drag_to, release, StructureDrag};
use super::structure_tools::{cut_at, draw, floor_point, set_wall, snap_point};
use crate::components::{Parts, PlanIndex, Structure, StructureKind};

/// Live structure editing's state (resource): the selected and hovered wall, opening or
/// stairs, the wall being dragged and the snap line shown.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StructureEdit {
    /// The selected wall, door, window or stairs.
    pub selected: Option<Entity>,
    /// The wall, door, window or stairs under the pointer while shift is held.
    pub hover: Option<Entity>,
    /// The line the dragged wall snapped to (world points), while it does.
    pub guide: Option<[Vec3; 2]>,
    /// Whether this frame's `delete` was taken by a wall, door or window (the object
    /// selection's `delete` then does nothing).
    pub took_delete: bool,
    /// The stages of the last rebuild and their seconds (for the figures; not state).
    pub stages: Vec<(&'static str, f64)>,
    /// What a plain click does.
    pub tool: StructureTool,
    /// The wall tool's first click (the start of the wall it draws next), plan metres.
    pub wall_start: Option<Vec2>,
    drag: Option<(StructureDrag, Button, Option<[f32; 2]>)>,
}

impl StructureEdit {
    /// Whether a wall is being dragged.
    #[must_use]
    pub fn dragging(&self) -> bool {
        self.drag.is_some()
    }
}

impl StateHash for StructureEdit {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.selected);
        hasher.add(&self.drag.is_some());
        hasher.add(&self.tool.word());
        hasher.add(&self.wall_start.map(|p| [p.x.to_bits(), p.y.to_bits()]));
    }
}

/// The storey the eye is on: the highest floor at or below it (the lowest storey when the eye
/// is below every floor).
#[must_use]
pub fn eye_storey(db: &WorldDb, eye: Vec3) -> Option<usize> {
    let storeys = &db.scene.ast.storeys;
    let below = storeys
        .iter()
        .enumerate()
        .filter(|(_, s)| s.z <= eye.z)
        .max_by(|a, b| a.1.z.total_cmp(&b.1.z).then(b.0.cmp(&a.0)))
        .map(|(i, _)| i);
    below.or_else(|| {
        storeys
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.z.total_cmp(&b.1.z))
            .map(|(i, _)| i)
    })
}

/// Where `ray` meets the convex planar `polygon` (its parameter), if it does.
fn ray_polygon(ray: &Ray, polygon: &[Vec3]) -> Option<f32> {
    if polygon.len() < 3 {
        return None;
    }
    let normal = (polygon[1] - polygon[0]).cross(polygon[2] - polygon[0]);
    let denom = ray.direction.dot(normal);
    if denom.abs() <= 1e-9 {
        return None;
    }
    let t = (polygon[0] - ray.origin).dot(normal) / denom;
    if t <= 0.0 {
        return None;
    }
    let x = ray.origin + ray.direction * t;
    let n = polygon.len();
    let inside = (0..n).all(|i| {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        (b - a).cross(x - a).dot(normal) >= 0.0
    });
    inside.then_some(t)
}

/// The wall, opening or stairs `ray` meets first, with the point, if no object is nearer.
#[must_use]
pub fn pick_structure(world: &World, ray: &Ray) -> Option<(Entity, Vec3)> {
    let db = world.resource::<WorldDb>();
    let entities = world.resource::<ObjectEntities>();
    let hit = db.spatial.first_hit(ray, f32::MAX, &exclude_none);
    let t_hit = hit.map_or(f32::MAX, |h| h.t);
    // An opening is picked through its hole: the nearest door or window portal before the hit.
    let opening = db
        .cells
        .portals
        .iter()
        .filter(|p| matches!(p.kind, PortalKind::Door | PortalKind::Window))
        .filter_map(|p| Some((ray_polygon(ray, &p.polygon)?, p.at)))
        .filter(|(t, _)| *t < t_hit)
        .min_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((t, at)) = opening {
        let (storey, k) = db
            .scene
            .ast
            .storeys
            .iter()
            .enumerate()
            .find_map(|(s, plan)| Some((s, plan.openings.iter().position(|o| o.at == at)?)))?;
        let entity = *plan_entities(world, storey).openings.get(k)?;
        return Some((entity, ray.at(t)));
    }
    let hit = hit?;
    match ProbeTarget::from_id(hit.id) {
        ProbeTarget::Structure(i) => {
            let kind = db.structure.pieces.get(i)?.kind;
            matches!(kind, PieceKind::Wall | PieceKind::Stairs)
                .then(|| entities.of_target(ProbeTarget::Structure(i)))
                .flatten()
                .map(|e| (e, hit.point))
        }
        _ => None,
    }
}

/// Everything the system changes, taken out of the world for the frame.
struct Frame {
    edit: StructureEdit,
    notice: Option<String>,
}

/// The `structure` system (see the module docs).
pub fn structure_system(world: &mut World) {
    let input = world.resource::<InputFrame>().clone();
    let mut frame = Frame {
        // Taken for the frame (the drag holds the storey's plan), put back at the end.
        edit: std::mem::take(world.resource_mut::<StructureEdit>()),
        notice: None,
    };
    frame.edit.took_delete = false;
    let avatar = *world.resource::<Avatar>();
    let viewport = *world.resource::<Viewport>();
    let ray_at = |pixel: Option<[f32; 2]>| pixel_ray(&avatar.camera(), viewport, pixel?);
    let storey = eye_storey(world.resource::<WorldDb>(), avatar.pose.eye);
    // An undo or redo during a drag first ends it: it is the gesture the undo takes back.
    let undoes = input
        .commands
        .iter()
        .any(|c| matches!(c, Command::Undo | Command::Redo));
    if undoes {
        if let Some((drag, _, _)) = frame.edit.drag.take() {
            release(world, drag);
            frame.edit.guide = None;
        }
    }
    for command in &input.commands {
        let done = match (command, storey) {
            (Command::Delete, _) => {
                delete(world, &mut frame);
                Ok(None)
            }
            (Command::Tool(tool), _) => {
                frame.edit.tool = *tool;
                frame.edit.wall_start = None;
                Ok(None)
            }
            // Escape: nothing selected, no tool.
            (Command::ClearSelection, _) => {
                frame.edit.tool = StructureTool::Select;
                frame.edit.wall_start = None;
                frame.edit.selected = None;
                Ok(None)
            }
            (Command::Structure { item, a, b }, Some(s)) => draw(world, s, *item, *a, *b),
            (Command::CutAt { item, at }, Some(s)) => cut_at(world, s, *item, *at),
            (Command::SetWall { wall, a, b }, Some(s)) => {
                set_wall(world, s, *wall, *a, *b).map(|()| None)
            }
            (Command::SelectWall(k), Some(s)) => match plan_entities(world, s).walls.get(*k) {
                Some(&e) => Ok(Some(e)),
                None => Err(format!("{command}: the storey has no wall {k}")),
            },
            (
                Command::Structure { .. }
                | Command::CutAt { .. }
                | Command::SetWall { .. }
                | Command::SelectWall(_),
                None,
            ) => Err(format!("{command}: the building has no storeys")),
            _ => Ok(None),
        };
        match done {
            Ok(Some(e)) => frame.edit.selected = Some(e),
            Ok(None) => {}
            Err(e) => frame.notice = Some(e),
        }
    }
    // A tool's plain click.
    for click in &input.pressed {
        if click.button != Button::Left || click.mods != Mods::NONE {
            continue;
        }
        let (Some(s), Some(ray)) = (storey, ray_at(click.pointer)) else {
            continue;
        };
        let done = match frame.edit.tool {
            StructureTool::Select => Ok(None),
            StructureTool::Wall => match floor_point(world.resource::<WorldDb>(), s, &ray) {
                None => Ok(None),
                Some(q) => {
                    let plan = &world.resource::<WorldDb>().scene.ast.storeys[s];
                    let (p, _) = snap_point(plan, q, frame.edit.wall_start);
                    match frame.edit.wall_start.replace(p) {
                        None => Ok(None),
                        Some(start) if (p - start).length() < 0.05 => {
                            frame.edit.wall_start = Some(start);
                            Ok(None)
                        }
                        Some(start) => draw(world, s, StructureItem::Wall, start, p),
                    }
                }
            },
            StructureTool::Door | StructureTool::Window => {
                let item = if frame.edit.tool == StructureTool::Door {
                    StructureItem::Door
                } else {
                    StructureItem::Window
                };
                match pick_structure(world, &ray) {
                    Some((e, point))
                        if world.get::<Structure>(e).map(|s| s.kind)
                            == Some(StructureKind::Piece(PieceKind::Wall)) =>
                    {
                        cut_at(world, s, item, point.truncate())
                    }
                    _ => Err(format!(
                        "the {} tool: click on a wall to cut a {} into it",
                        item.word(),
                        item.word()
                    )),
                }
            }
        };
        match done {
            Ok(Some(e)) => frame.edit.selected = Some(e),
            Ok(None) => {}
            Err(e) => frame.notice = Some(e),
        }
    }
    // The wall tool's line from its start to the pointer.
    if let (StructureTool::Wall, Some(start), Some(s)) =
        (frame.edit.tool, frame.edit.wall_start, storey)
    {
        let db = world.resource::<WorldDb>();
        if let Some(q) = ray_at(input.pointer).and_then(|r| floor_point(db, s, &r)) {
            let plan = &db.scene.ast.storeys[s];
            let (p, _) = snap_point(plan, q, Some(start));
            let z = plan.z + 0.01;
            frame.edit.guide = Some([start.extend(z), p.extend(z)]);
        }
    }
    for click in &input.pressed {
        let selects = matches!(click.button, Button::Left | Button::Middle) && click.mods.shift;
        if !selects {
            continue;
        }
        if click.hit.is_some() {
            frame.edit.selected = None;
            continue;
        }
        let picked = ray_at(click.pointer).and_then(|r| pick_structure(world, &r));
        frame.edit.selected = picked.map(|(e, _)| e);
        if let Some((entity, point)) = picked {
            frame.edit.drag = StructureDrag::begin(world, entity, point, click.button)
                .map(|d| (d, click.button, click.pointer));
        }
    }
    if let Some((mut drag, button, pressed_at)) = frame.edit.drag.take() {
        // Not stepped until the pointer leaves where it pressed (a click moves nothing).
        let moved = input.pointer != pressed_at;
        if input.is_held(button) && moved {
            if let Some(ray) = ray_at(input.pointer) {
                let done = drag_to(world, &mut drag, &ray);
                frame.edit.guide = done.guide;
                if let Some(stages) = done.stages {
                    frame.edit.stages = stages;
                }
                if done.notice.is_some() {
                    frame.notice = done.notice;
                }
            }
        }
        let released = input.released.iter().any(|c| c.button == button);
        if released || !input.is_held(button) {
            release(world, drag);
            frame.edit.guide = None;
        } else {
            let pressed_at = if moved { None } else { pressed_at };
            frame.edit.drag = Some((drag, button, pressed_at));
        }
    }
    frame.edit.hover = if input.mods.shift {
        ray_at(input.pointer)
            .and_then(|r| pick_structure(world, &r))
            .map(|(e, _)| e)
    } else {
        None
    };
    let alive = |e: &Entity| world.get::<Structure>(*e).is_some();
    if !frame.edit.selected.as_ref().is_some_and(alive) {
        frame.edit.selected = None;
    }
    *world.resource_mut::<StructureEdit>() = frame.edit;
    if let Some(message) = frame.notice {
        world.resource_mut::<Notice>().0 = Some(message);
    }
}

/// `delete` with structure selected (see the module docs).
fn delete(world: &mut World, frame: &mut Frame) {
    let Some(entity) = frame.edit.selected else {
        return;
    };
    frame.edit.took_delete = true;
    let (Some(s), Some(k)) = (
        world.get::<Structure>(entity).copied(),
        world.get::<PlanIndex>(entity).copied(),
    ) else {
        return;
    };
    let plan = world.resource::<WorldDb>().scene.ast.storeys[s.storey].clone();
    let (edit, openings, label) = match s.kind {
        StructureKind::Piece(PieceKind::Wall) => (
            PlanEdit::DeleteWall(k.0),
            openings_of(&plan, k.0),
            "structure.delete_wall",
        ),
        StructureKind::Door | StructureKind::Window => (
            PlanEdit::DeleteOpening(k.0),
            vec![k.0],
            "structure.delete_opening",
        ),
        StructureKind::Piece(_) => {
            frame.notice = Some("delete: stairs cannot be deleted".to_owned());
            return;
        }
    };
    // The leaves of the doors deleted go with them (stowed, so undo brings them back).
    let entities = plan_entities(world, s.storey);
    let leaves: Vec<Operation> = openings
        .iter()
        .filter_map(|&o| entities.openings.get(o))
        .flat_map(|&o| {
            world
                .get::<Parts>(o)
                .map(|p| p.0.clone())
                .unwrap_or_default()
        })
        .map(|leaf| Operation::Delete {
            object: leaf,
            links_before: crate::association::Links::none(),
            links_after: crate::association::Links::none(),
        })
        .collect();
    match commit_plan(world, label, s.storey, vec![edit], leaves) {
        Ok(_) => frame.edit.selected = None,
        Err(e) => frame.notice = Some(e),
    }
}
