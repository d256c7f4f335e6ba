//! Dragging structure (thesis §5.1), the `structure` system's gesture: a wall moved across
//! itself, one of its ends moved, the wall turned about its middle, or a door or window slid
//! along its wall — rebuilt every frame, stopped at the last valid pose.
//!
//! # Grips
//! The press decides the grip ([`Grip`]): shift+left on a wall within [`END_REACH`] of an end
//! moves that end, elsewhere moves the wall across itself; shift+middle on a wall turns it about
//! its middle; shift+left on a door or window slides it along its wall. The pointer is read in
//! the horizontal plane of the point grabbed. What the grip asks is snapped: offsets and slides
//! to [`SNAP_STEP`], a moved wall to the lines and ends of the storey's other walls, a moved end
//! to other walls' ends and lines and to right angles, a turn to whole degrees and to right
//! angles — each within [`SNAP`] (or [`SNAP_DEGREES`]); the line snapped to is the guide the
//! frame shows. An opening stops at its wall's ends and at the other openings on it.
//!
//! # Validity
//! Each frame the plan at the asked pose is built ([`apply_plan`], the loader's checks). A wall
//! moved across itself stops on the near edge of a flight of stairs, a hole or a shaft it would
//! sweep over, and with `option.collision=on` at the first object in its way that does not move
//! with it. A pose the checks refuse is not taken: the pose halfway back is tried, up to
//! [`BISECTIONS`] times, and the last one that builds is taken; the notice says why. Everything
//! is a function of the pose at the grab, so moving the pointer back restores it exactly.
//!
//! # What moves with it
//! The objects resting on the wall (its links), the on-wall objects against its faces and what
//! rests on them, and the door leaves of its openings go with the wall by the plan motion of its
//! centre line (about its fixed end when an end moves); a slid door's leaf goes with it.

use glam::{Affine3A, Vec2, Vec3};
use walkedit_ecs::{Entity, World};
use walkedit_engine::building::edit::{closest, openings_of, JOIN};
use walkedit_engine::building::plan::{Rect, Storey, Wall};
use walkedit_engine::building::{check_storey, Openness, PieceKind, PlanEdit};
use walkedit_engine::database::WorldDb;
use walkedit_engine::geom::{Aabb, Ray};

use super::behaviors::ObjectBehaviors;
use super::edit_log::{Chunk, EditLog, ObjectEdit, Operation, PlanChange};
use super::events::Button;
use super::group::{moving_group, GroupJob};
use super::links::LinkCache;
use super::restructure::{apply_plan, plan_entities, plan_motion, PlanEntities};
use super::settings::Settings;
use super::sync_spatial::queue;
use crate::components::{CachedLinks, PlanIndex, Structure, StructureKind};
use crate::objects::Objects;

/// How near (metres) a dragged wall's offset, or a moved end, must come to another wall's line
/// or end to snap to it.
pub const SNAP: f32 = 0.05;

/// The step offsets, slides and moved ends are rounded to, metres.
pub const SNAP_STEP: f32 = 0.01;

/// How near (degrees) a turned or moved wall must come to a right angle to snap to it.
pub const SNAP_DEGREES: f32 = 3.0;

/// How near (metres) an object must be to a wall's face to hang on it when it is dragged.
pub const ON_FACE: f32 = 0.03;

/// How near (metres, and at most a quarter of the wall) to an end a press grips that end.
pub const END_REACH: f32 = 0.4;

/// How many halvings a refused step searches for the last valid pose before it.
const BISECTIONS: usize = 7;

/// What the notice says when a pose would join two rooms or open one to the outdoors.
const OPENS: &str = "the wall stops: it would join two rooms or open one to the outside";

/// What a drag holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grip {
    /// The wall, moved across itself.
    Across,
    /// One end of the wall (its second end when `second`), the other staying.
    End {
        /// Whether it is the wall's second end.
        second: bool,
    },
    /// The wall, turned about its middle.
    Turn,
    /// Opening `opening` of the storey, slid along its wall.
    Slide {
        /// The opening (index into the storey's openings).
        opening: usize,
    },
}

