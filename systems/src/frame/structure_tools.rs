//! The structure tools and commands (thesis §5.1): drawing a wall, cutting a door or window
//! into a wall, moving a wall by numbers — each one undoable gesture on the eye's storey — and
//! where the wall tool's clicks land.
//!
//! # Design
//! The wall tool reads the pointer on the floor of the eye's storey and snaps the point as a
//! dragged end snaps ([`snap_point`]): to other walls' ends, onto their lines, to right angles
//! from the wall's start, else to 1 cm. The door and window tools cut an opening of the
//! default width (options `door_width`, `window_width`) centred on the point clicked, put on
//! the wall's centre line and held inside the wall. Sizes come from the options
//! (`wall_thickness`, `door_head`, `window_sill`, `window_head`), which the options window
//! edits. Validity is the plan's: an edit the loader's checks refuse changes nothing and says
//! why.

use glam::{Affine3A, Vec2};
use walkedit_ecs::{Entity, World};
use walkedit_engine::building::edit::{closest, host_wall, wall_under};
use walkedit_engine::building::plan::{drawn_at, Opening, OpeningKind, Storey, Wall};
use walkedit_engine::building::PlanEdit;
use walkedit_engine::database::WorldDb;
use walkedit_engine::geom::Ray;

use super::command::StructureItem;
use super::edit_log::{ObjectEdit, Operation};
use super::links::LinkCache;
use super::restructure::{commit_plan, plan_entities, plan_motion};
use super::settings::Settings;
use super::structure_drag::{wall_dependents, SNAP, SNAP_DEGREES, SNAP_STEP};

/// How many walls and openings were drawn in the session (resource): each drawn statement is
/// named by its number ([`drawn_at`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawnStatements(pub u32);

impl walkedit_ecs::StateHash for DrawnStatements {
    fn state_hash(&self, hasher: &mut walkedit_ecs::StateHasher) {
        hasher.add(&self.0);
    }
}

/// The position naming the next statement drawn in the session (counted in
/// [`DrawnStatements`]).
pub fn next_drawn(world: &mut World) -> walkedit_engine::scene::SourcePos {
    if !world.contains_resource::<DrawnStatements>() {
        world.insert_resource(DrawnStatements::default());
    }
    let drawn = world.resource_mut::<DrawnStatements>();
    drawn.0 += 1;
    drawn_at(drawn.0)
}

/// Where `ray` meets the floor of storey `storey` (plan metres), if it does ahead of its origin.
#[must_use]
pub fn floor_point(db: &WorldDb, storey: usize, ray: &Ray) -> Option<Vec2> {
    let z = db.scene.ast.storeys.get(storey)?.z;
    let dz = ray.direction.z;
    if dz.abs() <= 1e-6 {
        return None;
    }
    let t = (z - ray.origin.z) / dz;
    (t > 0.0).then(|| ray.at(t).truncate())
}

