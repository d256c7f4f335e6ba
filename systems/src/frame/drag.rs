//! The manipulation systems (DESIGN §3 steps 5–7; thesis §2.3.1, §3.2.2–3.2.6): `drag`,
//! `relocate` and `associate`.
//!
//! # Gestures
//! - **Drag**: a left (translate) or middle (rotate) press with shift or ctrl on a *selected*
//!   object starts a manipulation of it (now the focal object, grasped where the press hit it)
//!   and its group (the selection plus, with grouping on, what rests on it). Shift-press on an
//!   unselected object selects it first (the `pick` system runs before), so shift-press-drag
//!   is "select and move" in one gesture; ctrl-press grabs an object of a larger selection
//!   without changing it. While the button is held, `relocate` moves a fresh ADP from the grab
//!   pose along the focal object's relocation manifold and `associate` runs its chain; the
//!   group takes `motion × grab pose`. Nothing is re-associated before the release, so moving
//!   the pointer back restores the grab pose exactly (with `option.collision=on` the chain ends
//!   with `solid`, so the object stops at other objects). The release is an event of the
//!   frame: `drag` marks it with the final pointer, `relocate` and `associate` step it like any
//!   frame, `group` lets the gathering finish and publishes what it found (so nothing resting
//!   on the group is left behind by a quick release), and `commit` (`commit.rs`) commits the
//!   poses and the focal object's new links as one undo chunk.
//! - **Warp**: a ctrl+left click on anything but the selection moves the focal object and its
//!   group so the focal object's bounds rest against the surface under the cursor (centred
//!   on the point hit, out along its normal), then runs the focal object's chain from there
//!   with the bounds centre as the selection point (thesis §3.2.6: select, warp, fine-tune).
//! - **Commands**: `selection.offset=<dx>,<dy>,<dz>` (metres) and
//!   `selection.rotate=<x|y|z>,<degrees>` (about the focal object's bounds centre) move the
//!   group exactly, without associations; `behavior.relocation|add|remove|move=…` change the
//!   behaviour of every selected object ([`BehaviorEdit`]). Whatever cannot be done (an
//!   unknown procedure, nothing under the cursor) is said in the [`Notice`], which lasts until
//!   the next command or button press. `undo` and `redo` are the `undo` system's, the
//!   knapsack's commands the `knapsack` system's; both run after `commit`.
//!
//! In a frame the commands come first, then the presses, then the releases. A press is not
//! stepped until the pointer or the eye leaves where it grabbed: a release before that (in the
//! same frame, or after frames held still) is a click, which moves nothing and commits nothing
//! — the chain does not run on the press frame, so a click on a book over a table's edge
//! leaves it where it is.

use std::collections::BTreeMap;

use crate::association::{
    warp, Behavior, BehaviorEdit, DragMode, Links, Manipulation, Probe, Registry,
};
use crate::associations::{simulate, Simulation};
use glam::{Affine3A, Vec2, Vec3};
use walkedit_ecs::{Entity, World};
use walkedit_engine::physics::settle::{Outcome, SettleParams};

use crate::objects::Objects;

use super::avatar::{Avatar, Viewport};
use super::behaviors::{set_behavior, ObjectBehaviors};
use super::command::{rotation, Command};
use super::edit_log::{Chunk, EditLog, ObjectEdit};
use super::events::Button;
use super::group::{moving_group, GroupJob};
use super::input_frame::{Click, InputFrame};
use super::links::LinkCache;
use super::manipulation::{pointer_drag, Active, Drag};
use super::notice::Notice;
use super::projection::pixel_ray;
use super::selection::Selection;
use super::settings::{RedoMode, Settings};
use super::sync_spatial::PendingPlacements;

/// How far from the eye (along the floor) `door.toggle` reaches for a door, metres.
pub const DOOR_REACH: f32 = 2.5;

/// How far `door.toggle` opens a closed door, degrees.
pub const DOOR_OPENED: f32 = 90.0;

