//! Criterion benchmarks of the spatial index's probes on the `hall` building, against parry3d's
//! two-level equivalent in the same run.
//!
//! The scene ([`bench_scene`]) is the embedded default building, preset `hall` seed 1, loaded
//! through the world database: about 17,000 furniture instances of 24 classes (≈ 3.5 M instance
//! triangles) and the structure pieces. Its placements are rotations and translations only, so
//! parry3d, which places shapes by rigid isometries, sees identical geometry.
//!
//! Groups:
//! - `first_hit` (`walkedit`, `parry3d`): a fixed batch of [`RAYS`] random rays from inside
//!   rooms (0.5–2 m above the floor, uniform random directions), closest hit each, one thread.
//!   parry3d's side is a `TriMesh` per class (each with its own BVH) and a `Bvh` over the
//!   instance AABBs, casting into each candidate's `TriMesh` with the instance's pose.
//! - `containing` (`walkedit`): [`RAYS`] point probes at the rays' origins.
//! - `update_50` (`walkedit`): 50 instances moved (`set_placement` × 50) and `update` (a refit).
//! - `remove_add_1` (`walkedit`): one instance removed, added again and `update` (absorbed
//!   without a rebuild: a dead leaf and a pending entry, until enough edits pile up).
//! - `top_level_rebuild` (`walkedit`): `SpatialIndex::rebuild`, what `update` does when edits
//!   have piled up or refits have loosened the tree.
//!
//! Before measuring, the batch is checked: hit for hit against parry3d (mismatches are
//! printed, and must be about zero) and, for the first rays, against brute force.
//!
//! Run with `cargo bench -p walkedit-engine --bench probes`; the figures are recorded in
//! `docs/benchmarks.md`.

use std::hint::black_box;
use std::time::{Duration, Instant};
use walkedit_engine::generate::rng::Rng;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::{Affine3A, Quat, Vec2, Vec3};
use parry3d::bounding_volume::Aabb as ParryAabb;
use parry3d::math::Pose;
use parry3d::partitioning::{Bvh, BvhBuildStrategy};
use parry3d::query::{Ray as ParryRay, RayCast};
use parry3d::shape::TriMesh;
use walkedit_engine::database::load_generated;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::geom::Ray;
use walkedit_engine::mesh::MeshData;
use walkedit_engine::progress::Silent;
use walkedit_engine::spatial::reference::brute_force_first_hit;
use walkedit_engine::spatial::{exclude_none, InstanceSlot, SpatialIndex, UpdateKind};

/// Rays (and points) per measured batch.
const RAYS: usize = 10_000;
/// Rays also checked against brute force before measuring.
const BRUTE_FORCE_RAYS: usize = 100;

// ----- the scene: the hall building ---------------------------------------------------------

/// The `hall` preset (seed 1), loaded through the world database: every class mesh placed by
/// its instances, then every structure piece (walls, slabs, stairs, shafts) as a class of its
/// own with the identity placement. Its placements are translations and rotations only.
fn bench_scene() -> (Vec<MeshData>, Vec<(usize, Affine3A)>, Vec<RayRegion>) {
    let (db, _) = load_generated(&generate(Preset::Hall, 1), &mut Silent).expect("hall loads");
    let mut meshes: Vec<MeshData> = db.classes.iter().map(|c| c.mesh.clone()).collect();
    let mut instances: Vec<(usize, Affine3A)> = db
        .instances
        .iter()
        .map(|i| (i.class, i.placement))
        .collect();
    for piece in db
        .structure
        .pieces
        .iter()
        .filter(|p| !p.mesh.indices.is_empty())
    {
        meshes.push(piece.mesh.clone());
        instances.push((meshes.len() - 1, Affine3A::IDENTITY));
    }
    // Rays start inside rooms: the triangles of every indoor cell of a storey with walls.
    let storeys = &db.scene.ast.storeys;
    let regions = db
        .cells
        .cells
        .iter()
        .filter(|c| !c.outdoors && !storeys[c.storey].walls.is_empty())
        .flat_map(|c| c.triangles.iter().map(move |t| (*t, c.bounds.min.z)))
        .collect();
    (meshes, instances, regions)
}

/// A triangle of a room's floor plan and the room's floor height.
type RayRegion = ([Vec2; 3], f32);

/// [`RAYS`] rays from random points of the rooms, 0.5–2 m above the floor, in random directions.
fn bench_rays(regions: &[RayRegion]) -> Vec<Ray> {
    let mut rng = Rng::new(0x4A11_0002);
    (0..RAYS)
        .map(|_| {
            let ([a, b, c], floor) = regions[(rng.next_u64() % regions.len() as u64) as usize];
            let (mut u, mut v) = (rng.unit(), rng.unit());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            let p = a + (b - a) * u + (c - a) * v;
            let o = p.extend(floor + rng.range(0.5, 2.0));
            Ray::new(o, rng.direction())
        })
        .collect()
}

