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

use glam::{Affine3A, Vec2, Vec3};
use walkedit_ecs::{Entity, StateHash, StateHasher, World};
use walkedit_engine::building::edit::{host_wall, openings_of};
use walkedit_engine::building::plan::{
    drawn_at, Opening, OpeningKind, Storey, Wall, DEFAULT_DOOR_HEAD, DEFAULT_WALL_THICKNESS,
    DEFAULT_WINDOW_HEAD, DEFAULT_WINDOW_SILL,
};
use walkedit_engine::building::{check_storey, PieceKind, PlanEdit, PortalKind};
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::geom::{Aabb, Ray};
use walkedit_engine::spatial::exclude_none;

use super::avatar::{Avatar, Viewport};
use super::behaviors::ObjectBehaviors;
use super::command::{Command, StructureItem};
use super::edit_log::{apply_operation, Chunk, EditLog, ObjectEdit, Operation, PlanChange};
use super::entities::ObjectEntities;
use super::events::Button;
use super::group::{moving_group, GroupJob};
use super::input_frame::InputFrame;
use super::links::LinkCache;
use super::notice::Notice;
use super::projection::pixel_ray;
use super::restructure::{apply_plan, forget_change, plan_change, plan_entities, PlanEntities};
use super::settings::Settings;
use super::sync_spatial::queue;
use crate::components::{CachedLinks, Parts, PlanIndex, Structure, StructureKind};
use crate::objects::Objects;

/// How near (metres) a dragged wall's offset must come to another wall's line or end to snap
/// to it.
pub const SNAP: f32 = 0.05;

/// The step a dragged wall's offset is rounded to, metres.
pub const SNAP_STEP: f32 = 0.01;

/// How near (metres) an object must be to a wall's face to hang on it when it is dragged.
pub const ON_FACE: f32 = 0.03;

/// How many halvings a refused drag step searches for the last valid pose before it.
const BISECTIONS: usize = 7;

/// A wall being dragged.
#[derive(Clone, Debug, PartialEq)]
struct WallDrag {
    /// Its storey.
    storey: usize,
    /// Its statement (index into the storey's walls).
    wall: usize,
    /// The plan when it was grabbed.
    before: Storey,
    /// The walls' and openings' entities then.
    entities_before: PlanEntities,
    /// And as the last applied pose left them.
    entities_now: PlanEntities,
    /// The point grabbed (the drag runs in its horizontal plane).
    grab: Vec3,
    /// The wall's unit normal in plan (its left, looking from its first end).
    normal: Vec2,
    /// The offset along `normal` of the pose applied now, metres.
    offset: f32,
    /// What moves with the wall, with its placement at the grab.
    dependents: Vec<(Entity, Affine3A)>,
}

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
    /// How many walls and openings were drawn in the session (each names its statement).
    pub drawn: u32,
    /// Whether this frame's `delete` was taken by a wall, door or window (the object
    /// selection's `delete` then does nothing).
    pub took_delete: bool,
    drag: Option<WallDrag>,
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
        hasher.add(&self.drawn);
        hasher.add(&self.drag.as_ref().map(|d| (d.wall, d.offset.to_bits())));
    }
}