/// The chunk of moving `group` from where it is by `motion`, the focal object's links
/// becoming `focal_links`.
fn moved_chunk(
    objects: &Objects<'_>,
    links: &LinkCache<'_>,
    label: &str,
    group: &[Entity],
    motion: Affine3A,
    focal: Option<(Entity, Links)>,
) -> Chunk {
    Chunk::transforms(label, group_edits(objects, links, group, motion, focal))
}

/// The edits of moving `group` from where it is by `motion`, the focal object's links
/// becoming `focal_links`.
fn group_edits(
    objects: &Objects<'_>,
    links: &LinkCache<'_>,
    group: &[Entity],
    motion: Affine3A,
    focal: Option<(Entity, Links)>,
) -> Vec<ObjectEdit> {
    let focal = focal.as_ref().map(|(f, l)| (*f, l));
    group
        .iter()
        .filter_map(|&entity| {
            let before = objects.placement(entity)?;
            let links_before = links.links(entity);
            Some(ObjectEdit::member(
                entity,
                (before, motion * before),
                links_before,
                focal,
            ))
        })
        .collect()
}

/// Everything the drag system changes, taken out of the world for the frame.
struct Edit<'w> {
    objects: Objects<'w>,
    registry: &'w Registry,
    job: &'w GroupJob,
    avatar: Avatar,
    viewport: Viewport,
    grouping: bool,
    scaling: bool,
    collision: bool,
    simulation: bool,
    repulsion: f32,
    drag: Drag,
    selection: Selection,
    links: LinkCache<'w>,
    log: EditLog,
    behaviors: ObjectBehaviors<'w>,
    /// The behaviours this frame's commands changed, written to the entities after the frame.
    edited: BTreeMap<Entity, Behavior>,
    notice: Notice,
    /// The placements this frame's gestures queue.
    pending: Vec<(Entity, Affine3A)>,
}

