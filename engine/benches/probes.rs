//! Criterion benchmarks of the spatial index's probes on a synthetic hall-like building, against
//! parry3d's two-level equivalent in the same run.
//!
//! The scene ([`bench_scene`]) stands in for the procedural `hall` building until that
//! generator exists: two storeys of 6 m × 4 m offices in rows along 2 m corridors (walls as thin
//! boxes, doors onto the corridor, floor slabs and a roof), about 14,400 instances of 40
//! furniture classes (50–3,000 triangles: subdivided boxes, cylinders, UV spheres) and ≥ 2.2M
//! instance triangles. Placements are rotations and translations only (no scale), because
//! parry3d places shapes by rigid isometries: both sides then see identical geometry.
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

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::{Affine3A, Quat, Vec3};
use parry3d::bounding_volume::Aabb as ParryAabb;
use parry3d::math::Pose;
use parry3d::partitioning::{Bvh, BvhBuildStrategy};
use parry3d::query::{Ray as ParryRay, RayCast};
use parry3d::shape::TriMesh;
use walkedit_engine::geom::{Aabb, Ray};
use walkedit_engine::mesh::MeshData;
use walkedit_engine::spatial::reference::brute_force_first_hit;
use walkedit_engine::spatial::{exclude_none, InstanceSlot, SpatialIndex, UpdateKind};

/// Rays (and points) per measured batch.
const RAYS: usize = 10_000;
/// Rays also checked against brute force before measuring.
const BRUTE_FORCE_RAYS: usize = 100;

// ----- layout ---------------------------------------------------------------------------------

const STOREYS: usize = 2;
/// Offices along each corridor side.
const ROOMS_X: usize = 20;
/// Corridors per storey, each with a row of offices on both sides.
const BANDS: usize = 6;
const ROOM_W: f32 = 6.0;
const ROOM_D: f32 = 4.0;
const CORRIDOR: f32 = 2.0;
const STOREY_H: f32 = 3.0;
const SLAB_T: f32 = 0.2;
const WALL_T: f32 = 0.1;
const DOOR_W: f32 = 1.0;
const DOOR_H: f32 = 2.1;
/// Furniture classes and objects per office.
const FURNITURE_CLASSES: usize = 40;
const PER_ROOM: usize = 27;

/// SplitMix64: a small seeded generator, so every run builds the same scene and rays.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
    fn direction(&mut self) -> Vec3 {
        loop {
            let v = Vec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l = v.length_squared();
            if l > 1e-4 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }
}

// ----- class meshes ---------------------------------------------------------------------------

/// A flat grid of `n × n` quads from `origin` spanning `u` and `v`.
fn push_grid(m: &mut MeshData, origin: Vec3, u: Vec3, v: Vec3, n: usize, color: [f32; 3]) {
    let at = |i: usize, j: usize| origin + u * (i as f32 / n as f32) + v * (j as f32 / n as f32);
    for i in 0..n {
        for j in 0..n {
            m.push_quad(
                at(i, j),
                at(i + 1, j),
                at(i + 1, j + 1),
                at(i, j + 1),
                color,
            );
        }
    }
}

/// A box `size` with its bottom centre at the origin, each face an `n × n` grid.
fn subdivided_box(size: Vec3, n: usize) -> MeshData {
    let mut m = MeshData::default();
    let c = [0.7, 0.6, 0.5];
    let o = Vec3::new(-size.x / 2.0, -size.y / 2.0, 0.0);
    let (x, y, z) = (Vec3::X * size.x, Vec3::Y * size.y, Vec3::Z * size.z);
    push_grid(&mut m, o, y, x, n, c);
    push_grid(&mut m, o + z, x, y, n, c);
    push_grid(&mut m, o, x, z, n, c);
    push_grid(&mut m, o + y, z, x, n, c);
    push_grid(&mut m, o, z, y, n, c);
    push_grid(&mut m, o + x, y, z, n, c);
    m
}

/// A cylinder (elliptic when `size.x != size.y`) standing on the origin, `sides` around.
fn cylinder(size: Vec3, sides: usize) -> MeshData {
    let mut m = MeshData::default();
    let c = [0.4, 0.5, 0.6];
    let at = |i: usize, z: f32| {
        let a = std::f32::consts::TAU * (i % sides) as f32 / sides as f32;
        Vec3::new(size.x / 2.0 * a.cos(), size.y / 2.0 * a.sin(), z)
    };
    for i in 0..sides {
        let (a0, a1) = (at(i, 0.0), at(i + 1, 0.0));
        let (b0, b1) = (at(i, size.z), at(i + 1, size.z));
        m.push_quad(a0, a1, b1, b0, c);
        m.push_triangle(Vec3::ZERO, a1, a0, c);
        m.push_triangle(Vec3::Z * size.z, b0, b1, c);
    }
    m
}

