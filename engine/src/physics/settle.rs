//! Pseudo-static simulation with contact forces and adaptive repulsion (thesis §4.2.5).
//!
//! No momentum: at each iteration the body's contacts with its obstacles are found
//! ([`super::contact`]), the frictionless contact forces that balance the external forces as
//! far as they can are solved ([`super::pgs`]), and the net force and torque give an
//! acceleration. The body is then moved *along* that acceleration — a planned rigid motion
//! (translation of the centre of mass and rotation about it) whose length grows with the
//! acceleration, gravity alone giving [`SettleParams::step`] — as far as the collision
//! detector allows ([`super::advance::advance_among`]), and the loop repeats at the new pose,
//! which in general has new contacts. When the acceleration left is below
//! [`SettleParams::rest_acceleration`] the body is balanced: it is at rest.
//!
//! The thesis found the loop jams on sliding contacts: a motion meant to be parallel to a
//! surface comes out, by rounding, a hair towards it, the collision detector refuses it, the
//! contacts do not change and the object stays in an unbalanced pose. Its remedy was a
//! repulsive force at each contact, `k m / d²` for a user-set `k` and the gap `d`, which makes
//! the contacts let go a little, and it proposed making `k` adaptive. Here the contacts'
//! repulsive forces act through the centre of mass — slack, not a turn that would drive a
//! corner into the support. That is done here: the
//! repulsion is off while the body moves; when an unbalanced body cannot move, it is switched
//! on at [`SettleParams::repulsion`] and doubled at every further jammed iteration (up to
//! [`MAX_REPULSION_DOUBLINGS`]), and halved again after every move, so a resting body feels
//! none and a jammed one is let go of as gently as it can be. A body that stays jammed with the
//! largest repulsion is reported [`Outcome::Stuck`].
//!
//! When the body comes to rest floating above its support by more than ε (the contact
//! distance is larger than the clearance kept), a last translation along gravity closes the
//! gap.

use glam::{Affine3A, DMat3, DVec3, Mat3, Vec3};

use super::advance::{advance_among, Obstacle, RigidMotion};
use super::contact::{object_contacts, Contact, Tolerance};
use super::convex::{placed_bounds, ConvexPiece};
use super::gjk::object_distance;
use super::mass::MassProperties;
use super::pgs::{solve, Forces, Inertia, Row};
use crate::geom::Aabb;

/// A body in contact that moves less than this share of its planned step is jammed.
pub const MIN_PROGRESS: f64 = 0.01;

/// The most times the adaptive repulsion doubles before the body is reported stuck.
pub const MAX_REPULSION_DOUBLINGS: u32 = 24;

/// The figures of the simulation loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SettleParams {
    /// Gravity (m/s²).
    pub gravity: Vec3,
    /// The clearance the collision detector keeps (ε, metres).
    pub epsilon: f32,
    /// Pairs of pieces nearer than this touch (metres): more than ε(1 + `CONTACT_SLACK`), where
    /// the collision detector stops a motion and refuses one that closes the distance, so
    /// every pair that can refuse a motion bears contact forces; a few ε, so a body the
    /// repulsion has just let go of keeps its contacts while it slides.
    pub contact_distance: f32,
    /// Of a touching pair's contact points, those more than this farther apart than its
    /// closest are not touching (metres): a tilted face rests on its low side only.
    pub contact_slop: f32,
    /// The length of a step under gravity alone (metres): an acceleration `a` plans a
    /// motion of `step · a / |g|`, capped at `step`.
    pub step: f32,
    /// The largest turn of one step (radians).
    pub max_turn: f32,
    /// The repulsion constant `k` the adaptive repulsion starts from (m³/s²): the push at a
    /// contact with gap `d` is `k m / d²`.
    pub repulsion: f32,
    /// A body whose acceleration (at its farthest point) is below this is balanced (m/s²).
    pub rest_acceleration: f32,
    /// The most iterations one call makes.
    pub max_iterations: u32,
}

impl Default for SettleParams {
    fn default() -> Self {
        Self {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            epsilon: 1e-3,
            contact_distance: 4e-3,
            contact_slop: 5e-4,
            step: 0.05,
            max_turn: 0.1,
            repulsion: 1e-7,
            rest_acceleration: 2e-2,
            max_iterations: 2000,
        }
    }
}

