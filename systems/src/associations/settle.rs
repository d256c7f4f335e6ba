//! `settle` (issue: pseudo-static simulation; thesis §4.2.1, §4.2.5–4.2.6, fig. 22): while the
//! user holds the object it is subjected to the simulation loop — gravity, frictionless
//! contact forces, adaptive repulsion ([`walkedit_engine::physics::settle`]) — and the drag
//! pulls it like a rubber band instead of placing it.
//!
//! What the chain before `settle` did (the relocation and the associations) says where the
//! user wants the object; `settle` does not put it there. It keeps the object's simulated
//! pose from frame to frame in its scratch (starting at the grab pose) and pulls the grasped
//! point — moved to the height of the centre of mass, so a pull drags rather than tips — towards
//! where the chain put it, with an acceleration of [`PULL_STIFFNESS`] per metre up to
//! [`PULL_MAX_ACCELERATION`], running [`ITERATIONS_PER_FRAME`] iterations of the loop each
//! frame. So a desk pulled at a wall turns flush where its corner hits and, pulled on into the
//! corner, slides along the wall until the other wall stops it (fig. 22); a table let go of
//! with a leg in the air falls onto its legs; clicking and holding on an object without moving
//! the pointer lets it settle (WKCM's simulation control). The pose therefore depends on the
//! path of the pointer, not only on where it is: unlike the other procedures, a simulated drag
//! taken back to the grab pixel does not restore the grab pose.
//!
//! The body simulated is the object and what rides on it (its group) as one rigid compound:
//! dependents travel with the object (implicit grouping) and add their weight, and they are
//! kept out of what they would otherwise be carried into.
//!
//! The obstacles are every tangible object and structure piece whose box meets the reach of
//! this frame's motion, each link keeping its warm-start cache in the scratch. The body first
//! moves just clear of what it touches (`lift_clear`: it stands on its floor at distance 0, as
//! loaded); what it starts inside — a chair tucked under a desk whose convex pieces fill the
//! knee hole — cannot be advanced against and is left out of the simulation. Only a
//! manipulation's own (live) scratch runs the loop: a gathering's one-off query of an object
//! whose chain holds `settle` leaves it where it is.

use std::collections::{BTreeMap, BTreeSet};

use glam::{Affine3A, Vec3};
use walkedit_ecs::Entity;
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::advance::Obstacle;
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::gjk::PairCache;
use walkedit_engine::physics::mass::{pieces_mass, MassProperties};
use walkedit_engine::physics::settle::{
    lift_clear, overlapping, run, Outcome, Pull, SettleParams, SettleState, Settled,
};

use crate::association::{Adp, Association, Links, Probe, Scratch};
use crate::objects::Objects;

/// The pull's acceleration per metre between the grasped point and its target (1/s²).
pub const PULL_STIFFNESS: f32 = 4.0;
/// The largest acceleration the pull gives (m/s²): under half of gravity.
pub const PULL_MAX_ACCELERATION: f32 = 4.0;
/// Iterations of the simulation loop per frame of a drag.
pub const ITERATIONS_PER_FRAME: u32 = 48;
/// The least distance around the object's box that obstacles are looked for (metres); a call
/// of `n` iterations looks `n` steps around it.
pub const REACH: f32 = 1.0;
/// A contact whose normal's upward part exceeds this supports the body.
pub const SUPPORT_NORMAL: f32 = 0.5;
/// ... when it bears at least this share of the body's weight.
pub const SUPPORT_SHARE: f64 = 0.01;

/// The key of an obstacle's link: objects, then structure pieces (`ConvexStructure` solids).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Key {
    Object(Entity),
    Structure(usize),
}

/// A manipulation's simulation: the parameters, the simulated pose, the links' caches.
#[derive(Debug, Default)]
pub struct Simulation {
    /// The loop's parameters (the editor sets the repulsion from `option.repulsion`).
    pub params: SettleParams,
    state: Option<SettleState>,
    memory: Memory,
}

/// What a simulation keeps: the body, each link's warm-start cache, and the obstacles the
/// body started inside (left out).
#[derive(Debug, Default)]
struct Memory {
    body: Option<Compound>,
    caches: BTreeMap<Key, PairCache>,
    inside: BTreeSet<Key>,
}

