//! The `collide` system's links (thesis §4.2.2): objects are linked when the grouping search
//! meets them, unlinked when they no longer share a cell, and each link's closest features are
//! kept with a warm start.
//!
//! The scene is thesis fig. 17 on a floor plan (as `tests/scenes/grouping-cells.walk`): four
//! rooms in a row — A (x < 4), the closet B (4 < x < 4.6), C (4.6 < x < 8), D (x > 8) — joined
//! by doors at y = 1..2. The table stands in A; block 2, a plank on it, reaches into B; block 3
//! rests on block 2's end in B and reaches into C. Blocks 1 and 4 lie in A, block 5 in C,
//! block 6 in the doorway between C and D, block 7 in D. Selecting the table gathers the
//! table, block 2 and block 3, and the search meets cells A, B and C, never D.

use std::path::Path;

use glam::{Affine3A, Vec3};
use walkedit_ecs::World;
use walkedit_engine::database::{load_text, ObjectTable, WorldDb};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::gjk::{object_distance, PairCache};
use walkedit_engine::visibility::Visibility;
use walkedit_systems::association::{ClassBehaviors, Registry};
use walkedit_systems::collide::{
    collide_step, Collide, CollideStats, CollideWorld, CollisionLinks,
};
use walkedit_systems::components::{Presence, Stowed};
use walkedit_systems::frame::{place_now, world_of};
use walkedit_systems::grouping::{GatherWorld, Gathering, GatheringOptions, LinkCache};
use walkedit_systems::objects::Objects;

const SCENE: &str = "\
storey ground 0 3
wall 0 0 10 0
wall 10 0 10 4
wall 10 4 0 4
wall 0 4 0 0
wall 4 0 4 4
door 4 1 4 2
wall 4.6 0 4.6 4
door 4.6 1 4.6 2
wall 8 0 8 4
door 8 1 8 2
slab 0 0 10 4
box table 1.2 0.8 0.75
box block 0.2 0.2 0.2
box plank2 1.4 0.3 0.05
box plank3 0.8 0.2 0.05
instance table table translate 3.3 1.5 0
instance block1 block translate 1 3 0
instance block2 plank2 translate 3.88 1.5 0.75
instance block3 plank3 translate 4.5 1.5 0.8
instance block4 block translate 2 0.6 0
instance block5 block translate 6 3 0
instance block6 block translate 8 1.5 0
instance block7 block translate 9 3 0
";

struct Fixture {
    registry: Registry,
    behaviors: ClassBehaviors,
    visibility: Visibility,
    /// The scene's entities, whose components hold the association cache.
    links: World,
    gathering: Gathering,
    collide: Collide,
}

impl Fixture {
    fn new() -> Self {
        let db = load_text(Path::new("grouping-cells.walk"), SCENE).expect("scene loads");
        let registry = Registry::with_builtins();
        let behaviors = ClassBehaviors::from_db(&db, &registry).expect("behaviours");
        let links = world_of(db);
        let visibility = links.resource::<Visibility>().clone();
        Self {
            registry,
            behaviors,
            visibility,
            links,
            gathering: Gathering::new(),
            collide: Collide::new(),
        }
    }

