//! [`collide_step`]: one frame of the `collide` system — link what the gathering met, unlink
//! what drifted apart, and bring every moved link's closest features up to date (thesis
//! §4.2.2).
//!
//! The step follows one gathering at a time ([`Gathering::runs`]). Of the cells the gathering
//! met since the last frame ([`Gathering::met_cells`]) every object filed there
//! (`Visibility::cell_instances`) that is not in the group and is tangible (not stowed) is
//! linked to every member filed in the same cell; a member that joined since the last frame
//! is linked to the objects of the met cells it lies in. Then a link is dropped unless exactly
//! one of its objects is a member, both are tangible and they share a cell (as `sync_spatial`
//! filed them after the last move). Last, every link whose objects stand elsewhere than at its
//! last query — at the poses of this frame, `moving` where given, else where the database
//! placed them — is queried again with its warm start (`object_distance` on the link's
//! cache); the counters of the frame ([`CollideStats`]) say how many queries and GJK
//! iterations that took.
//!
//! Which links are looked at: all of them when the group or the cells met changed or a member
//! moved (a drag: nearly every link is due); otherwise only the links of the objects whose
//! placement, class, presence or cells changed since the last step — each linked object is
//! compared with what the step saw last — so a frame with the selection held still costs a
//! glance at each linked object, and a frame without a selection nothing.

use std::collections::BTreeMap;

use glam::Affine3A;
use std::sync::Arc;
use walkedit_engine::building::CellId;
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::pieces::PolyObject;
use walkedit_engine::visibility::Visibility;

use walkedit_engine::physics::gjk::object_distance;

use super::links::{CollisionLinks, Link};
use crate::grouping::Gathering;
use crate::objects::Objects;

/// What one frame of the collide step did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CollideStats {
    /// Links made this frame.
    pub linked: usize,
    /// Links dropped this frame.
    pub unlinked: usize,
    /// Links queried this frame (object-to-object distances).
    pub queries: usize,
    /// GJK support queries of those distances, all pairs of pieces together.
    pub iterations: u64,
    /// Links held after the frame.
    pub links: usize,
}

/// The collide system's state (a resource): the links and how far it followed the gathering.
#[derive(Clone, Debug, Default)]
pub struct Collide {
    links: CollisionLinks,
    run: Option<u64>,
    cells_seen: usize,
    met: Vec<bool>,
    members: Vec<usize>,
    seen: BTreeMap<usize, Seen>,
    last: CollideStats,
}

/// What decides an object's links, as the latest step saw it.
#[derive(Clone, Debug, PartialEq)]
struct Seen {
    pose: Affine3A,
    class: usize,
    tangible: bool,
    cells: Vec<CellId>,
    body: Option<Arc<PolyObject>>,
}

impl Collide {
    /// No links yet.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The links.
    #[must_use]
    pub fn links(&self) -> &CollisionLinks {
        &self.links
    }

    /// The links, for a caller that queries them itself (such as a collision-checked drag).
    pub fn links_mut(&mut self) -> &mut CollisionLinks {
        &mut self.links
    }

    /// What the latest step did.
    #[must_use]
    pub fn last(&self) -> CollideStats {
        self.last
    }

    /// Whether the cell was met by the gathering followed.
    fn is_met(&self, cell: CellId) -> bool {
        self.met.get(cell.index()).copied().unwrap_or(false)
    }
}

/// What the collide step reads: the world and the objects filed in each cell.
#[derive(Clone, Copy)]
pub struct CollideWorld<'a> {
    /// The objects (placements, cells, bodies; the gathering names its members by entity,
    /// this step by row).
    pub objects: &'a Objects<'a>,
    /// The objects filed in each cell.
    pub visibility: &'a Visibility,
}

/// Whether the object is in the world: it exists and is not stowed (disabled in the spatial
/// index).
fn tangible(objects: &Objects<'_>, object: usize) -> bool {
    objects
        .entity(object)
        .is_some_and(|e| objects.is_tangible(e))
}

/// The class and cells of the object at row `object`.
fn class_and_cells<'w>(objects: &Objects<'w>, object: usize) -> Option<(usize, &'w [CellId])> {
    let entity = objects.entity(object)?;
    Some((objects.class_index(entity)?, objects.cells(entity)))
}

/// The convex pieces of a linked object's body (none without one).
fn pieces_of(seen: &Seen) -> &[ConvexPiece] {
    seen.body.as_ref().map_or(&[], |b| b.pieces.as_slice())
}

/// Whether two ascending cell lists share a cell.
fn share_cell(a: &[CellId], b: &[CellId]) -> bool {
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].cmp(&b[j]) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => return true,
        }
    }
    false
}

/// Links each member filed in `cell` (or only `only`, when given) to each tangible non-member
/// filed there; returns the links made.
fn link_in_cell(
    links: &mut CollisionLinks,
    world: CollideWorld<'_>,
    members: &[usize],
    cell: CellId,
    only: Option<usize>,
) -> usize {
    let filed = world.visibility.cell_instances(cell);
    let is_member = |o: usize| members.binary_search(&o).is_ok();
    let mut made = 0;
    for &m in filed {
        let m = m as usize;
        if !is_member(m) || only.is_some_and(|x| x != m) || !tangible(world.objects, m) {
            continue;
        }
        for &o in filed {
            let o = o as usize;
            if !is_member(o) && tangible(world.objects, o) && links.link(m, o) {
                made += 1;
            }
        }
    }
    made
}

