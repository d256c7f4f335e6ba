//! [`Gathering`]: the dynamic gathering job (thesis §3.2.5 "Dynamic Gathering", fig. 17).
//!
//! A gathering is seeded with the selection. [`Gathering::start`] returns at once with the
//! cached closure of the seeds ([`LinkCache::closure`]: the likely candidates, the objects
//! known to rest on the group, are taken first) and queues the cells the group touches. Each
//! [`Gathering::step`] then asks at most a given number of objects — one *step* is one
//! object's query ([`query_links`]), never a time budget, so replays are deterministic:
//!
//! 1. seeds whose links were never computed are asked first, so a loop through a seed is seen
//!    (and broken) before anything joins through it, and so are the objects whose cached link
//!    was found stale since (their cells may be marked searched already);
//! 2. then, cell by cell in the order they were queued, every object filed in the cell
//!    (`Visibility::cell_instances`, ascending) that is not a member and was not asked in this
//!    run is asked what it rests on; its answer goes into the cache, and if it rests on a
//!    member it joins, with its own cached closure, and the cells of the new members not yet
//!    queued in this run are queued (the recursion of fig. 17: block 2 lies in cells A and B,
//!    so B is searched and block 3 found; cell D, touched by no member, is never searched).
//!
//! A new selection interrupts a gathering by starting another; what the first one asked stays
//! in the cache, so the next picks up where it left off. With the "one reference, no
//! insertion" assumption on ([`GatheringOptions::one_reference`], the default as in the
//! thesis) every cell is searched once across all gatherings and an object whose links are
//! cached is not asked again; off, each gathering searches its cells afresh and asks every
//! object there that is not already a member (members come from admitted cached links).
//!
//! During a drag the members have left their grab poses: a query then places the object asked
//! where it would be had it moved with the group (the `frame` of [`Gathering::step`]), blind to
//! the members that joined in the same step (they have not moved yet). Such an answer only
//! decides membership and is not cached; an object whose answer names no member is asked again
//! whenever another member joins (it may stand on one not yet found, such as a cup on a book on
//! the desk), and the cell is not marked searched, so the gathering after the release asks
//! these objects again at rest.
//!
//! The gathering also reports where its search went, for the `collide` system's links (thesis
//! §4.2.2: "a callback is registered with the object associations' grouping function to link
//! every object touched by the grouping search to the selected object"): [`Gathering::met_cells`]
//! lists, in order, each cell the search entered and each cell the group touches that an
//! earlier gathering searched already (skipped under the one-reference assumption, yet still
//! around the group); [`Gathering::runs`] counts the starts, so a reader can tell a new
//! gathering from the one it followed. Recording them changes nothing the gathering does.

use std::collections::VecDeque;

use glam::Affine3A;
use walkedit_ecs::Entity;
use walkedit_engine::building::CellId;
use walkedit_engine::visibility::Visibility;

use super::{breaks_loop, query_links, LinkCache};
use crate::association::{BehaviorOf, Links, Registry};
use crate::objects::Objects;

/// How a gathering runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GatheringOptions {
    /// The "one reference, no insertion" assumption: search each cell once across gatherings.
    pub one_reference: bool,
    /// The number of queries a frame may make.
    pub steps_per_frame: usize,
}

/// The default number of queries per frame.
pub const DEFAULT_STEPS_PER_FRAME: usize = 16;

impl Default for GatheringOptions {
    fn default() -> Self {
        Self {
            one_reference: true,
            steps_per_frame: DEFAULT_STEPS_PER_FRAME,
        }
    }
}

/// What a gathering reads: the world, the procedures and behaviours, the objects per cell.
#[derive(Clone, Copy)]
pub struct GatherWorld<'a> {
    /// The objects and the world database.
    pub objects: &'a Objects<'a>,
    /// The procedures.
    pub registry: &'a Registry,
    /// Every object's behaviour.
    pub behaviors: &'a dyn BehaviorOf,
    /// The objects filed in each cell.
    pub visibility: &'a Visibility,
}

