//! Structure edits in the world (thesis §5.1): a storey's plan replaced, and the world brought
//! along — the database rebuilds the storey ([`WorldDb::restructure`]), and here the entities
//! of its walls and openings are named anew, the objects are filed in the cells they are now
//! in, the visibility index is rebuilt, and the avatar is pushed out of a wall that came onto
//! it.
//!
//! # Design
//! A wall or an opening keeps its entity through every edit, so links to a wall (a picture on
//! it), the selection and the undo log stay valid: an edit names the entities of the storey's
//! walls and openings in statement order after it ([`PlanEntities`]), and undo names those
//! before it. An entity that is no longer in the plan (a deleted wall) keeps its name but loses
//! its [`Structure`] and its piece index, and gets them back when an undo puts the wall back.
//! An opening's [`Transform`] is the plan motion from where it was made
//! ([`OpeningOrigin`]) to where it lies, so it is a function of the plan alone and undo and
//! redo restore it with the plan.

use glam::{Affine3A, Quat, Vec2, Vec3};
use walkedit_ecs::{Entity, World};
use walkedit_engine::building::edit::{closest, openings_of};
use walkedit_engine::building::plan::Storey;
use walkedit_engine::building::{PieceKind, PlanEdit, PlanError, StoreyRebuild};
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::Visibility;

use super::avatar::Avatar;
use super::edit_log::{apply_operation, Chunk, EditLog, Operation, PlanChange};
use super::entities::{opening_kind, opening_name, ObjectEntities};
use super::events::CameraMode;
use super::settings::Settings;
use crate::components::{
    CellSpan, Name, ObjectIndex, OpeningOrigin, PieceIndex, PlanIndex, Structure, StructureKind,
    Transform, WorldBounds,
};
use crate::objects::Objects;

/// The entities of one storey's walls and openings, each in statement order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PlanEntities {
    /// One per wall statement.
    pub walls: Vec<Entity>,
    /// One per door or window statement.
    pub openings: Vec<Entity>,
}

/// The entities of storey `storey`'s walls and openings as the world has them now.
#[must_use]
pub fn plan_entities(world: &World, storey: usize) -> PlanEntities {
    let mut walls: Vec<(usize, Entity)> = Vec::new();
    let mut openings: Vec<(usize, Entity)> = Vec::new();
    for (entity, s, index) in world.query_ref::<(Entity, &Structure, &PlanIndex)>() {
        if s.storey != storey {
            continue;
        }
        match s.kind {
            StructureKind::Piece(PieceKind::Wall) => walls.push((index.0, entity)),
            StructureKind::Door | StructureKind::Window => openings.push((index.0, entity)),
            StructureKind::Piece(_) => {}
        }
    }
    walls.sort_unstable();
    openings.sort_unstable();
    PlanEntities {
        walls: walls.into_iter().map(|(_, e)| e).collect(),
        openings: openings.into_iter().map(|(_, e)| e).collect(),
    }
}

/// The plan motion taking the segment `a0`–`b0` onto `a1`–`b1` (a turn about z and a move).
#[must_use]
pub fn plan_motion((a0, b0): (Vec2, Vec2), (a1, b1): (Vec2, Vec2)) -> Affine3A {
    let angle = (b1 - a1).to_angle() - (b0 - a0).to_angle();
    let turn = Quat::from_rotation_z(angle);
    let moved = a1.extend(0.0) - turn * a0.extend(0.0);
    Affine3A::from_rotation_translation(turn, moved)
}