/// One frame of the collide system (see the module docs): follows `gathering`, whose members
/// are the group, with the group's poses of this frame in `moving` (`(object, placement)`, the
/// last entry of an object winning); returns the frame's counters.
pub fn collide_step(
    state: &mut Collide,
    world: CollideWorld<'_>,
    gathering: &Gathering,
    moving: &[(usize, Affine3A)],
) -> CollideStats {
    let objects = world.objects;
    let mut stats = CollideStats::default();
    let restarted = state.run != Some(gathering.runs());
    if restarted {
        state.run = Some(gathering.runs());
        state.cells_seen = 0;
        state.met.clear();
        state.members.clear();
    }
    let mut members: Vec<usize> = gathering
        .members()
        .iter()
        .filter_map(|&e| objects.row(e))
        .collect();
    members.sort_unstable();
    let members = members.as_slice();
    let met = gathering.met_cells();
    let fresh_cells = met.get(state.cells_seen..).unwrap_or(&[]);
    for &c in fresh_cells {
        let at = c.index();
        if state.met.len() <= at {
            state.met.resize(at + 1, false);
        }
        state.met[at] = true;
        stats.linked += link_in_cell(&mut state.links, world, members, c, None);
    }
    state.cells_seen = met.len();
    for &m in members {
        if state.members.binary_search(&m).is_ok() {
            continue;
        }
        let Some((_, cells)) = class_and_cells(objects, m) else {
            continue;
        };
        for &c in cells {
            if state.is_met(c) && !fresh_cells.contains(&c) {
                stats.linked += link_in_cell(&mut state.links, world, members, c, Some(m));
            }
        }
    }
    let regroup =
        restarted || !fresh_cells.is_empty() || stats.linked > 0 || state.members != members;
    state.members.clear();
    state.members.extend_from_slice(members);

    let is_member = |o: usize| members.binary_search(&o).is_ok();
    let mut poses: Vec<(usize, Affine3A)> = moving.to_vec();
    poses.sort_by_key(|p| p.0);
    let pose_of = |o: usize| {
        let last = poses.partition_point(|p| p.0 <= o);
        match last.checked_sub(1).map(|k| poses[k]) {
            Some((x, pose)) if x == o => pose,
            _ => objects
                .entity(o)
                .and_then(|e| objects.placement(e))
                .unwrap_or(Affine3A::IDENTITY),
        }
    };
    // The objects whose placement, class, body, presence or cells changed since the last step,
    // and those of them whose shape changed (their distances are stale at any pose).
    let mut changed = Vec::new();
    let mut reshaped = Vec::new();
    for o in state.links.objects() {
        let Some((class, cells)) = class_and_cells(objects, o) else {
            state.seen.remove(&o);
            changed.push(o);
            continue;
        };
        let pose = pose_of(o);
        let tangible = tangible(objects, o);
        let body = objects.entity(o).and_then(|e| objects.body(e));
        let same_shape = |s: &Seen| {
            s.class == class
                && match (&s.body, body) {
                    (Some(a), Some(b)) => Arc::ptr_eq(a, b),
                    (None, None) => true,
                    _ => false,
                }
        };
        let seen = state.seen.get(&o);
        if seen.is_some_and(|s| !same_shape(s)) {
            reshaped.push(o);
        }
        let same = seen.is_some_and(|s| {
            s.pose == pose && same_shape(s) && s.tangible == tangible && s.cells == cells
        });
        if !same {
            changed.push(o);
            state.seen.insert(
                o,
                Seen {
                    pose,
                    class,
                    tangible,
                    cells: cells.to_vec(),
                    body: body.cloned(),
                },
            );
        }
    }
    // What the links read of each linked object this step, looked up once above: its pose,
    // presence, cells and body (an object that is gone has no entry).
    let seen = &state.seen;
    reshaped.sort_unstable();
    // The links to look at: all after a change of the group or a move of one of its members
    // (then nearly every link is due), else those of the changed objects.
    let mut gone = Vec::new();
    let mut update = |(a, b): (usize, usize), link: &mut Link| {
        let (Some(sa), Some(sb)) = (seen.get(&a), seen.get(&b)) else {
            gone.push((a, b));
            return;
        };
        let keep = is_member(a) != is_member(b)
            && sa.tangible
            && sb.tangible
            && share_cell(&sa.cells, &sb.cells);
        if !keep {
            gone.push((a, b));
            return;
        }
        let poses = (sa.pose, sb.pose);
        let same_shapes =
            reshaped.binary_search(&a).is_err() && reshaped.binary_search(&b).is_err();
        if link.poses == Some(poses) && same_shapes {
            return;
        }
        let (pieces_a, pieces_b) = (pieces_of(sa), pieces_of(sb));
        link.closest = object_distance(pieces_a, &poses.0, pieces_b, &poses.1, &mut link.cache);
        link.poses = Some(poses);
        if let Some(found) = link.closest {
            stats.iterations += u64::from(found.iterations);
        }
        stats.queries += 1;
    };
    if regroup || changed.iter().any(|&o| is_member(o)) {
        for (pair, link) in state.links.iter_mut() {
            update(pair, link);
        }
    } else {
        let mut pairs: Vec<(usize, usize)> = changed
            .iter()
            .flat_map(|&o| {
                state
                    .links
                    .links_of(o)
                    .iter()
                    .map(move |&p| (o.min(p), o.max(p)))
            })
            .collect();
        pairs.sort_unstable();
        pairs.dedup();
        for pair in pairs {
            if let Some(link) = state.links.get_mut(pair.0, pair.1) {
                update(pair, link);
            }
        }
    }
    for &(a, b) in &gone {
        state.links.unlink(a, b);
    }
    stats.unlinked = gone.len();
    let links = &state.links;
    state.seen.retain(|&o, _| !links.links_of(o).is_empty());
    stats.links = state.links.len();
    state.last = stats;
    stats
}
