//! The `camera` system (DESIGN §3 step 2): applies the frame's [`Move`]s to the [`Avatar`].
//!
//! A walk turns first (`turn_deg` to the left, `pitch_deg` up, pitch clamped to ±89°), then
//! moves `forward` and `strafe` metres per second for one frame ([`FRAME_SECONDS`]) along the
//! new heading on the horizontal plane; z is kept as it is in both modes (the eye height over
//! the floors is the `avatar_gravity` system's). In fly mode the eye passes through everything.
//! In walk mode the avatar is a [`Capsule`] (radius [`WALK_RADIUS`], from [`STEP_OVER`] above
//! the feet — the set eye height below the eye — up to the eye) that does not pass through
//! structure or objects: [`capsule_motion`] probes the way ahead with horizontal rays at the
//! capsule's heights from the bottom to the top ([`PROBE_SPACING`] apart), each from its axis and from either side of it, stops
//! [`WALK_RADIUS`] short of the nearest surface met and slides along it by dropping the part of
//! the motion that goes into the surface. What is lower than [`STEP_OVER`] (a stair, a
//! threshold, a rug) is walked onto, and gravity lifts the eye. The probes are rays, as the
//! thesis's database offers (§4.1: "our system only supports ray projections"), not a swept
//! volume: a rod thinner than the gaps between them can slip through. `option.walk_collision=off`
//! lets the walking eye pass through everything; `option.capsule_radius` and
//! `option.step_over` set its size. [`walk_motion`] is the single-ray probe at the eye alone.

use glam::Vec3;
use walkedit_ecs::World;
use walkedit_engine::database::WorldDb;
use walkedit_engine::geom::Ray;
use walkedit_engine::spatial::exclude_none;

use super::avatar::{clamped, Avatar, DEFAULT_EYE_HEIGHT};
use super::command::ModeChange;
use super::events::{CameraMode, CameraPose};
use super::gravity::Gravity;
use super::input_frame::{InputFrame, Move};
use super::settings::Settings;
use super::FRAME_SECONDS;

/// How close, in metres, the walking eye comes to a wall or an object.
pub const WALK_RADIUS: f32 = 0.25;

/// How far above the feet the walking capsule begins, metres: lower things are walked onto.
pub const STEP_OVER: f32 = 0.35;

/// Slides tried per step: the first contact and up to two more surfaces (a corner).
const SLIDES: usize = 3;

/// The largest vertical gap between the capsule's probes, metres (a desk top between two
/// probes would otherwise slip through).
pub const PROBE_SPACING: f32 = 0.25;

/// The part of the radius the side probes stand off the capsule's axis.
const SIDE_PROBE: f32 = 0.7;

/// The walking avatar's body: a vertical capsule from [`Capsule::step_over`] above the feet
/// up to the eye.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// Its radius: how close the walking eye comes to a wall or an object, metres.
    pub radius: f32,
    /// The eye's height above the feet, metres.
    pub eye_height: f32,
    /// How far above the feet it begins, metres.
    pub step_over: f32,
}

impl Capsule {
    /// The capsule of the options (`walk_collision`, `capsule_radius`, `step_over`) for an
    /// avatar whose set eye height is `eye_height`; `None` when walking collision is off.
    #[must_use]
    pub fn from_settings(settings: &Settings, eye_height: Option<f32>) -> Option<Self> {
        if !settings.walk_collision {
            return None;
        }
        Some(Self {
            radius: settings.capsule_radius,
            eye_height: eye_height
                .filter(|h| h.is_finite() && *h > 0.0)
                .unwrap_or(DEFAULT_EYE_HEIGHT),
            step_over: settings.step_over,
        })
    }

    /// How far below the eye its probes are cast: from the top (0) down to the bottom,
    /// [`PROBE_SPACING`] apart or closer.
    #[must_use]
    pub fn probe_depths(&self) -> Vec<f32> {
        let span = (self.eye_height - self.step_over).max(0.0);
        let gaps = (span / PROBE_SPACING).ceil().clamp(1.0, 64.0) as usize;
        (0..=gaps).map(|i| span * i as f32 / gaps as f32).collect()
    }
}

