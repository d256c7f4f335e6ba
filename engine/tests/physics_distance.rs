//! Distances and times of impact between convex pieces, checked against parry3d (issue 10).
//!
//! Random convex pairs: random point clouds hulled by parry3d
//! (`ConvexPolyhedron::from_convex_hull`), the same hull vertices as a [`ConvexPiece`] (GJK needs
//! only the support function, so faces and edges are left empty), random rigid placements.
//! - distances agree with parry3d's within 1e-4 relative (1e-5 absolute near contact), the
//!   intersection flags agree, and every answer carries its own certificate: the closest points
//!   are `distance` apart and the plane between them separates the pieces;
//! - witness features are right on boxes placed vertex–face and edge–edge;
//! - warm-started queries after small motions take fewer support queries than cold ones;
//! - times of impact agree with `cast_shapes` (translation) and `cast_shapes_nonlinear`
//!   (translation and rotation) within 1e-3 and never pass contact (the pose reached is
//!   certified at least ε apart);
//! - an object's advancement is the earliest of its pairs' advancements;
//! - successive advancements from where the last one stopped never interpenetrate, and an
//!   object stopped in contact can move away again.
//!
//! parry3d's distance stops at a relative gap of sqrt(10 f32::EPSILON) ≈ 1.1e-3, so a few of its
//! answers lie more than 1e-4 above the true distance: the 1e-4 agreement is asserted for at
//! least 80% of the pairs (98% agree) and, for every pair, ours is certified within 1e-5 of the
//! true distance and parry3d's within its own tolerance of it.

use glam::{Affine3A, EulerRot, Quat, Vec3};
use parry3d::math::Pose;
use parry3d::query::{
    cast_shapes, cast_shapes_nonlinear, intersection_test, NonlinearRigidMotion, ShapeCastOptions,
};
use parry3d::shape::ConvexPolyhedron;
use walkedit_engine::generate::rng::Rng;
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::advance::{advance, advance_object, RigidMotion, CONTACT_SLACK};
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::gjk::{
    distance, faces_with, object_distance, Closest, Feature, PairCache,
};

#[path = "support/random_hull.rs"]
mod support;

/// A random convex hull of 6–35 points, 0.2–2 m across: parry3d's polyhedron and the piece.
fn random_hull(rng: &mut Rng) -> (ConvexPolyhedron, ConvexPiece) {
    support::random_hull(rng, 6..=35, (0.1, 1.0))
}

fn placement(rotation: Quat, translation: Vec3) -> (Affine3A, Pose) {
    (
        Affine3A::from_rotation_translation(rotation, translation),
        Pose::from_parts(translation, rotation),
    )
}

/// Every answer's own certificate, in `f64`: the closest points (on the pieces by
/// construction) are `distance` apart, an upper bound, and the plane between them separates the
/// pieces by at least `distance` (to 1e-6 relative), a lower bound. Returns the lower bound.
fn assert_certified(
    c: &Closest,
    a: &ConvexPiece,
    pa: &Affine3A,
    b: &ConvexPiece,
    pb: &Affine3A,
) -> f64 {
    if c.intersecting {
        return 0.0;
    }
    let (pa, pb) = (pa.as_daffine3(), pb.as_daffine3());
    let d = (c.point_b - c.point_a).as_dvec3();
    let distance = f64::from(c.distance);
    assert!(
        (d.length() - distance).abs() <= 1e-6 * (1.0 + distance),
        "{c:?}"
    );
    let n = c.normal.as_dvec3();
    assert!(
        (n.dot(d) - d.length()).abs() <= 1e-5 * d.length() + 1e-6,
        "{c:?}"
    );
    let max_a = a
        .vertices
        .iter()
        .map(|&v| pa.transform_point3(v.as_dvec3()).dot(n))
        .fold(f64::NEG_INFINITY, f64::max);
    let min_b = b
        .vertices
        .iter()
        .map(|&v| pb.transform_point3(v.as_dvec3()).dot(n))
        .fold(f64::INFINITY, f64::min);
    let lower = min_b - max_a;
    assert!(
        lower >= distance - 1e-6 * (1.0 + distance),
        "separation {lower} below the distance {distance}"
    );
    lower
}

