//! Criterion benchmark of a warm-started distance between linked convex pieces after a small
//! motion, against parry3d's cold `distance` on the same pairs and poses in the same run
//! (issue 10: "no slower than parry3d's cold distance").
//!
//! The pairs ([`PAIRS`]) are random convex hulls of 12–40 random points (parry3d's
//! `ConvexPolyhedron::from_convex_hull`; the same vertices as a `ConvexPiece`), 0.2–1 m across,
//! 0.1–0.6 m apart. Piece A of each pair follows a path of [`STEPS`] poses, each 2 mm and
//! 0.005 rad from the last, walked back and forth, so consecutive queries of a pair always
//! differ by a small motion. One measured iteration is one step of every pair:
//! - `walkedit_warm`: `object_distance` with the pair's `PairCache` (the previous step's
//!   simplex), as the collide system runs it for a linked pair;
//! - `walkedit_cold`: `gjk::distance` with no warm start;
//! - `parry3d_cold`: `parry3d::query::distance` on the same poses.
//!
//! Before measuring, every step of every pair is checked: warm against cold (1e-5) and against
//! parry3d (within parry3d's own tolerance, 1.2e-3 relative), and the mean support queries per
//! distance are printed.
//!
//! Run with `cargo bench -p walkedit-engine --bench distance`; the figures are recorded in
//! `docs/benchmarks.md`.

use std::hint::black_box;
use std::time::Duration;
use walkedit_engine::generate::rng::Rng;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::{Affine3A, Quat, Vec3};
use parry3d::math::Pose;
use parry3d::shape::ConvexPolyhedron;
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::gjk::{distance, object_distance, PairCache};

/// Pairs of pieces measured in one iteration.
const PAIRS: usize = 32;
/// Poses on each pair's path.
const STEPS: usize = 64;

/// One linked pair: both pieces in both libraries, B's pose and A's path.
struct Pair {
    hull_a: ConvexPolyhedron,
    piece_a: Vec<ConvexPiece>,
    hull_b: ConvexPolyhedron,
    piece_b: Vec<ConvexPiece>,
    pose_b: Affine3A,
    parry_b: Pose,
    path: Vec<(Affine3A, Pose)>,
}

#[path = "../tests/support/random_hull.rs"]
mod support;

/// A random hull of 12–40 points, 0.2–1 m across.
fn hull(rng: &mut Rng) -> (ConvexPolyhedron, ConvexPiece) {
    support::random_hull(rng, 12..=40, (0.1, 0.5))
}

fn parry_pose(p: &Affine3A) -> Pose {
    Pose::from_parts(p.translation.into(), Quat::from_mat3a(&p.matrix3))
}

fn pairs() -> Vec<Pair> {
    let mut rng = Rng::new(2026);
    let mut out = Vec::new();
    while out.len() < PAIRS {
        let (hull_a, a) = hull(&mut rng);
        let (hull_b, b) = hull(&mut rng);
        let start = Affine3A::from_quat(rng.rotation());
        // B somewhere around A, then pushed out until the gap is 0.1–0.6 m.
        let dir = rng.direction();
        let rot_b = rng.rotation();
        let gap = rng.range(0.1, 0.6);
        let mut r = 0.0;
        let pose_b = loop {
            let p = Affine3A::from_rotation_translation(rot_b, dir * r);
            let d = distance(&a, &start, &b, &p, None).distance;
            if d >= gap {
                break p;
            }
            r += gap - d + 1e-3;
        };
        // A's path: small steps of a slowly turning random walk (2 mm, 0.005 rad each).
        let mut path = Vec::with_capacity(STEPS);
        let (mut t, mut q) = (Vec3::ZERO, Quat::from_mat3a(&start.matrix3));
        let (mut heading, spin) = (rng.direction(), rng.direction());
        for _ in 0..STEPS {
            let p = Affine3A::from_rotation_translation(q, t);
            path.push((p, parry_pose(&p)));
            heading = (heading + rng.in_cube(0.2)).normalize();
            t += heading * 0.002;
            q = Quat::from_scaled_axis(spin * 0.005) * q;
        }
        // Keep the pair only if the whole path stays apart.
        if path
            .iter()
            .all(|(p, _)| distance(&a, p, &b, &pose_b, None).distance > 0.02)
        {
            out.push(Pair {
                hull_a,
                piece_a: vec![a],
                hull_b,
                piece_b: vec![b],
                parry_b: parry_pose(&pose_b),
                pose_b,
                path,
            });
        }
    }
    out
}