/// An ellipsoid in the box `size` standing on the origin: `rings` latitude bands of `segments`.
fn uv_sphere(size: Vec3, rings: usize, segments: usize) -> MeshData {
    let mut m = MeshData::default();
    let c = [0.3, 0.6, 0.3];
    let at = |r: usize, s: usize| {
        let theta = std::f32::consts::PI * r as f32 / rings as f32;
        let phi = std::f32::consts::TAU * (s % segments) as f32 / segments as f32;
        Vec3::new(
            size.x / 2.0 * theta.sin() * phi.cos(),
            size.y / 2.0 * theta.sin() * phi.sin(),
            size.z / 2.0 * (1.0 - theta.cos()),
        )
    };
    for r in 0..rings {
        for s in 0..segments {
            let (a, b) = (at(r, s), at(r, s + 1));
            let (c0, d) = (at(r + 1, s), at(r + 1, s + 1));
            if r == 0 {
                m.push_triangle(a, d, c0, c);
            } else if r == rings - 1 {
                m.push_triangle(a, b, c0, c);
            } else {
                m.push_quad(a, b, d, c0, c);
            }
        }
    }
    m
}

/// Furniture class `k` of [`FURNITURE_CLASSES`]: about `50 · 60^(k/39)` triangles (50–3,000).
fn furniture(k: usize, rng: &mut Rng) -> MeshData {
    let target = 50.0 * 60f32.powf(k as f32 / (FURNITURE_CLASSES - 1) as f32);
    let size = Vec3::new(
        rng.range(0.1, 1.6),
        rng.range(0.1, 1.2),
        rng.range(0.1, 1.8),
    );
    match k % 3 {
        0 => subdivided_box(size, ((target / 12.0).sqrt().round() as usize).max(2)),
        1 => cylinder(size, ((target / 4.0).round() as usize).max(12)),
        _ => {
            let segments = (target.sqrt().round() as usize).max(6);
            let rings = ((target / (2.0 * segments as f32)).round() as usize + 1).max(3);
            uv_sphere(size, rings, segments)
        }
    }
}

/// A structure piece: a box already in world coordinates.
fn slab(min: Vec3, max: Vec3) -> MeshData {
    let mut m = MeshData::default();
    m.push_box(&Aabb::from_corners(min, max), [0.9, 0.9, 0.9]);
    m
}

/// The y range of each office row of a storey: `(y0, y1, door on the +y side)`.
fn room_rows() -> Vec<(f32, f32, bool)> {
    let band = 2.0 * ROOM_D + CORRIDOR;
    (0..BANDS)
        .flat_map(|b| {
            let y = b as f32 * band;
            [
                (y, y + ROOM_D, true),
                (y + ROOM_D + CORRIDOR, y + band, false),
            ]
        })
        .collect()
}