/// Where the walking capsule with its eye at `eye` ends up moving by `motion` (see the module
/// docs): the whole way when no probe meets anything within the radius past the end of it,
/// else stopped that far short of the nearest surface met and slid along it; then, if the
/// place reached has something under the eye's ring higher than the capsule's bottom (a desk
/// top the side probes passed over or under), the move is cut to its x or y part that is
/// free, or not made.
#[must_use]
pub fn capsule_motion(db: &WorldDb, eye: Vec3, motion: Vec3, capsule: &Capsule) -> Vec3 {
    if !eye.is_finite() || !motion.is_finite() {
        return eye;
    }
    let reached = swept(db, eye, motion, capsule);
    let feet = feet_of(db, eye, capsule);
    if occupied(db, eye, feet, capsule) {
        // Already overlapping something (placed so): let it walk out.
        return reached;
    }
    let step = reached - eye;
    for candidate in [
        reached,
        eye + Vec3::new(step.x, 0.0, 0.0),
        eye + Vec3::new(0.0, step.y, 0.0),
    ] {
        if !occupied(db, candidate, feet, capsule) {
            return candidate;
        }
    }
    eye
}

/// Points on the ring the capsule's downward probes are cast from, as parts of its radius.
const RING: [(f32, f32); 9] = [
    (0.0, 0.0),
    (0.9, 0.0),
    (0.636, 0.636),
    (0.0, 0.9),
    (-0.636, 0.636),
    (-0.9, 0.0),
    (-0.636, -0.636),
    (0.0, -0.9),
    (0.636, -0.636),
];

/// The height of the capsule's feet for an eye at `eye`: the set eye height below it, or the
/// floor straight down if that is higher (the eye still rising onto a stair).
fn feet_of(db: &WorldDb, eye: Vec3, capsule: &Capsule) -> f32 {
    let set = eye.z - capsule.eye_height;
    let down = Ray::new(eye, Vec3::NEG_Z);
    match db
        .spatial
        .first_hit(&down, capsule.eye_height, &exclude_none)
    {
        Some(hit) => set.max(eye.z - hit.t),
        None => set,
    }
}

/// Whether something under the capsule's ring at `eye` stands higher than its bottom
/// (`step_over` above `feet`).
fn occupied(db: &WorldDb, eye: Vec3, feet: f32, capsule: &Capsule) -> bool {
    let reach = eye.z - (feet + capsule.step_over);
    if reach.is_nan() || reach <= 0.0 {
        return false;
    }
    let radius = capsule.radius.max(0.0);
    RING.iter().any(|&(x, y)| {
        let origin = eye + Vec3::new(x, y, 0.0) * radius;
        db.spatial
            .first_hit(&Ray::new(origin, Vec3::NEG_Z), reach, &exclude_none)
            .is_some()
    })
}

/// The horizontal sweep of [`capsule_motion`]: stopped and slid at what its side probes meet.
fn swept(db: &WorldDb, eye: Vec3, motion: Vec3, capsule: &Capsule) -> Vec3 {
    let radius = if capsule.radius.is_finite() {
        capsule.radius.max(0.0)
    } else {
        WALK_RADIUS
    };
    let depths = capsule.probe_depths();
    let mut eye = eye;
    let mut remaining = motion;
    for _ in 0..SLIDES {
        let length = remaining.length();
        if length <= 1e-6 {
            break;
        }
        let direction = remaining / length;
        let side =
            Vec3::new(-direction.y, direction.x, 0.0).normalize_or_zero() * radius * SIDE_PROBE;
        let mut nearest: Option<(f32, Vec3)> = None;
        for &depth in &depths {
            for offset in [Vec3::ZERO, side, -side] {
                let origin = eye - Vec3::Z * depth + offset;
                let ray = Ray::new(origin, direction);
                if let Some(hit) = db.spatial.first_hit(&ray, length + radius, &exclude_none) {
                    if nearest.is_none_or(|(t, _)| hit.t < t) {
                        nearest = Some((hit.t, hit.normal));
                    }
                }
            }
        }
        let Some((t, normal)) = nearest else {
            eye += remaining;
            break;
        };
        let free = (t - radius).clamp(0.0, length);
        eye += direction * free;
        let left = remaining - direction * free;
        // The normal faces the eye: a negative dot product is the part going into the surface.
        let mut normal = normal;
        normal.z = 0.0;
        let normal = normal.normalize_or_zero();
        let into = left.dot(normal).min(0.0);
        remaining = left - normal * into;
        remaining.z = 0.0;
    }
    eye
}