    fn objects(&self) -> Objects<'_> {
        Objects::of_world(&self.links)
    }

    fn id(&self, name: &str) -> usize {
        let objects = self.objects();
        (0..objects.len())
            .find(|&o| objects.entity(o).is_some_and(|e| objects.name(e) == name))
            .unwrap_or_else(|| panic!("no instance {name}"))
    }

    fn placement(&self, object: usize) -> Affine3A {
        self.objects().placement_of(object).expect("placed")
    }

    fn bounds(&self, object: usize) -> Aabb {
        self.objects().bounds_of(object).expect("placed")
    }

    fn cells(&self, object: usize) -> Vec<walkedit_engine::building::CellId> {
        self.objects().cells_of(object).to_vec()
    }

    fn name(&self, object: usize) -> String {
        let objects = self.objects();
        objects
            .entity(object)
            .map(|e| objects.name(e).to_owned())
            .expect("an object")
    }

    fn pieces(&self, object: usize) -> &[ConvexPiece] {
        let class = self.objects().class_of(object).expect("an object");
        &self.links.resource::<WorldDb>().classes[class]
            .physics
            .pieces
    }

    /// Takes `object` out of the world (stowed: intangible).
    fn stow(&mut self, object: usize) {
        let entity = self.objects().entity(object).expect("an object");
        self.links
            .insert_one(entity, Stowed(Presence::Stowed))
            .expect("alive");
    }

    /// Starts a gathering of `seeds`.
    fn select(&mut self, seeds: &[usize]) {
        let objects = Objects::of_world(&self.links);
        let world = GatherWorld {
            objects: &objects,
            registry: &self.registry,
            behaviors: &self.behaviors,
            visibility: &self.visibility,
        };
        let mut links = LinkCache::new(&self.links);
        let seeds = objects.entities().of_rows(seeds);
        self.gathering
            .start(world, &mut links, &seeds, &[], GatheringOptions::default());
        let writes = links.finish();
        writes.apply(&mut self.links);
    }

    /// Runs the gathering to its end.
    fn finish(&mut self) {
        let objects = Objects::of_world(&self.links);
        let world = GatherWorld {
            objects: &objects,
            registry: &self.registry,
            behaviors: &self.behaviors,
            visibility: &self.visibility,
        };
        let mut links = LinkCache::new(&self.links);
        self.gathering.finish(world, &mut links);
        let writes = links.finish();
        writes.apply(&mut self.links);
    }

    /// Makes at most `steps` gathering queries.
    fn step_gathering(&mut self, steps: usize) {
        let objects = Objects::of_world(&self.links);
        let world = GatherWorld {
            objects: &objects,
            registry: &self.registry,
            behaviors: &self.behaviors,
            visibility: &self.visibility,
        };
        let mut links = LinkCache::new(&self.links);
        self.gathering
            .step(world, &mut links, Affine3A::IDENTITY, steps);
        let writes = links.finish();
        writes.apply(&mut self.links);
    }

    /// Moves `object` to `pose` as `sync_spatial` does; how many objects moved.
    fn place(&mut self, object: usize, pose: Affine3A) -> usize {
        let entity = self.objects().entity(object).expect("an object");
        let moved = place_now(&mut self.links, entity, pose);
        self.visibility = self.links.resource::<Visibility>().clone();
        moved
    }

    /// One frame of the collide step with the group's poses of this frame.
    fn collide(&mut self, moving: &[(usize, Affine3A)]) -> CollideStats {
        let objects = Objects::of_world(&self.links);
        let world = CollideWorld {
            objects: &objects,
            visibility: &self.visibility,
        };
        collide_step(&mut self.collide, world, &self.gathering, moving)
    }

    /// The gathering's members by instance row, ascending.
    fn members(&self) -> Vec<usize> {
        let entities = self
            .links
            .resource::<walkedit_systems::entity_index::ObjectEntities>();
        let mut rows: Vec<usize> = self
            .gathering
            .members()
            .iter()
            .filter_map(|&e| entities.row_of(e))
            .collect();
        rows.sort_unstable();
        rows
    }

    /// The group's poses moved by `by`.
    fn group_moved(&self, by: Vec3) -> Vec<(usize, Affine3A)> {
        self.members()
            .into_iter()
            .map(|m| (m, Affine3A::from_translation(by) * self.placement(m)))
            .collect()
    }

    fn pairs(&self) -> Vec<(usize, usize)> {
        self.collide.links().iter().map(|(k, _)| k).collect()
    }
}

fn names(f: &Fixture, objects: &[usize]) -> Vec<String> {
    objects.iter().map(|&o| f.name(o)).collect()
}