/// A force pulling a point of the body towards a target: the rubber band of a drag (thesis
/// §4.2.1, fig. 22).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pull {
    /// The point pulled, in the body's local coordinates.
    pub anchor: Vec3,
    /// Where it is pulled to (world).
    pub target: Vec3,
    /// The acceleration per metre of stretch (1/s²).
    pub stiffness: f32,
    /// The largest acceleration the pull gives (m/s²).
    pub max_acceleration: f32,
}

/// The body simulated: its pieces and mass properties (local) and its pose.
#[derive(Clone, Copy, Debug)]
pub struct Body<'a> {
    /// The convex pieces, local coordinates.
    pub pieces: &'a [ConvexPiece],
    /// Volume (mass at density 1), centre of mass and inertia, local.
    pub mass: &'a MassProperties,
    /// The placement.
    pub pose: Affine3A,
}

/// How a simulation ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Balanced: the contact forces cancel the external ones.
    Rest,
    /// Unbalanced and unable to move even with the largest repulsion.
    Stuck,
    /// Still moving when the iterations ran out.
    Moving,
}

/// What a simulation did.
#[derive(Clone, Debug, PartialEq)]
pub struct Settled {
    /// The final pose.
    pub pose: Affine3A,
    /// How it ended.
    pub outcome: Outcome,
    /// Iterations made.
    pub iterations: u32,
    /// Iterations that found the body jammed (the repulsion then grew).
    pub jammed: u32,
    /// The repulsion constant in force at the end (0 when off).
    pub repulsion: f32,
    /// The contacts at the final pose, each with the index of its obstacle.
    pub contacts: Vec<(usize, Contact)>,
    /// The contact force magnitude at each of `contacts` (newtons per unit density).
    pub forces: Vec<f64>,
}

/// The state of one body's simulation carried between calls (a drag runs a few iterations a
/// frame): the pose and the adaptive repulsion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SettleState {
    /// The current pose.
    pub pose: Affine3A,
    /// The repulsion in force (0 when off).
    pub repulsion: f32,
    /// Consecutive jammed iterations.
    pub doublings: u32,
}

impl SettleState {
    /// A body at `pose` with no repulsion.
    #[must_use]
    pub fn at(pose: Affine3A) -> Self {
        Self {
            pose,
            repulsion: 0.0,
            doublings: 0,
        }
    }
}

/// One iteration's result.
enum Step {
    Balanced,
    Moved,
    Jammed,
    Stuck,
}

/// The world inverse inertia and arm radius of `body` at `pose`.
fn inertia_at(mass: &MassProperties, pose: &Affine3A) -> Inertia {
    let r = Mat3::from(pose.matrix3).as_dmat3();
    let local = mass.inertia.as_dmat3();
    let world = r * local * r.transpose();
    let inverse = if world.determinant().abs() > 1e-300 {
        world.inverse()
    } else {
        DMat3::ZERO
    };
    Inertia {
        mass: f64::from(mass.volume.max(1e-9)),
        inverse_inertia: inverse,
    }
}

/// The contacts of a body at `pose` (its box `here`) against every obstacle, each with its
/// obstacle's index:
/// those of the pairs of pieces within `params.contact_distance`, less their points more than
/// `params.contact_slop` farther apart than the pair's closest.
fn contacts_at(
    pieces: &[ConvexPiece],
    pose: &Affine3A,
    here: &Aabb,
    obstacles: &mut [Obstacle<'_>],
    params: &SettleParams,
) -> Vec<(usize, Contact)> {
    let mut out = Vec::new();
    let mut found = Vec::new();
    for (k, o) in obstacles.iter_mut().enumerate() {
        if !here.overlaps(&o.bounds, -params.contact_distance) {
            continue;
        }
        found.clear();
        object_contacts(
            pieces,
            pose,
            o.pieces,
            &o.pose,
            o.cache,
            Tolerance {
                distance: params.contact_distance,
                slop: params.contact_slop,
            },
            &mut found,
        );
        out.extend(found.iter().map(|&c| (k, c)));
    }
    out
}

/// The obstacles whose boxes lie within `margin` of the body's box `here`, reborrowed, with
/// their indices among `obstacles`.
fn near<'o>(
    obstacles: &'o mut [Obstacle<'_>],
    here: &Aabb,
    margin: f32,
) -> (Vec<usize>, Vec<Obstacle<'o>>) {
    let within = Aabb::from_corners(
        here.min - Vec3::splat(margin),
        here.max + Vec3::splat(margin),
    );
    obstacles
        .iter_mut()
        .enumerate()
        .filter(|(_, o)| o.bounds.overlaps(&within, 0.0))
        .map(|(k, o)| {
            (
                k,
                Obstacle::with_bounds(o.pieces, o.pose, o.bounds, &mut *o.cache),
            )
        })
        .unzip()
}

