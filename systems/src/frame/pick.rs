//! The `pick` system (DESIGN §3 step 4; thesis §2.3.1–2.3.3): the object under the pointer
//! ([`Hover`]), shift-click and alt-click selection, and the view and option commands.
//!
//! The ray runs from the eye through the pointer pixel. Only objects can be picked: structure
//! and elevator cars hide what lies behind them but are never picked. By faces, the first
//! surface the ray meets decides; by boxes, the nearest object whose world box the ray enters
//! (from outside: a box around the eye is not entered) in front of the first structure hit.
//!
//! In a frame, the commands come first (in order), then the left-button presses (in order),
//! each at the pointer where it happened: shift-click (left or middle button) selects the object
//! alone, makes it focal and puts the selection point where it was hit (the `drag` system then
//! starts moving it while the button is held); on nothing (or on structure) it clears the
//! selection. Alt-click toggles the object (the last clicked is focal); on nothing it does
//! nothing. Shift wins when both are held. Last, the hover is picked at the final pointer.

use walkedit_ecs::{Entity, World};
use walkedit_engine::database::ProbeTarget;
use walkedit_engine::geom::Ray;
use walkedit_engine::spatial::exclude_none;

use super::avatar::{Avatar, Viewport};
use super::command::Command;
use super::events::Button;
use super::input_frame::InputFrame;
use super::options::{apply_view_command, ViewOptions};
use super::picked::Picked;
use super::projection::pixel_ray;
use super::selection::{Hover, Selection};
use super::settings::{SelectBy, Settings};
use crate::objects::Objects;

/// The object `ray` picks (see the module docs), if any.
#[must_use]
pub fn pick(objects: &Objects<'_>, ray: &Ray, by: SelectBy) -> Option<Picked> {
    let db = objects.db();
    match by {
        SelectBy::Faces => {
            let hit = db.spatial.first_hit(ray, f32::MAX, &exclude_none)?;
            match ProbeTarget::from_id(hit.id) {
                ProbeTarget::Object(row) => Some(Picked {
                    object: objects.entity(row)?,
                    point: hit.point,
                }),
                _ => None,
            }
        }
        SelectBy::Boxes => {
            let not_objects = |id: u32| matches!(ProbeTarget::from_id(id), ProbeTarget::Object(_));
            let wall = db
                .spatial
                .first_hit(ray, f32::MAX, &not_objects)
                .map_or(f32::MAX, |hit| hit.t);
            let mut best: Option<(f32, Entity)> = None;
            for entity in objects.iter() {
                let Some(bounds) = objects.bounds(entity) else {
                    continue;
                };
                if !objects.is_tangible(entity) || bounds.is_empty() || bounds.contains(ray.origin)
                {
                    continue;
                }
                if let Some((near, _)) = bounds.ray_interval(ray, 0.0, wall) {
                    if best.is_none_or(|(t, _)| near < t) {
                        best = Some((near, entity));
                    }
                }
            }
            best.map(|(t, object)| Picked {
                object,
                point: ray.at(t),
            })
        }
    }
}

/// What a press on `hit` grasps: the nearest selected object that `hit` is a part of (its
/// parent, its parent's parent … its whole object), so after stepping up to the whole object a
/// press on its drawer moves the whole; else `hit` itself.
#[must_use]
pub fn selected_holder(objects: &Objects<'_>, selection: &Selection, hit: Entity) -> Entity {
    let mut at = hit;
    while let Some(part) = objects.part(at) {
        if selection.contains(part.parent) {
            return part.parent;
        }
        at = part.parent;
    }
    hit
}

/// The pick at `pixel` from the avatar's eye, if any.
#[must_use]
pub fn pick_at(
    objects: &Objects<'_>,
    avatar: &Avatar,
    viewport: Viewport,
    pixel: Option<[f32; 2]>,
    by: SelectBy,
) -> Option<Picked> {
    let ray = pixel_ray(&avatar.camera(), viewport, pixel?)?;
    pick(objects, &ray, by)
}

/// The `pick` system (see the module docs).
pub fn pick_system(world: &mut World) {
    let frame = world.resource::<InputFrame>().clone();
    let mut selection = world.resource::<Selection>().clone();
    let mut view = *world.resource::<ViewOptions>();
    let mut settings = world.resource::<Settings>().clone();
    let objects = Objects::of_world(world);
    for command in &frame.commands {
        match command {
            Command::ClearSelection => selection.clear(),
            Command::SelectWhole => {
                // Up to the parent when it is an object (a door leaf hangs on its opening).
                selection.step_up(|o| {
                    objects
                        .part(o)
                        .map(|p| p.parent)
                        .filter(|&p| objects.class_index(p).is_some())
                        .unwrap_or(o)
                });
            }
            _ => {
                apply_view_command(&mut view, &mut settings, command);
            }
        }
    }
    let avatar = *world.resource::<Avatar>();
    let viewport = *world.resource::<Viewport>();
    // Each press is picked once, here; `drag` and `group` read the hit off the click.
    let mut pressed = frame.pressed.clone();
    for click in &mut pressed {
        click.hit = pick_at(&objects, &avatar, viewport, click.pointer, view.select_by);
    }
    for click in &mut pressed {
        if let Some(hit) = click.hit.as_mut() {
            hit.object = selected_holder(&objects, &selection, hit.object);
        }
        let selects = match click.button {
            Button::Left => click.mods.shift || click.mods.alt,
            Button::Middle => click.mods.shift,
            Button::Right => false,
        };
        if !selects {
            continue;
        }
        let click = &*click;
        match (click.mods.shift, click.hit) {
            (true, Some(p)) => selection.select_only(p.object, p.point),
            (true, None) => selection.clear(),
            (false, Some(p)) => selection.toggle(p.object, p.point),
            (false, None) => {}
        }
    }
    selection.retain_existing(|o| objects.class_index(o).is_some());
    let hover = Hover(
        pick_at(&objects, &avatar, viewport, frame.pointer, view.select_by).map(|p| p.object),
    );
    *world.resource_mut::<Selection>() = selection;
    *world.resource_mut::<ViewOptions>() = view;
    *world.resource_mut::<Settings>() = settings;
    *world.resource_mut::<Hover>() = hover;
    world.resource_mut::<InputFrame>().pressed = pressed;
}