#[test]
fn the_objects_the_gathering_meets_are_linked_to_the_group_and_an_unexplored_cell_is_not() {
    let mut f = Fixture::new();
    let (table, b1, b2, b3, b4, b5, b6, b7) = (
        f.id("table"),
        f.id("block1"),
        f.id("block2"),
        f.id("block3"),
        f.id("block4"),
        f.id("block5"),
        f.id("block6"),
        f.id("block7"),
    );
    f.select(&[table]);
    f.finish();
    assert_eq!(f.members(), [table, b2, b3]);
    let mut touched: Vec<_> = f.members().iter().flat_map(|&m| f.cells(m)).collect();
    touched.sort_unstable();
    touched.dedup();
    assert_eq!(touched.len(), 3, "A, B and C");
    let mut met = f.gathering.met_cells().to_vec();
    met.sort_unstable();
    assert_eq!(
        met, touched,
        "the search met each cell the group touches, once"
    );
    let d = f.cells(b7)[0];
    assert!(
        !f.gathering.met_cells().contains(&d),
        "the search never enters D"
    );
    let stats = f.collide(&[]);

    assert_eq!(
        names(&f, f.collide.links().links_of(table)),
        ["block1", "block4"],
        "the table meets what lies in A"
    );
    assert_eq!(
        names(&f, f.collide.links().links_of(b2)),
        ["block1", "block4"]
    );
    assert_eq!(
        names(&f, f.collide.links().links_of(b3)),
        ["block5", "block6"],
        "block 3 reaches into C"
    );
    assert!(
        f.collide.links().links_of(b7).is_empty(),
        "D was not explored"
    );
    assert!(
        !f.collide.links().is_linked(table, b2),
        "members are not linked to each other"
    );
    assert!(
        !f.collide.links().is_linked(b1, b4),
        "neither is in the group"
    );
    assert_eq!(f.collide.links().links_of(b5), [b3]);
    assert_eq!(f.collide.links().links_of(b6), [b3]);
    assert_eq!(stats.linked, 6);
    assert_eq!(stats.links, 6);
    assert_eq!(stats.queries, 6, "every new link gets its closest features");
    assert_eq!(f.collide.last(), stats);
    for ((a, b), link) in f.collide.links().iter() {
        assert!(a < b);
        assert!(link.distance().is_some_and(|d| d >= 0.0), "{a}-{b} queried");
    }
}

#[test]
fn linking_follows_the_search_frame_by_frame_and_ends_where_linking_at_once_does() {
    let mut at_once = Fixture::new();
    let table = at_once.id("table");
    at_once.select(&[table]);
    at_once.finish();
    at_once.collide(&[]);

    let mut by_steps = Fixture::new();
    by_steps.select(&[table]);
    let mut frames = 0;
    let mut counts = Vec::new();
    while !by_steps.gathering.is_done() {
        by_steps.step_gathering(1);
        counts.push(by_steps.collide(&[]).links);
        frames += 1;
        assert!(frames < 100, "the gathering ends");
    }
    by_steps.collide(&[]);
    assert!(frames > 3);
    assert!(
        counts.first() < counts.last(),
        "links grow as the search goes: {counts:?}"
    );
    // Block 2 joins after cell A was met: it is linked to A's objects all the same.
    assert_eq!(by_steps.pairs(), at_once.pairs());
}

#[test]
fn a_later_gathering_of_the_same_group_links_again_though_its_cells_were_searched() {
    let mut f = Fixture::new();
    let table = f.id("table");
    f.select(&[table]);
    f.finish();
    f.collide(&[]);
    let first = f.pairs();
    assert!(!first.is_empty());

    f.gathering.stop();
    let cleared = f.collide(&[]);
    assert_eq!(cleared.links, 0, "no selection, no links");
    assert_eq!(cleared.unlinked, first.len());

    f.select(&[table]);
    f.finish();
    assert!(
        f.gathering.queried().is_empty(),
        "the cells were searched before"
    );
    f.collide(&[]);
    assert_eq!(f.pairs(), first);
}