/// The dynamic gathering job (resource state; see the module docs).
#[derive(Clone, Debug, Default)]
pub struct Gathering {
    options: GatheringOptions,
    seeds: Vec<Entity>,
    excluded: Vec<Entity>,
    members: Vec<Entity>,
    unknown_seeds: VecDeque<Entity>,
    deferred: Vec<Entity>,
    retry: VecDeque<Entity>,
    fresh: Vec<Entity>,
    cells: VecDeque<CellId>,
    queued: Vec<bool>,
    searched: Vec<bool>,
    current: Option<CellId>,
    current_clean: bool,
    candidates: Vec<Entity>,
    /// Whether each object (by entity slot) was asked in this run.
    asked: Vec<bool>,
    queried: Vec<Entity>,
    explored: Vec<CellId>,
    /// Whether each object (by entity slot) was ever asked since load.
    ever_asked: Vec<bool>,
    queries: u64,
    met: Vec<CellId>,
    runs: u64,
}

fn flag(flags: &mut Vec<bool>, at: usize) -> &mut bool {
    if flags.len() <= at {
        flags.resize(at + 1, false);
    }
    &mut flags[at]
}

/// The flag of `object` in `flags` (by entity slot), false if never set.
fn is_set(flags: &[bool], object: Entity) -> bool {
    flags.get(object.index() as usize).copied().unwrap_or(false)
}

impl Gathering {
    /// No gathering yet.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts a gathering of `seeds` (any order), leaving out `excluded` objects (and what
    /// rests only on them); the cached closure joins at once. Interrupts the one running.
    pub fn start(
        &mut self,
        world: GatherWorld<'_>,
        links: &mut LinkCache<'_>,
        seeds: &[Entity],
        excluded: &[Entity],
        options: GatheringOptions,
    ) {
        let objects = world.objects;
        let mut seeds: Vec<Entity> = seeds
            .iter()
            .copied()
            .filter(|&s| objects.class(s).is_some())
            .collect();
        seeds.sort_unstable();
        seeds.dedup();
        let mut excluded = excluded.to_vec();
        excluded.sort_unstable();
        excluded.dedup();
        if !options.one_reference {
            self.searched.clear();
        }
        self.options = options;
        self.members = links.closure(&seeds, &excluded);
        self.unknown_seeds = seeds
            .iter()
            .copied()
            .filter(|&s| !links.is_known(s))
            .collect();
        self.seeds = seeds;
        self.excluded = excluded;
        self.deferred.clear();
        self.retry.clear();
        self.fresh.clear();
        self.cells.clear();
        self.queued = vec![false; objects.db().cells.cells.len()];
        self.current = None;
        self.candidates.clear();
        self.asked.clear();
        self.queried.clear();
        self.explored.clear();
        self.met.clear();
        self.runs += 1;
        for m in self.members.clone() {
            self.queue_cells(objects, m);
        }
    }

    /// Stops the gathering and forgets its group (grouping turned off); the cache and the
    /// searched cells stay.
    pub fn stop(&mut self) {
        self.seeds.clear();
        self.members.clear();
        self.unknown_seeds.clear();
        self.deferred.clear();
        self.retry.clear();
        self.cells.clear();
        self.current = None;
        self.candidates.clear();
        self.met.clear();
    }

    fn queue_cells(&mut self, objects: &Objects<'_>, object: Entity) {
        for &c in objects.cells(object) {
            let queued = flag(&mut self.queued, c.index());
            if *queued {
                continue;
            }
            *queued = true;
            if self.options.one_reference && self.searched.get(c.index()).copied() == Some(true) {
                self.met.push(c);
                continue;
            }
            self.cells.push_back(c);
        }
    }

    /// Adds `object` and its cached closure to the members; queues their cells. During a drag
    /// (`moving`) the new members are blind spots until they move, and every object deferred
    /// so far is asked again.
    fn join(
        &mut self,
        objects: &Objects<'_>,
        links: &mut LinkCache<'_>,
        object: Entity,
        moving: bool,
    ) {
        for n in links.closure(&[object], &self.excluded) {
            if let Err(at) = self.members.binary_search(&n) {
                self.members.insert(at, n);
                self.queue_cells(objects, n);
                if moving {
                    self.fresh.push(n);
                }
            }
        }
        if moving {
            for d in std::mem::take(&mut self.deferred) {
                if let Some(asked) = self.asked.get_mut(d.index() as usize) {
                    *asked = false;
                }
                self.retry.push_back(d);
            }
        }
    }