#[test]
fn distances_agree_with_parry3d_on_random_convex_pairs() {
    let mut rng = Rng::new(10);
    let (mut separated, mut overlapping, mut within_1e4) = (0, 0, 0);
    for k in 0..400 {
        let (hull_a, a) = random_hull(&mut rng);
        let (hull_b, b) = random_hull(&mut rng);
        let (pose_a, parry_a) = placement(rng.rotation(), rng.in_cube(0.5));
        let offset = rng.direction() * rng.range(0.0, 2.5);
        let (pose_b, parry_b) = placement(rng.rotation(), Vec3::from(pose_a.translation) + offset);
        let ours = distance(&a, &pose_a, &b, &pose_b, None);
        let theirs = parry3d::query::distance(&parry_a, &hull_a, &parry_b, &hull_b)
            .expect("parry3d supports convex polyhedra")
            .distance;
        let parry_hit = intersection_test(&parry_a, &hull_a, &parry_b, &hull_b)
            .unwrap()
            .intersecting;
        let lower = assert_certified(&ours, &a, &pose_a, &b, &pose_b);
        if theirs > 1e-5 && ours.distance > 1e-5 {
            separated += 1;
            // The true distance lies in [lower, ours]: GJK's answer within 1e-5 relative.
            let exact = f64::from(ours.distance);
            assert!(
                exact - lower <= 1e-5 * exact + 1e-6,
                "pair {k}: {lower} {exact}"
            );
            // parry3d stops when its bounds are within sqrt(10 f32::EPSILON) ≈ 1.1e-3 relative
            // and returns the upper one: never below the true distance, at most that above.
            let gap = f64::from(theirs) - exact;
            assert!(
                gap > -(1e-5 * exact).max(1e-6) && gap < 1.2e-3 * exact + 1e-6,
                "pair {k}: parry3d {theirs} exact {exact}"
            );
            if (ours.distance - theirs).abs() <= (1e-4 * theirs).max(1e-5) {
                within_1e4 += 1;
            }
            assert!(!ours.intersecting && !parry_hit, "pair {k}");
        } else {
            // At or near contact both must say so, within 1e-5.
            assert!(
                ours.distance <= 1e-5 && theirs <= 1e-5,
                "pair {k}: walkedit {ours:?} parry3d {theirs}"
            );
            if ours.intersecting != parry_hit {
                assert!(
                    ours.distance <= 1e-5,
                    "pair {k}: flags differ away from contact"
                );
            } else {
                overlapping += usize::from(parry_hit);
            }
        }
    }
    println!(
        "{separated} separated pairs, {within_1e4} within 1e-4 relative of parry3d; \
         {overlapping} overlapping pairs agreed"
    );
    // parry3d's own stopping rule puts some of its answers beyond 1e-4 above the exact one.
    assert!(
        within_1e4 * 10 >= separated * 8,
        "{within_1e4} of {separated}"
    );
    assert!(
        separated > 100 && overlapping > 50,
        "{separated} separated, {overlapping} overlapping"
    );
}

fn cube(half: f32) -> ConvexPiece {
    ConvexPiece::from_box(&Aabb::from_corners(Vec3::splat(-half), Vec3::splat(half)))
}