impl Edit<'_> {
    /// The moving group of the selection (see [`moving_group`]).
    fn group(&mut self) -> Vec<Entity> {
        moving_group(
            self.job,
            &mut self.links,
            &self.selection.objects,
            self.grouping,
        )
    }

    /// The moving group of the whole objects of the selection: a selected part stands for its
    /// object (what moves by numbers or settles keeps its parts on their joints).
    fn whole_group(&mut self) -> Vec<Entity> {
        let wholes = self.wholes();
        moving_group(self.job, &mut self.links, &wholes, self.grouping)
    }

    /// The whole objects of the selection, in selection order, each once.
    fn wholes(&self) -> Vec<Entity> {
        let mut wholes: Vec<Entity> = Vec::new();
        for &o in &self.selection.objects {
            let whole = self.objects.whole(o);
            if !wholes.contains(&whole) {
                wholes.push(whole);
            }
        }
        wholes
    }

    /// The behaviour of `object`, with this frame's edits.
    fn behavior(&self, object: Entity) -> Behavior {
        match self.edited.get(&object) {
            Some(b) => b.clone(),
            None => self.behaviors.of(object),
        }
    }

    fn say(&mut self, message: impl Into<String>) {
        self.notice.0 = Some(message.into());
    }

    /// Applies a chunk's afters (or befores when `undo`) and records nothing.
    fn apply_chunk(&mut self, chunk: &Chunk, undo: bool) {
        for e in chunk.transform_edits() {
            let (pose, links) = if undo {
                (e.before, &e.links_before)
            } else {
                (e.after, &e.links_after)
            };
            if self.links.object(e.object).is_none() {
                continue;
            }
            self.pending.push((e.object, pose));
            self.links.set_links(e.object, links);
        }
    }

    /// Applies a new chunk and closes it in the log.
    fn commit(&mut self, chunk: Chunk) {
        self.apply_chunk(&chunk, false);
        self.log.push(chunk);
    }

    /// Moves the selection point (and the focal object's grasp) with `motion`.
    fn move_selection_point(&mut self, motion: Affine3A) {
        if let Some(p) = self.selection.point {
            self.selection.regrasp(motion.transform_point3(p));
        }
    }

    fn command(&mut self, command: &Command) {
        match command {
            Command::Behavior(edit) => self.behavior_edit(edit),
            Command::Offset(offset) => {
                self.numeric(command, Ok(Affine3A::from_translation(*offset)));
            }
            Command::Simulate => self.simulate(),
            Command::Joint { part, value } => self.set_joint(command, part, *value),
            Command::ToggleDoor => self.toggle_door(command),
            &Command::Rotate { axis, degrees } => {
                let motion = match self.selection.focal {
                    Some(focal) => {
                        let c = self
                            .objects
                            .bounds(focal)
                            .map_or(Vec3::ZERO, |b| b.center());
                        Ok(Affine3A::from_translation(c)
                            * Affine3A::from_quat(rotation(axis, degrees))
                            * Affine3A::from_translation(-c))
                    }
                    None => Err("nothing is selected".to_owned()),
                };
                self.numeric(command, motion);
            }
            _ => {}
        }
    }

    /// The edits of part `entity` going to `value` (held to its limits), what rests on it
    /// riding along; none for an entity that is no part.
    fn joint_edits(&mut self, entity: Entity, value: f32) -> Option<Vec<ObjectEdit>> {
        let joint = self.objects.joint(entity)?;
        let parent = self
            .objects
            .part(entity)
            .and_then(|p| self.objects.placement(p.parent))?;
        let now = self.objects.placement(entity)?;
        let target = parent * joint.motion(joint.clamp(value));
        let group = moving_group(self.job, &mut self.links, &[entity], self.grouping);
        Some(group_edits(
            &self.objects,
            &self.links,
            &group,
            target * now.inverse(),
            None,
        ))
    }

    /// `joint.<part>=<value>`: part `part` of every selected object (or of the object a selected
    /// part belongs to) at `value`, held to its limits; what rests on the part moves with it.
    /// One gesture.
    fn set_joint(&mut self, command: &Command, part: &str, value: f32) {
        if self.drag.active.is_some() {
            return self.say(format!("{command}: finish the drag first"));
        }
        if self.selection.objects.is_empty() {
            return self.say(format!("{command}: nothing is selected"));
        }
        let mut edits = Vec::new();
        for whole in self.wholes() {
            let found = self
                .objects
                .all_parts(whole)
                .into_iter()
                .find(|&p| self.objects.part_name(p) == Some(part));
            if let Some(more) = found.and_then(|entity| self.joint_edits(entity, value)) {
                edits.extend(more);
            }
        }
        if edits.is_empty() {
            return self.say(format!("{command}: no selected object has a part `{part}`"));
        }
        self.commit(Chunk::transforms(&command.to_string(), edits));
    }

    /// `door.toggle`: the door leaf nearest the eye in front of it (within [`DOOR_REACH`])
    /// opens to [`DOOR_OPENED`] when closed, and closes when open. One gesture.
    fn toggle_door(&mut self, command: &Command) {
        if self.drag.active.is_some() {
            return self.say(format!("{command}: finish the drag first"));
        }
        let camera = self.avatar.camera();
        let ahead = (camera.forward() * Vec3::new(1.0, 1.0, 0.0)).normalize_or_zero();
        let db = self.objects.db();
        let mut best: Option<(f32, Entity, f32)> = None;
        for leaf in &db.door_leaves {
            let Some(entity) = self.objects.entity(leaf.row) else {
                continue;
            };
            let (Some(class), Some(placement)) =
                (db.classes.get(leaf.class), self.objects.placement(entity))
            else {
                continue;
            };
            // Where the closed leaf stands: the doorway.
            let to = (class.bounds.center() - camera.eye) * Vec3::new(1.0, 1.0, 0.0);
            let distance = to.length();
            if distance > DOOR_REACH || to.dot(ahead) <= 0.0 {
                continue;
            }
            if best.is_none_or(|(d, _, _)| distance < d) {
                best = Some((distance, entity, leaf.value_at(placement)));
            }
        }
        let Some((_, entity, value)) = best else {
            return self.say(format!("{command}: no door in front of you"));
        };
        let target = if value < 1.0 { DOOR_OPENED } else { 0.0 };
        if let Some(edits) = self.joint_edits(entity, target) {
            self.commit(Chunk::transforms(&command.to_string(), edits));
        }
    }

    /// The simulation's parameters under the options.
    fn settle_params(&self) -> SettleParams {
        SettleParams {
            repulsion: self.repulsion,
            ..SettleParams::default()
        }
    }

    /// `simulate`: each selected object settles from where it is, its group riding on it, in
    /// selection order, each seeing where the ones before it came to rest; one gesture.
    fn simulate(&mut self) {
        if self.drag.active.is_some() {
            return self.say("simulate: finish the drag first");
        }
        if self.selection.objects.is_empty() {
            return self.say("simulate: nothing is selected");
        }
        let params = self.settle_params();
        let mut moved: BTreeMap<Entity, Affine3A> = BTreeMap::new();
        let mut edits = Vec::new();
        let mut report = Vec::new();
        let rode = |moved: &BTreeMap<Entity, Affine3A>, o: Entity| moved.contains_key(&o);
        for entity in self.wholes() {
            if rode(&moved, entity) {
                // It rode on an object settled before it.
                continue;
            }
            let group: Vec<Entity> =
                moving_group(self.job, &mut self.links, &[entity], self.grouping)
                    .into_iter()
                    .filter(|&m| !rode(&moved, m))
                    .collect();
            let moving = &group;
            let Some(start) = self.objects.placement(entity) else {
                continue;
            };
            let Some((settled, links)) =
                simulate(&self.objects, entity, start, moving, &moved, &params)
            else {
                continue;
            };
            let motion = settled.pose * start.inverse();
            let group_moves = group_edits(
                &self.objects,
                &self.links,
                &group,
                motion,
                Some((entity, links)),
            );
            for edit in &group_moves {
                moved.insert(edit.object, edit.after);
            }
            edits.extend(group_moves);
            let name = self.objects.name(entity);
            report.push(match settled.outcome {
                Outcome::Rest => format!("{name} settled in {} steps", settled.iterations),
                Outcome::Stuck => format!(
                    "{name} is stuck after {} steps (raise option.repulsion)",
                    settled.iterations
                ),
                Outcome::Moving => {
                    format!("{name} was still moving after {} steps", settled.iterations)
                }
            });
        }
        if let Some(focal) = self.selection.focal {
            let at = moved.get(&focal).zip(self.objects.placement(focal));
            if let Some((after, before)) = at {
                let motion = *after * before.inverse();
                self.move_selection_point(motion);
            }
        }
        self.commit(Chunk::transforms("simulate", edits));
        self.say(report.join("; "));
    }

    fn behavior_edit(&mut self, edit: &BehaviorEdit) {
        if self.selection.objects.is_empty() {
            return self.say("behaviour: nothing is selected");
        }
        for &object in &self.selection.objects.clone() {
            let mut behavior = self.behavior(object);
            if let Err(e) = edit.apply(&mut behavior, self.registry) {
                return self.say(e.to_string());
            }
            self.edited.insert(object, behavior);
        }
    }

    fn numeric(&mut self, command: &Command, motion: Result<Affine3A, String>) {
        if self.drag.active.is_some() {
            return self.say(format!("{command}: finish the drag first"));
        }
        let motion = match motion {
            Ok(m) if !self.selection.objects.is_empty() => m,
            Ok(_) => return self.say(format!("{command}: nothing is selected")),
            Err(e) => return self.say(format!("{command}: {e}")),
        };
        let group = self.whole_group();
        let label = command.to_string();
        let chunk = moved_chunk(&self.objects, &self.links, &label, &group, motion, None);
        self.commit(chunk);
        self.move_selection_point(motion);
    }

    fn press(&mut self, click: &Click) {
        if self.drag.active.is_some() || !(click.mods.shift || click.mods.ctrl) {
            return;
        }
        let mode = match click.button {
            Button::Left => DragMode::Translate,
            Button::Middle => DragMode::Rotate,
            Button::Right => return,
        };
        let Some(pixel) = click.pointer else {
            return;
        };
        match click.hit {
            Some(p) if self.selection.contains(p.object) => {
                self.selection.focus(p.object, p.point);
                self.begin(p.object, p.point, mode, click.button, pixel);
            }
            _ if click.mods.ctrl && click.button == Button::Left => self.warp(pixel),
            _ => {}
        }
    }

    fn begin(
        &mut self,
        focal: Entity,
        point: Vec3,
        mode: DragMode,
        button: Button,
        pixel: [f32; 2],
    ) {
        let mut behavior = self.behavior(focal);
        if self.objects.joint(focal).is_some() {
            // A part moves along its joint whatever behaviour it was given.
            behavior = Behavior {
                relocation: walkedit_engine::database::JOINT_RELOCATION.to_owned(),
                associations: Vec::new(),
            };
        }
        let holds = |b: &Behavior, name: &str| b.associations.iter().any(|a| a == name);
        if self.simulation && !holds(&behavior, "settle") {
            // Simulation while held: the chain's result pulls the object, which settles.
            behavior.associations.push("settle".to_owned());
        } else if self.collision && !self.simulation && !holds(&behavior, "solid") {
            // Collision-checked dragging: the whole motion is checked last.
            behavior.associations.push("solid".to_owned());
        }
        if behavior.relocation == "scale" && !self.scaling {
            return self.say("scaling is off: turn it on in the options (option.scaling=on)");
        }
        let Some(grab_ray) = pixel_ray(&self.avatar.camera(), self.viewport, pixel) else {
            return;
        };
        let group = self.group();
        let entity = focal;
        let Some(mut manipulation) =
            Manipulation::begin(&self.objects, entity, point, group, behavior, mode)
        else {
            return;
        };
        if let Some(scratch) = manipulation.association_scratch_mut("settle") {
            scratch.get_or_insert_with(|| Simulation::new(self.settle_params()));
        }
        self.drag.active = Some(Active {
            manipulation,
            button,
            grab_pixel: Vec2::from(pixel),
            grab_ray,
            links_before: self.links.links(entity),
            moved: false,
            stepped: false,
        });
    }

    /// The release of the held button: a click (the pointer never left the grab) ends the
    /// manipulation with nothing to commit; a drag is marked released, its last pointer this
    /// frame's, so `relocate` and `associate` step it as any frame and `commit` closes it.
    fn release(&mut self, click: &Click) {
        if self.drag.releasing {
            return;
        }
        let Some(active) = self
            .drag
            .active
            .as_ref()
            .filter(|a| a.button == click.button)
        else {
            return;
        };
        let moved = active.moved
            || active.stepped
            || click
                .pointer
                .is_some_and(|p| Vec2::from(p) != active.grab_pixel);
        if !moved {
            // A click: nothing moved, nothing to commit.
            self.drag.active = None;
            return;
        }
        self.drag.pointer = click
            .pointer
            .and_then(|p| pointer_drag(active, &self.avatar, self.viewport, p));
        self.drag.releasing = true;
    }

    fn warp(&mut self, pixel: [f32; 2]) {
        let Some(focal) = self.selection.focal else {
            return;
        };
        if self.objects.part(focal).is_some() {
            return self
                .say("warp: a part moves only along its joint (U selects the whole object)");
        }
        let camera = self.avatar.camera();
        let Some(ray) = pixel_ray(&camera, self.viewport, pixel) else {
            return;
        };
        let group = self.group();
        let entity = focal;
        let probe = Probe::new(&self.objects, camera.eye, &group);
        let chain = self.behavior(focal).associations;
        let Some((motion, links)) = warp(self.registry, &chain, entity, &probe, &ray) else {
            return self.say("warp: nothing under the cursor");
        };
        let chunk = moved_chunk(
            &self.objects,
            &self.links,
            "warp",
            &group,
            motion,
            Some((focal, links)),
        );
        self.commit(chunk);
        self.move_selection_point(motion);
    }
}