    fn is_member(&self, object: Entity) -> bool {
        self.members.binary_search(&object).is_ok()
    }

    /// Whether `found` names a member.
    fn on_member(&self, found: &Links) -> bool {
        found.rests_on.iter().any(|&t| self.is_member(t))
    }

    /// Asks `object` what it rests on (at `frame ×` its pose) and joins it when it rests on a
    /// member. At rest the answer goes into the cache; during a drag it only decides
    /// membership (the world around the moved group is not the one the object stands in), an
    /// answer naming no member defers the object until the next member joins, and the cell is
    /// not marked searched.
    fn ask(
        &mut self,
        world: GatherWorld<'_>,
        links: &mut LinkCache<'_>,
        object: Entity,
        frame: Affine3A,
    ) {
        let moving = !frame.abs_diff_eq(Affine3A::IDENTITY, 1e-6);
        let found = query_links(
            world.objects,
            world.registry,
            world.behaviors,
            object,
            frame,
            &self.fresh,
        );
        *flag(&mut self.asked, object.index() as usize) = true;
        *flag(&mut self.ever_asked, object.index() as usize) = true;
        self.queried.push(object);
        self.queries += 1;
        let joins = |g: &Self, kept: &Links| {
            !g.is_member(object) && !g.excluded.contains(&object) && g.on_member(kept)
        };
        if moving {
            self.current_clean = false;
            let mut kept = found;
            kept.rests_on.retain(|&t| {
                links.object(t).is_none() || (t != object && !breaks_loop(links, object, t))
            });
            if joins(self, &kept) {
                self.join(world.objects, links, object, true);
            } else if !self.is_member(object) {
                self.deferred.push(object);
            }
            return;
        }
        let kept = links.record(object, found);
        if joins(self, &kept) {
            self.join(world.objects, links, object, false);
        }
    }

    /// Makes at most `steps` queries (see the module docs), with the objects asked placed at
    /// `frame ×` their pose (identity outside a drag; the drag's applied motion during one);
    /// returns the number made.
    pub fn step(
        &mut self,
        world: GatherWorld<'_>,
        links: &mut LinkCache<'_>,
        frame: Affine3A,
        steps: usize,
    ) -> usize {
        let moving = !frame.abs_diff_eq(Affine3A::IDENTITY, 1e-6);
        self.fresh.clear();
        for object in links.take_dropped() {
            if world.objects.class(object).is_some() && !self.unknown_seeds.contains(&object) {
                if let Some(asked) = self.asked.get_mut(object.index() as usize) {
                    *asked = false;
                }
                self.unknown_seeds.push_back(object);
            }
        }
        let mut made = 0;
        while made < steps {
            if let Some(seed) = self.unknown_seeds.pop_front() {
                let asked = is_set(&self.asked, seed);
                if !moving && !asked && (!links.is_known(seed) || !self.is_member(seed)) {
                    self.ask(world, links, seed, frame);
                    made += 1;
                }
                continue;
            }
            if let Some(object) = self.retry.pop_front() {
                if !is_set(&self.asked, object) && !self.is_member(object) {
                    self.ask(world, links, object, frame);
                    made += 1;
                }
                continue;
            }
            if let Some(object) = self.candidates.pop() {
                let asked = is_set(&self.asked, object);
                let member = self.is_member(object);
                let skip = asked
                    || self.excluded.contains(&object)
                    || (member && (moving || links.is_known(object)))
                    || (self.options.one_reference && links.is_known(object));
                if !skip {
                    self.ask(world, links, object, frame);
                    made += 1;
                }
                continue;
            }
            if let Some(c) = self.current.take() {
                if self.options.one_reference && self.current_clean {
                    *flag(&mut self.searched, c.index()) = true;
                }
            }
            let Some(c) = self.cells.pop_front() else {
                break;
            };
            self.explored.push(c);
            self.met.push(c);
            self.current = Some(c);
            self.current_clean = true;
            let objects = world.objects;
            self.candidates = world
                .visibility
                .cell_instances(c)
                .iter()
                .rev()
                .filter_map(|&i| objects.entity(i as usize))
                .collect();
        }
        made
    }

