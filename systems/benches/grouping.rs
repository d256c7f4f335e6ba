//! Criterion benchmarks of implicit grouping (thesis §3.2.5; DESIGN §6), recorded in
//! `docs/benchmarks.md`.
//!
//! - `desk/cached_closure`: the group of a desk carrying 30 things (20 cups on it, 5 books on
//!   it with a cup on each), all links cached: [`LinkCache::closure`] from the desk.
//! - `desk/uncached_gathering`: the same desk with an empty cache: a whole
//!   [`Gathering`] — start, then every step to the end — over the cells it touches, which also
//!   hold 40 bins on the floor; the table and the gathering are made afresh (not measured).
//! - `desk/collide_frame`: one frame of the `collide` step ([`collide_step`]) while the desk
//!   and its 30 things move by a few millimetres (alternating between two offsets), every link
//!   between the group and the bins of its room queried again from its warm start; the links
//!   were made from the finished gathering before (not measured).
//! - `desk/collide_idle`: the same step when nothing moved (the selection held still): the
//!   links are checked, none is queried.
//! - `hall/gather_all`: every link of the `hall` preset (seed 1) computed from scratch, each
//!   object's chain asked once in query mode ([`gather_all`]).
//!
//! Run with `cargo bench -p walkedit-systems --bench grouping`.

use std::fmt::Write;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use glam::{Affine3A, Vec3};
use walkedit_engine::database::{load_generated, load_text, ObjectTable, WorldDb};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::visibility::Visibility;
use walkedit_systems::association::{Behavior, ClassBehaviors, Registry};
use walkedit_systems::collide::{collide_step, Collide, CollideWorld};
use walkedit_systems::frame::world_of;
use walkedit_systems::grouping::{gather_all, GatherWorld, Gathering, GatheringOptions, LinkCache};
use walkedit_systems::objects::Objects;

/// Two rooms joined by a door; in the first a desk with 30 things on it and 40 bins around.
fn desk_scene() -> String {
    let mut s = String::from(
        "storey ground 0 3\n\
         wall 0 0 12 0\nwall 12 0 12 8\nwall 12 8 0 8\nwall 0 8 0 0\n\
         wall 6 0 6 8\ndoor 6 3 6 4\nslab 0 0 12 8\n\
         box desk 2 1 0.75\nbox cup 0.08 0.08 0.1\nbox book 0.2 0.3 0.04\nbox bin 0.3 0.3 0.4\n\
         instance desk1 desk translate 3 4 0\n",
    );
    for i in 0..20 {
        let (x, y) = (2.2 + 0.4 * (i % 5) as f32, 3.65 + 0.2 * (i / 5) as f32);
        writeln!(s, "instance cup{i} cup translate {x} {y} 0.75").unwrap();
    }
    for i in 0..5 {
        let x = 2.2 + 0.4 * i as f32;
        writeln!(s, "instance book{i} book translate {x} 4.3 0.75").unwrap();
        writeln!(s, "instance bookcup{i} cup translate {x} 4.3 0.79").unwrap();
    }
    for i in 0..40 {
        let (x, y) = (0.5 + 0.6 * (i % 9) as f32, if i < 20 { 0.6 } else { 7.2 });
        writeln!(s, "instance bin{i} bin translate {x} {y} 0").unwrap();
    }
    s
}

/// Every object's behaviour from its class, or the default where a `behave` line names a
/// procedure this crate does not register.
fn behaviors(db: &WorldDb, registry: &Registry) -> ClassBehaviors {
    ClassBehaviors::from_db(db, registry)
        .unwrap_or_else(|_| ClassBehaviors(vec![Behavior::default(); db.classes.len()]))
}