// ----- the two sides --------------------------------------------------------------------------

struct Ours {
    index: SpatialIndex,
    slots: Vec<InstanceSlot>,
}

fn build_ours(meshes: &[MeshData], instances: &[(usize, Affine3A)]) -> Ours {
    let mut index = SpatialIndex::new();
    let classes: Vec<_> = meshes
        .iter()
        .map(|m| index.add_class(m).expect("bench meshes are valid"))
        .collect();
    let slots = instances
        .iter()
        .enumerate()
        .map(|(i, &(class, placement))| {
            index
                .add_instance(i as u32, classes[class], placement)
                .expect("rigid placements")
        })
        .collect();
    index.update();
    Ours { index, slots }
}

struct Parry {
    meshes: Vec<TriMesh>,
    /// Per instance: class and pose.
    instances: Vec<(usize, Pose)>,
    top: Bvh,
}

fn build_parry(meshes: &[MeshData], instances: &[(usize, Affine3A)]) -> Parry {
    let trimeshes: Vec<TriMesh> = meshes
        .iter()
        .map(|m| {
            let indices = m
                .indices
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect();
            TriMesh::new(m.positions.clone(), indices).expect("bench meshes are valid")
        })
        .collect();
    let mut aabbs = Vec::with_capacity(instances.len());
    let mut posed = Vec::with_capacity(instances.len());
    for &(class, placement) in instances {
        let (_, rotation, translation) = placement.to_scale_rotation_translation();
        // The same world bounds as the spatial index's: class bounds transformed.
        let b = meshes[class].bounds().transformed(&placement);
        aabbs.push(ParryAabb::new(b.min, b.max));
        posed.push((class, Pose::from_parts(translation, rotation)));
    }
    Parry {
        meshes: trimeshes,
        instances: posed,
        top: Bvh::from_leaves(BvhBuildStrategy::default(), &aabbs),
    }
}

impl Parry {
    /// The closest hit: (instance index, t).
    fn first_hit(&self, ray: &Ray) -> Option<(u32, f32)> {
        let ray = ParryRay::new(ray.origin, ray.direction);
        self.top.cast_ray(&ray, f32::MAX, |leaf, best| {
            let (class, pose) = &self.instances[leaf as usize];
            self.meshes[*class].cast_ray(pose, &ray, best, false)
        })
    }
}

/// How two answers to one ray compare.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Agreement {
    /// Both missed, or both hit the same instance at the same `t` (1e-4 relative).
    Same,
    /// Different instances at the same `t`: coincident surfaces, either is right.
    Tie,
    /// Anything else.
    Mismatch,
}

fn agreement(a: Option<(u32, f32)>, b: Option<(u32, f32)>) -> Agreement {
    match (a, b) {
        (None, None) => Agreement::Same,
        (Some((ia, ta)), Some((ib, tb))) if (ta - tb).abs() <= 1e-4 * tb.max(1.0) => {
            if ia == ib {
                Agreement::Same
            } else {
                Agreement::Tie
            }
        }
        _ => Agreement::Mismatch,
    }
}

/// Checks the batch hit for hit against parry3d and the first rays against brute force.
fn check(ours: &Ours, parry: &Parry, rays: &[Ray]) {
    let first = |ray: &Ray| {
        ours.index
            .first_hit(ray, f32::INFINITY, &exclude_none)
            .map(|h| (h.id, h.t))
    };
    let count =
        |results: &[Agreement], which: Agreement| results.iter().filter(|&&r| r == which).count();
    let vs_parry: Vec<Agreement> = rays
        .iter()
        .map(|ray| agreement(first(ray), parry.first_hit(ray)))
        .collect();
    let vs_brute: Vec<Agreement> = rays[..BRUTE_FORCE_RAYS]
        .iter()
        .map(|ray| {
            let b = brute_force_first_hit(&ours.index, ray, f32::INFINITY, &exclude_none);
            agreement(first(ray), b.map(|h| (h.id, h.t)))
        })
        .collect();
    let hits = rays.iter().filter(|ray| first(ray).is_some()).count();
    eprintln!(
        "probes check: {} rays, {hits} hit; vs parry3d: {} mismatches, {} ties at equal t; \
         vs brute force ({BRUTE_FORCE_RAYS} rays): {} mismatches, {} ties",
        rays.len(),
        count(&vs_parry, Agreement::Mismatch),
        count(&vs_parry, Agreement::Tie),
        count(&vs_brute, Agreement::Mismatch),
        count(&vs_brute, Agreement::Tie),
    );
    for (ray, _) in rays
        .iter()
        .zip(&vs_parry)
        .filter(|(_, &r)| r == Agreement::Mismatch)
        .take(5)
    {
        let b = brute_force_first_hit(&ours.index, ray, f32::INFINITY, &exclude_none);
        eprintln!(
            "  mismatch {ray:?}: walkedit {:?}, parry3d {:?}, brute force {:?}",
            first(ray),
            parry.first_hit(ray),
            b.map(|h| (h.id, h.t))
        );
    }
}