/// Takes the drag system's state out of `world` for a frame.
fn take_edit(world: &mut World) -> (Drag, Selection, EditLog, Notice) {
    (
        std::mem::take(world.resource_mut::<Drag>()),
        std::mem::take(world.resource_mut::<Selection>()),
        std::mem::take(world.resource_mut::<EditLog>()),
        std::mem::take(world.resource_mut::<Notice>()),
    )
}

/// The `drag` system: commands, presses (begin, warp) and releases (commit); see the module
/// docs.
pub fn drag_system(world: &mut World) {
    let frame = world.resource::<InputFrame>().clone();
    let (mut drag, selection, mut log, notice) = take_edit(world);
    log.keep_redo = world.resource::<Settings>().redo == RedoMode::Insert;
    drag.pointer = None;
    drag.adp = None;
    let settings = world.resource::<Settings>();
    let mut edit = Edit {
        objects: Objects::of_world(world),
        registry: world.resource::<Registry>(),
        job: world.resource::<GroupJob>(),
        avatar: *world.resource::<Avatar>(),
        viewport: *world.resource::<Viewport>(),
        grouping: settings.grouping,
        scaling: settings.scaling,
        collision: settings.collision,
        simulation: settings.simulation,
        repulsion: settings.repulsion,
        drag,
        selection,
        links: LinkCache::new(world),
        log,
        behaviors: ObjectBehaviors::of_world(world),
        edited: BTreeMap::new(),
        notice,
        pending: Vec::new(),
    };
    if !frame.commands.is_empty() || !frame.pressed.is_empty() {
        // A new gesture or command: the last one's notice has been seen.
        edit.notice.0 = None;
    }
    if let Some(refused) = frame.refused.last() {
        edit.say(refused.clone());
    }
    for command in &frame.commands {
        edit.command(command);
    }
    for click in &frame.pressed {
        edit.press(click);
    }
    for click in &frame.released {
        edit.release(click);
    }
    if let Some(active) = edit.drag.active.as_mut().filter(|_| !edit.drag.releasing) {
        if let Some(pixel) = frame.pointer {
            let pointer = pointer_drag(active, &edit.avatar, edit.viewport, pixel);
            // Until the pointer (or the eye) leaves the grab, the gesture may still be a
            // click: nothing is stepped, so a click moves nothing and commits nothing.
            active.moved |= pointer
                .as_ref()
                .is_some_and(|p| p.pixel != active.grab_pixel || p.ray != active.grab_ray);
            if active.moved {
                edit.drag.pointer = pointer;
            }
        }
    }
    let Edit {
        drag,
        selection,
        links,
        log,
        edited,
        notice,
        pending,
        ..
    } = edit;
    let links = links.finish();
    links.apply(world);
    world.resource_mut::<PendingPlacements>().extend(pending);
    *world.resource_mut::<Drag>() = drag;
    *world.resource_mut::<Selection>() = selection;
    *world.resource_mut::<EditLog>() = log;
    for (object, behavior) in edited {
        set_behavior(world, object, behavior);
    }
    *world.resource_mut::<Notice>() = notice;
}