    /// Runs the gathering to its end (no step limit); returns the number of queries made.
    pub fn finish(&mut self, world: GatherWorld<'_>, links: &mut LinkCache<'_>) -> usize {
        self.step(world, links, Affine3A::IDENTITY, usize::MAX)
    }

    /// Whether nothing is left to ask.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.unknown_seeds.is_empty()
            && self.retry.is_empty()
            && self.candidates.is_empty()
            && self.current.is_none()
            && self.cells.is_empty()
    }

    /// The options of the latest start.
    #[must_use]
    pub fn options(&self) -> GatheringOptions {
        self.options
    }

    /// The seeds, ascending.
    #[must_use]
    pub fn seeds(&self) -> &[Entity] {
        &self.seeds
    }

    /// The objects left out by hand, ascending.
    #[must_use]
    pub fn excluded(&self) -> &[Entity] {
        &self.excluded
    }

    /// The group found so far (the seeds included), ascending.
    #[must_use]
    pub fn members(&self) -> &[Entity] {
        &self.members
    }

    /// The objects asked in this gathering, in order.
    #[must_use]
    pub fn queried(&self) -> &[Entity] {
        &self.queried
    }

    /// Whether `object` was ever asked by any gathering since load.
    #[must_use]
    pub fn ever_queried(&self, object: Entity) -> bool {
        is_set(&self.ever_asked, object)
    }

    /// The number of queries of all gatherings since load.
    #[must_use]
    pub fn queries(&self) -> u64 {
        self.queries
    }

    /// The cells this gathering searched, in order.
    #[must_use]
    pub fn explored_cells(&self) -> &[CellId] {
        &self.explored
    }

    /// The cells this gathering met, in order: each cell its search entered, and each cell
    /// the group touches that an earlier gathering searched (see the module docs).
    #[must_use]
    pub fn met_cells(&self) -> &[CellId] {
        &self.met
    }

    /// The number of gatherings started since load (a new one resets [`Self::met_cells`]).
    #[must_use]
    pub fn runs(&self) -> u64 {
        self.runs
    }

    /// Whether a cell was marked searched under the one-reference assumption.
    #[must_use]
    pub fn is_searched(&self, cell: CellId) -> bool {
        self.searched.get(cell.index()).copied().unwrap_or(false)
    }
}