// ----- benchmarks -----------------------------------------------------------------------------

fn probes(c: &mut Criterion) {
    let (meshes, instances, regions) = bench_scene();
    let triangles: usize = instances
        .iter()
        .map(|&(class, _)| meshes[class].triangle_count())
        .sum();
    eprintln!(
        "bench scene: {} classes, {} instances, {} instance triangles",
        meshes.len(),
        instances.len(),
        triangles
    );
    assert!(instances.len() >= 14_000 && triangles >= 2_200_000);
    let start = Instant::now();
    let mut ours = build_ours(&meshes, &instances);
    let ours_build = start.elapsed();
    let start = Instant::now();
    let parry = build_parry(&meshes, &instances);
    let parry_build = start.elapsed();
    let (top_bytes, top_nodes, class_bytes, class_nodes, class_triangles) = ours.index.footprint();
    eprintln!(
        "build: walkedit {ours_build:.2?} (top level {top_nodes} nodes, {top_bytes} B; class \
         BVHs {class_nodes} nodes, {class_triangles} triangles, {class_bytes} B), \
         parry3d {parry_build:.2?}"
    );
    let rays = bench_rays(&regions);
    check(&ours, &parry, &rays);

    let mut group = c.benchmark_group("first_hit");
    group.throughput(Throughput::Elements(RAYS as u64));
    group.sample_size(20);
    group.warm_up_time(Duration::from_secs(2));
    group.measurement_time(Duration::from_secs(8));
    group.bench_function("walkedit", |b| {
        b.iter(|| {
            let mut sum = 0.0f32;
            for ray in &rays {
                if let Some(h) = ours.index.first_hit(ray, f32::INFINITY, &exclude_none) {
                    sum += h.t;
                }
            }
            black_box(sum)
        });
    });
    group.bench_function("parry3d", |b| {
        b.iter(|| {
            let mut sum = 0.0f32;
            for ray in &rays {
                if let Some((_, t)) = parry.first_hit(ray) {
                    sum += t;
                }
            }
            black_box(sum)
        });
    });
    group.finish();

    let mut group = c.benchmark_group("containing");
    group.throughput(Throughput::Elements(RAYS as u64));
    group.sample_size(20);
    group.bench_function("walkedit", |b| {
        b.iter(|| {
            let mut n = 0;
            for ray in &rays {
                n += ours.index.containing(ray.origin).len();
            }
            black_box(n)
        });
    });
    group.finish();

    // 50 furniture instances spread over the building, each with two nearby placements to
    // alternate between (a drag moving a group by a few centimetres per frame).
    // The hall's furniture instances come first, its structure pieces after them.
    let first_furniture = 0;
    let moved: Vec<(InstanceSlot, [Affine3A; 2])> = (0..50)
        .map(|k| {
            let i = first_furniture + k * 257;
            let p = instances[i].1;
            let nudge = Affine3A::from_rotation_translation(
                Quat::from_rotation_z(0.05),
                Vec3::new(0.04, 0.03, 0.0),
            );
            (ours.slots[i], [p, p * nudge])
        })
        .collect();
    let mut group = c.benchmark_group("update_50");
    group.bench_function("walkedit", |b| {
        let mut phase = 0;
        b.iter(|| {
            phase ^= 1;
            for (slot, placements) in &moved {
                ours.index
                    .set_placement(*slot, placements[phase])
                    .expect("live slot");
            }
            let kind = ours.index.update();
            debug_assert_eq!(kind, UpdateKind::Refit);
            black_box(kind)
        });
    });
    group.finish();

    // One instance removed and added again (a cut and paste): absorbed by the top level.
    let mut group = c.benchmark_group("remove_add_1");
    let mut slot = ours.slots[first_furniture];
    let class = ours.index.class_of(slot).expect("live slot");
    let placement = instances[first_furniture].1;
    group.bench_function("walkedit", |b| {
        b.iter(|| {
            let id = ours.index.remove_instance(slot).expect("live slot");
            slot = ours
                .index
                .add_instance(id, class, placement)
                .expect("rigid placement");
            black_box(ours.index.update())
        });
    });
    group.finish();

    let mut group = c.benchmark_group("top_level_rebuild");
    group.sample_size(10);
    group.bench_function("walkedit", |b| {
        b.iter(|| {
            ours.index.rebuild();
            black_box(ours.index.len())
        });
    });
    group.finish();
}

criterion_group!(benches, probes);
criterion_main!(benches);