#[test]
fn witness_features_vertex_face_and_edge_edge() {
    let a = cube(0.5);
    // B: the same cube turned to stand on a corner, 0.1 above A's top face.
    let corner_down = Quat::from_rotation_arc(Vec3::ONE.normalize(), Vec3::NEG_Z);
    let lowest = 0.5 * 3f32.sqrt();
    let pose_b =
        Affine3A::from_rotation_translation(corner_down, Vec3::new(0.1, -0.2, 0.5 + 0.1 + lowest));
    let c = distance(&a, &Affine3A::IDENTITY, &a, &pose_b, None);
    assert!((c.distance - 0.1).abs() < 1e-5, "{c:?}");
    let Feature::Vertex(vb) = c.feature_b else {
        panic!("B's feature is its lowest corner: {c:?}");
    };
    assert_eq!(vb, 7, "the corner (+½, +½, +½) points down");
    let Feature::Face(fa) = c.feature_a else {
        panic!("A's feature is its top face: {c:?}");
    };
    assert!(
        fa.iter().all(|&i| a.vertices[i as usize].z == 0.5),
        "{fa:?}"
    );

    // Edge–edge: A with a top edge along X, B above with a bottom edge along Y.
    let pose_a = Affine3A::from_rotation_x(std::f32::consts::FRAC_PI_4);
    let ridge = 0.5 * 2f32.sqrt();
    let pose_b = Affine3A::from_rotation_translation(
        Quat::from_rotation_y(std::f32::consts::FRAC_PI_4),
        Vec3::new(0.05, 0.1, 2.0 * ridge + 0.2),
    );
    let c = distance(&a, &pose_a, &a, &pose_b, None);
    assert!((c.distance - 0.2).abs() < 1e-5, "{c:?}");
    assert!(matches!(c.feature_a, Feature::Edge(_)), "{c:?}");
    assert!(matches!(c.feature_b, Feature::Edge(_)), "{c:?}");
    assert!(
        (c.point_a - Vec3::new(0.05, 0.0, ridge)).length() < 1e-5,
        "{c:?}"
    );
}

#[test]
fn warm_start_after_small_motions_takes_fewer_iterations() {
    let mut rng = Rng::new(11);
    let (mut cold_total, mut warm_total, mut queries) = (0u32, 0u32, 0u32);
    for _ in 0..100 {
        let (_, a) = random_hull(&mut rng);
        let (_, b) = random_hull(&mut rng);
        let rot_a = rng.rotation();
        let mut t_a = Vec3::ZERO;
        let mut r_a = rot_a;
        let pose_b = Affine3A::from_rotation_translation(
            rng.rotation(),
            rng.direction() * rng.range(2.2, 3.0),
        );
        let mut cache = PairCache::new(1, 1);
        let first = object_distance(
            std::slice::from_ref(&a),
            &Affine3A::from_rotation_translation(r_a, t_a),
            std::slice::from_ref(&b),
            &pose_b,
            &mut cache,
        )
        .unwrap();
        assert!(!first.closest.intersecting);
        // Twenty small motions: 1–5 mm and up to 0.01 rad each.
        for _ in 0..20 {
            t_a += rng.direction() * rng.range(0.001, 0.005);
            r_a = Quat::from_scaled_axis(rng.direction() * rng.range(0.0, 0.01)) * r_a;
            let pose_a = Affine3A::from_rotation_translation(r_a, t_a);
            let warm = object_distance(
                std::slice::from_ref(&a),
                &pose_a,
                std::slice::from_ref(&b),
                &pose_b,
                &mut cache,
            )
            .unwrap();
            let cold = distance(&a, &pose_a, &b, &pose_b, None);
            assert!(
                (warm.closest.distance - cold.distance).abs() <= 1e-5 * (1.0 + cold.distance),
                "warm {warm:?} cold {cold:?}"
            );
            assert_certified(&warm.closest, &a, &pose_a, &b, &pose_b);
            warm_total += warm.iterations;
            cold_total += cold.iterations;
            queries += 1;
        }
    }
    let (warm, cold) = (
        f64::from(warm_total) / f64::from(queries),
        f64::from(cold_total) / f64::from(queries),
    );
    println!("support queries per distance: warm {warm:.2}, cold {cold:.2}");
    assert!(
        warm < 0.6 * cold,
        "warm {warm:.2} not well below cold {cold:.2}"
    );
}

/// A random separated pair and a velocity of A that heads at B (plus a sideways part).
struct Cast {
    hull_a: ConvexPolyhedron,
    a: ConvexPiece,
    hull_b: ConvexPolyhedron,
    b: ConvexPiece,
    pose_a: Affine3A,
    parry_a: Pose,
    pose_b: Affine3A,
    parry_b: Pose,
    velocity: Vec3,
}

