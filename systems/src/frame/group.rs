//! The `group` system (DESIGN §3 step 9, §6; thesis §3.2.5): steps the dynamic gathering of the
//! selection's group and publishes the objects it finds for a drag in progress.
//!
//! # Design
//! [`GroupJob`] (resource) holds the [`Gathering`] and what starts it again: a gathering starts
//! whenever the selection changes and after every edit (a drag's release, a warp, a numeric
//! move, undo, redo — the group moved, so its cells and its neighbours changed), but never in
//! the middle of a drag. Each frame it makes at most `option.grouping_steps` queries
//! (deterministic). During a drag the objects still to be asked are asked where they would be
//! had they moved with the group (the motion already applied), and each member found that the
//! manipulation lacks is published in [`Joiners`] with the pose it stands at; the `commit`
//! system joins it (it takes `motion × that pose` at once, and the release's undo chunk keeps
//! that pose as its before). The system reads the manipulation and never changes it. On a
//! release frame the gathering runs to its end first, so a quick drag leaves nothing behind.
//!
//! Alt-click (thesis §3.2.5, "grouping manually"): on an object of the group that is not
//! selected, it takes the object — and whatever rests only on it — out of the group; on any
//! other object the `pick` system toggles it in or out of the selection, and the gathering of
//! the new selection adds or drops its dependents with it. `option.grouping=off` stops the
//! gathering: the selection moves alone. `option.one_reference=off` drops the thesis's "one
//! reference, no insertion" assumption: every gathering searches its cells afresh.

use crate::association::Registry;
use crate::grouping::{GatherWorld, Gathering, GatheringOptions, LinkCache};
use crate::objects::Objects;
use glam::Affine3A;
use walkedit_ecs::{Entity, StateHash, StateHasher, World};
use walkedit_engine::visibility::Visibility;

use super::behaviors::ObjectBehaviors;
use super::edit_log::EditLog;
use super::events::Button;
use super::input_frame::InputFrame;
use super::manipulation::Drag;
use super::selection::Selection;
use super::settings::Settings;

/// The gathering of the selection's group and what it was started for (resource).
#[derive(Clone, Debug, Default)]
pub struct GroupJob {
    gathering: Gathering,
    seeds: Vec<Entity>,
    excluded: Vec<Entity>,
    edit_mark: (usize, usize),
    options: Option<GatheringOptions>,
    dragging: bool,
    applied: Option<Affine3A>,
}

impl GroupJob {
    /// The gathering (its members, counters and cells).
    #[must_use]
    pub fn gathering(&self) -> &Gathering {
        &self.gathering
    }

    /// The objects taken out of the group by alt-click, ascending.
    #[must_use]
    pub fn excluded(&self) -> &[Entity] {
        &self.excluded
    }
}

impl StateHash for GroupJob {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(self.gathering.members());
        hasher.add(&self.excluded);
        hasher.add(&self.gathering.queries());
    }
}

/// What a gathering of `selection`'s group starts from: the selected objects and their parts
/// (what rests in a drawer belongs to the group of its cabinet), ascending, each once.
#[must_use]
pub fn group_seeds(objects: &Objects<'_>, selection: &[Entity]) -> Vec<Entity> {
    let mut seeds = selection.to_vec();
    for &s in selection {
        seeds.extend(objects.all_parts(s));
    }
    seeds.sort_unstable();
    seeds.dedup();
    seeds
}

/// The group that moves with `selection` now: with grouping on, its cached closure (stale and
/// loop-closing links dropped), without the objects taken out by hand, plus what the running
/// gathering of this selection found; the selection alone with grouping off. The parts of
/// every member come along whatever the options (a part goes where its object goes), and with
/// grouping on so does what rests on them. Objects only, by entity, ascending.
pub fn moving_group(
    job: &GroupJob,
    links: &mut LinkCache<'_>,
    selection: &[Entity],
    grouping: bool,
) -> Vec<Entity> {
    let seeds = group_seeds(links.objects(), selection);
    let gathered = grouping && job.seeds == seeds;
    let mut group = seeds;
    loop {
        if grouping {
            group = links.closure(&group, &job.excluded);
        }
        if gathered {
            for &m in job.gathering.members() {
                if let Err(at) = group.binary_search(&m) {
                    group.insert(at, m);
                }
            }
        }
        let parts: Vec<Entity> = group
            .iter()
            .flat_map(|&m| links.objects().all_parts(m))
            .collect();
        let mut added = false;
        for p in parts {
            if let Err(at) = group.binary_search(&p) {
                group.insert(at, p);
                added = true;
            }
        }
        // The parts' parts came with them; what rests on new parts needs one more closure.
        if !(added && grouping) {
            break;
        }
    }
    group.retain(|&e| links.object(e).is_some());
    group
}

