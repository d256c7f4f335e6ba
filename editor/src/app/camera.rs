//! The `camera` system (DESIGN §3 step 2): applies the frame's [`Move`]s to the [`Avatar`].
//!
//! A walk turns first (`turn_deg` to the left, `pitch_deg` up, pitch clamped to ±89°), then
//! moves `forward` and `strafe` metres per second for one frame ([`FRAME_SECONDS`]) along the
//! new heading on the horizontal plane; z is kept as it is in both modes (eye height over the
//! floors arrives with avatar gravity). In fly mode the eye passes through everything. In walk
//! mode it does not pass through walls or objects: [`walk_motion`] probes the segment ahead
//! (one ray, [`WALK_RADIUS`] beyond the step), stops that far short of what it meets and slides
//! along it by dropping the part of the motion that goes into the surface.

use glam::Vec3;
use walkedit_ecs::World;
use walkedit_engine::database::WorldDb;
use walkedit_engine::geom::Ray;
use walkedit_engine::spatial::exclude_none;

use super::avatar::{clamped, Avatar};
use super::input_frame::{InputFrame, ModeChange, Move};
use super::FRAME_SECONDS;
use crate::input::{CameraMode, CameraPose};

/// How close, in metres, the walking eye comes to a wall or an object.
pub const WALK_RADIUS: f32 = 0.25;

/// Slides tried per step: the first contact and up to two more surfaces (a corner).
const SLIDES: usize = 3;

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

/// `pose` after one frame of walking (see the module docs).
#[must_use]
pub fn walk_step(
    db: &WorldDb,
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
        CameraMode::Walk => walk_motion(db, pose.eye, motion),
    };
    pose
}

/// Applies one move to `pose`.
#[must_use]
pub fn apply_move(db: &WorldDb, pose: CameraPose, step: &Move) -> CameraPose {
    match *step {
        Move::Set(new_pose) => clamped(new_pose),
        Move::Walk {
            forward,
            strafe,
            turn_deg,
            pitch_deg,
        } => walk_step(db, pose, forward, strafe, turn_deg, pitch_deg),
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
    let mut pose = world.resource::<Avatar>().pose;
    for step in &frame.moves {
        pose = apply_move(db, pose, step);
    }
    world.resource_mut::<Avatar>().pose = pose;
}
