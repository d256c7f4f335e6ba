//! The spatial index against brute force: first hits, containment and visibility in a seeded
//! synthetic scene of boxes, cylinders and triangle soups under rotated, scaled (also
//! non-uniformly and sheared), mirrored, disabled and excluded instances; then after moves,
//! removals and additions.

use glam::{Affine3A, Quat, Vec3};
use walkedit_engine::generate::rng::Rng;
use walkedit_engine::geom::{Aabb, Ray};
use walkedit_engine::mesh::MeshData;
use walkedit_engine::spatial::reference::{
    brute_force_containing, brute_force_first_hit, brute_force_visible,
};
use walkedit_engine::spatial::{
    exclude_none, ClassId, Hit, InstanceSlot, SpatialIndex, UpdateKind,
};

/// What these tests draw beyond the generator's own numbers.
trait Draws {
    /// A vector with each coordinate uniformly between `lo`'s and `hi`'s.
    fn vec(&mut self, lo: Vec3, hi: Vec3) -> Vec3;
    /// An integer uniformly below `n`.
    fn below(&mut self, n: u64) -> u64;
    /// A rotation uniformly over all rotations (rejection from the 4-cube).
    fn uniform_rotation(&mut self) -> Quat;
}

impl Draws for Rng {
    fn vec(&mut self, lo: Vec3, hi: Vec3) -> Vec3 {
        Vec3::new(
            self.range(lo.x, hi.x),
            self.range(lo.y, hi.y),
            self.range(lo.z, hi.z),
        )
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
    fn uniform_rotation(&mut self) -> Quat {
        loop {
            let q = Quat::from_xyzw(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l = q.length_squared();
            if l > 1e-3 && l <= 1.0 {
                return q.normalize();
            }
        }
    }
}

fn cylinder(radius: f32, height: f32, sides: usize) -> MeshData {
    let mut m = MeshData::default();
    let c = [0.6, 0.6, 0.6];
    let at = |i: usize, z: f32| {
        let a = std::f32::consts::TAU * (i % sides) as f32 / sides as f32;
        Vec3::new(radius * a.cos(), radius * a.sin(), z)
    };
    for i in 0..sides {
        let (a0, a1) = (at(i, 0.0), at(i + 1, 0.0));
        let (b0, b1) = (at(i, height), at(i + 1, height));
        m.push_quad(a0, a1, b1, b0, c);
        m.push_triangle(Vec3::ZERO, a1, a0, c);
        m.push_triangle(Vec3::Z * height, b0, b1, c);
    }
    m
}

fn soup(rng: &mut Rng, count: usize, spread: f32) -> MeshData {
    let mut m = MeshData::default();
    for _ in 0..count {
        let centre = rng.vec(Vec3::ZERO, Vec3::ONE);
        let corner = |rng: &mut Rng| centre + rng.vec(Vec3::splat(-spread), Vec3::splat(spread));
        let (a, b, c) = (corner(rng), corner(rng), corner(rng));
        m.push_triangle(a, b, c, [0.3, 0.5, 0.7]);
    }
    m
}

fn boxed(min: Vec3, max: Vec3) -> MeshData {
    let mut m = MeshData::default();
    m.push_box(&Aabb::from_corners(min, max), [0.8, 0.8, 0.8]);
    m
}

/// A placement mixing rotation, non-uniform scale, sometimes shear (a second rotation inside
/// the scale) and sometimes a mirror.
fn random_placement(rng: &mut Rng, region: (Vec3, Vec3)) -> Affine3A {
    let mut scale = rng.vec(Vec3::splat(0.3), Vec3::splat(2.0));
    if rng.below(4) == 0 {
        match rng.below(3) {
            0 => scale.x = -scale.x,
            1 => scale.y = -scale.y,
            _ => scale.z = -scale.z,
        }
    }
    let outer =
        Affine3A::from_rotation_translation(rng.uniform_rotation(), rng.vec(region.0, region.1));
    let inner = if rng.below(3) == 0 {
        Affine3A::from_quat(rng.uniform_rotation())
    } else {
        Affine3A::IDENTITY
    };
    outer * Affine3A::from_scale(scale) * inner
}

struct Scene {
    index: SpatialIndex,
    classes: Vec<ClassId>,
    slots: Vec<InstanceSlot>,
    region: (Vec3, Vec3),
    next_id: u32,
}

const fn excluded(id: u32) -> bool {
    id.is_multiple_of(5)
}

fn build_scene(rng: &mut Rng) -> Scene {
    let mut index = SpatialIndex::new();
    let meshes = [
        boxed(Vec3::ZERO, Vec3::ONE),
        boxed(Vec3::new(-1.0, -0.25, 0.0), Vec3::new(1.0, 0.25, 0.8)),
        cylinder(0.5, 1.2, 24),
        cylinder(0.2, 2.0, 7),
        soup(rng, 100, 0.15),
        soup(rng, 40, 0.5),
    ];
    let mut classes: Vec<ClassId> = meshes.iter().map(|m| index.add_class(m).unwrap()).collect();
    // A structure piece: a wall already in world coordinates, placed with the identity.
    let wall = index
        .add_class(&boxed(Vec3::new(4.0, -1.0, 0.0), Vec3::new(4.2, 12.0, 3.0)))
        .unwrap();
    let region = (Vec3::new(0.0, 0.0, 0.0), Vec3::new(10.0, 10.0, 4.0));
    let mut scene = Scene {
        index,
        classes: classes.clone(),
        slots: Vec::new(),
        region,
        next_id: 10,
    };
    let s = scene
        .index
        .add_instance(7, wall, Affine3A::IDENTITY)
        .unwrap();
    scene.slots.push(s);
    classes.push(wall);
    for i in 0..120 {
        add_random(&mut scene, rng);
        if i % 7 == 3 {
            let s = *scene.slots.last().unwrap();
            scene.index.set_enabled(s, false).unwrap();
        }
    }
    assert_eq!(scene.index.update(), UpdateKind::Rebuild);
    scene
}

fn add_random(scene: &mut Scene, rng: &mut Rng) {
    let class = scene.classes[rng.below(scene.classes.len() as u64) as usize];
    let placement = random_placement(rng, scene.region);
    let id = scene.next_id;
    scene.next_id += 3;
    let slot = scene.index.add_instance(id, class, placement).unwrap();
    scene.slots.push(slot);
}

fn random_ray(rng: &mut Rng, region: (Vec3, Vec3)) -> (Ray, f32) {
    let origin = rng.vec(region.0 - Vec3::splat(1.0), region.1 + Vec3::splat(1.0));
    // Unnormalised on purpose: t is in units of the direction.
    let direction = rng.direction() * rng.range(0.25, 3.0);
    let t_max = if rng.below(4) == 0 {
        rng.range(0.5, 6.0)
    } else {
        f32::INFINITY
    };
    (Ray::new(origin, direction), t_max)
}

/// The world normal of `hit.triangle` of the instance hit, facing the ray origin.
fn triangle_normal(index: &SpatialIndex, hit: &Hit, ray: &Ray) -> Vec3 {
    let class = index.class(index.class_of(hit.slot).unwrap()).unwrap();
    let m = index.placement(hit.slot).unwrap();
    let [a, b, c] = class
        .triangle(hit.triangle as usize)
        .map(|p| m.transform_point3(p));
    let n = (b - a).cross(c - a).normalize();
    if n.dot(ray.direction) > 0.0 {
        -n
    } else {
        n
    }
}

/// Compares `first_hit` with brute force on `count` rays; returns how many hit something.
fn check_rays(index: &SpatialIndex, rng: &mut Rng, region: (Vec3, Vec3), count: usize) -> usize {
    let exclude = |id: u32| excluded(id);
    let mut hits = 0;
    for k in 0..count {
        let (ray, t_max) = random_ray(rng, region);
        let ours = index.first_hit(&ray, t_max, &exclude);
        let reference = brute_force_first_hit(index, &ray, t_max, &exclude);
        match (ours, reference) {
            (None, None) => {}
            (Some(h), Some(r)) => {
                hits += 1;
                assert_eq!(
                    (h.id, h.slot),
                    (r.id, r.slot),
                    "ray {k} {ray:?}: ours {h:?}, brute force {r:?}"
                );
                assert!(
                    (h.t - r.t).abs() <= 1e-4 * r.t.max(1.0),
                    "ray {k}: t {} vs {}",
                    h.t,
                    r.t
                );
                assert!(!excluded(h.id), "ray {k} hit excluded id {}", h.id);
                assert_eq!(index.is_enabled(h.slot), Some(true));
                let n = triangle_normal(index, &h, &ray);
                assert!(
                    (h.normal.length() - 1.0).abs() < 1e-5 && h.normal.dot(n) > 0.9999,
                    "ray {k}: normal {} vs triangle {n}",
                    h.normal
                );
                assert!(h.normal.dot(ray.direction) <= 0.0, "normal faces away");
                assert!((h.point - ray.at(h.t)).length() < 1e-5 * h.t.max(1.0) * 10.0);
            }
            (o, r) => panic!("ray {k} {ray:?} t_max {t_max}: ours {o:?}, brute force {r:?}"),
        }
    }
    hits
}

#[test]
fn first_hit_matches_brute_force() {
    let mut rng = Rng::new(0x5EED_0001);
    let scene = build_scene(&mut rng);
    let hits = check_rays(&scene.index, &mut rng, scene.region, 2000);
    // The check means something only if many rays hit.
    assert!(hits > 600, "only {hits} of 2000 rays hit");
}

#[test]
fn probes_match_brute_force_after_moves_removals_and_additions() {
    let mut rng = Rng::new(0x5EED_0002);
    let mut scene = build_scene(&mut rng);
    for _ in 0..50 {
        let slot = scene.slots[1 + rng.below(scene.slots.len() as u64 - 1) as usize];
        let placement = random_placement(&mut rng, scene.region);
        scene.index.set_placement(slot, placement).unwrap();
    }
    let kind = scene.index.update();
    assert_ne!(kind, UpdateKind::UpToDate);
    assert!(scene.index.is_up_to_date());
    let hits = check_rays(&scene.index, &mut rng, scene.region, 600);
    assert!(hits > 180, "{hits}");

    // Small moves are refits, and still exact.
    for i in 0..50 {
        let slot = scene.slots[1 + i];
        let m = scene.index.placement(slot).unwrap();
        let nudge = Affine3A::from_translation(Vec3::new(0.05, -0.03, 0.02));
        scene.index.set_placement(slot, nudge * m).unwrap();
    }
    assert_eq!(scene.index.update(), UpdateKind::Refit);
    check_rays(&scene.index, &mut rng, scene.region, 600);

    // A few removals and additions are absorbed without a rebuild (dead leaves and the
    // pending list); probes must still be exact, and removed instances gone.
    let mut removed = Vec::new();
    for _ in 0..3 {
        let k = 1 + rng.below(scene.slots.len() as u64 - 1) as usize;
        let slot = scene.slots.swap_remove(k);
        removed.push(scene.index.remove_instance(slot).unwrap());
    }
    for _ in 0..4 {
        add_random(&mut scene, &mut rng);
    }
    assert_eq!(scene.index.update(), UpdateKind::Refit);
    let hits = check_rays(&scene.index, &mut rng, scene.region, 600);
    assert!(hits > 180, "{hits}");
    check_containing(&scene, &mut rng, 300);
    let mut all_hits = Vec::new();
    for _ in 0..500 {
        let (ray, t_max) = random_ray(&mut rng, scene.region);
        if let Some(h) = scene.index.first_hit(&ray, t_max, &exclude_none) {
            all_hits.push(h.id);
        }
    }
    assert!(removed.iter().all(|id| !all_hits.contains(id)));
    // Newly added instances (the pending list) are found.
    let added: Vec<u32> = scene.slots[scene.slots.len() - 4..]
        .iter()
        .map(|&s| scene.index.id(s).unwrap())
        .collect();
    assert!(
        added.iter().any(|id| all_hits.contains(id)),
        "no ray hit an added instance"
    );

    // Many more: rebuilt.
    for _ in 0..10 {
        let k = 1 + rng.below(scene.slots.len() as u64 - 1) as usize;
        let slot = scene.slots.swap_remove(k);
        scene.index.remove_instance(slot).unwrap();
    }
    for _ in 0..10 {
        add_random(&mut scene, &mut rng);
    }
    assert_eq!(scene.index.update(), UpdateKind::Rebuild);
    let hits = check_rays(&scene.index, &mut rng, scene.region, 600);
    assert!(hits > 180, "{hits}");
    check_containing(&scene, &mut rng, 300);
}

/// Compares `containing` with brute force at `count` random points; returns how many points
/// lie in two or more bounds.
fn check_containing(scene: &Scene, rng: &mut Rng, count: usize) -> usize {
    let mut several = 0;
    for _ in 0..count {
        let p = rng.vec(scene.region.0, scene.region.1);
        let ours = scene.index.containing(p);
        assert_eq!(ours, brute_force_containing(&scene.index, p), "at {p}");
        let vols: Vec<f32> = scene
            .index
            .containing_slots(p)
            .iter()
            .map(|&s| scene.index.bounds(s).unwrap().volume())
            .collect();
        assert!(vols.windows(2).all(|w| w[0] <= w[1]), "not smallest first");
        if ours.len() >= 2 {
            several += 1;
        }
    }
    several
}

#[test]
fn containing_matches_brute_force_in_order() {
    let mut rng = Rng::new(0x5EED_0003);
    let scene = build_scene(&mut rng);
    let several = check_containing(&scene, &mut rng, 1000);
    assert!(several > 50, "only {several} points in two or more bounds");
}

#[test]
fn visible_matches_brute_force() {
    let mut rng = Rng::new(0x5EED_0004);
    let scene = build_scene(&mut rng);
    let exclude = |id: u32| excluded(id);
    let mut blocked = 0;
    for _ in 0..500 {
        let eye = rng.vec(scene.region.0, scene.region.1);
        let point = rng.vec(scene.region.0, scene.region.1);
        let ours = scene.index.visible(eye, point, &exclude);
        assert_eq!(
            ours,
            brute_force_visible(&scene.index, eye, point, &exclude)
        );
        blocked += usize::from(!ours);
    }
    assert!(blocked > 50 && blocked < 450, "{blocked} of 500 blocked");
}

fn wall_scene() -> (SpatialIndex, InstanceSlot, InstanceSlot) {
    let mut index = SpatialIndex::new();
    let wall = index
        .add_class(&boxed(
            Vec3::new(-0.05, -2.0, 0.0),
            Vec3::new(0.05, 2.0, 3.0),
        ))
        .unwrap();
    let cube = index.add_class(&boxed(Vec3::ZERO, Vec3::ONE)).unwrap();
    let w = index.add_instance(100, wall, Affine3A::IDENTITY).unwrap();
    let c = index
        .add_instance(
            200,
            cube,
            Affine3A::from_translation(Vec3::new(2.0, -0.5, 1.0)),
        )
        .unwrap();
    index.update();
    (index, w, c)
}

#[test]
fn visible_is_blocked_by_a_wall_unless_it_is_excluded_or_disabled() {
    let (mut index, wall, _) = wall_scene();
    let eye = Vec3::new(-2.0, 0.0, 1.5);
    // A point on the cube's face toward the eye: its own surface must not hide it.
    let on_face = Vec3::new(2.0, 0.0, 1.5);
    let beside = Vec3::new(-1.0, 1.0, 1.5);
    assert!(!index.visible(eye, on_face, &exclude_none));
    assert!(index.visible(eye, beside, &exclude_none));
    assert!(index.visible(eye, eye, &exclude_none));
    assert!(index.visible(eye, on_face, &|id| id == 100));
    assert!(!index.visible(eye, on_face, &|id| id == 200));
    // Beyond the cube, the cube itself blocks.
    assert!(!index.visible(eye, Vec3::new(3.5, 0.0, 1.5), &|id| id == 100));
    index.set_enabled(wall, false).unwrap();
    assert!(index.visible(eye, on_face, &exclude_none));
    index.set_enabled(wall, true).unwrap();
    assert!(!index.visible(eye, on_face, &exclude_none));
    // Seen from the other side, through the gap above the wall.
    assert!(index.visible(
        Vec3::new(-2.0, 0.0, 4.0),
        Vec3::new(2.0, 0.0, 3.5),
        &exclude_none
    ));
}

#[test]
fn first_hit_reports_the_face_point_normal_and_triangle() {
    let (index, wall, cube) = wall_scene();
    let ray = Ray::new(Vec3::new(-2.0, 0.0, 1.5), Vec3::X * 2.0);
    let h = index.first_hit(&ray, f32::INFINITY, &exclude_none).unwrap();
    assert_eq!((h.id, h.slot), (100, wall));
    assert!((h.t - 0.975).abs() < 1e-6, "t {} in direction units", h.t);
    assert!((h.point - Vec3::new(-0.05, 0.0, 1.5)).length() < 1e-5);
    assert!((h.normal - Vec3::NEG_X).length() < 1e-6);
    assert!(
        h.triangle == 8 || h.triangle == 9,
        "−X face, got {}",
        h.triangle
    );
    // Short of the wall: nothing.
    assert!(index.first_hit(&ray, 0.9, &exclude_none).is_none());
    let h = index
        .first_hit(&ray, f32::INFINITY, &|id| id == 100)
        .unwrap();
    assert_eq!(h.slot, cube);
    // From inside the cube the normal still faces the origin.
    let inside = Ray::new(Vec3::new(2.5, 0.0, 1.5), Vec3::Z);
    let h = index
        .first_hit(&inside, f32::INFINITY, &exclude_none)
        .unwrap();
    assert_eq!(h.id, 200);
    assert!((h.normal - Vec3::NEG_Z).length() < 1e-6);
}

#[test]
fn ties_between_coincident_instances_go_to_the_smaller_id() {
    let mut index = SpatialIndex::new();
    let cube = index.add_class(&boxed(Vec3::ZERO, Vec3::ONE)).unwrap();
    let place = Affine3A::from_translation(Vec3::new(3.0, 0.0, 0.0));
    for id in [9, 4, 6] {
        index.add_instance(id, cube, place).unwrap();
    }
    index.update();
    let ray = Ray::new(Vec3::new(0.0, 0.5, 0.5), Vec3::X);
    assert_eq!(index.first_hit(&ray, 10.0, &exclude_none).unwrap().id, 4);
    assert_eq!(index.first_hit(&ray, 10.0, &|id| id == 4).unwrap().id, 6);
    assert_eq!(index.containing(Vec3::new(3.5, 0.5, 0.5)), vec![4, 6, 9]);
}

#[test]
fn an_empty_index_and_degenerate_rays_find_nothing() {
    let mut index = SpatialIndex::new();
    let ray = Ray::new(Vec3::ZERO, Vec3::X);
    assert!(index
        .first_hit(&ray, f32::INFINITY, &exclude_none)
        .is_none());
    assert!(index.containing(Vec3::ZERO).is_empty());
    let cube = index.add_class(&boxed(Vec3::ZERO, Vec3::ONE)).unwrap();
    let empty = index.add_class(&MeshData::default()).unwrap();
    index
        .add_instance(1, cube, Affine3A::from_translation(Vec3::X * 2.0))
        .unwrap();
    index.add_instance(2, empty, Affine3A::IDENTITY).unwrap();
    index.update();
    assert_eq!(
        index
            .first_hit(&ray, f32::INFINITY, &exclude_none)
            .unwrap()
            .id,
        1
    );
    assert!(index
        .first_hit(&Ray::new(Vec3::ZERO, Vec3::ZERO), 5.0, &exclude_none)
        .is_none());
    assert!(index.first_hit(&ray, 0.0, &exclude_none).is_none());
    let nan = Ray::new(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::X);
    assert!(index.first_hit(&nan, 5.0, &exclude_none).is_none());
    assert_eq!(index.containing(Vec3::new(2.5, 0.5, 0.5)), vec![1]);
}
