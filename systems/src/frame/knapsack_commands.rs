//! The `knapsack` system (thesis §3.4): every command that stows, copies, pastes or renames
//! objects through the [`Knapsack`], and `delete` (`undo` and `redo` are the `undo` system's,
//! [`super::undo`], which runs just before).
//!
//! # Commands
//! - `delete` (Del): stows the selection and its group for good (one chunk).
//! - `knapsack.cut` (Ctrl+X): stows the selection and its group as one new item.
//! - `knapsack.copy` (Ctrl+C): copies of the selection and its group (links inside the group
//!   go copy to copy) go into the knapsack as one new item; the originals stay.
//! - `knapsack.paste` (Ctrl+V): the selected item (or the last) leaves the knapsack: restored,
//!   and warped like a ctrl+click warp — its focal object's bounds against the surface under
//!   the pointer (the viewport centre without one), then its chain — the group following the
//!   same motion. The pasted focal object becomes the selection.
//! - `knapsack.paste_copy`: the same with a copy of the item; the item stays.
//! - `knapsack.rename=<name>`: renames the item's focal object; a taken name is refused.
//! - `knapsack.delete`: the item leaves the list; its objects stay stowed for good.
//! - `knapsack.load=<path>`: objects from an OBJ or `.walk` file become new stowed objects,
//!   one item each ([`super::knapsack_load`]).
//! - `knapsack.select=<index>`: picks the item the other commands act on (not logged).
//!
//! Every command but `knapsack.select` closes one chunk in the log. The system runs after
//! `commit` and `undo`, so in one frame the drag system's commands and a drag's release come
//! first; it first applies what they left pending, so the two compose.

use std::collections::BTreeMap;

use crate::association::{warp, Links, Probe, Registry};
use glam::{Affine3A, Vec3};
use walkedit_ecs::{Entity, World};
use walkedit_engine::database::ObjectTable;

use crate::entity_index::ObjectEntities;
use crate::objects::Objects;

use super::avatar::{Avatar, Viewport};
use super::behaviors::ObjectBehaviors;
use super::command::{check_name, Command, KnapsackCommand};
use super::copies::{name_taken, part_copy_name, CopyNames};
use super::edit_log::{self, Chunk, EditLog, ObjectEdit, Operation};
use super::group::{moving_group, GroupJob};
use super::input_frame::InputFrame;
use super::knapsack::{Item, Knapsack};
use super::knapsack_load::load_into_knapsack;
use super::links::LinkCache;
use super::manipulation::Drag;
use super::notice::Notice;
use super::projection::pixel_ray;
use super::selection::Selection;
use super::settings::{RedoMode, Settings};
use super::stowed::Presences;
use super::sync_spatial::apply_pending;

/// Only the links of `links` to objects of `group` (ascending; `map` renames them), the
/// structure and everything else outside dropped: what a stowed object keeps.
fn links_inside(links: &Links, group: &[Entity], map: &dyn Fn(Entity) -> Entity) -> Links {
    Links {
        rests_on: links
            .rests_on
            .iter()
            .filter(|t| group.binary_search(t).is_ok())
            .map(|&t| map(t))
            .collect(),
    }
}

/// The knapsack system's view of the world for one command.
struct Run<'w> {
    world: &'w mut World,
}

