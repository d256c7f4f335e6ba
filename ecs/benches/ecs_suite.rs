//! Criterion benchmarks of walkedit-ecs against hecs on the ecs_bench_suite workloads.
//!
//! Every workload is one criterion group with two functions, `walkedit` and `hecs`, measured in
//! the same run so the two figures are comparable on a noisy machine:
//!
//! - `simple_insert`: spawn 10,000 entities of `(Transform, Position, Rotation, Velocity)` with
//!   `spawn_batch` into a fresh world; world creation (and drop) is inside the measured closure,
//!   as in ecs_bench_suite.
//! - `simple_iter`: 10,000 such entities; measured is one pass of
//!   `(&Velocity, &mut Position)` adding the velocity to the position.
//! - `frag_iter`: 26 archetypes of 20 entities each (`(X(0.0), Data(1.0))` for X in A..Z);
//!   measured is one pass of `&mut Data` doubling it.
//! - `add_remove`: 10,000 entities with `A`; measured is inserting `B` on every entity, then
//!   removing it from every entity.
//! - `schedule`: 10,000 each of `(A, B)`, `(A, B, C)`, `(A, B, C, D)`, `(A, B, C, E)`; three
//!   systems swap A with B, C with D and C with E. walkedit runs a [`Schedule`] of three
//!   [`System`]s that declare their writes (so the declared-access checks are part of the
//!   figure). hecs has no scheduler: its side runs the same three `query_mut` loops in sequence.
//!
//! Run with `cargo bench -p walkedit-ecs --bench ecs_suite`; the figures are recorded in
//! `docs/benchmarks.md`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion};
use walkedit_ecs::{Schedule, System};

/// Entities per archetype in the 10,000-entity workloads.
const N: usize = 10_000;

// ----- components ---------------------------------------------------------------------------

/// A 4×4 matrix, as in ecs_bench_suite (`cgmath::Matrix4<f32>`).
#[derive(Clone, Copy)]
#[expect(dead_code, reason = "only stored and moved, as in ecs_bench_suite")]
struct Transform([[f32; 4]; 4]);

/// A position (`cgmath::Vector3<f32>`).
#[derive(Clone, Copy)]
struct Position([f32; 3]);

/// A rotation (`cgmath::Vector3<f32>`).
#[derive(Clone, Copy)]
#[expect(dead_code, reason = "only stored and moved, as in ecs_bench_suite")]
struct Rotation([f32; 3]);

/// A velocity (`cgmath::Vector3<f32>`).
#[derive(Clone, Copy)]
struct Velocity([f32; 3]);