/// The late members of the manipulation in progress that this frame's gathering found, each
/// with the pose it stands at (resource, published by `group` for `commit`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Joiners(pub Vec<(Entity, Affine3A)>);

/// The options the settings give.
fn options_of(settings: &Settings) -> GatheringOptions {
    GatheringOptions {
        one_reference: settings.one_reference,
        steps_per_frame: settings.grouping_steps,
    }
}

/// Alt-clicks on unselected members of the group: taken out again, and out of the group;
/// true when the objects left out changed.
fn manual_grouping(world: &World, job: &mut GroupJob, selection: &mut Selection) -> bool {
    let before = job.excluded.clone();
    let frame = world.resource::<InputFrame>();
    for click in &frame.pressed {
        if click.button != Button::Left || !click.mods.alt || click.mods.shift {
            continue;
        }
        let Some((p, e)) = click.hit.map(|p| (p, p.object)) else {
            continue;
        };
        let implicit = job.gathering.members().binary_search(&e).is_ok()
            && job.seeds.binary_search(&e).is_err();
        if implicit && selection.contains(p.object) {
            // `pick` toggled it into the selection: the gesture means "not in the group".
            selection.toggle(p.object, p.point);
            if let Err(at) = job.excluded.binary_search(&e) {
                job.excluded.insert(at, e);
            }
        } else if let Ok(at) = job.excluded.binary_search(&e) {
            job.excluded.remove(at);
        }
    }
    job.excluded != before
}

/// The `group` system (see the module docs).
pub fn group_system(world: &mut World) {
    let mut job = std::mem::take(world.resource_mut::<GroupJob>());
    let mut selection = std::mem::take(world.resource_mut::<Selection>());
    let mut joined = Vec::new();
    let settings = world.resource::<Settings>();
    let grouping = settings.grouping;
    let options = options_of(settings);
    let by_hand = grouping && manual_grouping(world, &mut job, &mut selection);
    let log = world.resource::<EditLog>();
    let edit_mark = (log.done.len(), log.undone.len());
    let behaviors = ObjectBehaviors::of_world(world);
    let mut links = LinkCache::new(world);
    let objects = Objects::of_world(world);
    let gather = GatherWorld {
        objects: &objects,
        registry: world.resource::<Registry>(),
        behaviors: &behaviors,
        visibility: world.resource::<Visibility>(),
    };
    let drag = world.resource::<Drag>();
    let dragging = drag.is_active();
    let mid_drag = dragging && job.dragging;
    let seeds = group_seeds(&objects, &selection.objects);
    if !grouping || seeds.is_empty() {
        job.gathering.stop();
        job.seeds.clear();
        job.excluded.clear();
    } else if !mid_drag
        && (by_hand
            || seeds != job.seeds
            || edit_mark != job.edit_mark
            || job.options != Some(options)
            || job.dragging != dragging)
    {
        if !seeds.iter().any(|s| job.seeds.contains(s)) {
            job.excluded.clear();
        }
        job.excluded.retain(|e| seeds.binary_search(e).is_err());
        job.gathering
            .start(gather, &mut links, &seeds, &job.excluded, options);
        job.seeds = seeds;
        job.options = Some(options);
    }
    job.edit_mark = edit_mark;
    if grouping && !job.seeds.is_empty() {
        let frame = job.applied.unwrap_or(Affine3A::IDENTITY);
        // A release lets the gathering that followed the drag run to its end, so a quick
        // release leaves nothing resting on the group behind.
        let steps = if drag.is_releasing() && mid_drag {
            usize::MAX
        } else {
            options.steps_per_frame
        };
        job.gathering.step(gather, &mut links, frame, steps);
        if let Some(m) = drag
            .manipulation()
            .filter(|_| mid_drag || !drag.is_releasing())
        {
            for &o in job.gathering.members() {
                if job.excluded.binary_search(&o).is_ok() || m.group().binary_search(&o).is_ok() {
                    continue;
                }
                if let Some(placement) = gather.objects.placement(o) {
                    joined.push((o, placement));
                }
            }
        }
    }
    // A released drag is over once `commit` has closed it: the next gesture starts afresh.
    let follows = dragging && !drag.is_releasing();
    job.applied = drag.manipulation().filter(|_| follows).map(|m| m.motion());
    job.dragging = follows;
    let links = links.finish();
    links.apply(world);
    *world.resource_mut::<GroupJob>() = job;
    *world.resource_mut::<Selection>() = selection;
    world.resource_mut::<Joiners>().0 = joined;
}