/// The farthest distance of a vertex from `centre`.
fn radius(pieces: &[ConvexPiece], pose: &Affine3A, centre: Vec3) -> f32 {
    pieces
        .iter()
        .flat_map(|p| p.vertices.iter())
        .map(|&v| pose.transform_point3(v).distance(centre))
        .fold(0.0, f32::max)
        .max(1e-3)
}

/// The external force and torque (about the centre of mass) on a body of `mass` at `pose`:
/// gravity and the pull.
fn external(
    mass: &MassProperties,
    pose: &Affine3A,
    params: &SettleParams,
    pull: Option<&Pull>,
) -> (DVec3, DVec3) {
    let m = f64::from(mass.volume.max(1e-9));
    let centre = pose.transform_point3(mass.centre);
    let mut force = DVec3::from(params.gravity) * m;
    let mut torque = DVec3::ZERO;
    if let Some(p) = pull {
        let at = pose.transform_point3(p.anchor);
        let stretch = p.target - at;
        let a = (stretch.length() * p.stiffness).min(p.max_acceleration);
        let f = DVec3::from(stretch.normalize_or_zero() * a) * m;
        force += f;
        torque += DVec3::from(at - centre).cross(f);
    }
    (force, torque)
}

/// The solver's rows of `contacts` and the contact forces balancing the external forces as
/// far as they can.
fn solve_contacts(
    mass: &MassProperties,
    pose: &Affine3A,
    contacts: &[(usize, Contact)],
    params: &SettleParams,
    pull: Option<&Pull>,
) -> (Vec<Row>, Forces) {
    let centre = pose.transform_point3(mass.centre);
    let rows: Vec<Row> = contacts
        .iter()
        .map(|(_, c)| Row {
            arm: DVec3::from(c.point - centre),
            normal: DVec3::from(c.normal),
        })
        .collect();
    let (force, torque) = external(mass, pose, params, pull);
    let tolerance = f64::from(params.rest_acceleration) * 1e-2;
    let forces = solve(&rows, &inertia_at(mass, pose), force, torque, tolerance);
    (rows, forces)
}