/// The simulated body: the object and what rides on it (its group), as one rigid set of convex
/// pieces in the object's local coordinates, with their mass properties and box.
#[derive(Debug)]
struct Compound {
    pieces: Vec<ConvexPiece>,
    mass: MassProperties,
    bounds: Aabb,
}

impl Compound {
    /// `object` at `pose` carrying the other objects of `group` where they stand.
    fn of(probe: &Probe, object: Entity, pose: Affine3A) -> Option<Self> {
        let objects = probe.objects();
        let own = objects.body(object)?;
        let into_local = pose.inverse();
        let riders: Vec<ConvexPiece> = probe
            .moving()
            .iter()
            .filter(|&&m| m != object)
            .filter_map(|&m| Some((objects.placement(m)?, objects.body(m)?)))
            .flat_map(|(placement, body)| {
                let frame = into_local * placement;
                body.pieces.iter().map(move |p| p.transformed(&frame))
            })
            .collect();
        let (pieces, mass) = if riders.is_empty() {
            (own.pieces.clone(), own.mass)
        } else {
            let all: Vec<ConvexPiece> = own.pieces.iter().cloned().chain(riders).collect();
            let mass = pieces_mass(&all);
            (all, mass)
        };
        let bounds = pieces.iter().fold(Aabb::EMPTY, |b, p| b.union(p.bounds()));
        Some(Self {
            pieces,
            mass,
            bounds,
        })
    }
}

/// The obstacles of `near` (ascending keys) linked through their caches in `caches`.
fn link<'a>(
    near: &[(Key, &'a [ConvexPiece], Affine3A, Aabb)],
    caches: &'a mut BTreeMap<Key, PairCache>,
) -> Vec<Obstacle<'a>> {
    for (key, _, _, _) in near {
        caches.entry(*key).or_default();
    }
    caches
        .iter_mut()
        .filter(|(k, _)| near.binary_search_by(|(n, _, _, _)| n.cmp(k)).is_ok())
        .zip(near)
        .map(|((_, cache), (_, pieces, pose, bounds))| {
            Obstacle::with_bounds(pieces, *pose, *bounds, cache)
        })
        .collect()
}

impl Simulation {
    /// A simulation with `params`, not started.
    #[must_use]
    pub fn new(params: SettleParams) -> Self {
        Self {
            params,
            ..Self::default()
        }
    }
}

/// The `settle` association.
#[derive(Clone, Copy, Debug, Default)]
pub struct Settle;

/// The obstacles near `reach` for a body that is not one of `moving`: the tangible objects
/// the spatial index finds there (those in `moved` at the poses given there) and the structure
/// pieces, as keys (ascending: objects, then structure) with their pieces and poses.
fn obstacles_near<'a>(
    db: &'a WorldDb,
    probe: &Probe<'a>,
    reach: &Aabb,
    moved: &BTreeMap<Entity, Affine3A>,
) -> Vec<(Key, &'a [ConvexPiece], Affine3A, Aabb)> {
    let all = probe.objects();
    let entities = all.entities();
    let mut objects: Vec<(Entity, Affine3A)> = db
        .spatial
        .overlapping(reach)
        .into_iter()
        .filter_map(|id| match ProbeTarget::from_id(id) {
            ProbeTarget::Object(o) => entities.of(o),
            _ => None,
        })
        .filter(|o| !moved.contains_key(o))
        .filter_map(|o| Some((o, all.placement(o)?)))
        .collect();
    objects.extend(
        moved
            .iter()
            .filter(|(o, pose)| {
                all.class(**o)
                    .is_some_and(|c| c.bounds.transformed(pose).overlaps(reach, 0.0))
            })
            .map(|(o, pose)| (*o, *pose)),
    );
    objects.sort_by_key(|(o, _)| *o);
    objects.dedup_by_key(|(o, _)| *o);
    let mut out: Vec<(Key, &'a [ConvexPiece], Affine3A, Aabb)> = objects
        .into_iter()
        .filter(|(o, _)| !probe.is_moving(*o) && probe.is_tangible(*o))
        .filter_map(|(o, pose)| {
            let physics = all.body(o)?;
            let bounds = physics.bounds().transformed(&pose);
            Some((Key::Object(o), physics.pieces.as_slice(), pose, bounds))
        })
        .collect();
    let structure = &db.convex_structure;
    out.extend(structure.meeting(reach, 0.0).into_iter().map(|s| {
        let solid = &structure.solids[s];
        (
            Key::Structure(s),
            std::slice::from_ref(&solid.piece),
            Affine3A::IDENTITY,
            solid.bounds,
        )
    }));
    out
}

/// What the simulation of one object reads: the world and its probe, the object, where
/// objects an earlier settling of the same command moved stand now, the parameters, the pull.
#[derive(Clone, Copy)]
struct RunOf<'a> {
    db: &'a WorldDb,
    probe: &'a Probe<'a>,
    object: Entity,
    moved: &'a BTreeMap<Entity, Affine3A>,
    params: &'a SettleParams,
    pull: Option<&'a Pull>,
}