#[test]
fn a_pair_is_unlinked_once_its_objects_share_no_cell() {
    let mut f = Fixture::new();
    let (table, b1, b2) = (f.id("table"), f.id("block1"), f.id("block2"));
    f.select(&[table]);
    f.finish();
    f.collide(&[]);
    assert!(f.collide.links().is_linked(table, b1));
    assert!(f.collide.links().is_linked(b2, b1));

    // Block 1 is carried to room D.
    let to_d = Affine3A::from_translation(Vec3::new(9.0, 2.5, 0.0));
    assert_eq!(f.place(b1, to_d), 1);
    let stats = f.collide(&[]);
    assert_eq!(stats.unlinked, 2);
    assert!(!f.collide.links().is_linked(table, b1));
    assert!(!f.collide.links().is_linked(b2, b1));
    assert!(f.collide.links().links_of(b1).is_empty());
    assert!(
        f.collide.links().is_linked(table, f.id("block4")),
        "the rest stay"
    );
}

#[test]
fn a_small_motion_costs_fewer_iterations_than_the_cold_start_and_an_idle_frame_none() {
    let mut f = Fixture::new();
    let table = f.id("table");
    f.select(&[table]);
    f.finish();
    let cold = f.collide(&[]);
    assert!(cold.queries > 0);

    let idle = f.collide(&[]);
    assert_eq!(idle.queries, 0, "nothing moved, nothing is asked");
    assert_eq!(idle.iterations, 0);

    let moved = f.group_moved(Vec3::new(0.002, 0.001, 0.0));
    let warm = f.collide(&moved);
    assert_eq!(
        warm.queries, cold.queries,
        "every link has a member that moved"
    );
    assert!(
        warm.iterations < cold.iterations,
        "warm {} < cold {}",
        warm.iterations,
        cold.iterations
    );
    assert!(warm.iterations <= 2 * warm.queries as u64, "{warm:?}");
}

#[test]
fn the_distances_kept_agree_with_a_cold_query_at_the_same_poses() {
    let mut f = Fixture::new();
    let table = f.id("table");
    f.select(&[table]);
    f.finish();
    f.collide(&[]);
    for k in 1..=5 {
        let moved = f.group_moved(Vec3::new(0.01 * k as f32, -0.005 * k as f32, 0.0));
        f.collide(&moved);
        for ((a, b), link) in f.collide.links().iter() {
            let (pa, pb) = link.poses.expect("queried");
            let expected = moved
                .iter()
                .rev()
                .find(|m| m.0 == a)
                .map_or(f.placement(a), |m| m.1);
            assert_eq!(pa, expected, "the pose of this frame");
            let pieces_a = f.pieces(a);
            let pieces_b = f.pieces(b);
            let mut fresh = PairCache::default();
            let cold = object_distance(pieces_a, &pa, pieces_b, &pb, &mut fresh)
                .expect("both have pieces")
                .closest
                .distance;
            let kept = link.distance().expect("queried");
            assert!(
                (kept - cold).abs() <= 1e-5 * cold.max(1.0),
                "{a}-{b}: kept {kept}, cold {cold}"
            );
        }
    }
}

#[test]
fn the_same_steps_give_the_same_links_in_the_same_order() {
    let run = || {
        let mut f = Fixture::new();
        let table = f.id("table");
        f.select(&[table]);
        let mut trace = Vec::new();
        while !f.gathering.is_done() {
            f.step_gathering(2);
            trace.push(f.collide(&[]));
        }
        let moved = f.group_moved(Vec3::new(0.05, 0.0, 0.0));
        trace.push(f.collide(&moved));
        let links: Vec<_> = f
            .collide
            .links()
            .iter()
            .map(|(k, l)| (k, l.distance().map(f32::to_bits)))
            .collect();
        (trace, links)
    };
    let (trace, links) = run();
    assert_eq!(run(), (trace.clone(), links.clone()));
    let keys: Vec<_> = links.iter().map(|l| l.0).collect();
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    assert_eq!(keys, sorted, "links iterate in ascending pair order");
}

