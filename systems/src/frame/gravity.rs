//! The `avatar_gravity` system (DESIGN §3 step 3, thesis §4.1): keeps the walking eye at its
//! height over the floors, lets it fall and land, climbs stairs and rides elevators.
//!
//! # Design
//! The model itself is `crate::avatar` (plain functions over explicit state); this
//! system casts its rays and keeps its state in two resources:
//!
//! - [`Gravity`]: the avatar's [`GravityState`] (set eye height, vertical velocity) and what
//!   the last step did. A `camera` event forgets the set height (it is measured again on the
//!   next walking frame, as the thesis's "first call"); a change of mode keeps it, so flying
//!   up and walking again falls back to the floor (to the default 1.6 m over it when no
//!   height was known yet).
//! - [`Elevators`]: one [`ElevatorCar`] per `WorldDb::platforms` entry (height, target stop,
//!   speed). `elevator.call=<stop>` sends the car the avatar stands on (else the nearest one)
//!   to that stop; `elevator.ride` (key `E`) sends the car the avatar stands on to its next
//!   stop. Every frame each car moves towards its target at `option.elevator_speed`; its
//!   probe placement in the spatial index follows, and the packet draws it where it is.
//!
//! Each walking frame: the ray straight down from the eye names what the avatar stands on; a
//! car carries a resting avatar with it (its rise or fall added to the eye); then the
//! eye-height ray and the toe-hold ray (from `option.toe_hold` of the eye height ahead along
//! the heading, only when nothing blocks the way there) give the distances that
//! [`gravity_step`] turns into the new eye height. In fly mode gravity is off and the
//! velocity is dropped. Every parameter is an option ([`gravity_params`]).

use crate::avatar::{gravity_step, ElevatorCar, GravityParams, GravityState, Phase};
use glam::{Affine3A, Vec3};
use walkedit_ecs::{StateHash, StateHasher, World};
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::geom::Ray;
use walkedit_engine::spatial::exclude_none;

use super::avatar::{Avatar, DEFAULT_EYE_HEIGHT};
use super::command::Command;
use super::events::CameraMode;
use super::input_frame::{InputFrame, Move};
use super::settings::Settings;
use super::FRAME_SECONDS;

/// How far down the eye-height rays look, metres.
pub const FLOOR_RANGE: f32 = 1000.0;

/// The avatar's gravity state (resource).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gravity {
    /// The model's state: set eye height and vertical velocity.
    pub state: GravityState,
    /// What the last walking step did.
    pub phase: Phase,
}

impl Default for Gravity {
    fn default() -> Self {
        Self {
            state: GravityState::default(),
            phase: Phase::NoFloor,
        }
    }
}

impl StateHash for Gravity {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.state.eye_height);
        hasher.add(&self.state.velocity);
    }
}

/// The elevator cars (resource): one per `WorldDb::platforms` entry, in order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Elevators {
    /// The cars.
    pub cars: Vec<ElevatorCar>,
}

impl Elevators {
    /// Every car of `db` standing at its lowest stop (where the spatial index has it).
    #[must_use]
    pub fn for_db(db: &WorldDb) -> Self {
        Self {
            cars: db
                .platforms
                .iter()
                .map(|p| ElevatorCar::at_stop(&p.stops, 0, DEFAULT_ELEVATOR_SPEED))
                .collect(),
        }
    }

    /// The floor height of every car, in order (the packet's `platform_heights`).
    #[must_use]
    pub fn heights(&self) -> Vec<f32> {
        self.cars.iter().map(|c| c.height).collect()
    }
}

impl StateHash for Elevators {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.cars.len());
        for car in &self.cars {
            hasher.add(&car.height);
            hasher.add(&car.target);
        }
    }
}

/// The speed of a car without `option.elevator_speed`, metres per second.
pub const DEFAULT_ELEVATOR_SPEED: f32 = 1.5;

/// The gravity parameters of the options (`eye_height`, `rise`, `fall_acceleration`,
/// `landing_damping`, `small_step`, `toe_hold`; percentages as fractions).
#[must_use]
pub fn gravity_params(settings: &Settings) -> GravityParams {
    GravityParams {
        eye_height: settings.eye_height,
        rise_fraction: settings.rise / 100.0,
        fall_acceleration: settings.fall_acceleration,
        landing_damping: settings.landing_damping,
        small_step_fraction: settings.small_step / 100.0,
        toe_hold_fraction: settings.toe_hold / 100.0,
    }
    .sanitized()
}

