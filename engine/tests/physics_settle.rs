//! Pseudo-static settling (issue 10; thesis §4.2.1, §4.2.5, fig. 22): the loop brings the
//! thesis's examples to rest, never leaving the body interpenetrating anything on the way.
//!
//! - a table with two legs in the air falls back onto all four;
//! - a box on an incline slides down it onto the floor;
//! - a book hanging over the edge of a table tips off and falls to the floor;
//! - a desk pulled by its centre towards a wall turns flush against it where its corner hits
//!   and, pulled on into the corner, slides along the wall until it is flush against both
//!   walls (fig. 22);
//! - a box resting on the floor is balanced at once and does not move; one dropped onto it comes
//!   to rest flat, one tipped on an edge falls onto a face;
//! - a box standing exactly on the floor (distance 0, as loaded) or against a wall is first
//!   moved just clear of them (`lift_clear`);
//! - with the repulsion off, the sliding box jams on the incline (thesis §4.2.5): the adaptive
//!   repulsion is what lets it go.

use glam::{Affine3A, Quat, Vec3};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::advance::Obstacle;
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::gjk::{object_distance, PairCache};
use walkedit_engine::physics::mass::pieces_mass;
use walkedit_engine::physics::settle::{
    lift_clear, run, Outcome, Pull, SettleParams, SettleState, Settled,
};

fn boxed(min: Vec3, max: Vec3) -> ConvexPiece {
    ConvexPiece::from_box(&Aabb::from_corners(min, max))
}

/// The static world: objects of pieces at poses.
struct World(Vec<(Vec<ConvexPiece>, Affine3A)>);

impl World {
    fn with_floor() -> Self {
        Self(vec![(
            vec![boxed(Vec3::new(-6.0, -6.0, -0.2), Vec3::new(6.0, 6.0, 0.0))],
            Affine3A::IDENTITY,
        )])
    }

    fn add(&mut self, piece: ConvexPiece) {
        self.0.push((vec![piece], Affine3A::IDENTITY));
    }

    /// The least distance from `pieces` at `pose` to the world (−1 when intersecting).
    fn clearance(&self, pieces: &[ConvexPiece], pose: &Affine3A) -> f32 {
        self.0
            .iter()
            .filter_map(|(p, at)| object_distance(pieces, pose, p, at, &mut PairCache::default()))
            .map(|c| {
                if c.closest.intersecting {
                    -1.0
                } else {
                    c.closest.distance
                }
            })
            .fold(f32::INFINITY, f32::min)
    }

    /// Runs the loop one iteration at a time from `state` for at most `iterations`,
    /// asserting after each that nothing interpenetrates.
    fn simulate(
        &self,
        pieces: &[ConvexPiece],
        state: &mut SettleState,
        pull: Option<&Pull>,
        iterations: u32,
    ) -> Settled {
        self.simulate_with(pieces, state, pull, iterations, &SettleParams::default())
    }

    /// [`Self::simulate`] with other parameters.
    fn simulate_with(
        &self,
        pieces: &[ConvexPiece],
        state: &mut SettleState,
        pull: Option<&Pull>,
        iterations: u32,
        params: &SettleParams,
    ) -> Settled {
        let mass = pieces_mass(pieces);
        let mut caches: Vec<PairCache> = self.0.iter().map(|_| PairCache::default()).collect();
        let mut last = None;
        let mut jammed = 0;
        for i in 0..iterations {
            let mut obstacles: Vec<Obstacle<'_>> = self
                .0
                .iter()
                .zip(caches.iter_mut())
                .map(|((p, at), cache)| Obstacle::new(p, *at, cache))
                .collect();
            let out = run(pieces, &mass, state, &mut obstacles, params, pull, 1);
            let gap = self.clearance(pieces, &out.pose);
            assert!(
                gap >= params.epsilon * 0.5,
                "iteration {i}: {gap} from the world at {:?}",
                out.pose
            );
            jammed += out.jammed;
            let done = out.outcome != Outcome::Moving;
            last = Some(Settled {
                iterations: i + 1,
                ..out
            });
            if done {
                break;
            }
        }
        Settled {
            jammed,
            ..last.expect("at least one iteration")
        }
    }
}

