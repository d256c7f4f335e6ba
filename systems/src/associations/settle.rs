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
//! The obstacles are every tangible object and structure piece whose box meets the reach of
//! this frame's motion, each link keeping its warm-start cache in the scratch. Only a
//! manipulation's own (live) scratch runs the loop: a gathering's one-off query of an object
//! whose chain holds `settle` leaves it where it is.

use std::collections::BTreeMap;

use glam::{Affine3A, Vec3};
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::advance::Obstacle;
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::gjk::PairCache;
use walkedit_engine::physics::settle::{
    lift_clear, run, Outcome, Pull, SettleParams, SettleState, Settled,
};

use crate::association::{Adp, Association, Links, Probe, Scratch};

/// The pull's acceleration per metre between the grasped point and its target (1/s²).
pub const PULL_STIFFNESS: f32 = 4.0;
/// The largest acceleration the pull gives (m/s²): under half of gravity.
pub const PULL_MAX_ACCELERATION: f32 = 4.0;
/// Iterations of the simulation loop per frame of a drag.
pub const ITERATIONS_PER_FRAME: u32 = 48;
/// How far around the object's boxes obstacles are looked for in a frame (metres).
pub const REACH: f32 = 1.0;
/// A contact whose normal's upward part exceeds this supports the body.
pub const SUPPORT_NORMAL: f32 = 0.5;

/// The key of an obstacle's link: objects, then structure pieces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Key {
    Object(usize),
    Structure(usize),
}

/// A manipulation's simulation: the parameters, the simulated pose, the links' caches.
#[derive(Debug, Default)]
pub struct Simulation {
    /// The loop's parameters (the editor sets the repulsion from `option.repulsion`).
    pub params: SettleParams,
    state: Option<SettleState>,
    caches: BTreeMap<Key, PairCache>,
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

/// The obstacles near `reach` for a body that is not one of `moving`: tangible objects and
/// structure pieces, as keys with their pieces and poses.
fn obstacles_near<'a>(
    db: &'a WorldDb,
    probe: &Probe<'_>,
    reach: &Aabb,
    moved: &BTreeMap<usize, Affine3A>,
) -> Vec<(Key, &'a [ConvexPiece], Affine3A)> {
    let mut out = Vec::new();
    for (i, other) in db.instances.iter().enumerate() {
        let class = &db.classes[other.class];
        let (pose, bounds) = match moved.get(&i) {
            Some(p) => (*p, class.bounds.transformed(p)),
            None => (other.placement, other.bounds),
        };
        if probe.is_moving(i) || !bounds.overlaps(reach, 0.0) || !probe.is_tangible(i) {
            continue;
        }
        out.push((Key::Object(i), class.physics.pieces.as_slice(), pose));
    }
    out
}

/// Runs `iterations` of the loop on `state` for `object` among what is near `reach`, with the
/// links' caches in `caches`; a `fresh` state is first lifted clear of what it touches.
#[allow(clippy::too_many_arguments)]
fn step(
    db: &WorldDb,
    probe: &Probe<'_>,
    object: usize,
    state: &mut SettleState,
    fresh: bool,
    moved: &BTreeMap<usize, Affine3A>,
    caches: &mut BTreeMap<Key, PairCache>,
    params: &SettleParams,
    pull: Option<&Pull>,
    iterations: u32,
) -> Option<(Vec<Key>, Settled)> {
    let instance = db.instances.get(object)?;
    let physics = &db.classes.get(instance.class)?.physics;
    let local = physics.bounds();
    let here = local.transformed(&state.pose);
    let mut reach =
        Aabb::from_corners(here.min - Vec3::splat(REACH), here.max + Vec3::splat(REACH));
    if let Some(p) = pull {
        reach = reach.union(Aabb::from_corners(p.target, p.target));
    }
    let near = obstacles_near(db, probe, &reach, moved);
    for (key, _, _) in &near {
        caches.entry(*key).or_default();
    }
    let mut obstacles: Vec<Obstacle<'_>> = Vec::with_capacity(near.len());
    let mut slots: Vec<(&Key, &mut PairCache)> = caches
        .iter_mut()
        .filter(|(k, _)| near.binary_search_by(|(n, _, _)| n.cmp(k)).is_ok())
        .collect();
    for ((_, pieces, pose), (_, cache)) in near.iter().zip(slots.iter_mut()) {
        obstacles.push(Obstacle {
            pieces,
            pose: *pose,
            cache,
        });
    }
    if fresh {
        state.pose = lift_clear(&physics.pieces, state.pose, &mut obstacles, params);
    }
    let settled = run(
        &physics.pieces,
        &physics.mass,
        state,
        &mut obstacles,
        params,
        pull,
        iterations,
    );
    Some((near.iter().map(|(k, _, _)| *k).collect(), settled))
}

/// The supports of a settled body: the obstacles (of `near`, in order) whose contacts push
/// it up.
fn supports(near: &[Key], settled: &Settled) -> Links {
    let mut links = Links::none();
    for (k, c) in &settled.contacts {
        if c.normal.z > SUPPORT_NORMAL {
            let target = match near.get(*k) {
                Some(Key::Object(i)) => ProbeTarget::Object(*i),
                Some(Key::Structure(i)) => ProbeTarget::Structure(*i),
                None => continue,
            };
            links.merge(Links::on(target));
        }
    }
    links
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
        let Some(instance) = db.instances.get(object) else {
            return Links::none();
        };
        let mass = db.classes[instance.class].physics.mass;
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
        let settled = step(
            db,
            probe,
            object,
            &mut state,
            fresh,
            &BTreeMap::new(),
            &mut sim.caches,
            &params,
            Some(&pull),
            ITERATIONS_PER_FRAME,
        );
        sim.state = Some(state);
        adp.apply(state.pose * target.inverse());
        settled.map_or_else(Links::none, |(near, s)| supports(&near, &s))
    }
}

/// Iterations between fresh looks for obstacles when settling an object to rest.
pub const ITERATIONS_PER_LOOK: u32 = 64;

/// Settles `object` from where it is to rest under gravity among the tangible objects other
/// than `moving` (the object's group, ascending) and the structure: the `simulate` command.
/// Objects in `moved` stand at the poses given there instead of their placements (those an
/// earlier object's settling of the same command moved). Returns the result and what the
/// object then rests on; `None` for an unknown object.
#[must_use]
pub fn simulate(
    db: &WorldDb,
    object: usize,
    moving: &[usize],
    moved: &BTreeMap<usize, Affine3A>,
    params: &SettleParams,
) -> Option<(Settled, Links)> {
    let instance = db.instances.get(object)?;
    let probe = Probe::new(db, instance.bounds.center(), moving);
    let mut state = SettleState::at(instance.placement);
    let mut caches = BTreeMap::new();
    let mut done = 0;
    loop {
        let chunk = ITERATIONS_PER_LOOK.min(params.max_iterations - done);
        let (near, mut settled) = step(
            db,
            &probe,
            object,
            &mut state,
            done == 0,
            moved,
            &mut caches,
            params,
            None,
            chunk,
        )?;
        done += settled.iterations;
        settled.iterations = done;
        if settled.outcome != Outcome::Moving || done >= params.max_iterations {
            let links = supports(&near, &settled);
            return Some((settled, links));
        }
    }
}
