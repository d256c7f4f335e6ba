//! The world as a shared document sees it (thesis §5.3, several users in one building): every
//! object of the scene, by name, as a [`SharedObject`] — its class, what it rests on, its
//! placement, whether it is placed, stowed or gone, its own behaviour and its joint values —
//! and the [`SharedSync`] resource through which the collaboration client and the frame's
//! systems trade them.
//!
//! # Design
//! An object resting on another object is placed *relative to it* (the first object among its
//! references is its frame); one resting on structure, or on nothing, is placed in the world.
//! That is implicit grouping (thesis §3.2.5) written into the document: moving a table changes
//! the table's record alone, because the cup on it keeps its place on the table, so a user
//! moving the table and another sliding the cup along it at the same moment both keep their
//! edits, and the cup is on the table wherever the table went.
//!
//! Every client computes an object's world placement from the records the same way
//! ([`world_pose`], parents first), so all clients of one document place every object on the
//! same bits, the author of a gesture included (`shared_publish` puts its objects on those
//! bits once the gesture is written).
//!
//! Parts of articulated objects are not records of their own: the whole's record carries its
//! joint values, and the parts are placed from them.

use std::collections::BTreeMap;

use glam::Affine3A;
use walkedit_ecs::{Entity, StateHash, StateHasher, World};

use super::behaviors::ObjectBehaviors;
use super::links::LinkCache;
use super::stowed::{Presence, Presences};
use crate::grouping::{gather_all, GatherWorld};
use crate::objects::Objects;

/// How far two records' placements may differ (metres, or the matrix's unitless entries) and
/// still be the same: a parent moved with its children recomputes their relative placements
/// a few bits off, which is no change.
pub const SAME_POSE: f32 = 1e-5;

/// One object as the shared document holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct SharedObject {
    /// Its class's name.
    pub class: String,
    /// The names of the objects or structure it rests on, in the order found.
    pub on: Vec<String>,
    /// Its placement, relative to its frame (the first object among `on`; the world when there
    /// is none): the columns of the affine map, x axis, y axis, z axis, translation.
    pub pose: [f32; 12],
    /// Placed, stowed (deleted or in a knapsack) or gone (an undone copy).
    pub presence: Presence,
    /// Its own behaviour (relocation, then associations), when it has one.
    pub behavior: Option<Vec<String>>,
    /// Its parts' joint values, in its class's part order (none for a rigid object).
    pub joints: Vec<(String, f32)>,
}

impl SharedObject {
    /// Whether `other` is this record, placements compared within [`SAME_POSE`].
    #[must_use]
    pub fn same(&self, other: &Self) -> bool {
        self.class == other.class
            && self.on == other.on
            && self.presence == other.presence
            && self.behavior == other.behavior
            && self.joints == other.joints
            && self
                .pose
                .iter()
                .zip(&other.pose)
                .all(|(a, b)| (a - b).abs() <= SAME_POSE)
    }

    /// The placement as an affine map.
    #[must_use]
    pub fn affine(&self) -> Affine3A {
        Affine3A::from_cols_array(&self.pose)
    }
}

/// One change to the shared document: `name`'s record set (or removed, for `None`).
#[derive(Clone, Debug, PartialEq)]
pub struct SharedChange {
    /// The object's name (the document's key).
    pub name: String,
    /// Its record; `None` when the name is no longer used (the object was renamed).
    pub record: Option<SharedObject>,
    /// The name it had before, when the change renames it.
    pub renamed_from: Option<String>,
    /// The object it was copied from, when it was made during a session.
    pub copy_of: Option<String>,
}

impl SharedChange {
    /// `name`'s record set.
    #[must_use]
    pub fn set(name: &str, record: SharedObject) -> Self {
        Self {
            name: name.to_owned(),
            record: Some(record),
            renamed_from: None,
            copy_of: None,
        }
    }
}

/// The collaboration bridge (resource; present only while the editor is joined to a shared
/// document): remote changes waiting to enter the world, the gestures waiting to be sent, and
/// the document's records as this client last knew them.
#[derive(Clone, Debug, Default)]
pub struct SharedSync {
    /// Remote changes the client received, for `shared_receive` to apply.
    pub inbox: Vec<SharedChange>,
    /// Remote changes held back while a local drag moves their objects: applied at the
    /// release, or dropped when the gesture changed the object (the local gesture wins).
    pub deferred: Vec<SharedChange>,
    /// The log's mark when changes were first deferred (a new chunk since means the gesture
    /// was committed).
    pub deferred_mark: Option<LogMark>,
    /// Each committed gesture's changes, one transaction each, for the client to send.
    pub outbox: Vec<Vec<SharedChange>>,
    /// The document's records as last known, by name.
    pub baseline: BTreeMap<String, SharedObject>,
    /// The name each object row had in `baseline`.
    pub names: BTreeMap<usize, String>,
    /// The log's mark when the world was last compared with `baseline`.
    pub mark: Option<LogMark>,
    /// Objects a remote change named that this scene cannot make (a class loaded from a file
    /// by a peer, a copy of an unknown object), with why.
    pub warnings: Vec<String>,
}