/// The scene: class meshes, and instances as (class index, world from local). Structure pieces
/// are meshes in world coordinates with the identity placement. Replaceable by the `hall`
/// generator's output.
fn bench_scene() -> (Vec<MeshData>, Vec<(usize, Affine3A)>) {
    let mut rng = Rng(0x4A11_0001);
    let mut meshes: Vec<MeshData> = (0..FURNITURE_CLASSES)
        .map(|k| furniture(k, &mut rng))
        .collect();
    let mut instances = Vec::new();
    let mut structure = |meshes: &mut Vec<MeshData>, m: MeshData| {
        meshes.push(m);
        instances.push((meshes.len() - 1, Affine3A::IDENTITY));
    };
    let width = ROOMS_X as f32 * ROOM_W;
    let depth = BANDS as f32 * (2.0 * ROOM_D + CORRIDOR);
    for s in 0..=STOREYS {
        // Floor slab of storey `s` (the roof for `s == STOREYS`): its top is the floor.
        let z = s as f32 * STOREY_H;
        structure(
            &mut meshes,
            slab(Vec3::new(0.0, 0.0, z - SLAB_T), Vec3::new(width, depth, z)),
        );
    }
    let mut furniture_at = Vec::new();
    for s in 0..STOREYS {
        let z0 = s as f32 * STOREY_H;
        let z1 = z0 + STOREY_H - SLAB_T;
        for (y0, y1, door_up) in room_rows() {
            // The wall away from the corridor, and the corridor wall with a door per office.
            let (back, front) = if door_up { (y0, y1) } else { (y1, y0) };
            for i in 0..ROOMS_X {
                let x0 = i as f32 * ROOM_W;
                let x1 = x0 + ROOM_W;
                let wy = |y: f32| (y - WALL_T / 2.0, y + WALL_T / 2.0);
                let (b0, b1) = wy(back);
                structure(
                    &mut meshes,
                    slab(Vec3::new(x0, b0, z0), Vec3::new(x1, b1, z1)),
                );
                let (f0, f1) = wy(front);
                let door0 = x0 + ROOM_W / 2.0 - DOOR_W / 2.0;
                let door1 = door0 + DOOR_W;
                let mut m = slab(Vec3::new(x0, f0, z0), Vec3::new(door0, f1, z1));
                m.append(&slab(Vec3::new(door1, f0, z0), Vec3::new(x1, f1, z1)));
                m.append(&slab(
                    Vec3::new(door0, f0, z0 + DOOR_H),
                    Vec3::new(door1, f1, z1),
                ));
                structure(&mut meshes, m);
                furniture_at.push((x0, x1, y0, y1, z0));
            }
            for i in 0..=ROOMS_X {
                let x = i as f32 * ROOM_W;
                structure(
                    &mut meshes,
                    slab(
                        Vec3::new(x - WALL_T / 2.0, y0, z0),
                        Vec3::new(x + WALL_T / 2.0, y1, z1),
                    ),
                );
            }
        }
        // Corridor end walls.
        for b in 0..BANDS {
            let y0 = b as f32 * (2.0 * ROOM_D + CORRIDOR) + ROOM_D;
            for x in [0.0, width] {
                structure(
                    &mut meshes,
                    slab(
                        Vec3::new(x - WALL_T / 2.0, y0, z0),
                        Vec3::new(x + WALL_T / 2.0, y0 + CORRIDOR, z1),
                    ),
                );
            }
        }
    }
    // Furniture: small classes more often (weight ∝ 1 / triangles).
    let weights: Vec<f32> = meshes[..FURNITURE_CLASSES]
        .iter()
        .map(|m| 1.0 / m.triangle_count() as f32)
        .collect();
    let total: f32 = weights.iter().sum();
    for (x0, x1, y0, y1, z0) in furniture_at {
        for _ in 0..PER_ROOM {
            let mut pick = rng.range(0.0, total);
            let class = weights
                .iter()
                .position(|&w| {
                    pick -= w;
                    pick <= 0.0
                })
                .unwrap_or(FURNITURE_CLASSES - 1);
            let z = if rng.unit() < 0.3 { z0 + 0.75 } else { z0 };
            let at = Vec3::new(
                rng.range(x0 + 0.3, x1 - 0.3),
                rng.range(y0 + 0.3, y1 - 0.3),
                z,
            );
            let yaw = Quat::from_rotation_z(rng.range(0.0, std::f32::consts::TAU));
            // One in ten has fallen over: a general rotation.
            let rotation = if rng.unit() < 0.1 {
                yaw * Quat::from_axis_angle(rng.direction(), rng.range(0.0, 3.0))
            } else {
                yaw
            };
            instances.push((class, Affine3A::from_rotation_translation(rotation, at)));
        }
    }
    (meshes, instances)
}

/// Where rays start: office interiors, 0.5–2 m above the floor.
fn bench_ray_regions() -> Vec<Aabb> {
    let mut regions = Vec::new();
    for s in 0..STOREYS {
        let z0 = s as f32 * STOREY_H;
        for (y0, y1, _) in room_rows() {
            for i in 0..ROOMS_X {
                let x0 = i as f32 * ROOM_W;
                regions.push(Aabb::from_corners(
                    Vec3::new(x0 + 0.2, y0 + 0.2, z0 + 0.5),
                    Vec3::new(x0 + ROOM_W - 0.2, y1 - 0.2, z0 + 2.0),
                ));
            }
        }
    }
    regions
}

fn bench_rays() -> Vec<Ray> {
    let regions = bench_ray_regions();
    let mut rng = Rng(0x4A11_0002);
    (0..RAYS)
        .map(|_| {
            let r = regions[(rng.next_u64() % regions.len() as u64) as usize];
            let o = Vec3::new(
                rng.range(r.min.x, r.max.x),
                rng.range(r.min.y, r.max.y),
                rng.range(r.min.z, r.max.z),
            );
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
    let (meshes, instances) = bench_scene();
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
    let rays = bench_rays();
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
    let first_furniture = instances
        .iter()
        .position(|&(class, _)| class < FURNITURE_CLASSES)
        .expect("offices are furnished");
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