/// Where the walking eye at `eye` ends up moving by `motion`: the whole way when nothing is
/// within [`WALK_RADIUS`] past the end of it, else stopped that far short of the surface hit
/// and slid along it (the part of the motion into the surface removed, kept horizontal).
#[must_use]
pub fn walk_motion(db: &WorldDb, eye: Vec3, motion: Vec3) -> Vec3 {
    if !eye.is_finite() || !motion.is_finite() {
        return eye;
    }
    let mut eye = eye;
    let mut remaining = motion;
    for _ in 0..SLIDES {
        let length = remaining.length();
        if length <= 1e-6 {
            break;
        }
        let direction = remaining / length;
        let ray = Ray::new(eye, direction);
        let Some(hit) = db
            .spatial
            .first_hit(&ray, length + WALK_RADIUS, &exclude_none)
        else {
            eye += remaining;
            break;
        };
        let free = (hit.t - WALK_RADIUS).clamp(0.0, length);
        eye += direction * free;
        let left = remaining - direction * free;
        // The normal faces the eye: a negative dot product is the part going into the surface.
        let into = left.dot(hit.normal).min(0.0);
        remaining = left - hit.normal * into;
        remaining.z = 0.0;
    }
    eye
}

/// `pose` after one frame of walking (see the module docs); a walking `body` does not pass
/// through structure or objects (`None`: it passes through everything).
#[must_use]
pub fn walk_step(
    db: &WorldDb,
    body: Option<&Capsule>,
    pose: CameraPose,
    forward: f32,
    strafe: f32,
    turn_deg: f32,
    pitch_deg: f32,
) -> CameraPose {
    let mut pose = pose;
    if turn_deg.is_finite() {
        pose.yaw_deg = (pose.yaw_deg + turn_deg + 180.0).rem_euclid(360.0) - 180.0;
    }
    if pitch_deg.is_finite() {
        pose.pitch_deg += pitch_deg;
    }
    pose = clamped(pose);
    let yaw = pose.yaw_deg.to_radians();
    let ahead = Vec3::new(yaw.cos(), yaw.sin(), 0.0);
    let right = Vec3::new(yaw.sin(), -yaw.cos(), 0.0);
    let motion = (ahead * forward + right * strafe) * FRAME_SECONDS;
    if !motion.is_finite() {
        return pose;
    }
    pose.eye = match pose.mode {
        CameraMode::Fly => pose.eye + motion,
        CameraMode::Walk => match body {
            Some(capsule) => capsule_motion(db, pose.eye, motion, capsule),
            None => pose.eye + motion,
        },
    };
    pose
}

/// Applies one move to `pose` (a walk with `body`, see [`walk_step`]).
#[must_use]
pub fn apply_move(
    db: &WorldDb,
    body: Option<&Capsule>,
    pose: CameraPose,
    step: &Move,
) -> CameraPose {
    match *step {
        Move::Set(new_pose) => clamped(new_pose),
        Move::Walk {
            forward,
            strafe,
            turn_deg,
            pitch_deg,
        } => walk_step(db, body, pose, forward, strafe, turn_deg, pitch_deg),
        Move::Mode(change) => {
            let mode = match change {
                ModeChange::Set(mode) => mode,
                ModeChange::Toggle => match pose.mode {
                    CameraMode::Walk => CameraMode::Fly,
                    CameraMode::Fly => CameraMode::Walk,
                },
            };
            CameraPose { mode, ..pose }
        }
    }
}

/// The `camera` system: the frame's moves, in order, onto the avatar.
pub fn camera_system(world: &mut World) {
    let frame = world.resource::<InputFrame>();
    if frame.moves.is_empty() {
        return;
    }
    let db = world.resource::<WorldDb>();
    let eye_height = world.resource::<Gravity>().state.eye_height;
    let body = Capsule::from_settings(world.resource::<Settings>(), eye_height);
    let mut pose = world.resource::<Avatar>().pose;
    for step in &frame.moves {
        pose = apply_move(db, body.as_ref(), pose, step);
    }
    world.resource_mut::<Avatar>().pose = pose;
}