#[test]
fn a_new_selection_drops_the_old_links_and_links_its_own() {
    let mut f = Fixture::new();
    let (table, b5) = (f.id("table"), f.id("block5"));
    f.select(&[table]);
    f.finish();
    f.collide(&[]);
    f.select(&[b5]);
    f.finish();
    assert_eq!(f.members(), [b5]);
    let stats = f.collide(&[]);
    assert!(stats.unlinked > 0);
    for ((a, b), _) in f.collide.links().iter() {
        assert!(a == b5 || b == b5, "{a}-{b} has no member");
    }
    assert_eq!(
        names(&f, f.collide.links().links_of(b5)),
        ["block3", "block6"],
        "what lies in C"
    );
}

#[test]
fn a_link_answers_in_the_callers_order_from_one_cache() {
    let f = Fixture::new();
    let (a, b) = (f.id("block4"), f.id("block1"));
    let mut links = CollisionLinks::new();
    assert!(links.link(a, b));
    assert!(!links.link(b, a), "one link per pair");
    assert!(!links.link(a, a));
    assert_eq!(links.len(), 1);
    assert_eq!(links.links_of(a), [b]);
    assert_eq!(links.links_of(b), [a]);
    let pieces = |o: usize| f.pieces(o);
    let pose = |o: usize| f.placement(o);

    let mut forward = links.cache_mut(a, b).expect("linked");
    assert!(forward.swapped(), "block4 comes after block1");
    let ab = forward
        .distance(pieces(a), &pose(a), pieces(b), &pose(b))
        .expect("pieces");
    let mut backward = links.cache_mut(b, a).expect("linked");
    assert!(!backward.swapped());
    let ba = backward
        .distance(pieces(b), &pose(b), pieces(a), &pose(a))
        .expect("pieces");
    assert_eq!(ab.closest.distance, ba.closest.distance);
    assert_eq!(ab.closest.point_a, ba.closest.point_b);
    assert_eq!(ab.closest.normal, -ba.closest.normal);
    assert!(ab.closest.point_a.distance(f.bounds(a).center()) < 0.2);
    assert!(
        ba.iterations <= ab.iterations,
        "the second query starts warm"
    );
    assert_eq!(links.distance(a, b), Some(ab.closest.distance));

    assert!(links.unlink(b, a));
    assert!(!links.unlink(a, b));
    assert!(links.is_empty());
    assert!(links.links_of(a).is_empty());
    assert!(links.cache_mut(a, b).is_none());
}

#[test]
fn an_object_moved_or_stowed_while_the_group_holds_still_updates_only_its_own_links() {
    let mut f = Fixture::new();
    let (table, b1, b2, b4) = (
        f.id("table"),
        f.id("block1"),
        f.id("block2"),
        f.id("block4"),
    );
    f.select(&[table]);
    f.finish();
    f.collide(&[]);
    let before = f.collide.links().distance(table, b4);

    // Block 1 slides within room A: its two links are asked again, no other.
    let nudged = Affine3A::from_translation(Vec3::new(0.1, 0.0, 0.0)) * f.placement(b1);
    f.place(b1, nudged);
    let stats = f.collide(&[]);
    assert_eq!((stats.queries, stats.unlinked), (2, 0), "{stats:?}");
    assert_eq!(f.collide.links().distance(table, b4), before);
    let link = f.collide.links().get(table, b1).expect("still linked");
    assert_eq!(link.poses.map(|p| p.1), Some(nudged));

    // Block 4 is stowed: it is intangible, so unlinked.
    f.stow(b4);
    let stats = f.collide(&[]);
    assert_eq!((stats.queries, stats.unlinked), (0, 2), "{stats:?}");
    assert!(f.collide.links().links_of(b4).is_empty());
    assert!(f.collide.links().is_linked(b2, b1));
}