/// What the ray straight down from `eye` meets first: its distance and target.
#[must_use]
pub fn floor_below(db: &WorldDb, eye: Vec3) -> Option<(f32, ProbeTarget)> {
    if !eye.is_finite() {
        return None;
    }
    db.spatial
        .first_hit(&Ray::new(eye, Vec3::NEG_Z), FLOOR_RANGE, &exclude_none)
        .map(|hit| (hit.t, ProbeTarget::from_id(hit.id)))
}

/// The distance down from the toe-hold point `ahead` of `eye` (horizontal), if nothing blocks
/// the way from the eye to it and there is a floor under it.
#[must_use]
pub fn toe_hold_below(db: &WorldDb, eye: Vec3, ahead: Vec3) -> Option<f32> {
    let length = ahead.length();
    if length.is_nan() || length <= 1e-6 || !eye.is_finite() {
        return None;
    }
    let way = Ray::new(eye, ahead / length);
    if db.spatial.first_hit(&way, length, &exclude_none).is_some() {
        return None;
    }
    floor_below(db, eye + ahead).map(|(t, _)| t)
}

/// The car a resting avatar at `eye` stands on, if any (the cars where `elevators` has them): the one the ray straight down meets
/// first, or one whose floor is level with the floor met (within [`LEVEL`]) and whose shaft
/// the eye is over (a car at the lowest stop lies flush on the slab).
#[must_use]
pub fn car_under(db: &WorldDb, elevators: &Elevators, eye: Vec3) -> Option<usize> {
    let (t, target) = floor_below(db, eye)?;
    if let ProbeTarget::Platform(i) = target {
        return Some(i);
    }
    let floor = eye.z - t;
    db.platforms.iter().enumerate().find_map(|(i, p)| {
        let height = elevators.cars.get(i)?.height;
        let over = eye.x >= p.rect.min.x
            && eye.x <= p.rect.max.x
            && eye.y >= p.rect.min.y
            && eye.y <= p.rect.max.y;
        (over && (height - floor).abs() <= LEVEL).then_some(i)
    })
}

/// How close a car's floor and the floor met must be to count as standing on the car, metres.
pub const LEVEL: f32 = 0.01;

/// The car nearest `eye` on the plan (ties: the first).
fn nearest_car(db: &WorldDb, eye: Vec3) -> Option<usize> {
    let mut best: Option<(usize, f32)> = None;
    for (i, p) in db.platforms.iter().enumerate() {
        let d = p.car_center.distance(eye.truncate());
        if best.is_none_or(|(_, b)| d < b) {
            best = Some((i, d));
        }
    }
    best.map(|(i, _)| i)
}

/// Applies this frame's elevator commands for an avatar at `eye`.
fn elevator_commands(db: &WorldDb, elevators: &mut Elevators, commands: &[Command], eye: Vec3) {
    for command in commands {
        if *command == Command::ElevatorRide {
            if let Some(i) = car_under(db, elevators, eye) {
                if let (Some(car), Some(p)) = (elevators.cars.get_mut(i), db.platforms.get(i)) {
                    let next = car.next_stop(&p.stops);
                    car.call(&p.stops, next);
                }
            }
        } else if let Command::ElevatorCall(stop) = *command {
            let Some(i) = car_under(db, elevators, eye).or_else(|| nearest_car(db, eye)) else {
                continue;
            };
            if let (Some(car), Some(p)) = (elevators.cars.get_mut(i), db.platforms.get(i)) {
                car.call(&p.stops, stop);
            }
        }
    }
}

/// Moves every car one frame and its probe placement with it; returns each car's rise.
fn move_cars(db: &mut WorldDb, elevators: &mut Elevators, speed: f32) -> Vec<f32> {
    let mut rises = vec![0.0; elevators.cars.len()];
    let mut moved = false;
    for (i, car) in elevators.cars.iter_mut().enumerate() {
        let Some(p) = db.platforms.get(i) else {
            continue;
        };
        car.speed = speed;
        rises[i] = car.step(&p.stops, FRAME_SECONDS);
        if rises[i] == 0.0 {
            continue;
        }
        let placement = Affine3A::from_translation(p.car_center.extend(car.height));
        let id = ProbeTarget::Platform(i).id();
        let slot = db.spatial.slots().find(|&s| db.spatial.id(s) == Some(id));
        if let Some(slot) = slot {
            moved |= db.spatial.set_placement(slot, placement).is_ok();
        }
    }
    if moved {
        db.spatial.update();
    }
    rises
}