fn up_of(pose: &Affine3A) -> Vec3 {
    pose.transform_vector3(Vec3::Z).normalize()
}

fn world_bounds(pieces: &[ConvexPiece], pose: &Affine3A) -> Aabb {
    Aabb::from_points(
        pieces
            .iter()
            .flat_map(|p| p.vertices.iter().map(|&v| pose.transform_point3(v))),
    )
}

/// A table: a 1.2 × 0.8 top 0.05 thick on four 0.7 legs, its feet at z = 0.
fn table() -> Vec<ConvexPiece> {
    let leg = |x: f32, y: f32| {
        boxed(
            Vec3::new(x - 0.04, y - 0.04, 0.0),
            Vec3::new(x + 0.04, y + 0.04, 0.7),
        )
    };
    vec![
        boxed(Vec3::new(-0.6, -0.4, 0.7), Vec3::new(0.6, 0.4, 0.75)),
        leg(-0.52, -0.32),
        leg(0.52, -0.32),
        leg(-0.52, 0.32),
        leg(0.52, 0.32),
    ]
}

#[test]
fn a_table_with_two_legs_in_the_air_falls_to_rest_on_four() {
    let world = World::with_floor();
    let table = table();
    // Turned 8° about the line through the feet of the +x legs (their outer edge at x = 0.56):
    // the −x legs are 15 cm in the air.
    let pivot = Vec3::new(0.56, 0.0, 1e-3);
    let tilt = Quat::from_rotation_y(8f32.to_radians());
    let pose = Affine3A::from_translation(pivot)
        * Affine3A::from_quat(tilt)
        * Affine3A::from_translation(-pivot + Vec3::new(0.0, 0.0, 1e-3));
    let lifted = world_bounds(&table[1..2], &pose).min.z;
    assert!(lifted > 0.1, "a leg in the air: {lifted}");
    let mut state = SettleState::at(pose);
    let out = world.simulate(&table, &mut state, None, 600);
    assert_eq!(out.outcome, Outcome::Rest, "{out:?}");
    assert!(up_of(&out.pose).z > 0.99996, "level: {}", up_of(&out.pose));
    for leg in &table[1..] {
        let foot = world_bounds(std::slice::from_ref(leg), &out.pose).min.z;
        assert!(
            (0.0..4e-3).contains(&foot),
            "every foot on the floor: {foot}"
        );
    }
}

#[path = "support/incline.rs"]
mod support;

/// The incline as a world, the cube, its start pose and the ramp's length.
fn incline() -> (World, Vec<ConvexPiece>, Affine3A, f32) {
    let (floor, ramp, cube, start) = support::incline();
    let world = World(vec![
        (vec![floor], Affine3A::IDENTITY),
        (vec![ramp], Affine3A::IDENTITY),
    ]);
    (world, cube, start, support::LENGTH)
}

#[test]
fn a_box_on_an_incline_slides_down_onto_the_floor() {
    let (world, cube, start, length) = incline();
    let mut state = SettleState::at(start);
    let out = world.simulate(&cube, &mut state, None, 2000);
    assert_eq!(out.outcome, Outcome::Rest, "{out:?}");
    let b = world_bounds(&cube, &out.pose);
    assert!((0.0..4e-3).contains(&b.min.z), "on the floor: {b:?}");
    assert!(
        up_of(&out.pose).abs().max_element() > 0.9998,
        "flat on a face"
    );
    assert!(b.min.x > length - 0.05, "past the foot of the ramp: {b:?}");
    assert!(
        out.jammed >= 1,
        "the sliding contact jammed and the repulsion let go: {out:?}"
    );
}

#[test]
fn without_repulsion_the_sliding_box_jams_as_the_thesis_found() {
    let (world, cube, start, _) = incline();
    let mut state = SettleState::at(start);
    let params = SettleParams {
        repulsion: 0.0,
        ..SettleParams::default()
    };
    let out = world.simulate_with(&cube, &mut state, None, 2000, &params);
    assert_eq!(out.outcome, Outcome::Stuck, "{out:?}");
    let moved = out.pose.translation.distance(start.translation);
    assert!(moved < 0.05, "stopped high on the slope: {moved}");
}