/// A drag of structure in progress.
#[derive(Clone, Debug, PartialEq)]
pub struct StructureDrag {
    /// The storey.
    storey: usize,
    /// The wall dragged, or the slid opening's wall.
    wall: usize,
    /// What is held.
    grip: Grip,
    /// The plan at the grab.
    before: Storey,
    /// The walls' and openings' entities then.
    entities_before: PlanEntities,
    /// And as the pose applied now left them.
    entities_now: PlanEntities,
    /// The point grabbed (the drag runs in its horizontal plane).
    grab: Vec3,
    /// The pose at the grab: the offset across, the end's position, the turn (radians) or the
    /// slide (metres) — the first coordinate unless the end is held.
    start: Vec2,
    /// The pose applied now.
    value: Vec2,
    /// What moves with it, with its placement at the grab.
    dependents: Vec<(Entity, Affine3A)>,
    /// How the storey's rooms stood at the grab: a drag never joins two rooms or opens one to
    /// the outdoors.
    openness: Openness,
}

/// The wall `w`'s unit direction and left normal.
fn frame_of(w: &Wall) -> (Vec2, Vec2) {
    let d = (w.b - w.a).normalize_or_zero();
    (d, d.perp())
}

/// The extent of `bounds` along a wall line (from `origin` along `dir`) and across it (along
/// `normal`), each as (min, max).
#[must_use]
pub fn plan_interval(
    bounds: &Aabb,
    origin: Vec2,
    dir: Vec2,
    normal: Vec2,
) -> ((f32, f32), (f32, f32)) {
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

/// Rounds to [`SNAP_STEP`].
fn step(v: f32) -> f32 {
    (v / SNAP_STEP).round() * SNAP_STEP
}

/// `v` turned onto the nearest right angle of the plan axes when within [`SNAP_DEGREES`].
fn right_angle(v: Vec2) -> Option<Vec2> {
    let angle = v.to_angle();
    let quarter = std::f32::consts::FRAC_PI_2;
    let snapped = (angle / quarter).round() * quarter;
    ((angle - snapped).abs().to_degrees() <= SNAP_DEGREES && (angle - snapped).abs() > 1e-7)
        .then(|| Vec2::from_angle(snapped) * v.length())
}

impl StructureDrag {
    /// The drag a press of `button` on `entity` at `point` starts, if it grips anything.
    #[must_use]
    pub fn begin(world: &World, entity: Entity, point: Vec3, button: Button) -> Option<Self> {
        let s = *world.get::<Structure>(entity)?;
        let k = world.get::<PlanIndex>(entity)?.0;
        let before = world
            .resource::<WorldDb>()
            .scene
            .ast
            .storeys
            .get(s.storey)?
            .clone();
        let entities = plan_entities(world, s.storey);
        let (wall, grip, dependents) = match s.kind {
            StructureKind::Piece(PieceKind::Wall) => {
                let w = *before.walls.get(k)?;
                let len = (w.b - w.a).length();
                if len <= JOIN {
                    return None;
                }
                let (dir, _) = frame_of(&w);
                let along = (point.truncate() - w.a).dot(dir);
                let reach = END_REACH.min(len * 0.25);
                let grip = match button {
                    Button::Middle => Grip::Turn,
                    _ if along <= reach => Grip::End { second: false },
                    _ if along >= len - reach => Grip::End { second: true },
                    _ => Grip::Across,
                };
                (
                    k,
                    grip,
                    wall_dependents(world, entity, k, &before, &entities),
                )
            }
            StructureKind::Door | StructureKind::Window if button == Button::Left => {
                let o = before.openings.get(k)?;
                let wall = walkedit_engine::building::edit::host_wall(&before, o.a, o.b)?;
                let leaves = Objects::of_world(world).parts(entity).to_vec();
                let objects = Objects::of_world(world);
                let dependents = leaves
                    .into_iter()
                    .filter_map(|e| Some((e, objects.placement(e)?)))
                    .collect();
                (wall, Grip::Slide { opening: k }, dependents)
            }
            _ => return None,
        };
        let w = before.walls[wall];
        let start = match grip {
            Grip::End { second } => {
                if second {
                    w.b
                } else {
                    w.a
                }
            }
            _ => Vec2::ZERO,
        };
        let openness = Openness::of_graph(&world.resource::<WorldDb>().cells, s.storey);
        Some(Self {
            openness,
            storey: s.storey,
            wall,
            grip,
            before,
            entities_before: entities.clone(),
            entities_now: entities,
            grab: point,
            start,
            value: start,
            dependents,
        })
    }

    /// What is held.
    #[must_use]
    pub fn grip(&self) -> Grip {
        self.grip
    }

    /// The plan edit of pose `value`.
    fn edit(&self, value: Vec2) -> PlanEdit {
        let w = self.before.walls[self.wall];
        let (dir, normal) = frame_of(&w);
        match self.grip {
            Grip::Across => PlanEdit::MoveWall {
                wall: self.wall,
                a: w.a + normal * value.x,
                b: w.b + normal * value.x,
            },
            Grip::End { second } => PlanEdit::MoveWall {
                wall: self.wall,
                a: if second { w.a } else { value },
                b: if second { value } else { w.b },
            },
            Grip::Turn => {
                let mid = (w.a + w.b) * 0.5;
                let half = Vec2::from_angle(value.x).rotate(w.b - mid);
                PlanEdit::MoveWall {
                    wall: self.wall,
                    a: mid - half,
                    b: mid + half,
                }
            }
            Grip::Slide { opening } => {
                let o = self.before.openings[opening];
                PlanEdit::MoveOpening {
                    opening,
                    a: o.a + dir * value.x,
                    b: o.b + dir * value.x,
                }
            }
        }
    }

    /// The motion of what goes with it at pose `value`.
    fn motion(&self, value: Vec2) -> Affine3A {
        let w = self.before.walls[self.wall];
        match (self.grip, self.edit(value)) {
            (Grip::End { second: true }, PlanEdit::MoveWall { b, .. }) => {
                plan_motion((w.a, w.b), (w.a, b))
            }
            (Grip::End { second: false }, PlanEdit::MoveWall { a, .. }) => {
                plan_motion((w.b, w.a), (w.b, a))
            }
            (_, PlanEdit::MoveWall { a, b, .. }) => plan_motion((w.a, w.b), (a, b)),
            (_, PlanEdit::MoveOpening { opening, a, b }) => {
                let o = self.before.openings[opening];
                plan_motion((o.a, o.b), (a, b))
            }
            _ => Affine3A::IDENTITY,
        }
    }

    /// The plan at pose `value`.
    fn plan_at(&self, value: Vec2) -> Storey {
        self.edit(value).apply(&self.before)
    }

    /// The pose the pointer `ray` asks (snapped) and the guide line snapped to.
    fn wanted(&self, ray: &Ray) -> Option<(Vec2, Option<[Vec3; 2]>)> {
        let dz = ray.direction.z;
        if dz.abs() <= 1e-6 {
            return None;
        }
        let t = (self.grab.z - ray.origin.z) / dz;
        if t <= 0.0 {
            return None;
        }
        let q = ray.at(t).truncate();
        let z = self.grab.z;
        let w = self.before.walls[self.wall];
        let (dir, normal) = frame_of(&w);
        let line = |a: Vec2, b: Vec2| [a.extend(z), b.extend(z)];
        Some(match self.grip {
            Grip::Across => {
                let raw = (q - self.grab.truncate()).dot(normal);
                let mut best: Option<(f32, f32, [Vec3; 2])> = None;
                for (i, other) in self.before.walls.iter().enumerate() {
                    if i == self.wall {
                        continue;
                    }
                    let (od, _) = frame_of(other);
                    let mut candidates: Vec<(f32, [Vec3; 2])> = Vec::new();
                    if od.perp_dot(dir).abs() <= 1e-3 {
                        candidates.push(((other.a - w.a).dot(normal), line(other.a, other.b)));
                    }
                    for end in [other.a, other.b] {
                        let c = (end - w.a).dot(normal);
                        if c.abs() > 1e-4 {
                            candidates.push((c, line(end, end + dir * (w.b - w.a).length())));
                        }
                    }
                    for (c, guide) in candidates {
                        let gap = (c - raw).abs();
                        if gap <= SNAP && best.is_none_or(|(g, _, _)| gap < g) {
                            best = Some((gap, c, guide));
                        }
                    }
                }
                match best {
                    Some((_, c, guide)) => (Vec2::new(c, 0.0), Some(guide)),
                    None => (Vec2::new(step(raw), 0.0), None),
                }
            }
            Grip::End { second } => {
                let fixed = if second { w.a } else { w.b };
                let moving = self.start;
                // The end follows the pointer's motion from the grab.
                let q = moving + (q - self.grab.truncate());
                let snapped = Vec2::new(step(q.x), step(q.y));
                let ends = self
                    .before
                    .walls
                    .iter()
                    .flat_map(|o| [o.a, o.b])
                    .filter(|e| (*e - moving).length() > JOIN && (*e - fixed).length() > JOIN)
                    .map(|e| ((e - q).length(), e))
                    .filter(|(d, _)| *d <= SNAP)
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                if let Some((_, e)) = ends {
                    return Some((e, Some(line(fixed, e))));
                }
                let on_line = self
                    .before
                    .walls
                    .iter()
                    .enumerate()
                    .filter(|(i, o)| {
                        *i != self.wall
                            && (o.a - moving).length() > JOIN
                            && (o.b - moving).length() > JOIN
                    })
                    .filter_map(|(_, o)| {
                        let d = o.b - o.a;
                        let (t, near) = closest(q, o.a, o.b);
                        let gap = (near - q).length();
                        // On an axis-aligned line the other coordinate keeps its 1 cm step.
                        let p = if d.y == 0.0 && t > 0.0 && t < 1.0 {
                            Vec2::new(snapped.x, o.a.y)
                        } else if d.x == 0.0 && t > 0.0 && t < 1.0 {
                            Vec2::new(o.a.x, snapped.y)
                        } else {
                            near
                        };
                        (gap <= SNAP).then_some((gap, p, line(o.a, o.b)))
                    })
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                if let Some((_, p, guide)) = on_line {
                    return Some((p, Some(guide)));
                }
                match right_angle(snapped - fixed) {
                    Some(v) => {
                        let p = fixed + v;
                        (p, Some(line(fixed, p)))
                    }
                    None => (snapped, None),
                }
            }
            Grip::Turn => {
                let mid = (w.a + w.b) * 0.5;
                let grabbed = self.grab.truncate() - mid;
                let now = q - mid;
                if grabbed.length() <= 1e-3 || now.length() <= 1e-3 {
                    return None;
                }
                let mut angle = grabbed.angle_to(now).to_degrees().round().to_radians();
                let turned = Vec2::from_angle(angle).rotate(w.b - w.a);
                let mut guide = None;
                if let Some(v) = right_angle(turned) {
                    angle += turned.angle_to(v);
                    let half = v * 0.5;
                    guide = Some(line(mid - half * 1.5, mid + half * 1.5));
                }
                (Vec2::new(angle, 0.0), guide)
            }
            Grip::Slide { opening } => {
                let o = self.before.openings[opening];
                let (t0, t1) = {
                    let (x, y) = ((o.a - w.a).dot(dir), (o.b - w.a).dot(dir));
                    (x.min(y), x.max(y))
                };
                let len = (w.b - w.a).length();
                let (mut lo, mut hi) = (0.0_f32, len);
                for (k, other) in self.before.openings.iter().enumerate() {
                    if k == opening
                        || walkedit_engine::building::edit::host_wall(
                            &self.before,
                            other.a,
                            other.b,
                        ) != Some(self.wall)
                    {
                        continue;
                    }
                    let (x, y) = ((other.a - w.a).dot(dir), (other.b - w.a).dot(dir));
                    let (s0, s1) = (x.min(y), x.max(y));
                    if s1 <= t0 + 1e-4 {
                        lo = lo.max(s1);
                    } else if s0 >= t1 - 1e-4 {
                        hi = hi.min(s0);
                    }
                }
                let shift = step((q - self.grab.truncate()).dot(dir)).clamp(lo - t0, hi - t1);
                (Vec2::new(shift, 0.0), None)
            }
        })
    }

    /// The furthest a wall moved across may sweep from where it is towards `wanted` without
    /// passing over stairs, a hole or a shaft of its storey (it stops on the near edge), and
    /// what it stopped at.
    fn void_limit(&self, db: &WorldDb, wanted: f32) -> (f32, Option<&'static str>) {
        const EPS: f32 = 1e-3;
        let plan = &self.before;
        let w = plan.walls[self.wall];
        let (dir, normal) = frame_of(&w);
        let len = (w.b - w.a).length();
        let flat = |r: &Rect| Aabb::from_corners(r.min.extend(0.0), r.max.extend(0.0));
        let mut voids: Vec<(Aabb, &'static str)> = Vec::new();
        voids.extend(plan.stairs.iter().map(|t| (flat(&t.rect), "stairs")));
        voids.extend(plan.holes.iter().map(|h| (flat(h), "hole")));
        let elevators = db.scene.ast.storeys.iter().flat_map(|o| &o.elevators);
        for e in elevators.filter(|e| e.cuts_floor_at(plan.z)) {
            voids.push((flat(&e.rect), "elevator shaft"));
        }
        let now = self.value.x;
        let (mut limit, mut what) = (wanted, None);
        for (r, name) in voids {
            let (along, across) = plan_interval(&r, w.a, dir, normal);
            if along.1 <= EPS || along.0 >= len - EPS || across.1 - across.0 <= 2.0 * EPS {
                continue;
            }
            if wanted > now && across.0 >= now - EPS && across.0 < limit {
                (limit, what) = (across.0, Some(name));
            }
            if wanted < now && across.1 <= now + EPS && across.1 > limit {
                (limit, what) = (across.1, Some(name));
            }
        }
        (limit, what)
    }

    /// The furthest a wall moved across may go from where it is towards `wanted` without
    /// cutting through an object that does not move with it, and that object's name.
    fn furniture_limit(&self, world: &World, wanted: f32) -> (f32, Option<String>) {
        let objects = Objects::of_world(world);
        let w = self.before.walls[self.wall];
        let (dir, normal) = frame_of(&w);
        let len = (w.b - w.a).length();
        let half = w.thickness * 0.5;
        let now = self.value.x;
        let (lo, hi) = (now.min(wanted), now.max(wanted));
        let (z0, z1) = (self.before.z, self.before.z + self.before.height);
        let (mut limit, mut blocker) = (wanted, None);
        for e in objects.iter() {
            if !objects.is_tangible(e) || self.dependents.iter().any(|(d, _)| *d == e) {
                continue;
            }
            let Some(bounds) = objects.bounds(e) else {
                continue;
            };
            if bounds.max.z <= z0 + 1e-3 || bounds.min.z >= z1 {
                continue;
            }
            let (along, across) = plan_interval(&bounds, w.a, dir, normal);
            if along.1 <= 1e-3 || along.0 >= len - 1e-3 {
                continue;
            }
            if across.1 <= lo - half + 1e-3 || across.0 >= hi + half - 1e-3 {
                continue;
            }
            let (stop, nearer) = if wanted >= now {
                let stop = across.0 - half - 1e-3;
                (stop, stop < limit)
            } else {
                let stop = across.1 + half + 1e-3;
                (stop, stop > limit)
            };
            if nearer {
                limit = stop;
                blocker = Some(objects.name(e).to_owned());
            }
        }
        let limit = if wanted >= now {
            limit.max(now)
        } else {
            limit.min(now)
        };
        (limit, blocker)
    }

    /// Whether the wall at pose `value` cuts through an object that does not move with it.
    fn cuts_furniture(&self, world: &World, value: Vec2) -> Option<String> {
        let plan = self.plan_at(value);
        let w = plan.walls[self.wall];
        let (dir, normal) = frame_of(&w);
        let len = (w.b - w.a).length();
        let half = w.thickness * 0.5;
        let (z0, z1) = (plan.z, plan.z + plan.height);
        let objects = Objects::of_world(world);
        let found = objects.iter().find_map(|e| {
            if !objects.is_tangible(e) || self.dependents.iter().any(|(d, _)| *d == e) {
                return None;
            }
            let bounds = objects.bounds(e)?;
            if bounds.max.z <= z0 + 1e-3 || bounds.min.z >= z1 {
                return None;
            }
            let (along, across) = plan_interval(&bounds, w.a, dir, normal);
            let cuts = along.1 > 1e-3
                && along.0 < len - 1e-3
                && across.1 > -half + 1e-3
                && across.0 < half - 1e-3;
            cuts.then(|| objects.name(e).to_owned())
        });
        found
    }
}

/// What moves with wall `k` (entity `entity`) of `plan`: the objects resting on it (its
/// links) and the on-wall objects against its faces, what rests on those and their parts, and
/// the door leaves in its openings.
pub(super) fn wall_dependents(
    world: &World,
    entity: Entity,
    k: usize,
    plan: &Storey,
    entities: &PlanEntities,
) -> Vec<(Entity, Affine3A)> {
    let objects = Objects::of_world(world);
    let behaviors = ObjectBehaviors::of_world(world);
    let w = plan.walls[k];
    let (dir, normal) = frame_of(&w);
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
    for o in openings_of(plan, k) {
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

/// What one frame of a drag did.
#[derive(Clone, Debug, Default)]
pub struct DragFrame {
    /// Why the pose asked was not taken, if it was not.
    pub notice: Option<String>,
    /// The line snapped to.
    pub guide: Option<[Vec3; 2]>,
    /// The rebuild's stages, when the plan was rebuilt.
    pub stages: Option<Vec<(&'static str, f64)>>,
}

/// One frame of `drag`: towards the pose the pointer `ray` asks, as far as the plan, the
/// storey's voids and (with collision on) the furniture allow.
pub fn drag_to(world: &mut World, drag: &mut StructureDrag, ray: &Ray) -> DragFrame {
    let mut out = DragFrame::default();
    let Some((mut wanted, guide)) = drag.wanted(ray) else {
        return out;
    };
    out.guide = guide;
    let collision = world.resource::<Settings>().collision;
    if drag.grip == Grip::Across {
        let (limit, void) = drag.void_limit(world.resource::<WorldDb>(), wanted.x);
        if let Some(what) = void {
            out.notice = Some(format!("the wall stops: it would cross the {what}"));
            wanted.x = limit;
        }
        if collision {
            let (limit, blocker) = drag.furniture_limit(world, wanted.x);
            if let Some(name) = blocker {
                out.notice = Some(format!("the wall stops at {name}"));
                wanted.x = limit;
            }
        }
    }
    if wanted == drag.value {
        return out;
    }
    let blocked = |world: &World, drag: &StructureDrag, v: Vec2| {
        let wall_grip = !matches!(drag.grip, Grip::Slide { .. } | Grip::Across);
        if collision && wall_grip {
            drag.cuts_furniture(world, v)
        } else {
            None
        }
    };
    let mut target = None;
    if let Some(name) = blocked(world, drag, wanted) {
        out.notice = Some(format!("the wall stops at {name}"));
    } else {
        match apply_plan(world, drag.storey, drag.plan_at(wanted), &drag.entities_now) {
            Ok((rebuild, entities)) => {
                drag.entities_now = entities;
                out.stages = Some(rebuild.stages);
                if Openness::of_graph(&world.resource::<WorldDb>().cells, drag.storey)
                    == drag.openness
                {
                    target = Some(wanted);
                } else {
                    out.notice = Some(OPENS.to_owned());
                }
            }
            Err(e) => out.notice = Some(format!("the wall stops: {}", e.message)),
        }
    }
    if target.is_none() {
        // The last valid pose on the way: halve the step until it builds.
        let (mut good, mut bad) = (drag.value, wanted);
        let mut found = None;
        let mut storeys = world.resource::<WorldDb>().scene.ast.storeys.clone();
        for _ in 0..BISECTIONS {
            let mut mid = (good + bad) * 0.5;
            if drag.grip != Grip::Turn {
                mid = Vec2::new(step(mid.x), step(mid.y));
            }
            if mid == good || mid == bad {
                break;
            }
            storeys[drag.storey] = drag.plan_at(mid);
            let closed = check_storey(&storeys, drag.storey).is_ok_and(|o| o == drag.openness);
            if closed && blocked(world, drag, mid).is_none() {
                good = mid;
                found = Some(mid);
            } else {
                bad = mid;
            }
        }
        // The pose found, or back where it was (a pose applied and found to open a room).
        let value = found.unwrap_or(drag.value);
        let now = world.resource::<WorldDb>().scene.ast.storeys[drag.storey].clone();
        if found.is_some() || now != drag.plan_at(value) {
            if let Ok((rebuild, entities)) =
                apply_plan(world, drag.storey, drag.plan_at(value), &drag.entities_now)
            {
                drag.entities_now = entities;
                out.stages = Some(rebuild.stages);
                target = Some(value);
            }
        }
    }
    if let Some(value) = target {
        drag.value = value;
        let motion = drag.motion(value);
        for &(e, grab) in &drag.dependents {
            queue(world, e, motion * grab);
        }
    }
    out
}

/// The release of `drag`: the plan edit and the moves of what went with it, one chunk (nothing
/// when it did not move).
pub fn release(world: &mut World, drag: StructureDrag) {
    if drag.value == drag.start {
        return;
    }
    let after = world.resource::<WorldDb>().scene.ast.storeys[drag.storey].clone();
    let motion = drag.motion(drag.value);
    let label = match drag.grip {
        Grip::Across => "structure.move",
        Grip::End { .. } => "structure.move_end",
        Grip::Turn => "structure.turn",
        Grip::Slide { .. } => "structure.slide",
    };
    let mut ops = vec![Operation::Plan(Box::new(PlanChange {
        storey: drag.storey,
        edits: vec![drag.edit(drag.value)],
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
            after: motion * grab,
            links_before: l.clone(),
            links_after: l,
        }));
    }
    world.resource_mut::<EditLog>().push(Chunk {
        label: label.to_owned(),
        ops,
        ..Chunk::default()
    });
}