/// The `relocate` system: the focal object's relocation from the grab pose by this frame's
/// pointer.
pub fn relocate_system(world: &mut World) {
    let mut drag = std::mem::take(world.resource_mut::<Drag>());
    if let (Some(active), Some(pointer)) = (&mut drag.active, drag.pointer) {
        let objects = Objects::of_world(world);
        let registry = world.resource::<Registry>();
        drag.adp = Some(active.manipulation.relocate(&objects, registry, &pointer));
        active.stepped = true;
    }
    *world.resource_mut::<Drag>() = drag;
}

/// The `associate` system: the chain on the relocated packet; the group's poses become
/// pending and the selection point follows.
pub fn associate_system(world: &mut World) {
    let mut drag = std::mem::take(world.resource_mut::<Drag>());
    if let (Some(active), Some(adp), Some(pointer)) =
        (&mut drag.active, drag.adp.take(), drag.pointer)
    {
        let objects = Objects::of_world(world);
        let registry = world.resource::<Registry>();
        let motion = active
            .manipulation
            .associate(&objects, registry, adp, pointer.eye);
        let point = motion.transform_point3(active.manipulation.point());
        let poses: Vec<_> = active.manipulation.poses().collect();
        world.resource_mut::<PendingPlacements>().extend(poses);
        world.resource_mut::<Selection>().regrasp(point);
    }
    *world.resource_mut::<Drag>() = drag;
}