#[test]
fn a_book_over_the_edge_of_a_table_falls_off() {
    let mut world = World::with_floor();
    // A table as one block, its top at 0.75, its edge at x = 0.5.
    world.add(boxed(Vec3::new(-0.5, -0.4, 0.0), Vec3::new(0.5, 0.4, 0.75)));
    // A 30 × 22 × 4 cm book, 25 cm of it over the edge.
    let book = vec![boxed(
        Vec3::new(-0.15, -0.11, 0.0),
        Vec3::new(0.15, 0.11, 0.04),
    )];
    let start = Affine3A::from_translation(Vec3::new(0.6, 0.0, 0.75 + 1e-3));
    let mut state = SettleState::at(start);
    let out = world.simulate(&book, &mut state, None, 2000);
    assert_eq!(out.outcome, Outcome::Rest, "{out:?}");
    let b = world_bounds(&book, &out.pose);
    assert!(b.min.z < 4e-3 && b.max.z < 0.35, "on the floor: {b:?}");
    assert!(b.min.x > 0.5 - 1e-3, "beside the table: {b:?}");
}

#[test]
fn a_resting_box_is_balanced_at_once() {
    let world = World::with_floor();
    let cube = vec![boxed(Vec3::new(-0.2, -0.2, 0.0), Vec3::new(0.2, 0.2, 0.4))];
    let start = Affine3A::from_translation(Vec3::new(1.0, 1.0, 1e-3));
    let mut state = SettleState::at(start);
    let out = world.simulate(&cube, &mut state, None, 10);
    assert_eq!((out.outcome, out.iterations), (Outcome::Rest, 1), "{out:?}");
    assert!(out.pose.translation.abs_diff_eq(start.translation, 1e-3));
}

#[test]
fn fig22_a_desk_pulled_into_a_corner_ends_flush_against_both_walls() {
    let mut world = World::with_floor();
    // The back wall's face at y = 2, the side wall's face at x = 2.
    world.add(boxed(Vec3::new(-3.0, 2.0, 0.0), Vec3::new(2.2, 2.2, 2.5)));
    world.add(boxed(Vec3::new(2.0, -3.0, 0.0), Vec3::new(2.2, 2.2, 2.5)));
    // A 1.4 × 0.7 desk, 0.75 high, turned 15° away from the wall.
    let desk = vec![boxed(
        Vec3::new(-0.7, -0.35, 0.0),
        Vec3::new(0.7, 0.35, 0.75),
    )];
    let start = Affine3A::from_rotation_translation(
        Quat::from_rotation_z(15f32.to_radians()),
        Vec3::new(0.0, 0.6, 1e-3),
    );
    let centre = pieces_mass(&desk).centre;
    let pull_to = |target: Vec3| Pull {
        anchor: centre,
        target: Vec3::new(target.x, target.y, centre.z),
        stiffness: 4.0,
        max_acceleration: 4.0,
    };
    let mut state = SettleState::at(start);
    // (1)–(3): pulled straight at the back wall, it hits with a corner and turns flush.
    let out = world.simulate(
        &desk,
        &mut state,
        Some(&pull_to(Vec3::new(0.0, 3.0, 0.0))),
        800,
    );
    assert_eq!(out.outcome, Outcome::Rest, "{out:?}");
    let along = out.pose.transform_vector3(Vec3::X);
    assert!(along.y.abs() < 5e-3, "flush with the back wall: {along}");
    let b = world_bounds(&desk, &out.pose);
    assert!(
        b.max.y > 2.0 - 4e-3 && b.max.y < 2.0,
        "against the back wall: {b:?}"
    );
    // (4): pulled on into the corner, it slides along the wall until the side wall stops it.
    let out = world.simulate(
        &desk,
        &mut state,
        Some(&pull_to(Vec3::new(3.0, 3.0, 0.0))),
        800,
    );
    assert_eq!(out.outcome, Outcome::Rest, "{out:?}");
    let along = out.pose.transform_vector3(Vec3::X);
    assert!(along.y.abs() < 5e-3, "still flush: {along}");
    let b = world_bounds(&desk, &out.pose);
    assert!(
        b.max.y > 2.0 - 4e-3 && b.max.y < 2.0,
        "against the back wall: {b:?}"
    );
    assert!(
        b.max.x > 2.0 - 4e-3 && b.max.x < 2.0,
        "against the side wall: {b:?}"
    );
    assert!(b.min.z < 4e-3, "still on the floor: {b:?}");
}