impl StateHash for SharedSync {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.inbox.len());
        hasher.add(&self.deferred.len());
        hasher.add(&self.outbox.len());
        hasher.add(&self.baseline.len());
    }
}

/// Where the operation log stands: chunks done and undone, and nodes done. Any gesture,
/// undo or redo changes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogMark(pub usize, pub usize, pub usize);

impl LogMark {
    /// The mark of `world`'s log.
    #[must_use]
    pub fn of(world: &World) -> Self {
        world
            .get_resource::<super::edit_log::EditLog>()
            .map_or(Self(0, 0, 0), |log| {
                Self(log.done.len(), log.undone.len(), log.nodes())
            })
    }
}

/// The frame object of an object resting on `rests_on`: the first that is an object with a
/// record (a whole, not a part).
fn frame_of(objects: &Objects<'_>, rests_on: &[Entity]) -> Option<Entity> {
    rests_on
        .iter()
        .copied()
        .find(|&e| objects.row(e).is_some() && objects.part(e).is_none())
}

/// Every object of the scene (parts left out) with its row, its name and its record, in row
/// order.
#[must_use]
pub fn shared_objects(world: &World) -> Vec<(usize, String, SharedObject)> {
    let objects = Objects::of_world(world);
    let links = LinkCache::new(world);
    let presences = Presences::of_world(world);
    let behaviors = ObjectBehaviors::of_world(world);
    let db = objects.db();
    let mut out = Vec::new();
    for entity in objects.iter() {
        if objects.part(entity).is_some() {
            continue;
        }
        let (Some(row), Some(placement), Some(class)) = (
            objects.row(entity),
            objects.placement(entity),
            objects.class_index(entity),
        ) else {
            continue;
        };
        let rests_on = links.rests_on(entity);
        let relative = match frame_of(&objects, rests_on).and_then(|f| objects.placement(f)) {
            Some(frame) => frame.inverse() * placement,
            None => placement,
        };
        out.push((
            row,
            objects.name(entity).to_owned(),
            SharedObject {
                class: db.classes[class].name.clone(),
                on: links.names(entity).into_iter().map(str::to_owned).collect(),
                pose: relative.to_cols_array(),
                presence: presences.of(row),
                behavior: behaviors.own(entity).map(|b| {
                    std::iter::once(b.relocation.clone())
                        .chain(b.associations.iter().cloned())
                        .collect()
                }),
                joints: objects.joint_values(entity),
            },
        ));
    }
    out.sort_by_key(|(row, _, _)| *row);
    out
}

/// The world placement of every record of `records` (by name), parents before children: an
/// object resting on an object is its frame's placement times its own; one whose frame is not
/// a record is placed where its record says, in the world.
#[must_use]
pub fn world_poses(records: &BTreeMap<String, SharedObject>) -> BTreeMap<String, Affine3A> {
    let mut placed: BTreeMap<String, Affine3A> = BTreeMap::new();
    for name in records.keys() {
        world_pose(records, name, &mut placed, 0);
    }
    placed
}

/// How deep frames may nest before a cycle is assumed (and the record placed in the world).
const DEEPEST_FRAME: usize = 64;

/// [`world_poses`] for one record, memoised in `placed`.
fn world_pose(
    records: &BTreeMap<String, SharedObject>,
    name: &str,
    placed: &mut BTreeMap<String, Affine3A>,
    depth: usize,
) -> Option<Affine3A> {
    if let Some(pose) = placed.get(name) {
        return Some(*pose);
    }
    let record = records.get(name)?;
    let own = record.affine();
    let frame = record
        .on
        .iter()
        .find(|n| records.contains_key(n.as_str()) && n.as_str() != name);
    let pose = match frame {
        Some(frame) if depth < DEEPEST_FRAME => {
            world_pose(records, frame, placed, depth + 1).map_or(own, |f| f * own)
        }
        _ => own,
    };
    placed.insert(name.to_owned(), pose);
    Some(pose)
}

/// Finds every object's references from scratch ([`gather_all`]): what a seed of the shared
/// document holds, so that it is the same for every client that seeds it, and so that the
/// first gesture on a table does not rewrite the records of the cups on it.
pub fn find_all_links(world: &mut World) {
    let writes = {
        let mut links = LinkCache::new(world);
        let objects = Objects::of_world(world);
        let behaviors = ObjectBehaviors::of_world(world);
        let (Some(registry), Some(visibility)) = (
            world.get_resource::<crate::association::Registry>(),
            world.get_resource::<walkedit_engine::visibility::Visibility>(),
        ) else {
            return;
        };
        gather_all(
            GatherWorld {
                objects: &objects,
                registry,
                behaviors: &behaviors,
                visibility,
            },
            &mut links,
        );
        links.finish()
    };
    writes.apply(world);
}