impl Run<'_> {
    fn say(&mut self, message: impl Into<String>) {
        self.world.resource_mut::<Notice>().0 = Some(message.into());
    }

    fn grouping(&self) -> bool {
        self.world.resource::<Settings>().grouping
    }

    /// The selection's moving group (placed objects only) and its focal object.
    fn selected_group(&mut self) -> Option<(usize, Vec<usize>)> {
        let selection = self.world.resource::<Selection>();
        let stowed = Presences::of_world(self.world);
        let entities = self.world.resource::<ObjectEntities>();
        let placed = |o: Entity| entities.row_of(o).filter(|&r| stowed.is_placed(r));
        // A selected part stands for its whole object: parts go where their object goes.
        let whole = Objects::of_world(self.world);
        let mut objects: Vec<Entity> = selection
            .objects
            .iter()
            .map(|&o| whole.whole(o))
            .filter(|&o| placed(o).is_some())
            .collect();
        let mut seen = Vec::with_capacity(objects.len());
        objects.retain(|&o| {
            let first = !seen.contains(&o);
            seen.push(o);
            first
        });
        let focal = selection
            .focal
            .map(|f| whole.whole(f))
            .filter(|f| objects.contains(f))
            .or_else(|| objects.first().copied())?;
        let focal = placed(focal)?;
        let grouping = self.grouping();
        let world = &mut *self.world;
        let mut links = LinkCache::new(world);
        let group = moving_group(world.resource::<GroupJob>(), &mut links, &objects, grouping);
        links.finish().apply(world);
        let stowed = Presences::of_world(self.world);
        let entities = self.world.resource::<ObjectEntities>();
        let mut group: Vec<usize> = group
            .into_iter()
            .filter_map(|o| entities.row_of(o))
            .filter(|&r| stowed.is_placed(r))
            .collect();
        group.sort_unstable();
        Some((focal, group))
    }

    fn run(&mut self, command: &Command) {
        let busy = self.world.resource::<Drag>().is_active();
        let ours = match command {
            Command::Delete | Command::Knapsack(_) => true,
            Command::Program(name) => name.starts_with("knapsack."),
            _ => false,
        };
        let structure = self
            .world
            .get_resource::<super::structure_edit::StructureEdit>()
            .is_some_and(|s| s.took_delete);
        if !ours || (structure && *command == Command::Delete) {
            return;
        }
        let label = command.to_string();
        if busy {
            return self.say(format!("{label}: finish the drag first"));
        }
        match command {
            Command::Delete => self.stow(&label, false),
            Command::Knapsack(k) => match k {
                KnapsackCommand::Cut => self.stow(&label, true),
                KnapsackCommand::Copy => self.copy_in(),
                KnapsackCommand::Paste => self.paste(false),
                KnapsackCommand::PasteCopy => self.paste(true),
                KnapsackCommand::Delete => self.drop_item(),
                KnapsackCommand::Rename(name) => self.rename(name),
                KnapsackCommand::Select(index) => self.select(*index),
                KnapsackCommand::Load(path) => match load_into_knapsack(self.world, path) {
                    Ok(chunk) => edit_log::commit(self.world, chunk),
                    Err(e) => self.say(format!("knapsack.load: {e}")),
                },
            },
            _ => self.say(format!("{label}: takes an argument ({label}=…)")),
        }
    }

    /// `delete` (`into_knapsack` false) and `knapsack.cut`.
    fn stow(&mut self, command: &str, into_knapsack: bool) {
        let Some((focal, group)) = self.selected_group() else {
            return self.say(format!("{command}: nothing is selected"));
        };
        let links = LinkCache::new(self.world);
        let members = self.world.resource::<ObjectEntities>().of_rows(&group);
        let ops = group
            .iter()
            .filter_map(|&object| {
                let object = links.entity(object)?;
                let links_before = links.links(object);
                Some(Operation::Delete {
                    object,
                    links_after: links_inside(&links_before, &members, &|o| o),
                    links_before,
                })
            })
            .collect();
        let selection = self.world.resource::<Selection>().clone();
        let knapsack = self.world.resource::<Knapsack>().clone();
        let mut after = knapsack.clone();
        if into_knapsack {
            after
                .items
                .extend(Item::of_objects(self.world, focal, &group));
            after.selected = None;
        }
        edit_log::commit(
            self.world,
            Chunk {
                label: command.to_owned(),
                ops,
                selection: Some((selection, Selection::default())),
                knapsack: into_knapsack.then_some((knapsack, after)),
            },
        );
    }

    /// The copy nodes of `group` (new objects appended after the last, each with an entity
    /// spawned bare for it now, so the nodes can name it before it exists), the copies' indices
    /// and entities in the same order, and the copy of `focal`.
    fn copies_of(
        &mut self,
        focal: usize,
        group: &[usize],
    ) -> (Vec<Operation>, Vec<(usize, Entity)>, usize) {
        let first = self.world.resource::<ObjectEntities>().len();
        let index_of = |o: usize| first + group.binary_search(&o).unwrap_or(0);
        let entities = self.world.resource::<ObjectEntities>();
        let source_entities: Option<Vec<Entity>> = group.iter().map(|&s| entities.of(s)).collect();
        // Every object has its entity: a source without one copies nothing.
        let Some(source_entities) = source_entities else {
            return (Vec::new(), Vec::new(), focal);
        };
        let objects = Objects::of_world(self.world);
        let placements: Option<Vec<Affine3A>> = source_entities
            .iter()
            .map(|&e| objects.placement(e))
            .collect();
        // Every source stands somewhere: one that does not copies nothing (before any entity
        // is made, so none is left behind and the copies' rows stay consecutive).
        let Some(placements) = placements else {
            return (Vec::new(), Vec::new(), focal);
        };
        let copy_entities: Vec<Entity> = group.iter().map(|_| self.world.spawn(())).collect();
        let mut names = *self.world.resource::<CopyNames>();
        let mut ops = Vec::with_capacity(group.len());
        let mut copies = Vec::with_capacity(group.len());
        let mut taken: Vec<String> = Vec::new();
        let mut copy_names: BTreeMap<usize, String> = BTreeMap::new();
        let links = LinkCache::new(self.world);
        let mut sorted = source_entities.clone();
        sorted.sort_unstable();
        let copy_of = |e: Entity| {
            let at = source_entities.iter().position(|&s| s == e).unwrap_or(0);
            copy_entities[at]
        };
        let sources: Vec<(usize, Entity, Links)> = group
            .iter()
            .zip(&source_entities)
            .map(|(&s, &e)| (s, e, links_inside(&links.links(e), &sorted, &copy_of)))
            .collect();
        for (k, (((_, source_entity, links), &object), &placement)) in sources
            .into_iter()
            .zip(&copy_entities)
            .zip(&placements)
            .enumerate()
        {
            let objects = Objects::of_world(self.world);
            let taken_in_world = |n: &str| objects.named(n).is_some();
            // A part's copy is named after its owner's copy, which comes first (lower row).
            let owner_copy = objects.part(source_entity).and_then(|p| {
                let at = source_entities.iter().position(|&s| s == p.owner)?;
                copy_names.get(&at).cloned()
            });
            let name = match owner_copy
                .and_then(|owner| part_copy_name(&objects, source_entity, &owner))
                .filter(|n| !taken_in_world(n) && !taken.contains(n))
            {
                Some(name) => name,
                None => loop {
                    let name = names.name_for(&taken_in_world, objects.name(source_entity));
                    if !taken.contains(&name) {
                        break name;
                    }
                },
            };
            copy_names.insert(k, name.clone());
            taken.push(name.clone());
            copies.push((first + k, object));
            ops.push(Operation::Copy {
                source: source_entity,
                object,
                name,
                placement,
                links,
            });
        }
        *self.world.resource_mut::<CopyNames>() = names;
        (ops, copies, index_of(focal))
    }

    /// `knapsack.copy`.
    fn copy_in(&mut self) {
        let Some((focal, group)) = self.selected_group() else {
            return self.say("knapsack.copy: nothing is selected");
        };
        let (mut ops, copies, focal_copy) = self.copies_of(focal, &group);
        let stows: Vec<Operation> = ops
            .iter()
            .map(|op| match op {
                Operation::Copy { object, links, .. } => Operation::Delete {
                    object: *object,
                    links_before: links.clone(),
                    links_after: links.clone(),
                },
                other => other.clone(),
            })
            .collect();
        ops.extend(stows);
        let knapsack = self.world.resource::<Knapsack>().clone();
        let mut chunk = Chunk {
            label: "knapsack.copy".to_owned(),
            ops,
            selection: None,
            knapsack: None,
        };
        // The copies' entities are spawned as their nodes are done: the item names them after.
        edit_log::apply_chunk(self.world, &chunk, false);
        let mut after = knapsack.clone();
        after.items.extend(Item::of_objects(
            self.world,
            focal_copy,
            &copies.iter().map(|&(i, _)| i).collect::<Vec<_>>(),
        ));
        after.selected = None;
        self.world.resource_mut::<Knapsack>().clone_from(&after);
        chunk.knapsack = Some((knapsack, after));
        self.world.resource_mut::<EditLog>().push(chunk);
    }

    /// The warp of `focal` (its group `moving` blind to the probes) to the surface under the
    /// pointer, then its chain: the motion and the focal object's new links.
    fn warp(&self, focal: usize, moving: &[usize]) -> Result<(Affine3A, Links), String> {
        let avatar = self.world.resource::<Avatar>();
        let viewport = *self.world.resource::<Viewport>();
        let pixel = self
            .world
            .resource::<InputFrame>()
            .pointer
            .unwrap_or([viewport.width as f32 / 2.0, viewport.height as f32 / 2.0]);
        let camera = avatar.camera();
        let ray = pixel_ray(&camera, viewport, pixel).ok_or("the pointer is off the view")?;
        let entities = self.world.resource::<ObjectEntities>();
        let moving = entities.of_rows(moving);
        let entity = entities.of(focal).ok_or("the object has no entity")?;
        let objects = Objects::of_world(self.world);
        let probe = Probe::new(&objects, camera.eye, &moving);
        let chain = ObjectBehaviors::of_world(self.world)
            .of(entity)
            .associations;
        let registry = self.world.resource::<Registry>();
        warp(registry, &chain, entity, &probe, &ray)
            .ok_or_else(|| "nothing under the cursor".to_owned())
    }

    /// `knapsack.paste` (`copy` false) and `knapsack.paste_copy`.
    fn paste(&mut self, copy: bool) {
        let label = if copy {
            "knapsack.paste_copy"
        } else {
            "knapsack.paste"
        };
        let knapsack = self.world.resource::<Knapsack>().clone();
        let Some(at) = knapsack.current() else {
            return self.say(format!("{label}: the knapsack is empty"));
        };
        let Some((item_focal, item_group)) = knapsack.items[at].objects(self.world) else {
            return self.say(format!("{label}: the item's objects are gone"));
        };
        let (motion, focal_links) = match self.warp(item_focal, &item_group) {
            Ok(warp) => warp,
            Err(e) => return self.say(format!("{label}: {e}")),
        };
        let (mut ops, objects, focal) = if copy {
            self.copies_of(item_focal, &item_group)
        } else {
            let links = LinkCache::new(self.world);
            let objects: Vec<(usize, Entity)> = item_group
                .iter()
                .filter_map(|&o| Some((o, links.entity(o)?)))
                .collect();
            let ops = objects
                .iter()
                .map(|&(_, object)| Operation::Restore { object })
                .collect();
            (ops, objects, item_focal)
        };
        let links = LinkCache::new(self.world);
        let view = Objects::of_world(self.world);
        let Some(focal_entity) = objects.iter().find(|&&(i, _)| i == focal).map(|&(_, e)| e) else {
            return self.say(format!("{label}: the item's objects are gone"));
        };
        for (&(_, entity), &source) in objects.iter().zip(&item_group) {
            let Some(before) = view.placement_of(source) else {
                continue;
            };
            let links_before = if copy {
                match ops.iter().find(|op| op.object() == Some(entity)) {
                    Some(Operation::Copy { links, .. }) => links.clone(),
                    _ => Links::none(),
                }
            } else {
                links.links(entity)
            };
            ops.push(Operation::Transform(ObjectEdit::member(
                entity,
                (before, motion * before),
                links_before,
                Some((focal_entity, &focal_links)),
            )));
        }
        let center = view
            .bounds_of(item_focal)
            .map_or(Vec3::ZERO, |b| b.center());
        let mut selection = Selection::default();
        selection.select_only(focal_entity, motion.transform_point3(center));
        let mut after = knapsack.clone();
        if !copy {
            after.items.remove(at);
            after.selected = None;
        }
        let before_selection = self.world.resource::<Selection>().clone();
        edit_log::commit(
            self.world,
            Chunk {
                label: label.to_owned(),
                ops,
                selection: Some((before_selection, selection)),
                knapsack: (!copy).then_some((knapsack, after)),
            },
        );
    }

    /// `knapsack.rename=<name>`.
    fn rename(&mut self, name: &str) {
        if let Err(e) = check_name(name) {
            return self.say(format!("knapsack.rename: {e}"));
        }
        let knapsack = self.world.resource::<Knapsack>();
        let Some(at) = knapsack.current() else {
            return self.say("knapsack.rename: the knapsack is empty");
        };
        let Some((object, _)) = knapsack.items[at].objects(self.world) else {
            return self.say("knapsack.rename: the item's objects are gone");
        };
        let Some(entity) = LinkCache::new(self.world).entity(object) else {
            return self.say("knapsack.rename: the item's objects are gone");
        };
        let from = Objects::of_world(self.world).name(entity).to_owned();
        if from == name {
            return;
        }
        if name_taken(self.world, name) {
            return self.say(format!("knapsack.rename: the name {name:?} is taken"));
        }
        edit_log::commit(
            self.world,
            Chunk {
                label: "knapsack.rename".to_owned(),
                ops: vec![Operation::Rename {
                    object: entity,
                    from,
                    to: name.to_owned(),
                }],
                ..Chunk::default()
            },
        );
    }

    /// `knapsack.delete`.
    fn drop_item(&mut self) {
        let knapsack = self.world.resource::<Knapsack>().clone();
        let Some(at) = knapsack.current() else {
            return self.say("knapsack.delete: the knapsack is empty");
        };
        let mut after = knapsack.clone();
        after.items.remove(at);
        after.selected = None;
        edit_log::commit(
            self.world,
            Chunk {
                label: "knapsack.delete".to_owned(),
                knapsack: Some((knapsack, after)),
                ..Chunk::default()
            },
        );
    }

    /// `knapsack.select=<index>`.
    fn select(&mut self, index: usize) {
        let count = self.world.resource::<Knapsack>().items.len();
        match index {
            i if i < count => self.world.resource_mut::<Knapsack>().selected = Some(i),
            _ => self.say(format!(
                "knapsack.select: {index} is not an item (the knapsack holds {count})"
            )),
        }
    }
}

/// The `knapsack` system: `delete`, `undo`, `redo` and the `knapsack.*` commands; see the
/// module docs.
pub fn knapsack_system(world: &mut World) {
    let insert = world.resource::<Settings>().redo == RedoMode::Insert;
    world.resource_mut::<EditLog>().keep_redo = insert;
    let commands = world.resource::<InputFrame>().commands.clone();
    if commands.is_empty() {
        return;
    }
    // What the drag system moved this frame lands first, so the log's befores are current.
    apply_pending(world);
    let mut run = Run { world };
    for command in &commands {
        run.run(command);
    }
}
