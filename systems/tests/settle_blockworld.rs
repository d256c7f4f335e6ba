//! Pseudo-static settling on `blockworld` (issue 10; thesis §4.2.6–4.2.7: "the user can cause
//! blocks to settle, octahedra to fall over, or bricks to tip off of surfaces"): every object
//! of the preset, in turn, is lifted and tipped by a seeded random amount (where that pose is
//! clear of everything else) and settled from there with `simulate`; each comes to rest lower
//! than it started, clear of every other object and of the floor, and resting on something.

use std::collections::BTreeMap;
use walkedit_engine::generate::rng::Rng;
use walkedit_systems::frame::world_of;
use walkedit_systems::objects::Objects;

use glam::{Affine3A, Quat, Vec3};
use walkedit_engine::database::{load_generated, Instance, WorldDb};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::gjk::{object_distance, PairCache};
use walkedit_engine::physics::settle::{Outcome, SettleParams};
use walkedit_engine::progress::Silent;
use walkedit_systems::associations::simulate;

/// The least distance from `object` at `pose` to every other object and to the structure
/// (negative when they intersect).
fn clearance(db: &WorldDb, instances: &[Instance], object: usize, pose: &Affine3A) -> f32 {
    let mine = &db.classes[instances[object].class].physics.pieces;
    let near = |theirs: &[ConvexPiece], at: &Affine3A| {
        object_distance(mine, pose, theirs, at, &mut PairCache::default()).map_or(
            f32::INFINITY,
            |c| {
                if c.closest.intersecting {
                    -1.0
                } else {
                    c.closest.distance
                }
            },
        )
    };
    let objects = instances
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != object)
        .map(|(_, other)| near(&db.classes[other.class].physics.pieces, &other.placement));
    let structure = db
        .convex_structure
        .solids
        .iter()
        .map(|s| near(std::slice::from_ref(&s.piece), &Affine3A::IDENTITY));
    objects.chain(structure).fold(f32::INFINITY, f32::min)
}

#[test]
fn every_block_lifted_and_tipped_settles_clear_of_everything() {
    let (db, _) =
        load_generated(&generate(Preset::Blockworld, 1), &mut Silent).expect("blockworld loads");
    let params = SettleParams::default();
    // The loaded table, as it stays: the simulation moves nothing.
    let instances = db.instances.clone();
    let world = world_of(db);
    let db = world.resource::<WorldDb>();
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let mut rng = Rng::new(10);
    let mut settled = 0;
    for (object, instance) in instances.iter().enumerate() {
        let centre = instance.bounds.center();
        let axis = Quat::from_rotation_z(rng.range(0.0, std::f32::consts::TAU)) * Vec3::X;
        let tip = Quat::from_axis_angle(axis, rng.range(10f32, 35.0).to_radians());
        let lift = rng.range(0.2, 0.5);
        let start = Affine3A::from_translation(centre + Vec3::Z * lift)
            * Affine3A::from_quat(tip)
            * Affine3A::from_translation(-centre)
            * instance.placement;
        if clearance(db, &instances, object, &start) < 2.0 * params.epsilon {
            // Something stands on it or beside it: this pose would enter it.
            continue;
        }
        let entity = entities.of(object).expect("an entity");
        let (out, links) = simulate(
            &objects,
            entity,
            start,
            &[entity],
            &BTreeMap::new(),
            &params,
        )
        .expect("a known object");
        let name = &instance.name;
        assert_eq!(out.outcome, Outcome::Rest, "{name}: {out:?}");
        let gap = clearance(db, &instances, object, &out.pose);
        assert!(
            gap >= params.epsilon * 0.5,
            "{name} ends {gap} from the rest"
        );
        let (from, to) = (
            start.transform_point3(Vec3::ZERO).z,
            out.pose.transform_point3(Vec3::ZERO).z,
        );
        assert!(to < from, "{name} came down: {from} → {to}");
        assert!(!links.rests_on.is_empty(), "{name} rests on something");
        settled += 1;
    }
    assert!(settled >= 12, "only {settled} objects could be tipped");
}