/// Runs at most `iterations` of the loop on `state` for `object` among what it can reach in
/// them, with the links' caches in `caches`; a `fresh` state is first lifted clear of what it
/// touches.
fn chunk(
    run_of: &RunOf<'_>,
    state: &mut SettleState,
    fresh: bool,
    memory: &mut Memory,
    iterations: u32,
) -> Option<(Vec<Key>, Settled)> {
    let RunOf {
        db,
        probe,
        object,
        moved,
        params,
        pull,
    } = *run_of;
    if memory.body.is_none() {
        memory.body = Some(Compound::of(probe, object, state.pose)?);
    }
    let body = memory.body.as_ref()?;
    let here = body.bounds.transformed(&state.pose);
    // No point of the body moves farther than twice `step` in an iteration (`step` of
    // translation and `step` of turn at its farthest point): whatever it can meet in this call
    // lies within that of where it is.
    let margin = REACH.max(2.0 * iterations as f32 * params.step + params.contact_distance);
    let reach = Aabb::from_corners(
        here.min - Vec3::splat(margin),
        here.max + Vec3::splat(margin),
    );
    let mut near = obstacles_near(db, probe, &reach, moved);
    if fresh {
        // Clear of what it touches; what it starts inside is left out of this simulation.
        let mut obstacles = link(&near, &mut memory.caches);
        state.pose = lift_clear(&body.pieces, state.pose, &mut obstacles, params);
        let inside = overlapping(&body.pieces, &state.pose, &mut obstacles, params);
        memory.inside.extend(inside.iter().map(|&k| near[k].0));
    }
    near.retain(|(key, _, _, _)| !memory.inside.contains(key));
    let mut obstacles = link(&near, &mut memory.caches);
    let settled = run(
        &body.pieces,
        &body.mass,
        state,
        &mut obstacles,
        params,
        pull,
        iterations,
    );
    Some((near.iter().map(|(k, _, _, _)| *k).collect(), settled))
}

/// Runs at most `iterations` of the loop on `state` for `object`, [`ITERATIONS_PER_LOOK`] at a
/// time, each batch among the obstacles it can reach, until the body rests or sticks; the
/// obstacles of the last batch (as keys) and the result.
fn step(
    run_of: &RunOf<'_>,
    state: &mut SettleState,
    fresh: bool,
    memory: &mut Memory,
    iterations: u32,
) -> Option<(Vec<Key>, Settled)> {
    let (mut done, mut jammed) = (0, 0);
    let mut fresh = fresh;
    loop {
        let batch = ITERATIONS_PER_LOOK.min(iterations - done);
        let (near, mut settled) = chunk(run_of, state, fresh, memory, batch)?;
        fresh = false;
        done += settled.iterations;
        jammed += settled.jammed;
        if settled.outcome != Outcome::Moving || done >= iterations || settled.iterations == 0 {
            settled.iterations = done;
            settled.jammed = jammed;
            return Some((near, settled));
        }
    }
}