/// Replaces storey `storey`'s plan by `plan`, whose walls and openings are the entities of
/// `entities` (one per statement; missing ones are spawned), and brings the world along (see
/// the module docs). On error nothing changes.
///
/// # Errors
/// The edited plan cannot be built (the loader's message).
pub fn apply_plan(
    world: &mut World,
    storey: usize,
    plan: Storey,
    entities: &PlanEntities,
) -> Result<(StoreyRebuild, PlanEntities), PlanError> {
    let plan_copy = plan.clone();
    let mut rebuild = world.resource_mut::<WorldDb>().restructure(storey, plan)?;
    let mut clock = std::time::Instant::now();
    let plan = plan_copy;
    let before = plan_entities(world, storey);
    let mut walls = entities.walls.clone();
    walls.truncate(plan.walls.len());
    while walls.len() < plan.walls.len() {
        walls.push(world.spawn((Name(String::new()),)));
    }
    let mut openings = entities.openings.clone();
    openings.truncate(plan.openings.len());
    while openings.len() < plan.openings.len() {
        openings.push(world.spawn((Name(String::new()),)));
    }
    // Entities that left the plan.
    for &e in before.walls.iter().chain(&before.openings) {
        if !walls.contains(&e) && !openings.contains(&e) {
            let _ = world.remove_one::<Structure>(e);
            let _ = world.remove_one::<PlanIndex>(e);
            let _ = world.remove_one::<PieceIndex>(e);
        }
    }
    // The pieces, renumbered; the storey's walls by statement.
    let old_pieces = world.resource::<ObjectEntities>().pieces().to_vec();
    let db = world.resource::<WorldDb>();
    let mut pieces: Vec<Option<Entity>> = vec![None; db.structure.pieces.len()];
    for (i, &e) in old_pieces.iter().enumerate() {
        if let Some(j) = rebuild.piece(i) {
            pieces[j] = Some(e);
        }
    }
    let wall_pieces: Vec<(usize, usize, String, walkedit_engine::geom::Aabb)> = rebuild
        .new_walls
        .clone()
        .filter_map(|j| {
            let p = &db.structure.pieces[j];
            let k = plan.walls.iter().position(|w| w.at == p.at)?;
            Some((j, k, p.name.clone(), p.mesh.bounds()))
        })
        .collect();
    let wall_kind = Structure {
        kind: StructureKind::Piece(PieceKind::Wall),
        storey,
    };
    for (k, &e) in walls.iter().enumerate() {
        let _ = world.remove_one::<PieceIndex>(e);
        let _ = world.insert(
            e,
            (
                Name(format!("{}.wall{k}", plan.name)),
                wall_kind,
                PlanIndex(k),
            ),
        );
    }
    for (j, k, name, bounds) in wall_pieces {
        let e = walls[k];
        pieces[j] = Some(e);
        let _ = world.insert(e, (PieceIndex(j), Name(name), WorldBounds(bounds)));
    }
    let pieces: Vec<Entity> = pieces.into_iter().flatten().collect();
    for (j, &e) in pieces.iter().enumerate() {
        if let Some(index) = world.get_mut::<PieceIndex>(e) {
            index.0 = j;
        }
    }
    world.resource_mut::<ObjectEntities>().set_pieces(pieces);
    for (k, &e) in openings.iter().enumerate() {
        let opening = &plan.openings[k];
        let origin = world
            .get::<OpeningOrigin>(e)
            .copied()
            .unwrap_or(OpeningOrigin {
                a: opening.a,
                b: opening.b,
            });
        let _ = world.insert(
            e,
            (
                Name(opening_name(&plan, k)),
                Structure {
                    kind: opening_kind(opening),
                    storey,
                },
                PlanIndex(k),
                origin,
                Transform(plan_motion((origin.a, origin.b), (opening.a, opening.b))),
            ),
        );
    }
    rebuild
        .stages
        .push(("entities", clock.elapsed().as_secs_f64()));
    clock = std::time::Instant::now();
    refile_objects(world, &rebuild);
    rebuild.stages.push((
        "objects' cells and visibility",
        clock.elapsed().as_secs_f64(),
    ));
    push_avatar_out(world, storey);
    // What depends on where things stand (the door-clearance check) looks again.
    if let Some(epoch) = world.get_resource_mut::<super::placement_epoch::PlacementEpoch>() {
        epoch.bump();
    }
    Ok((rebuild, PlanEntities { walls, openings }))
}

/// Files every object whose cells the rebuild touched in the cells it is in now (an object
/// of the rebuilt storey is located again, one of a later storey renumbered), and brings the
/// visibility index along (an object out of the world stays out of it).
fn refile_objects(world: &mut World, rebuild: &StoreyRebuild) {
    let shift = rebuild.cells;
    let renumbered = shift.old_end != shift.new_end;
    let mut rows = Vec::new();
    world.resource_scope(|world, db: &mut WorldDb| {
        let mut cells = Vec::new();
        for (row, bounds, span) in world.query::<(&ObjectIndex, &WorldBounds, &mut CellSpan)>() {
            let lost = span.0.is_empty() || span.0.iter().any(|&c| shift.map(c).is_none());
            if lost {
                db.cells.cells_touching_into(&bounds.0, &mut cells);
                if let Some(leaf) = db.door_leaf_of_row(row.0) {
                    db.add_leaf_cells(leaf, &mut cells);
                }
                std::mem::swap(&mut span.0, &mut cells);
                rows.push(row.0);
            } else if renumbered && span.0.iter().any(|&c| shift.touches(c)) {
                for c in &mut span.0 {
                    *c = shift.map(*c).unwrap_or(*c);
                }
                rows.push(row.0);
            }
        }
    });
    rows.sort_unstable();
    world.resource_scope(|world, visibility: &mut Visibility| {
        let objects = Objects::of_world(world);
        visibility.restructure(world.resource::<WorldDb>(), &objects, &rows, rebuild);
    });
}