/// A 40 cm cube standing on the floor at the origin (its bottom at z = 0).
fn standing_cube() -> Vec<ConvexPiece> {
    vec![boxed(Vec3::new(-0.2, -0.2, 0.0), Vec3::new(0.2, 0.2, 0.4))]
}

#[test]
fn a_box_dropped_onto_the_floor_rests_flat_on_it() {
    let world = World::with_floor();
    let cube = standing_cube();
    let mut state = SettleState::at(Affine3A::from_translation(Vec3::new(0.0, 0.0, 0.8)));
    let out = world.simulate(&cube, &mut state, None, 200);
    assert_eq!(out.outcome, Outcome::Rest, "{out:?}");
    let gap = world.clearance(&cube, &out.pose);
    assert!((5e-4..2e-3).contains(&gap), "{gap}");
    assert!(up_of(&out.pose).z > 0.99999);
}

#[test]
fn a_box_on_one_edge_falls_flat() {
    // Tilted 25° on its edge at x = 0.2: it tips over onto a face.
    let world = World::with_floor();
    let cube = standing_cube();
    let pivot = Vec3::new(0.2, 0.0, 0.0);
    let start = Affine3A::from_translation(pivot + Vec3::new(0.0, 0.0, 1e-3))
        * Affine3A::from_quat(Quat::from_rotation_y(25f32.to_radians()))
        * Affine3A::from_translation(-pivot);
    let mut state = SettleState::at(start);
    let out = world.simulate(&cube, &mut state, None, 600);
    assert_eq!(out.outcome, Outcome::Rest, "{out:?}");
    assert!(
        up_of(&out.pose).abs().max_element() > 0.9999,
        "a face is down"
    );
}

/// The world's obstacles over fresh caches, for `lift_clear`.
fn lifted(world: &World, pieces: &[ConvexPiece], pose: Affine3A) -> Affine3A {
    let mut caches: Vec<PairCache> = world.0.iter().map(|_| PairCache::default()).collect();
    let mut obstacles: Vec<Obstacle<'_>> = world
        .0
        .iter()
        .zip(caches.iter_mut())
        .map(|((p, at), cache)| Obstacle::new(p, *at, cache))
        .collect();
    lift_clear(pieces, pose, &mut obstacles, &SettleParams::default())
}

#[test]
fn a_box_standing_exactly_on_the_floor_is_lifted_clear_and_settles_back() {
    let world = World::with_floor();
    let cube = standing_cube();
    let epsilon = SettleParams::default().epsilon;
    let up = lifted(&world, &cube, Affine3A::IDENTITY);
    assert!((up.translation.z - epsilon).abs() < 1e-6, "{up:?}");
    assert!((up.translation.x, up.translation.y) == (0.0, 0.0));
    let mut state = SettleState::at(up);
    let out = world.simulate(&cube, &mut state, None, 10);
    assert_eq!(out.outcome, Outcome::Rest, "{out:?}");
    assert!(out.pose.translation.z > 0.0 && out.pose.translation.z < 2e-3);
}

#[test]
fn a_box_standing_against_a_wall_is_moved_off_it_too() {
    let mut world = World::with_floor();
    // The wall's face at x = 0.2 and its top above the box: lifting alone cannot clear it.
    world.add(boxed(Vec3::new(0.2, -5.0, 0.0), Vec3::new(0.4, 5.0, 3.0)));
    let cube = standing_cube();
    let epsilon = SettleParams::default().epsilon;
    let off = lifted(&world, &cube, Affine3A::IDENTITY);
    let moved = Vec3::from(off.translation);
    assert!(
        moved.x < 0.0 && moved.z > 0.0,
        "up and away from the wall: {moved}"
    );
    assert!(moved.length() <= 2.0 * epsilon + 1e-6, "{moved}");
    assert!(world.clearance(&cube, &off) >= epsilon * 0.5);
}