/// A world holding `db` and its entities, whose components hold the links.
fn desk(c: &mut Criterion) {
    let load = || load_text(Path::new("desk.walk"), &desk_scene()).expect("the desk scene loads");
    let mut ecs = world_of(load());
    let bare = world_of(load());
    let registry = Registry::with_builtins();
    let db = ecs.resource::<WorldDb>();
    let behaviors = behaviors(db, &registry);
    let visibility = ecs.resource::<Visibility>().clone();
    let desk = Objects::of_world(&ecs)
        .entity(0)
        .expect("the desk's entity");
    // One gathering from the desk fills the cache; its links are written into the components.
    let mut gathering = Gathering::new();
    let writes = {
        let objects = Objects::of_world(&ecs);
        let world = GatherWorld {
            objects: &objects,
            registry: &registry,
            behaviors: &behaviors,
            visibility: &visibility,
        };
        let mut links = LinkCache::new(&ecs);
        gathering.start(world, &mut links, &[desk], &[], GatheringOptions::default());
        gathering.finish(world, &mut links);
        links.finish()
    };
    writes.apply(&mut ecs);
    let objects = Objects::of_world(&ecs);
    let world = GatherWorld {
        objects: &objects,
        registry: &registry,
        behaviors: &behaviors,
        visibility: &visibility,
    };
    assert_eq!(gathering.members().len(), 31, "the desk and its 30 things");
    let mut cached = LinkCache::new(&ecs);
    assert_eq!(cached.closure(&[desk], &[]).len(), 31);

    let mut group = c.benchmark_group("desk");
    group.bench_function("cached_closure", |b| {
        b.iter(|| black_box(cached.closure(black_box(&[desk]), &[])));
    });
    group.bench_function("uncached_gathering", |b| {
        b.iter_batched(
            || (LinkCache::new(&bare), Gathering::new()),
            |(mut links, mut gathering)| {
                gathering.start(world, &mut links, &[desk], &[], GatheringOptions::default());
                gathering.finish(world, &mut links);
                black_box(gathering.members().len())
            },
            BatchSize::SmallInput,
        );
    });

    let cw = CollideWorld {
        objects: &objects,
        visibility: &visibility,
    };
    let mut collide = Collide::new();
    let cold = collide_step(&mut collide, cw, &gathering, &[]);
    eprintln!("desk: {cold:?} at rest");
    let moved = |by: Vec3| -> Vec<(usize, Affine3A)> {
        let entities = objects.entities();
        gathering
            .members()
            .iter()
            .filter_map(|&m| entities.row_of(m))
            .map(|m| {
                (
                    m,
                    Affine3A::from_translation(by) * objects.placement_of(m).expect("placed"),
                )
            })
            .collect()
    };
    let offsets = [
        moved(Vec3::new(0.002, 0.001, 0.0)),
        moved(Vec3::new(0.004, 0.0, 0.0)),
    ];
    let warm = collide_step(&mut collide, cw, &gathering, &offsets[0]);
    eprintln!("desk: {warm:?} after a small motion");
    assert_eq!(warm.queries, cold.queries);
    let mut k = 0;
    group.bench_function("collide_frame", |b| {
        b.iter(|| {
            k += 1;
            black_box(collide_step(&mut collide, cw, &gathering, &offsets[k % 2]))
        });
    });
    let still = collide_step(&mut collide, cw, &gathering, &offsets[k % 2]);
    assert_eq!(still.queries, 0);
    group.bench_function("collide_idle", |b| {
        b.iter(|| black_box(collide_step(&mut collide, cw, &gathering, &offsets[k % 2])));
    });
    group.finish();
}

fn hall(c: &mut Criterion) {
    let generated = generate(Preset::Hall, 1);
    let (db, _) = load_generated(&generated, &mut Silent).expect("hall loads");
    let ecs = world_of(db);
    let db = ecs.resource::<WorldDb>();
    let registry = Registry::with_builtins();
    let behaviors = behaviors(db, &registry);
    let visibility = ecs.resource::<Visibility>().clone();
    let objects = Objects::of_world(&ecs);
    let world = GatherWorld {
        objects: &objects,
        registry: &registry,
        behaviors: &behaviors,
        visibility: &visibility,
    };
    let mut links = LinkCache::new(&ecs);
    let asked = gather_all(world, &mut links);
    let linked = objects
        .iter()
        .filter(|&o| !links.rests_on(o).is_empty())
        .count();
    eprintln!("hall: {asked} objects asked, {linked} rest on something");
    assert!(
        linked * 10 >= asked * 9,
        "most objects of hall rest on something"
    );
    let mut group = c.benchmark_group("hall");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("gather_all", |b| {
        b.iter_batched(
            || LinkCache::new(&ecs),
            |mut links| black_box(gather_all(world, &mut links)),
            BatchSize::LargeInput,
        );
    });
    group.finish();
}

criterion_group!(benches, desk, hall);
criterion_main!(benches);