fn random_cast(rng: &mut Rng) -> Cast {
    loop {
        let (hull_a, a) = random_hull(rng);
        let (hull_b, b) = random_hull(rng);
        let (pose_a, parry_a) = placement(rng.rotation(), Vec3::ZERO);
        let (pose_b, parry_b) = placement(rng.rotation(), rng.direction() * rng.range(1.5, 3.0));
        if distance(&a, &pose_a, &b, &pose_b, None).distance < 0.05 {
            continue;
        }
        let towards = Vec3::from(pose_b.translation).normalize();
        let velocity = (towards + rng.in_cube(0.4)).normalize() * rng.range(0.5, 2.0);
        return Cast {
            hull_a,
            a,
            hull_b,
            b,
            pose_a,
            parry_a,
            pose_b,
            parry_b,
            velocity,
        };
    }
}

const EPSILON: f32 = 1e-5;
const T_MAX: f32 = 4.0;

/// Checks our advancement against parry3d's time of impact (`None`: no impact before T_MAX).
fn check_toi(
    k: usize,
    ours: walkedit_engine::physics::advance::Advance,
    theirs: Option<f32>,
    at: impl Fn(f32) -> (Affine3A, Pose),
    c: &Cast,
) -> f32 {
    match theirs {
        Some(t) => {
            assert!(ours.hit, "pair {k}: parry3d hits at {t}, walkedit {ours:?}");
            assert!(
                (ours.t - t).abs() <= 1e-3,
                "pair {k}: walkedit {ours:?} parry3d {t}"
            );
        }
        // A miss by parry3d: ours too, or a graze that passes within ε(1 + slack) — the
        // motion has to stop there, since the distance may not fall below ε.
        None => assert!(
            !ours.hit || ours.distance < (1.0 + CONTACT_SLACK) * EPSILON,
            "pair {k}: parry3d misses, walkedit {ours:?}"
        ),
    }
    // Never an interpenetrating pose: the pose at `t` is certified apart by at least ε (so no
    // contact was passed: the distance stayed above ε on the way).
    let (pose, parry) = at(ours.t);
    let d = distance(&c.a, &pose, &c.b, &c.pose_b, None);
    let lower = assert_certified(&d, &c.a, &pose, &c.b, &c.pose_b);
    assert!(
        !d.intersecting && lower >= 0.9 * f64::from(EPSILON),
        "pair {k}: {d:?}"
    );
    // (parry3d is no judge at this separation: its `distance` and `intersection_test` answer
    // 0 and `true` for some of these certified poses, 1e-5 apart, below its own tolerance of
    // sqrt(10 f32::EPSILON) ≈ 1.1e-3 relative.) Its pose along the motion is the same as ours:
    let p = Vec3::new(0.3, -0.2, 0.1);
    assert!(
        (pose.transform_point3(p) - parry * p).length() < 1e-4,
        "pair {k}"
    );
    theirs.map_or(0.0, |t| (ours.t - t).abs())
}

#[test]
fn linear_times_of_impact_agree_with_parry3d_cast_shapes() {
    let mut rng = Rng::new(12);
    let (mut hits, mut worst) = (0, 0.0f32);
    for k in 0..150 {
        let c = random_cast(&mut rng);
        let motion = RigidMotion::translation(c.pose_a, c.velocity);
        let mut warm = Default::default();
        let ours = advance(&c.a, &motion, &c.b, &c.pose_b, T_MAX, EPSILON, &mut warm);
        let options = ShapeCastOptions {
            max_time_of_impact: T_MAX,
            target_distance: 0.0,
            stop_at_penetration: true,
            compute_impact_geometry_on_penetration: false,
        };
        let theirs = cast_shapes(
            &c.parry_a,
            c.velocity,
            &c.hull_a,
            &c.parry_b,
            Vec3::ZERO,
            &c.hull_b,
            options,
        )
        .unwrap()
        .map(|h| h.time_of_impact);
        hits += usize::from(theirs.is_some());
        let at = |t: f32| {
            let p = motion.pose_at(t);
            (
                p,
                Pose::from_parts(p.translation.into(), Quat::from_mat3a(&p.matrix3)),
            )
        };
        worst = worst.max(check_toi(k, ours, theirs, at, &c));
    }
    println!("{hits} impacts, largest |t − t_parry3d| {worst:.2e}");
    assert!(hits > 50, "{hits} hits");
}