/// Every object's links computed from scratch: each object asked once, in address order, its
/// answer recorded (with loop breaking); returns the number of objects asked.
pub fn gather_all(world: GatherWorld<'_>, links: &mut LinkCache<'_>) -> usize {
    let mut n = 0;
    for object in world.objects.iter() {
        let found = query_links(
            world.objects,
            world.registry,
            world.behaviors,
            object,
            Affine3A::IDENTITY,
            &[],
        );
        links.record(object, found);
        n += 1;
    }
    n
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use walkedit_engine::database::load_text;

    use walkedit_ecs::World;

    use super::*;
    use crate::association::ClassBehaviors;

    const SCENE: &str = "\
storey ground 0 3
slab 0 0 10 10
box table 1.2 0.8 0.75
box cup 0.08 0.08 0.1
box crate 0.3 0.3 0.3
instance table1 table translate 5 5 0
instance cupA cup translate 5 4 0
instance boxC crate translate 5.2 5 0.75
instance cupB cup translate 5.2 5 1.05
";

    struct Fixture {
        ecs: World,
        registry: Registry,
        behaviors: ClassBehaviors,
        visibility: Visibility,
    }

    impl Fixture {
        fn new() -> Self {
            let db = load_text(Path::new("fig6.walk"), SCENE).expect("scene loads");
            let registry = Registry::with_builtins();
            let behaviors = ClassBehaviors::from_db(&db, &registry).expect("behaviours");
            let visibility = Visibility::new(&db, &db.instances);
            Self {
                ecs: crate::frame::world_of(db),
                registry,
                behaviors,
                visibility,
            }
        }

        fn world<'a>(&'a self, objects: &'a Objects<'a>) -> GatherWorld<'a> {
            GatherWorld {
                objects,
                registry: &self.registry,
                behaviors: &self.behaviors,
                visibility: &self.visibility,
            }
        }
    }

    #[test]
    fn a_step_asks_at_most_its_budget_and_small_steps_find_the_same_group() {
        let f = Fixture::new();
        let objects = Objects::of_world(&f.ecs);
        let e = |rows: &[usize]| objects.entities().of_rows(rows);
        let mut links = LinkCache::new(&f.ecs);
        let mut g = Gathering::new();
        g.start(
            f.world(&objects),
            &mut links,
            &e(&[0]),
            &[],
            GatheringOptions::default(),
        );
        assert_eq!(g.members(), e(&[0]), "nothing is cached at load");
        let mut frames = 0;
        while !g.is_done() {
            assert!(g.step(f.world(&objects), &mut links, Affine3A::IDENTITY, 1) <= 1);
            frames += 1;
        }
        assert_eq!(g.members(), e(&[0, 2, 3]), "box C and cup B, not cup A");
        assert_eq!(g.queried(), e(&[0, 1, 2, 3]));
        assert!(frames >= 4);

        let mut all_at_once = LinkCache::new(&f.ecs);
        let mut h = Gathering::new();
        h.start(
            f.world(&objects),
            &mut all_at_once,
            &e(&[0]),
            &[],
            GatheringOptions::default(),
        );
        h.finish(f.world(&objects), &mut all_at_once);
        assert_eq!(h.members(), g.members());
        for o in e(&[0, 1, 2, 3]) {
            assert_eq!(all_at_once.of(o), links.of(o));
        }
    }

    #[test]
    fn an_interrupted_gathering_leaves_its_work_in_the_cache_for_the_next() {
        let f = Fixture::new();
        let objects = Objects::of_world(&f.ecs);
        let e = |rows: &[usize]| objects.entities().of_rows(rows);
        let mut links = LinkCache::new(&f.ecs);
        let mut g = Gathering::new();
        g.start(
            f.world(&objects),
            &mut links,
            &e(&[0]),
            &[],
            GatheringOptions::default(),
        );
        g.step(f.world(&objects), &mut links, Affine3A::IDENTITY, 3); // table, cup A, box C
        assert_eq!(g.members(), e(&[0, 2]));
        // A new selection (cup A) interrupts; then the table is selected again.
        g.start(
            f.world(&objects),
            &mut links,
            &e(&[1]),
            &[],
            GatheringOptions::default(),
        );
        g.start(
            f.world(&objects),
            &mut links,
            &e(&[0]),
            &[],
            GatheringOptions::default(),
        );
        assert_eq!(g.members(), e(&[0, 2]), "box C at once, from the cache");
        g.finish(f.world(&objects), &mut links);
        assert_eq!(g.members(), e(&[0, 2, 3]));
        assert_eq!(g.queried(), e(&[3]), "only cup B was left to ask");
        assert_eq!(g.queries(), 4);

        // With the cell searched once, a later gathering asks nobody; without the assumption
        // it searches the cell again, asking what the cache does not already hold as a member.
        g.start(
            f.world(&objects),
            &mut links,
            &e(&[0]),
            &[],
            GatheringOptions::default(),
        );
        g.finish(f.world(&objects), &mut links);
        assert!(g.queried().is_empty());
        assert_eq!(g.members(), e(&[0, 2, 3]));
        let off = GatheringOptions {
            one_reference: false,
            ..GatheringOptions::default()
        };
        g.start(f.world(&objects), &mut links, &e(&[0]), &[], off);
        g.finish(f.world(&objects), &mut links);
        assert_eq!(g.queried(), e(&[1]));
        assert_eq!(g.members(), e(&[0, 2, 3]));
    }

    #[test]
    fn excluded_objects_and_what_rests_only_on_them_stay_out() {
        let f = Fixture::new();
        let objects = Objects::of_world(&f.ecs);
        let e = |rows: &[usize]| objects.entities().of_rows(rows);
        let mut links = LinkCache::new(&f.ecs);
        let mut g = Gathering::new();
        g.start(
            f.world(&objects),
            &mut links,
            &e(&[0]),
            &e(&[2]),
            GatheringOptions::default(),
        );
        g.finish(f.world(&objects), &mut links);
        assert_eq!(g.members(), e(&[0]));
        assert_eq!(g.excluded(), e(&[2]));
    }
}