/// One iteration of the loop from `state`.
fn iterate(
    pieces: &[ConvexPiece],
    mass: &MassProperties,
    state: &mut SettleState,
    obstacles: &mut [Obstacle<'_>],
    params: &SettleParams,
    pull: Option<&Pull>,
    contacts: &mut Vec<(usize, Contact)>,
) -> Step {
    let pose = state.pose;
    let centre = pose.transform_point3(mass.centre);
    let body = inertia_at(mass, &pose);
    let reach = radius(pieces, &pose, centre);
    // Only the obstacles within one step's reach can touch or stop the body this iteration.
    let margin = 2.0 * params.step + params.contact_distance;
    let here = placed_bounds(pieces, &pose);
    let (index, mut near) = near(obstacles, &here, margin);
    let obstacles = near.as_mut_slice();
    *contacts = contacts_at(pieces, &pose, &here, obstacles, params);
    for (k, _) in contacts.iter_mut() {
        *k = index[*k];
    }
    let g = DVec3::from(params.gravity);
    let (rows, forces) = solve_contacts(mass, &pose, contacts, params, pull);
    let (force, torque) = external(mass, &pose, params, pull);
    let (mut a, alpha) = body.acceleration(force + forces.force, torque + forces.torque);
    let unbalanced = a.length() + alpha.length() * f64::from(reach);
    if unbalanced < f64::from(params.rest_acceleration) {
        return Step::Balanced;
    }
    if state.repulsion > 0.0 {
        // Through the centre of mass: the push gives the collision detector slack without
        // turning the body (a turn would drive a corner into what it rests on).
        let push: DVec3 = contacts
            .iter()
            .zip(&rows)
            .map(|((_, c), row)| {
                let d = f64::from(c.gap.max(params.epsilon * 0.5));
                row.normal * (f64::from(state.repulsion) * body.mass / (d * d))
            })
            .sum();
        a += push / body.mass;
    }
    // The planned motion: `step` per |g| of acceleration, capped in length and turn.
    let scale = f64::from(params.step) / g.length().max(1e-9);
    let mut linear = a * scale;
    let mut angular = alpha * scale;
    let reach = f64::from(reach);
    let length = linear.length().max(angular.length() * reach);
    if length > f64::from(params.step) {
        let k = f64::from(params.step) / length;
        linear *= k;
        angular *= k;
    }
    if angular.length() > f64::from(params.max_turn) {
        let k = f64::from(params.max_turn) / angular.length();
        linear *= k;
        angular *= k;
    }
    let motion = RigidMotion {
        start: pose,
        centre,
        linear: linear.as_vec3(),
        angular: angular.as_vec3(),
    };
    let hit = advance_among(pieces, &motion, obstacles, 1.0, params.epsilon);
    let planned = linear.length() + angular.length() * reach;
    let moved = f64::from(hit.t) * planned;
    // Stopped short by what it already touches (a creep of a hair per iteration is no
    // progress); an approach stopped at first contact is a move.
    let least = if contacts.is_empty() {
        0.0
    } else {
        MIN_PROGRESS * planned
    };
    if moved > least.max(f64::from(params.epsilon) * 1e-3) {
        state.pose = motion.pose_at(hit.t);
        state.doublings = 0;
        state.repulsion = if state.repulsion * 0.5 < params.repulsion {
            0.0
        } else {
            state.repulsion * 0.5
        };
        return Step::Moved;
    }
    state.repulsion = if state.repulsion == 0.0 {
        params.repulsion
    } else {
        state.repulsion * 2.0
    };
    state.doublings += 1;
    if state.doublings > MAX_REPULSION_DOUBLINGS {
        return Step::Stuck;
    }
    Step::Jammed
}

/// Runs at most `iterations` iterations of the pseudo-static loop on `state` (the body of
/// `pieces` and `mass`) among `obstacles`, under gravity and the optional `pull`; stops early
/// at rest or stuck. The drag form of the loop: the state carries over to the next call.
pub fn run(
    pieces: &[ConvexPiece],
    mass: &MassProperties,
    state: &mut SettleState,
    obstacles: &mut [Obstacle<'_>],
    params: &SettleParams,
    pull: Option<&Pull>,
    iterations: u32,
) -> Settled {
    let mut contacts = Vec::new();
    let mut done = 0;
    let mut jammed = 0;
    let mut outcome = Outcome::Moving;
    if state.doublings > MAX_REPULSION_DOUBLINGS {
        // Stuck in the last call: the pull may have changed since; try again from no
        // repulsion.
        state.doublings = 0;
        state.repulsion = 0.0;
    }
    while done < iterations {
        done += 1;
        match iterate(pieces, mass, state, obstacles, params, pull, &mut contacts) {
            Step::Balanced => {
                outcome = Outcome::Rest;
                break;
            }
            Step::Moved => {}
            Step::Jammed => jammed += 1,
            Step::Stuck => {
                jammed += 1;
                outcome = Outcome::Stuck;
                break;
            }
        }
    }
    if outcome == Outcome::Rest {
        close_gap(pieces, state, obstacles, params);
    }
    let here = placed_bounds(pieces, &state.pose);
    let (index, mut touching) = near(obstacles, &here, params.contact_distance);
    contacts = contacts_at(pieces, &state.pose, &here, &mut touching, params);
    for (k, _) in contacts.iter_mut() {
        *k = index[*k];
    }
    let (_, forces) = solve_contacts(mass, &state.pose, &contacts, params, pull);
    Settled {
        pose: state.pose,
        outcome,
        iterations: done,
        jammed,
        repulsion: state.repulsion,
        contacts,
        forces: forces.magnitudes,
    }
}

/// The largest multiple of ε [`lift_clear`] moves a body by (a power of two).
pub const MAX_LIFT: u32 = 8;

/// The least distance from `pieces` at `pose` to the obstacles (0 when touching or
/// overlapping, infinite with none near).
fn clearance(pieces: &[ConvexPiece], pose: &Affine3A, obstacles: &mut [Obstacle<'_>]) -> f32 {
    obstacles
        .iter_mut()
        .filter_map(|o| object_distance(pieces, pose, o.pieces, &o.pose, o.cache))
        .map(|c| {
            if c.closest.intersecting {
                0.0
            } else {
                c.closest.distance
            }
        })
        .fold(f32::INFINITY, f32::min)
}

/// `pose`, or the nearest pose off it — by ε, 2ε, 4ε or 8ε ([`MAX_LIFT`]), straight up
/// (against gravity) first, then up and sideways, then sideways — at least ε/2 clear of every
/// obstacle; failing that, the first of those poses clear of the most (what it overlaps more
/// deeply is then left out of the simulation, [`overlapping`]). A body resting exactly on its
/// support, or standing against a wall (as loaded: distance 0), touches it, where the distance
/// query gives no separating direction and conservative advancement no room to move; the loop
/// starts from a pose just clear of it.
#[must_use]
pub fn lift_clear(
    pieces: &[ConvexPiece],
    pose: Affine3A,
    obstacles: &mut [Obstacle<'_>],
    params: &SettleParams,
) -> Affine3A {
    let up = -params.gravity.normalize_or_zero();
    let (h1, h2) = up.any_orthonormal_pair();
    let mut directions = vec![up];
    for lift in [1.0, 0.0] {
        for (a, b) in [
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, 1.0),
            (0.0, -1.0),
            (1.0, 1.0),
            (1.0, -1.0),
            (-1.0, 1.0),
            (-1.0, -1.0),
        ] {
            directions.push((up * lift + h1 * a + h2 * b).normalize());
        }
    }
    let candidates = std::iter::once(Vec3::ZERO).chain(
        (0..=MAX_LIFT.ilog2())
            .map(|k| params.epsilon * (1u32 << k) as f32)
            .flat_map(|d| directions.iter().map(move |&dir| dir * d)),
    );
    // The first pose clear of everything; else the first clear of the most.
    let mut best: Option<(usize, Affine3A)> = None;
    for offset in candidates {
        let p = Affine3A::from_translation(offset) * pose;
        let blocked = overlapping(pieces, &p, obstacles, params).len();
        if blocked == 0 {
            return p;
        }
        if best.is_none_or(|(fewest, _)| blocked < fewest) {
            best = Some((blocked, p));
        }
    }
    best.map_or(pose, |(_, p)| p)
}

/// Settles `body` among `obstacles` under gravity: the pseudo-static loop from its pose
/// (lifted clear of a support it touches, [`lift_clear`]) until it rests, sticks or
/// `params.max_iterations` run out (the `simulate` command).
pub fn settle(body: &Body<'_>, obstacles: &mut [Obstacle<'_>], params: &SettleParams) -> Settled {
    let mut state = SettleState::at(lift_clear(body.pieces, body.pose, obstacles, params));
    let inside = overlapping(body.pieces, &state.pose, obstacles, params);
    let mut clear: Vec<Obstacle<'_>> = obstacles
        .iter_mut()
        .enumerate()
        .filter(|(k, _)| inside.binary_search(k).is_err())
        .map(|(_, o)| Obstacle::with_bounds(o.pieces, o.pose, o.bounds, &mut *o.cache))
        .collect();
    run(
        body.pieces,
        body.mass,
        &mut state,
        &mut clear,
        params,
        None,
        params.max_iterations,
    )
}

/// The obstacles (indices, ascending) that `pieces` at `pose` is not ε/2 clear of. Those it
/// overlaps cannot be advanced against — no motion gets clear of them without passing through
/// — so a simulation starting there leaves them out (a chair under a desk whose convex pieces
/// fill the knee hole).
#[must_use]
pub fn overlapping(
    pieces: &[ConvexPiece],
    pose: &Affine3A,
    obstacles: &mut [Obstacle<'_>],
    params: &SettleParams,
) -> Vec<usize> {
    let here = placed_bounds(pieces, pose);
    let mut out = Vec::new();
    for (k, o) in obstacles.iter_mut().enumerate() {
        if here.overlaps(&o.bounds, -params.epsilon)
            && clearance(pieces, pose, std::slice::from_mut(o)) < params.epsilon * 0.5
        {
            out.push(k);
        }
    }
    out
}

/// Moves a resting body along gravity until it is ε from what is below.
fn close_gap(
    pieces: &[ConvexPiece],
    state: &mut SettleState,
    obstacles: &mut [Obstacle<'_>],
    params: &SettleParams,
) {
    let down = params.gravity.normalize_or_zero() * params.contact_distance;
    if down == Vec3::ZERO {
        return;
    }
    let motion = RigidMotion::translation(state.pose, down);
    let hit = advance_among(pieces, &motion, obstacles, 1.0, params.epsilon);
    if hit.hit.is_some() {
        state.pose = motion.pose_at(hit.t);
    }
}