/// The step index of the `i`-th iteration, walking the path back and forth.
fn step(i: usize) -> usize {
    let period = 2 * (STEPS - 1);
    let k = i % period;
    if k < STEPS {
        k
    } else {
        period - k
    }
}

/// Checks warm against cold and parry3d on every step; prints the support queries per query.
fn check(pairs: &[Pair]) {
    let (mut warm_it, mut cold_it, mut n) = (0u64, 0u64, 0u64);
    let mut worst_parry = 0.0f32;
    for pair in pairs {
        let mut cache = PairCache::new(1, 1);
        for i in 0..3 * STEPS {
            let (pose, parry) = &pair.path[step(i)];
            let warm =
                object_distance(&pair.piece_a, pose, &pair.piece_b, &pair.pose_b, &mut cache)
                    .expect("both have pieces");
            let cold = distance(&pair.piece_a[0], pose, &pair.piece_b[0], &pair.pose_b, None);
            let theirs = parry3d::query::distance(parry, &pair.hull_a, &pair.parry_b, &pair.hull_b)
                .expect("parry3d supports convex polyhedra")
                .distance;
            assert!((warm.closest.distance - cold.distance).abs() < 1e-5);
            let rel = (theirs - cold.distance) / cold.distance;
            assert!(
                rel > -1e-5 && rel < 1.2e-3,
                "parry3d {theirs} walkedit {cold:?}"
            );
            worst_parry = worst_parry.max(rel.abs());
            if i > 0 {
                warm_it += u64::from(warm.iterations);
                cold_it += u64::from(cold.iterations);
                n += 1;
            }
        }
    }
    println!(
        "distance check: {} pairs × {} steps agree; support queries per distance: warm {:.2}, \
         cold {:.2}; largest parry3d − walkedit {:.1e} relative",
        pairs.len(),
        3 * STEPS,
        warm_it as f64 / n as f64,
        cold_it as f64 / n as f64,
        worst_parry
    );
}

fn bench(c: &mut Criterion) {
    let pairs = pairs();
    check(&pairs);
    let mut group = c.benchmark_group("distance");
    group.throughput(Throughput::Elements(pairs.len() as u64));
    group.warm_up_time(Duration::from_secs(2));
    group.measurement_time(Duration::from_secs(5));

    let mut caches: Vec<PairCache> = pairs.iter().map(|_| PairCache::new(1, 1)).collect();
    let mut i = 0usize;
    group.bench_function("walkedit_warm", |b| {
        b.iter(|| {
            i += 1;
            let s = step(i);
            let mut sum = 0.0;
            for (pair, cache) in pairs.iter().zip(caches.iter_mut()) {
                let r = object_distance(
                    &pair.piece_a,
                    &pair.path[s].0,
                    &pair.piece_b,
                    &pair.pose_b,
                    cache,
                );
                sum += r.map_or(0.0, |r| r.closest.distance);
            }
            black_box(sum)
        });
    });
    let mut i = 0usize;
    group.bench_function("walkedit_cold", |b| {
        b.iter(|| {
            i += 1;
            let s = step(i);
            let mut sum = 0.0;
            for pair in &pairs {
                sum += distance(
                    &pair.piece_a[0],
                    &pair.path[s].0,
                    &pair.piece_b[0],
                    &pair.pose_b,
                    None,
                )
                .distance;
            }
            black_box(sum)
        });
    });
    let mut i = 0usize;
    group.bench_function("parry3d_cold", |b| {
        b.iter(|| {
            i += 1;
            let s = step(i);
            let mut sum = 0.0;
            for pair in &pairs {
                sum += parry3d::query::distance(
                    &pair.path[s].1,
                    &pair.hull_a,
                    &pair.parry_b,
                    &pair.hull_b,
                )
                .map_or(0.0, |d| d.distance);
            }
            black_box(sum)
        });
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