/// The position naming the next statement drawn in the session (counted in
/// [`StructureEdit::drawn`]).
pub fn next_drawn(world: &mut World) -> walkedit_engine::scene::SourcePos {
    if !world.contains_resource::<StructureEdit>() {
        world.insert_resource(StructureEdit::default());
    }
    let edit = world.resource_mut::<StructureEdit>();
    edit.drawn += 1;
    drawn_at(edit.drawn)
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

/// The storey and statement of a wall entity.
fn wall_of(world: &World, entity: Entity) -> Option<(usize, usize)> {
    let s = world.get::<Structure>(entity)?;
    let k = world.get::<PlanIndex>(entity)?;
    (s.kind == StructureKind::Piece(PieceKind::Wall)).then_some((s.storey, k.0))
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
        edit: world.resource::<StructureEdit>().clone(),
        notice: None,
    };
    frame.edit.took_delete = false;
    for command in &input.commands {
        match command {
            Command::Structure { item, a, b } => draw(world, &mut frame, *item, *a, *b),
            Command::Delete => delete(world, &mut frame),
            _ => {}
        }
    }
    let avatar = *world.resource::<Avatar>();
    let viewport = *world.resource::<Viewport>();
    let ray_at = |pixel: Option<[f32; 2]>| pixel_ray(&avatar.camera(), viewport, pixel?);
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
        if let (Some((entity, point)), Button::Left) = (picked, click.button) {
            frame.edit.drag = begin_drag(world, entity, point);
        }
    }
    if frame.edit.drag.is_some() && input.is_held(Button::Left) {
        if let Some(ray) = ray_at(input.pointer) {
            drag_to(world, &mut frame, &ray);
        }
    }
    if !input.released.is_empty() || !input.is_held(Button::Left) {
        if let Some(drag) = frame.edit.drag.take() {
            release(world, drag);
            frame.edit.guide = None;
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

/// A one-chunk structure gesture: `edits` applied to storey `storey`'s plan, with `more`
/// nodes after the plan's; on error the notice says why and nothing changes. Returns the
/// walls' and openings' entities after.
fn commit_plan(
    world: &mut World,
    frame: &mut Frame,
    label: &str,
    storey: usize,
    edits: Vec<PlanEdit>,
    more: Vec<Operation>,
) -> Option<PlanEntities> {
    let change = plan_change(world, storey, edits)?;
    match apply_plan(world, storey, change.after.clone(), &change.entities_after) {
        Ok(_) => {
            let entities = change.entities_after.clone();
            for op in &more {
                apply_operation(world, op, false);
            }
            let mut ops = vec![Operation::Plan(Box::new(change))];
            ops.extend(more);
            world.resource_mut::<EditLog>().push(Chunk {
                label: label.to_owned(),
                ops,
                ..Chunk::default()
            });
            Some(entities)
        }
        Err(e) => {
            forget_change(world, &change);
            frame.notice = Some(format!("{label}: {}", e.message));
            None
        }
    }
}

/// `structure.wall|door|window=…` (see the module docs).
fn draw(world: &mut World, frame: &mut Frame, item: StructureItem, a: Vec2, b: Vec2) {
    let eye = world.resource::<Avatar>().pose.eye;
    let label = format!("structure.{}", item.word());
    let Some(storey) = eye_storey(world.resource::<WorldDb>(), eye) else {
        frame.notice = Some(format!("{label}: the building has no storeys"));
        return;
    };
    frame.edit.drawn += 1;
    let at = drawn_at(frame.edit.drawn);
    let plan = world.resource::<WorldDb>().scene.ast.storeys[storey].clone();
    let edit = match item {
        StructureItem::Wall => PlanEdit::AddWall(Wall {
            a,
            b,
            thickness: DEFAULT_WALL_THICKNESS,
            at,
        }),
        StructureItem::Door | StructureItem::Window => {
            let Some((wa, wb)) = onto_wall(&plan, a, b) else {
                frame.notice = Some(format!("{label}: there is no wall under that line"));
                return;
            };
            let kind = if item == StructureItem::Door {
                OpeningKind::Door {
                    head: DEFAULT_DOOR_HEAD,
                }
            } else {
                OpeningKind::Window {
                    sill: DEFAULT_WINDOW_SILL,
                    head: DEFAULT_WINDOW_HEAD,
                }
            };
            PlanEdit::AddOpening(Opening {
                a: wa,
                b: wb,
                kind,
                leaf: None,
                at,
            })
        }
    };
    let Some(entities) = commit_plan(world, frame, &label, storey, vec![edit], Vec::new()) else {
        return;
    };
    frame.edit.selected = match item {
        StructureItem::Wall => entities.walls.last().copied(),
        _ => entities.openings.last().copied(),
    };
}

/// The segment `a`–`b` put onto the centre line of the wall of `plan` it lies over (within the
/// wall's thickness of its line), if any.
fn onto_wall(plan: &Storey, a: Vec2, b: Vec2) -> Option<(Vec2, Vec2)> {
    if host_wall(plan, a, b).is_some() {
        return Some((a, b));
    }
    let mid = (a + b) * 0.5;
    let (w, _) = plan
        .walls
        .iter()
        .filter_map(|w| {
            let d = w.b - w.a;
            let t =
                ((mid - w.a).dot(d) / d.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
            let dist = (w.a + d * t - mid).length();
            (dist <= w.thickness * 0.5 + 0.05).then_some((w, dist))
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))?;
    let d = w.b - w.a;
    let onto = |p: Vec2| w.a + d * ((p - w.a).dot(d) / d.length_squared());
    Some((onto(a), onto(b)))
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
    if commit_plan(world, frame, label, s.storey, vec![edit], leaves).is_some() {
        frame.edit.selected = None;
    }
}

/// The drag of the wall `entity` grabbed at `point`, if it is a wall.
fn begin_drag(world: &World, entity: Entity, point: Vec3) -> Option<WallDrag> {
    let (storey, wall) = wall_of(world, entity)?;
    let before = world
        .resource::<WorldDb>()
        .scene
        .ast
        .storeys
        .get(storey)?
        .clone();
    let w = *before.walls.get(wall)?;
    let normal = (w.b - w.a).perp().normalize_or_zero();
    if normal == Vec2::ZERO {
        return None;
    }
    let entities = plan_entities(world, storey);
    let dependents = wall_dependents(world, entity, &w, &before, &entities);
    Some(WallDrag {
        storey,
        wall,
        before,
        entities_before: entities.clone(),
        entities_now: entities,
        grab: point,
        normal,
        offset: 0.0,
        dependents,
    })
}

/// What moves with wall `entity` (`w`, of `plan`): the objects resting on it (its links) and
/// the on-wall objects against its faces, what rests on those and their parts, and the door
/// leaves in its openings.
fn wall_dependents(
    world: &World,
    entity: Entity,
    w: &Wall,
    plan: &Storey,
    entities: &PlanEntities,
) -> Vec<(Entity, Affine3A)> {
    let objects = Objects::of_world(world);
    let behaviors = ObjectBehaviors::of_world(world);
    let (dir, normal) = {
        let d = (w.b - w.a).normalize_or_zero();
        (d, d.perp())
    };
    let len = (w.b - w.a).length();
    let half = w.thickness * 0.5;
    let mut seeds: Vec<Entity> = Vec::new();
    for (e, links) in world.query_ref::<(Entity, &CachedLinks)>() {
        if !objects.is_tangible(e) {
            continue;
        }
        if links.rests_on.contains(&entity) {
            seeds.push(e);
            continue;
        }
        let Some(bounds) = objects.bounds(e) else {
            continue;
        };
        if bounds.min.z < plan.z - 0.01 || bounds.min.z > plan.z + plan.height {
            continue;
        }
        let (along, across) = plan_interval(&bounds, w.a, dir, normal);
        let on_face = (across.0 - half).abs() <= ON_FACE || (across.1 + half).abs() <= ON_FACE;
        let within = along.0 >= -ON_FACE && along.1 <= len + ON_FACE;
        if on_face && within && behaviors.of(e).associations.iter().any(|a| a == "on-wall") {
            seeds.push(e);
        }
    }
    for &o in &openings_of(plan, entities_wall_index(entities, entity)) {
        if let Some(&opening) = entities.openings.get(o) {
            seeds.extend(objects.parts(opening).iter().copied());
        }
    }
    seeds.sort_unstable();
    seeds.dedup();
    let mut links = LinkCache::new(world);
    let group = moving_group(&GroupJob::default(), &mut links, &seeds, true);
    group
        .into_iter()
        .filter_map(|e| Some((e, objects.placement(e)?)))
        .collect()
}

/// The statement index of wall `entity` among `entities`' walls (past the end if absent).
fn entities_wall_index(entities: &PlanEntities, entity: Entity) -> usize {
    entities
        .walls
        .iter()
        .position(|&e| e == entity)
        .unwrap_or(usize::MAX)
}

/// The extent of `bounds` along a wall line (from `origin` along `dir`) and across it (along
/// `normal`), each as (min, max).
fn plan_interval(bounds: &Aabb, origin: Vec2, dir: Vec2, normal: Vec2) -> ((f32, f32), (f32, f32)) {
    let corners = [
        Vec2::new(bounds.min.x, bounds.min.y),
        Vec2::new(bounds.max.x, bounds.min.y),
        Vec2::new(bounds.min.x, bounds.max.y),
        Vec2::new(bounds.max.x, bounds.max.y),
    ];
    let span = |axis: Vec2| {
        corners.iter().fold((f32::MAX, f32::MIN), |(lo, hi), &c| {
            let v = (c - origin).dot(axis);
            (lo.min(v), hi.max(v))
        })
    };
    (span(dir), span(normal))
}

/// The offset the pointer ray asks of the drag, snapped (1 cm, other walls' lines and ends),
/// and the guide line snapped to.
fn wanted_offset(drag: &WallDrag, ray: &Ray) -> Option<(f32, Option<[Vec3; 2]>)> {
    let dz = ray.direction.z;
    if dz.abs() <= 1e-6 {
        return None;
    }
    let t = (drag.grab.z - ray.origin.z) / dz;
    if t <= 0.0 {
        return None;
    }
    let q = ray.at(t).truncate();
    let raw = (q - drag.grab.truncate()).dot(drag.normal);
    let mut offset = (raw / SNAP_STEP).round() * SNAP_STEP;
    let w = drag.before.walls[drag.wall];
    let z = drag.grab.z;
    let mut best: Option<(f32, f32, [Vec3; 2])> = None;
    let dir = (w.b - w.a).normalize_or_zero();
    for (i, other) in drag.before.walls.iter().enumerate() {
        if i == drag.wall {
            continue;
        }
        let od = (other.b - other.a).normalize_or_zero();
        let mut candidates: Vec<(f32, [Vec2; 2])> = Vec::new();
        if od.perp_dot(dir).abs() <= 1e-3 {
            candidates.push(((other.a - w.a).dot(drag.normal), [other.a, other.b]));
        }
        for end in [other.a, other.b] {
            let c = (end - w.a).dot(drag.normal);
            if c.abs() > 1e-4 {
                candidates.push((c, [end, end + dir * (w.b - w.a).length()]));
            }
        }
        for (c, line) in candidates {
            let gap = (c - raw).abs();
            if gap <= SNAP && best.is_none_or(|(g, _, _)| gap < g) {
                best = Some((gap, c, [line[0].extend(z), line[1].extend(z)]));
            }
        }
    }
    let guide = best.map(|(_, c, line)| {
        offset = c;
        line
    });
    Some((offset, guide))
}

/// The plan with the dragged wall at `offset`.
fn moved_plan(drag: &WallDrag, offset: f32) -> Storey {
    let w = drag.before.walls[drag.wall];
    let shift = drag.normal * offset;
    PlanEdit::MoveWall {
        wall: drag.wall,
        a: w.a + shift,
        b: w.b + shift,
    }
    .apply(&drag.before)
}

/// The furthest the dragged wall may go from its current offset towards `wanted` without
/// cutting through an object that does not move with it (collision checking on).
fn furniture_limit(world: &World, drag: &WallDrag, wanted: f32) -> (f32, Option<String>) {
    let objects = Objects::of_world(world);
    let w = drag.before.walls[drag.wall];
    let dir = (w.b - w.a).normalize_or_zero();
    let len = (w.b - w.a).length();
    let half = w.thickness * 0.5;
    let (lo, hi) = (drag.offset.min(wanted), drag.offset.max(wanted));
    let (z0, z1) = (drag.before.z, drag.before.z + drag.before.height);
    let mut limit = wanted;
    let mut blocker = None;
    for e in objects.iter() {
        if !objects.is_tangible(e) || drag.dependents.iter().any(|(d, _)| *d == e) {
            continue;
        }
        let Some(bounds) = objects.bounds(e) else {
            continue;
        };
        if bounds.max.z <= z0 + 1e-3 || bounds.min.z >= z1 {
            continue;
        }
        let (along, across) = plan_interval(&bounds, w.a, dir, drag.normal);
        if along.1 <= 1e-3 || along.0 >= len - 1e-3 {
            continue;
        }
        // The band the wall's body sweeps between the two offsets.
        if across.1 <= lo - half + 1e-3 || across.0 >= hi + half - 1e-3 {
            continue;
        }
        let stop = if wanted >= drag.offset {
            across.0 - half - 1e-3
        } else {
            across.1 + half + 1e-3
        };
        let nearer = if wanted >= drag.offset {
            stop < limit
        } else {
            stop > limit
        };
        if nearer {
            limit = stop;
            blocker = Some(objects.name(e).to_owned());
        }
    }
    if wanted >= drag.offset {
        limit = limit.max(drag.offset);
    } else {
        limit = limit.min(drag.offset);
    }
    (limit, blocker)
}

/// The furthest the dragged wall's centre line may sweep from its current offset towards
/// `wanted` without passing over a flight of stairs, a hole or an elevator shaft of its storey
/// (it stops on the near edge), and what it stopped at.
fn void_limit(db: &WorldDb, drag: &WallDrag, wanted: f32) -> (f32, Option<&'static str>) {
    let plan = &drag.before;
    let w = plan.walls[drag.wall];
    let dir = (w.b - w.a).normalize_or_zero();
    let len = (w.b - w.a).length();
    let mut voids: Vec<(Aabb, &'static str)> = Vec::new();
    let flat = |r: &walkedit_engine::building::plan::Rect| {
        Aabb::from_corners(r.min.extend(0.0), r.max.extend(0.0))
    };
    voids.extend(plan.stairs.iter().map(|t| (flat(&t.rect), "stairs")));
    voids.extend(plan.holes.iter().map(|h| (flat(h), "hole")));
    for other in &db.scene.ast.storeys {
        for e in &other.elevators {
            let lo = e.stops.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = e.stops.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            if plan.z > lo + 1e-3 && plan.z <= hi + 1e-3 {
                voids.push((flat(&e.rect), "elevator shaft"));
            }
        }
    }
    const EPS: f32 = 1e-3;
    let mut limit = wanted;
    let mut what = None;
    for (r, name) in voids {
        let (along, across) = plan_interval(&r, w.a, dir, drag.normal);
        if along.1 <= EPS || along.0 >= len - EPS || across.1 - across.0 <= 2.0 * EPS {
            continue;
        }
        if wanted > drag.offset && across.0 >= drag.offset - EPS && across.0 < limit {
            limit = across.0;
            what = Some(name);
        }
        if wanted < drag.offset && across.1 <= drag.offset + EPS && across.1 > limit {
            limit = across.1;
            what = Some(name);
        }
    }
    (limit, what)
}

/// One frame of a wall drag: towards the offset the pointer asks, as far as the plan and (with
/// collision on) the furniture allow.
fn drag_to(world: &mut World, frame: &mut Frame, ray: &Ray) {
    let Some(drag) = frame.edit.drag.clone() else {
        return;
    };
    let Some((mut wanted, guide)) = wanted_offset(&drag, ray) else {
        return;
    };
    frame.edit.guide = guide;
    let (limit, void) = void_limit(world.resource::<WorldDb>(), &drag, wanted);
    if let Some(what) = void {
        frame.notice = Some(format!("the wall stops: it would cross the {what}"));
        wanted = limit;
    }
    if world.resource::<Settings>().collision {
        let (limit, blocker) = furniture_limit(world, &drag, wanted);
        if let Some(name) = blocker {
            frame.notice = Some(format!("the wall stops at {name}"));
            wanted = limit;
        }
    }
    if wanted == drag.offset {
        return;
    }
    let mut drag = drag;
    let target = match apply_plan(
        world,
        drag.storey,
        moved_plan(&drag, wanted),
        &drag.entities_now,
    ) {
        Ok((_, entities)) => {
            drag.entities_now = entities;
            Some(wanted)
        }
        Err(e) => {
            frame.notice = Some(format!("the wall stops: {}", e.message));
            // The last valid pose on the way: halve the step until it builds.
            let (mut good, mut bad) = (drag.offset, wanted);
            let mut found = None;
            for _ in 0..BISECTIONS {
                let mid = ((good + bad) * 0.5 / SNAP_STEP).round() * SNAP_STEP;
                if mid == good || mid == bad {
                    break;
                }
                let plan = moved_plan(&drag, mid);
                let storeys = {
                    let mut s = world.resource::<WorldDb>().scene.ast.storeys.clone();
                    s[drag.storey] = plan;
                    s
                };
                if check_storey(&storeys, drag.storey).is_ok() {
                    good = mid;
                    found = Some(mid);
                } else {
                    bad = mid;
                }
            }
            found.and_then(|offset| {
                apply_plan(
                    world,
                    drag.storey,
                    moved_plan(&drag, offset),
                    &drag.entities_now,
                )
                .ok()
                .map(|(_, entities)| {
                    drag.entities_now = entities;
                    offset
                })
            })
        }
    };
    if let Some(offset) = target {
        drag.offset = offset;
        let shift = Affine3A::from_translation((drag.normal * offset).extend(0.0));
        for &(e, grab) in &drag.dependents {
            queue(world, e, shift * grab);
        }
    }
    frame.edit.drag = Some(drag);
}

/// The release of a wall drag: the plan edit and the moves of what went with the wall, one
/// chunk (nothing when the wall did not move).
fn release(world: &mut World, drag: WallDrag) {
    if drag.offset == 0.0 {
        return;
    }
    let after = world.resource::<WorldDb>().scene.ast.storeys[drag.storey].clone();
    let w = after.walls[drag.wall];
    let shift = Affine3A::from_translation((drag.normal * drag.offset).extend(0.0));
    let mut ops = vec![Operation::Plan(Box::new(PlanChange {
        storey: drag.storey,
        edits: vec![PlanEdit::MoveWall {
            wall: drag.wall,
            a: w.a,
            b: w.b,
        }],
        before: drag.before,
        after,
        entities_before: drag.entities_before,
        entities_after: drag.entities_now,
    }))];
    let links = LinkCache::new(world);
    for &(e, grab) in &drag.dependents {
        let l = links.links(e);
        ops.push(Operation::Transform(ObjectEdit {
            object: e,
            before: grab,
            after: shift * grab,
            links_before: l.clone(),
            links_after: l,
        }));
    }
    world.resource_mut::<EditLog>().push(Chunk {
        label: "structure.move".to_owned(),
        ops,
        ..Chunk::default()
    });
}