/// The `avatar_gravity` system (see the module docs).
pub fn avatar_gravity_system(world: &mut World) {
    let frame = world.resource::<InputFrame>();
    let reset = frame.moves.iter().any(|m| matches!(m, Move::Set(_)));
    let mode_changed = frame.moves.iter().any(|m| matches!(m, Move::Mode(_)));
    let commands = frame.commands.clone();
    let settings = world.resource::<Settings>();
    let params = gravity_params(settings);
    let speed = Some(settings.elevator_speed)
        .filter(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(DEFAULT_ELEVATOR_SPEED);
    let mut pose = world.resource::<Avatar>().pose;
    let mut gravity = *world.resource::<Gravity>();
    if reset {
        gravity.state.reset();
    }
    if mode_changed && gravity.state.eye_height.is_none() {
        // Walking after flying with no height known yet: the default, not the flight's.
        gravity.state.eye_height = Some(DEFAULT_EYE_HEIGHT);
    }
    let mut elevators = std::mem::take(world.resource_mut::<Elevators>());
    let db = world.resource_mut::<WorldDb>();
    elevator_commands(db, &mut elevators, &commands, pose.eye);
    let walking = pose.mode == CameraMode::Walk && pose.eye.is_finite();
    let standing_on = if walking && !gravity.state.airborne() {
        car_under(db, &elevators, pose.eye)
    } else {
        None
    };
    let rises = move_cars(db, &mut elevators, speed);
    if walking {
        if let Some(rise) = standing_on.and_then(|i| rises.get(i)) {
            pose.eye.z += rise;
        }
        let height = gravity
            .state
            .eye_height
            .or(params.eye_height)
            .unwrap_or(DEFAULT_EYE_HEIGHT);
        let yaw = pose.yaw_deg.to_radians();
        let ahead = Vec3::new(yaw.cos(), yaw.sin(), 0.0) * (height * params.toe_hold_fraction);
        let eye_distance = floor_below(db, pose.eye).map(|(t, _)| t);
        let toe_distance = toe_hold_below(db, pose.eye, ahead);
        let (z, phase) = gravity_step(
            &params,
            &mut gravity.state,
            pose.eye.z,
            eye_distance,
            toe_distance,
            FRAME_SECONDS,
        );
        pose.eye.z = z;
        gravity.phase = phase;
    } else {
        gravity.state.velocity = 0.0;
    }
    world.resource_mut::<Avatar>().pose = pose;
    *world.resource_mut::<Gravity>() = gravity;
    *world.resource_mut::<Elevators>() = elevators;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::camera::Capsule;

    #[test]
    fn the_options_give_the_parameters() {
        let mut settings = Settings::default();
        assert_eq!(gravity_params(&settings), GravityParams::default());
        for setting in [
            "eye_height=1.7",
            "rise=50",
            "fall_acceleration=4.9",
            "landing_damping=0",
            "small_step=25",
            "toe_hold=0",
        ] {
            settings.apply(setting).expect(setting);
        }
        let p = gravity_params(&settings);
        assert_eq!(p.eye_height, Some(1.7));
        assert_eq!(p.rise_fraction, 0.5);
        assert_eq!(p.fall_acceleration, 4.9);
        assert_eq!(p.landing_damping, 0.0);
        assert_eq!(p.small_step_fraction, 0.25);
        assert_eq!(p.toe_hold_fraction, 0.0);
        let body = Capsule::from_settings(&settings, Some(1.7)).expect("collision on");
        assert_eq!(body.radius, 0.25);
        settings.apply("walk_collision=off").unwrap();
        assert_eq!(Capsule::from_settings(&settings, Some(1.7)), None);
    }

    #[test]
    fn elevator_commands_are_checked() {
        assert_eq!(
            Command::parse("elevator.call=1"),
            Ok(Command::ElevatorCall(1))
        );
        assert!(Command::parse("elevator.call=-1").is_err());
        assert_eq!(Command::parse("elevator.ride"), Ok(Command::ElevatorRide));
    }
}