/// Pushes the walking avatar's eye out of the walls of storey `storey` it is inside (closer to
/// a centre line than half the wall's thickness and the capsule's radius), to the side it is
/// on.
fn push_avatar_out(world: &mut World, storey: usize) {
    let Some(avatar) = world.get_resource::<Avatar>().copied() else {
        return;
    };
    if avatar.pose.mode != CameraMode::Walk {
        return;
    }
    let radius = world
        .get_resource::<Settings>()
        .map_or(0.25, |s| s.capsule_radius);
    let db = world.resource::<WorldDb>();
    let Some(plan) = db.scene.ast.storeys.get(storey) else {
        return;
    };
    let eye = avatar.pose.eye;
    if eye.z < plan.z || eye.z > plan.z + plan.height + 0.5 {
        return;
    }
    let mut p = eye.truncate();
    for w in &plan.walls {
        let d = w.b - w.a;
        if d.length_squared() <= f32::MIN_POSITIVE {
            continue;
        }
        let off = p - closest(p, w.a, w.b).1;
        let reach = w.thickness * 0.5 + radius;
        let dist = off.length();
        if dist < reach {
            let away = if dist > 1e-6 {
                off / dist
            } else {
                d.perp().normalize_or_zero()
            };
            p += away * (reach - dist + 1e-3);
        }
    }
    if p != eye.truncate() {
        let moved = Vec3::new(p.x, p.y, eye.z);
        world.resource_mut::<Avatar>().pose.eye = moved;
    }
}

/// The entities of storey `plan`'s walls and openings after `edit`, from `before`: the same
/// ones moved, the deleted ones left out, a bare new entity for each added one (spawned now,
/// given its components when the edit is done).
fn entities_after(
    world: &mut World,
    before: &PlanEntities,
    plan: &Storey,
    edit: &PlanEdit,
) -> PlanEntities {
    let mut out = before.clone();
    match *edit {
        PlanEdit::MoveWall { .. } | PlanEdit::MoveOpening { .. } => {}
        PlanEdit::AddWall(_) => out.walls.push(world.spawn((Name(String::new()),))),
        PlanEdit::DeleteWall(i) => {
            let on = openings_of(plan, i);
            if i < out.walls.len() {
                out.walls.remove(i);
            }
            out.openings = out
                .openings
                .iter()
                .enumerate()
                .filter(|(k, _)| !on.contains(k))
                .map(|(_, &e)| e)
                .collect();
        }
        PlanEdit::AddOpening(_) => out.openings.push(world.spawn((Name(String::new()),))),
        PlanEdit::DeleteOpening(k) => {
            if k < out.openings.len() {
                out.openings.remove(k);
            }
        }
    }
    out
}

/// The log node of doing `edits` to storey `storey`'s plan as it is now (new walls and
/// openings get bare entities; nothing else changes until the node is done). `None` for a
/// storey the building lacks.
pub fn plan_change(world: &mut World, storey: usize, edits: Vec<PlanEdit>) -> Option<PlanChange> {
    let before = world
        .resource::<WorldDb>()
        .scene
        .ast
        .storeys
        .get(storey)?
        .clone();
    let entities_before = plan_entities(world, storey);
    let mut plan = before.clone();
    let mut entities = entities_before.clone();
    for edit in &edits {
        entities = entities_after(world, &entities, &plan, edit);
        plan = edit.apply(&plan);
    }
    Some(PlanChange {
        storey,
        edits,
        before,
        after: plan,
        entities_before,
        entities_after: entities,
    })
}

/// Despawns the bare entities `change` made for what it adds (its edit was refused).
pub fn forget_change(world: &mut World, change: &PlanChange) {
    let old: Vec<Entity> = change
        .entities_before
        .walls
        .iter()
        .chain(&change.entities_before.openings)
        .copied()
        .collect();
    for &e in change
        .entities_after
        .walls
        .iter()
        .chain(&change.entities_after.openings)
    {
        if !old.contains(&e) && world.get::<Structure>(e).is_none() {
            let _ = world.despawn(e);
        }
    }
}

/// A one-chunk structure gesture labelled `label`: `edits` done to storey `storey`'s plan,
/// then the `more` nodes (what went with it). Returns the walls' and openings' entities after;
/// on error (a plan that would not load) nothing changes and the message says why.
///
/// # Errors
/// The edited plan cannot be built.
pub fn commit_plan(
    world: &mut World,
    label: &str,
    storey: usize,
    edits: Vec<PlanEdit>,
    more: Vec<Operation>,
) -> Result<PlanEntities, String> {
    let change = plan_change(world, storey, edits)
        .ok_or_else(|| format!("{label}: there is no storey {storey}"))?;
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
            Ok(entities)
        }
        Err(e) => {
            forget_change(world, &change);
            Err(format!("{label}: {}", e.message))
        }
    }
}