/// The supports of a settled body: the obstacles (of `near`, in order) whose contacts push
/// it up, bearing at least [`SUPPORT_SHARE`] of its `weight` (a contact within reach that
/// bears no force, or only the solver's slack, is no support).
fn supports(probe: &Probe, near: &[Key], settled: &Settled, weight: f64) -> Links {
    let structure = &probe.db().convex_structure;
    let mut links = Links::none();
    for ((k, c), f) in settled.contacts.iter().zip(&settled.forces) {
        if c.normal.z > SUPPORT_NORMAL && *f > SUPPORT_SHARE * weight {
            let target = match near.get(*k) {
                Some(Key::Object(o)) => Some(*o),
                Some(Key::Structure(s)) => probe
                    .entities()
                    .of_target(ProbeTarget::Structure(structure.solids[*s].owner)),
                None => continue,
            };
            if let Some(entity) = target {
                links.merge(Links::on(entity));
            }
        }
    }
    links
}

/// The weight of `object` under `params`' gravity (density 1).
fn weight(objects: &Objects<'_>, object: Entity, params: &SettleParams) -> f64 {
    let volume = objects.body(object).map_or(0.0, |b| b.mass.volume);
    f64::from(volume) * f64::from(params.gravity.length())
}

impl Association for Settle {
    fn name(&self) -> &'static str {
        "settle"
    }

    fn associate(&self, adp: &mut Adp, probe: &Probe, scratch: &mut Scratch) -> Links {
        if !scratch.is_live() {
            return Links::none();
        }
        let db = probe.db();
        let object = adp.object();
        let Some(body) = probe.objects().body(object) else {
            return Links::none();
        };
        let mass = body.mass;
        let start = adp.initial_placement();
        let target = adp.placement();
        let grasp = start.inverse().transform_point3(adp.initial_point());
        let anchor = Vec3::new(grasp.x, grasp.y, mass.centre.z);
        let sim = scratch.get_or_insert_with(Simulation::default);
        let fresh = sim.state.is_none();
        let mut state = sim.state.unwrap_or_else(|| SettleState::at(start));
        let pull = Pull {
            anchor,
            target: target.transform_point3(anchor),
            stiffness: PULL_STIFFNESS,
            max_acceleration: PULL_MAX_ACCELERATION,
        };
        let params = sim.params;
        let none_moved = BTreeMap::new();
        let run_of = RunOf {
            db,
            probe,
            object,
            moved: &none_moved,
            params: &params,
            pull: Some(&pull),
        };
        let settled = step(
            &run_of,
            &mut state,
            fresh,
            &mut sim.memory,
            ITERATIONS_PER_FRAME,
        );
        sim.state = Some(state);
        adp.apply(state.pose * target.inverse());
        settled.map_or_else(Links::none, |(near, s)| {
            supports(probe, &near, &s, weight(probe.objects(), object, &params))
        })
    }
}

/// Iterations between fresh looks for the obstacles in reach.
pub const ITERATIONS_PER_LOOK: u32 = 8;

/// Settles `object` from `start` to rest under gravity among the tangible objects other than
/// `moving` (the object's group, ascending) and the structure: the `simulate` command (from
/// where the object stands). Objects in `moved` stand at the poses given there instead of
/// their placements (those an earlier object's settling of the same command moved). Returns
/// the result and what the object then rests on; `None` for an unknown object.
#[must_use]
pub fn simulate(
    objects: &Objects<'_>,
    object: Entity,
    start: Affine3A,
    moving: &[Entity],
    moved: &BTreeMap<Entity, Affine3A>,
    params: &SettleParams,
) -> Option<(Settled, Links)> {
    let db = objects.db();
    let probe = Probe::new(objects, objects.bounds(object)?.center(), moving);
    let mut state = SettleState::at(start);
    let mut memory = Memory::default();
    let run_of = RunOf {
        db,
        probe: &probe,
        object,
        moved,
        params,
        pull: None,
    };
    let (near, settled) = step(
        &run_of,
        &mut state,
        true,
        &mut memory,
        params.max_iterations,
    )?;
    let links = supports(&probe, &near, &settled, weight(objects, object, params));
    Some((settled, links))
}