#[test]
fn rotating_times_of_impact_agree_with_parry3d_cast_shapes_nonlinear() {
    let mut rng = Rng::new(13);
    let (mut hits, mut worst) = (0, 0.0f32);
    for k in 0..100 {
        let c = random_cast(&mut rng);
        let local_centre = rng.in_cube(0.2);
        let angular = rng.direction() * rng.range(0.5, 3.0);
        let motion = RigidMotion {
            start: c.pose_a,
            centre: c.pose_a.transform_point3(local_centre),
            linear: c.velocity,
            angular,
        };
        let mut warm = Default::default();
        let ours = advance(&c.a, &motion, &c.b, &c.pose_b, T_MAX, EPSILON, &mut warm);
        let parry_motion = NonlinearRigidMotion::new(c.parry_a, local_centre, c.velocity, angular);
        let theirs = cast_shapes_nonlinear(
            &parry_motion,
            &c.hull_a,
            &NonlinearRigidMotion::constant_position(c.parry_b),
            &c.hull_b,
            0.0,
            T_MAX,
            true,
        )
        .unwrap()
        .map(|h| h.time_of_impact);
        hits += usize::from(theirs.is_some());
        let at = |t: f32| (motion.pose_at(t), parry_motion.position_at_time(t));
        worst = worst.max(check_toi(k, ours, theirs, at, &c));
    }
    println!("{hits} impacts, largest |t − t_parry3d| {worst:.2e}");
    assert!(hits > 30, "{hits} hits");
}

#[test]
fn object_advance_is_the_earliest_pair_advance() {
    let mut rng = Rng::new(14);
    for _ in 0..30 {
        let pieces_a: Vec<ConvexPiece> = (0..3).map(|_| random_hull(&mut rng).1).collect();
        let pieces_b: Vec<ConvexPiece> = (0..2).map(|_| random_hull(&mut rng).1).collect();
        let pose_a = Affine3A::from_rotation_translation(rng.rotation(), Vec3::ZERO);
        let pose_b = Affine3A::from_quat(Quat::from_euler(EulerRot::XYZ, 0.1, 0.2, 0.3))
            * Affine3A::from_translation(rng.direction() * 3.5);
        let towards = Vec3::from(pose_b.translation).normalize();
        let motion = RigidMotion {
            start: pose_a,
            centre: Vec3::ZERO,
            linear: towards + rng.in_cube(0.3),
            angular: rng.in_cube(1.0),
        };
        let mut cache = PairCache::default();
        let whole = advance_object(
            &pieces_a, &motion, &pieces_b, &pose_b, T_MAX, EPSILON, &mut cache,
        );
        let mut earliest = (T_MAX, None);
        for (i, a) in pieces_a.iter().enumerate() {
            for (j, b) in pieces_b.iter().enumerate() {
                let r = advance(
                    a,
                    &motion,
                    b,
                    &pose_b,
                    T_MAX,
                    EPSILON,
                    &mut Default::default(),
                );
                if r.hit && r.t < earliest.0 {
                    earliest = (r.t, Some((i, j)));
                }
            }
        }
        assert_eq!(
            whole.hit.is_some(),
            earliest.1.is_some(),
            "{whole:?} {earliest:?}"
        );
        assert!(
            (whole.t - earliest.0).abs() < 1e-4,
            "{whole:?} {earliest:?}"
        );
        let mut fresh = PairCache::default();
        let d = object_distance(
            &pieces_a,
            &motion.pose_at(whole.t),
            &pieces_b,
            &pose_b,
            &mut fresh,
        )
        .unwrap();
        assert!(d.closest.distance >= 0.99 * EPSILON, "{d:?}");
    }
}