/// The point `q` snapped as the wall tool snaps it (see the module docs), from the wall's
/// start `from` when it has one, and the plan line snapped to.
#[must_use]
pub fn snap_point(plan: &Storey, q: Vec2, from: Option<Vec2>) -> (Vec2, Option<[Vec2; 2]>) {
    let step = |v: f32| (v / SNAP_STEP).round() * SNAP_STEP;
    let snapped = Vec2::new(step(q.x), step(q.y));
    let end = plan
        .walls
        .iter()
        .flat_map(|w| [w.a, w.b])
        .map(|e| ((e - q).length(), e))
        .filter(|(d, _)| *d <= SNAP)
        .min_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((_, e)) = end {
        return (e, None);
    }
    let on_line = plan
        .walls
        .iter()
        .filter_map(|w| {
            let d = w.b - w.a;
            let (t, near) = closest(q, w.a, w.b);
            let gap = (near - q).length();
            let p = if d.y == 0.0 {
                Vec2::new(snapped.x, w.a.y)
            } else if d.x == 0.0 {
                Vec2::new(w.a.x, snapped.y)
            } else {
                near
            };
            (gap <= SNAP && t > 0.0 && t < 1.0).then_some((gap, p, [w.a, w.b]))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    // Square to the wall's start: along the plan axis nearest the pointer's direction.
    let square = from.and_then(|start| {
        let v = snapped - start;
        let quarter = std::f32::consts::FRAC_PI_2;
        let angle = v.to_angle();
        let right = (angle / quarter).round() * quarter;
        (v.length() > 0.0 && (angle - right).abs().to_degrees() <= SNAP_DEGREES).then(|| {
            let axis = Vec2::from_angle(right);
            // Along the axis, the length keeps its 1 cm step.
            let p = start + axis * step(v.dot(axis));
            let p = Vec2::new(
                if axis.x.abs() < 0.5 { start.x } else { p.x },
                if axis.y.abs() < 0.5 { start.y } else { p.y },
            );
            (start, axis, p)
        })
    });
    match (on_line, square) {
        (Some((_, p, line)), Some((start, axis, _))) => {
            // On the wall's line and square, where the axis from the start meets it.
            let d = line[1] - line[0];
            let denom = axis.perp_dot(d);
            if denom.abs() > 1e-6 {
                let u = (line[0] - start).perp_dot(d) / denom;
                let x = start + axis * u;
                let x = Vec2::new(
                    if axis.x.abs() < 0.5 { start.x } else { x.x },
                    if axis.y.abs() < 0.5 { start.y } else { x.y },
                );
                let x = Vec2::new(
                    if d.x == 0.0 { line[0].x } else { x.x },
                    if d.y == 0.0 { line[0].y } else { x.y },
                );
                if (x - q).length() <= SNAP {
                    return (x, Some(line));
                }
            }
            (p, Some(line))
        }
        (Some((_, p, line)), None) => (p, Some(line)),
        (None, Some((start, _, p))) => (p, Some([start, p])),
        (None, None) => (snapped, None),
    }
}

/// `structure.wall|door|window=…`: a wall drawn on storey `storey` from `a` to `b`, or an
/// opening cut along that segment into the wall under it. Returns the new wall or opening.
///
/// # Errors
/// No wall under the segment, or a plan the checks refuse.
pub fn draw(
    world: &mut World,
    storey: usize,
    item: StructureItem,
    a: Vec2,
    b: Vec2,
) -> Result<Option<Entity>, String> {
    let label = format!("structure.{}", item.word());
    let plan = world.resource::<WorldDb>().scene.ast.storeys[storey].clone();
    let settings = world.resource::<Settings>().clone();
    let edit = match item {
        StructureItem::Wall => PlanEdit::AddWall(Wall {
            a,
            b,
            thickness: settings.wall_thickness,
            at: next_drawn(world),
        }),
        StructureItem::Door | StructureItem::Window => {
            let (wa, wb) = onto_wall(&plan, a, b)
                .ok_or_else(|| format!("{label}: there is no wall under that line"))?;
            let kind = if item == StructureItem::Door {
                OpeningKind::Door {
                    head: settings.door_head,
                }
            } else {
                OpeningKind::Window {
                    sill: settings.window_sill,
                    head: settings.window_head,
                }
            };
            PlanEdit::AddOpening(Opening {
                a: wa,
                b: wb,
                kind,
                leaf: None,
                at: next_drawn(world),
            })
        }
    };
    let entities = commit_plan(world, &label, storey, vec![edit], Vec::new())?;
    Ok(match item {
        StructureItem::Wall => entities.walls.last().copied(),
        _ => entities.openings.last().copied(),
    })
}

/// The segment `a`–`b` put onto the centre line of the wall of `plan` it lies over (within the
/// wall's thickness of its line), if any.
fn onto_wall(plan: &Storey, a: Vec2, b: Vec2) -> Option<(Vec2, Vec2)> {
    if host_wall(plan, a, b).is_some() {
        return Some((a, b));
    }
    let w = nearest_wall(plan, (a + b) * 0.5)?;
    let d = w.b - w.a;
    let onto = |p: Vec2| w.a + d * ((p - w.a).dot(d) / d.length_squared());
    Some((onto(a), onto(b)))
}

/// The wall of `plan` under plan point `p` (within its thickness of its centre line, and 5 cm
/// more).
fn nearest_wall(plan: &Storey, p: Vec2) -> Option<&Wall> {
    wall_under(plan, p, 0.05).map(|i| &plan.walls[i])
}

/// `structure.door_at|window_at=<x>,<y>` and the door and window tools' clicks: an opening of
/// the default width centred on `at`, on the wall under it, held inside the wall. Returns the
/// new opening.
///
/// # Errors
/// No wall under the point, a wall too short for the opening, or a plan the checks refuse.
pub fn cut_at(
    world: &mut World,
    storey: usize,
    item: StructureItem,
    at: Vec2,
) -> Result<Option<Entity>, String> {
    let label = format!("structure.{}_at", item.word());
    let plan = world.resource::<WorldDb>().scene.ast.storeys[storey].clone();
    let settings = world.resource::<Settings>();
    let width = if item == StructureItem::Door {
        settings.door_width
    } else {
        settings.window_width
    };
    let w = *nearest_wall(&plan, at).ok_or_else(|| format!("{label}: there is no wall there"))?;
    let len = (w.b - w.a).length();
    if len < width {
        return Err(format!(
            "{label}: the wall is {len:.2} m long, too short for a {width} m {}",
            item.word()
        ));
    }
    let dir = (w.b - w.a) / len;
    let step = |v: f32| (v / SNAP_STEP).round() * SNAP_STEP;
    let centre = step((at - w.a).dot(dir)).clamp(width * 0.5, len - width * 0.5);
    let (t0, t1) = (centre - width * 0.5, centre + width * 0.5);
    draw(world, storey, item, w.a + dir * t0, w.a + dir * t1)
}

/// `structure.set_wall=<k>,…`: wall `wall` of storey `storey` moved to `a`–`b`, the walls
/// joined to it stretching and what hangs on it going with it.
///
/// # Errors
/// No such wall, or a plan the checks refuse.
pub fn set_wall(
    world: &mut World,
    storey: usize,
    wall: usize,
    a: Vec2,
    b: Vec2,
) -> Result<(), String> {
    let label = "structure.set_wall";
    let plan = world.resource::<WorldDb>().scene.ast.storeys[storey].clone();
    let w = *plan
        .walls
        .get(wall)
        .ok_or_else(|| format!("{label}: the storey has no wall {wall}"))?;
    let entities = plan_entities(world, storey);
    let entity = *entities
        .walls
        .get(wall)
        .ok_or_else(|| format!("{label}: the storey has no wall {wall}"))?;
    let motion: Affine3A = plan_motion((w.a, w.b), (a, b));
    let dependents = wall_dependents(world, entity, wall, &plan, &entities);
    let links = LinkCache::new(world);
    let moves: Vec<Operation> = dependents
        .iter()
        .map(|&(e, p)| {
            let l = links.links(e);
            Operation::Transform(ObjectEdit {
                object: e,
                before: p,
                after: motion * p,
                links_before: l.clone(),
                links_after: l,
            })
        })
        .collect();
    commit_plan(
        world,
        label,
        storey,
        vec![PlanEdit::MoveWall { wall, a, b }],
        moves,
    )
    .map(|_| ())
}