const IDENTITY: [[f32; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// The `simple_insert` / `simple_iter` bundle.
fn simple_bundle() -> (Transform, Position, Rotation, Velocity) {
    (
        Transform(IDENTITY),
        Position([1.0, 0.0, 0.0]),
        Rotation([1.0, 0.0, 0.0]),
        Velocity([1.0, 0.0, 0.0]),
    )
}

/// The `f32` newtypes of `add_remove` and `schedule`.
mod ab {
    pub struct A(pub f32);
    pub struct B(pub f32);
    pub struct C(pub f32);
    pub struct D(pub f32);
    pub struct E(pub f32);
}

/// The 26 archetype-splitting types of `frag_iter` and the `Data` they sit next to.
mod frag {
    pub struct Data(pub f32);

    macro_rules! frag_types {
        ($($t:ident),*) => {
            $(
                #[expect(dead_code, reason = "only splits archetypes")]
                pub struct $t(pub f32);
            )*

            /// Spawns 20 `($t(0.0), Data(1.0))` per type into a walkedit world.
            pub fn spawn_walkedit(world: &mut walkedit_ecs::World) {
                $(world.spawn_batch((0..20).map(|_| ($t(0.0), Data(1.0))));)*
            }

            /// Spawns 20 `($t(0.0), Data(1.0))` per type into a hecs world.
            pub fn spawn_hecs(world: &mut hecs::World) {
                $(world.spawn_batch((0..20).map(|_| ($t(0.0), Data(1.0))));)*
            }
        };
    }

    frag_types!(A, B, C, D, E, F, G, H, I, J, K, L, M, N, O, P, Q, R, S, T, U, V, W, X, Y, Z);
}

// ----- group settings -----------------------------------------------------------------------

/// Short, fixed timing so the whole suite runs in a few minutes on two shared cores.
fn configure<M: criterion::measurement::Measurement>(group: &mut BenchmarkGroup<'_, M>) {
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(50);
}

// ----- simple_insert ------------------------------------------------------------------------

fn simple_insert(c: &mut Criterion) {
    let mut group = c.benchmark_group("simple_insert");
    configure(&mut group);
    group.bench_function("walkedit", |b| {
        b.iter(|| {
            let mut world = walkedit_ecs::World::new();
            let spawned = world.spawn_batch((0..N).map(|_| simple_bundle()));
            black_box(&spawned);
            world
        });
    });
    group.bench_function("hecs", |b| {
        b.iter(|| {
            let mut world = hecs::World::new();
            // As in ecs_bench_suite: dropping the batch iterator spawns whatever it has not
            // yielded yet, so no handle vector is built.
            world.spawn_batch((0..N).map(|_| simple_bundle()));
            world
        });
    });
    group.finish();
}

// ----- simple_iter --------------------------------------------------------------------------

fn simple_iter(c: &mut Criterion) {
    let mut group = c.benchmark_group("simple_iter");
    configure(&mut group);
    group.bench_function("walkedit", |b| {
        let mut world = walkedit_ecs::World::new();
        world.spawn_batch((0..N).map(|_| simple_bundle()));
        b.iter(|| {
            for (velocity, position) in world.query::<(&Velocity, &mut Position)>() {
                for (p, v) in position.0.iter_mut().zip(velocity.0) {
                    *p += v;
                }
            }
            black_box(&mut world);
        });
    });
    group.bench_function("hecs", |b| {
        let mut world = hecs::World::new();
        world.spawn_batch((0..N).map(|_| simple_bundle()));
        b.iter(|| {
            for (velocity, position) in world.query_mut::<(&Velocity, &mut Position)>() {
                for (p, v) in position.0.iter_mut().zip(velocity.0) {
                    *p += v;
                }
            }
            black_box(&mut world);
        });
    });
    group.finish();
}

// ----- frag_iter ----------------------------------------------------------------------------

fn frag_iter(c: &mut Criterion) {
    use frag::Data;

    let mut group = c.benchmark_group("frag_iter");
    configure(&mut group);
    group.bench_function("walkedit", |b| {
        let mut world = walkedit_ecs::World::new();
        frag::spawn_walkedit(&mut world);
        b.iter(|| {
            for data in world.query::<&mut Data>() {
                data.0 *= 2.0;
            }
            black_box(&mut world);
        });
    });
    group.bench_function("hecs", |b| {
        let mut world = hecs::World::new();
        frag::spawn_hecs(&mut world);
        b.iter(|| {
            for data in world.query_mut::<&mut Data>() {
                data.0 *= 2.0;
            }
            black_box(&mut world);
        });
    });
    group.finish();
}

// ----- add_remove ---------------------------------------------------------------------------

fn add_remove(c: &mut Criterion) {
    use ab::{A, B};

    let mut group = c.benchmark_group("add_remove");
    configure(&mut group);
    group.bench_function("walkedit", |b| {
        let mut world = walkedit_ecs::World::new();
        let entities = world.spawn_batch((0..N).map(|_| (A(0.0),)));
        b.iter(|| {
            for &entity in &entities {
                world.insert_one(entity, B(0.0)).unwrap();
            }
            for &entity in &entities {
                black_box(world.remove_one::<B>(entity).unwrap());
            }
        });
    });
    group.bench_function("hecs", |b| {
        let mut world = hecs::World::new();
        let entities: Vec<hecs::Entity> = world.spawn_batch((0..N).map(|_| (A(0.0),))).collect();
        b.iter(|| {
            for &entity in &entities {
                world.insert_one(entity, B(0.0)).unwrap();
            }
            for &entity in &entities {
                black_box(world.remove_one::<B>(entity).unwrap());
            }
        });
    });
    group.finish();
}

// ----- schedule -----------------------------------------------------------------------------

fn ab_system(world: &mut walkedit_ecs::World) {
    use ab::{A, B};
    for (a, b) in world.query::<(&mut A, &mut B)>() {
        std::mem::swap(&mut a.0, &mut b.0);
    }
}

fn cd_system(world: &mut walkedit_ecs::World) {
    use ab::{C, D};
    for (c, d) in world.query::<(&mut C, &mut D)>() {
        std::mem::swap(&mut c.0, &mut d.0);
    }
}

fn ce_system(world: &mut walkedit_ecs::World) {
    use ab::{C, E};
    for (c, e) in world.query::<(&mut C, &mut E)>() {
        std::mem::swap(&mut c.0, &mut e.0);
    }
}

fn schedule(c: &mut Criterion) {
    use ab::{A, B, C, D, E};

    let mut group = c.benchmark_group("schedule");
    configure(&mut group);
    group.bench_function("walkedit", |b| {
        let mut world = walkedit_ecs::World::new();
        world.spawn_batch((0..N).map(|_| (A(0.0), B(0.0))));
        world.spawn_batch((0..N).map(|_| (A(0.0), B(0.0), C(0.0))));
        world.spawn_batch((0..N).map(|_| (A(0.0), B(0.0), C(0.0), D(0.0))));
        world.spawn_batch((0..N).map(|_| (A(0.0), B(0.0), C(0.0), E(0.0))));
        let mut schedule = Schedule::new()
            .with(System::new("ab", ab_system).writes::<A>().writes::<B>())
            .with(System::new("cd", cd_system).writes::<C>().writes::<D>())
            .with(System::new("ce", ce_system).writes::<C>().writes::<E>());
        b.iter(|| {
            schedule.run(&mut world);
            black_box(&mut world);
        });
    });
    // hecs has no scheduler: the three systems' loops run in sequence, so this side carries
    // no per-system bookkeeping and is the floor for the walkedit figure.
    group.bench_function("hecs", |b| {
        let mut world = hecs::World::new();
        world.spawn_batch((0..N).map(|_| (A(0.0), B(0.0))));
        world.spawn_batch((0..N).map(|_| (A(0.0), B(0.0), C(0.0))));
        world.spawn_batch((0..N).map(|_| (A(0.0), B(0.0), C(0.0), D(0.0))));
        world.spawn_batch((0..N).map(|_| (A(0.0), B(0.0), C(0.0), E(0.0))));
        b.iter(|| {
            for (a, b) in world.query_mut::<(&mut A, &mut B)>() {
                std::mem::swap(&mut a.0, &mut b.0);
            }
            for (c, d) in world.query_mut::<(&mut C, &mut D)>() {
                std::mem::swap(&mut c.0, &mut d.0);
            }
            for (c, e) in world.query_mut::<(&mut C, &mut E)>() {
                std::mem::swap(&mut c.0, &mut e.0);
            }
            black_box(&mut world);
        });
    });
    group.finish();
}

criterion_group!(
    benches,
    simple_insert,
    simple_iter,
    frag_iter,
    add_remove,
    schedule
);
criterion_main!(benches);