#[test]
fn successive_advancements_never_interpenetrate_and_leave_contact() {
    let mut rng = Rng::new(15);
    let (mut contacts, mut left_contact) = (0, 0);
    for _ in 0..40 {
        let c = random_cast(&mut rng);
        let mut pose = c.pose_a;
        let mut warm = Default::default();
        let mut in_contact = false;
        for _ in 0..25 {
            // A drag: mostly towards B, sometimes away, with some spin.
            let towards = (Vec3::from(c.pose_b.translation) - Vec3::from(pose.translation))
                .normalize_or_zero();
            let sign = if rng.unit() < 0.7 { 1.0 } else { -1.0 };
            let motion = RigidMotion {
                start: pose,
                centre: pose.translation.into(),
                linear: (towards * sign + rng.in_cube(0.7)) * rng.range(0.2, 1.5),
                angular: rng.in_cube(1.0),
            };
            let r = advance(&c.a, &motion, &c.b, &c.pose_b, 1.0, EPSILON, &mut warm);
            if in_contact && r.t > 1e-3 {
                left_contact += 1;
            }
            pose = motion.pose_at(r.t);
            let d = distance(&c.a, &pose, &c.b, &c.pose_b, None);
            let lower = assert_certified(&d, &c.a, &pose, &c.b, &c.pose_b);
            assert!(
                !d.intersecting && lower > 0.5 * f64::from(EPSILON),
                "{d:?} {r:?}"
            );
            in_contact = r.hit;
            contacts += usize::from(r.hit);
        }
    }
    println!("{contacts} contacts, {left_contact} moves away from a contact");
    assert!(
        contacts > 100 && left_contact > 20,
        "{contacts} {left_contact}"
    );
}

#[test]
fn classes_of_a_loaded_scene_have_distances_features_and_impacts() {
    let text = "box crate 1 1 1\n\
                instance a crate\n\
                instance b crate rotate z 45 translate 2.5 0 0\n";
    let db = walkedit_engine::database::load_text(std::path::Path::new("crates.walk"), text)
        .expect("the scene loads");
    let by_name = |n: &str| db.instances.iter().find(|i| i.name == n).expect("instance");
    let (a, b) = (by_name("a"), by_name("b"));
    let (pieces_a, pieces_b) = (
        &db.classes[a.class].physics.pieces,
        &db.classes[b.class].physics.pieces,
    );
    let mut cache = PairCache::default();
    let d = object_distance(pieces_a, &a.placement, pieces_b, &b.placement, &mut cache).unwrap();
    // B turned 45° about Z points an edge (vertical, two corners) at A's +X face.
    let expected = 2.5 - 0.5 * 2f32.sqrt() - 0.5;
    assert!((d.closest.distance - expected).abs() < 1e-5, "{d:?}");
    let piece_a = &pieces_a[d.piece_a];
    let faces: Vec<usize> = faces_with(piece_a, &d.closest.feature_a).collect();
    // The closest points are a vertical segment's worth (B's edge against A's face): any of
    // them may be the witness, and A's feature is on its +X face.
    assert!(
        faces
            .iter()
            .any(|&f| piece_a.faces[f].normal.dot(Vec3::X) > 0.999),
        "{d:?} {faces:?}"
    );
    // Pushed along +X, A stops ε short of B.
    let motion = RigidMotion::translation(a.placement, Vec3::X);
    let r = advance_object(
        pieces_a,
        &motion,
        pieces_b,
        &b.placement,
        5.0,
        EPSILON,
        &mut cache,
    );
    assert!(r.hit.is_some(), "{r:?}");
    assert!(
        r.t <= expected - EPSILON + 1e-6 && r.t > expected - 2.0 * EPSILON,
        "{r:?}"
    );
}
