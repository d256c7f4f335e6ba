//! Criterion benchmark of pseudo-static settling (issue 10: "a box settling on a ramp: < 16 ms
//! in total").
//!
//! A 30 cm box laid on a 2 m ramp rising to 0.9 m (a 24° slope), half a metre from its top,
//! ε from its surface, in a room's floor slab: one measured iteration is the whole simulation
//! from that pose — contacts, contact forces, conservative advancement, repeated — until the
//! box rests on the floor past the ramp's foot (checked before measuring, with the iteration
//! and jam counts printed). The links' caches start cold each time, as for a fresh `simulate`
//! command.
//!
//! Run with `cargo bench -p walkedit-engine --bench settle`; the figures are recorded in
//! `docs/benchmarks.md`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Affine3A;
use walkedit_engine::physics::advance::Obstacle;
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::gjk::PairCache;
use walkedit_engine::physics::mass::pieces_mass;
use walkedit_engine::physics::settle::{settle, Body, Outcome, SettleParams, Settled};

#[path = "../tests/support/incline.rs"]
mod support;

/// The floor and the ramp, and the box with its starting pose on the slope.
fn scene() -> (Vec<Vec<ConvexPiece>>, Vec<ConvexPiece>, Affine3A) {
    let (floor, ramp, cube, start) = support::incline();
    (vec![vec![floor], vec![ramp]], cube, start)
}

/// The whole simulation from the start pose, with cold caches.
fn simulate(world: &[Vec<ConvexPiece>], cube: &[ConvexPiece], start: Affine3A) -> Settled {
    let mass = pieces_mass(cube);
    let mut caches = vec![PairCache::default(); world.len()];
    let mut obstacles: Vec<Obstacle<'_>> = world
        .iter()
        .zip(caches.iter_mut())
        .map(|(pieces, cache)| Obstacle::new(pieces, Affine3A::IDENTITY, cache))
        .collect();
    let body = Body {
        pieces: cube,
        mass: &mass,
        pose: start,
    };
    settle(&body, &mut obstacles, &SettleParams::default())
}

fn bench(c: &mut Criterion) {
    let (world, cube, start) = scene();
    let out = simulate(&world, &cube, start);
    assert_eq!(out.outcome, Outcome::Rest, "{out:?}");
    assert!(out.pose.translation.x > 2.0 && out.pose.translation.z < 0.16);
    println!(
        "box on a ramp: at rest after {} iterations ({} jammed), at {:?}",
        out.iterations, out.jammed, out.pose.translation
    );
    let mut group = c.benchmark_group("settle");
    group.measurement_time(Duration::from_secs(5));
    group.bench_function("box_on_ramp", |b| {
        b.iter(|| black_box(simulate(&world, &cube, black_box(start))));
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
