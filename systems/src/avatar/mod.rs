//! The gravity avatar (thesis §4.1, DESIGN §3 step 3): the walking eye kept at its height over
//! the floors, falling, landing, climbing stairs and riding elevators, as plain functions over
//! explicit state.
//!
//! # Design
//! The model only ever sees distances measured by rays straight down (the thesis's one
//! primitive, "the projections are not inexpensive"), so it is written over numbers, not over
//! the world: the editor's `avatar_gravity` system casts the rays and calls these functions.
//!
//! - [`GravityState`] is what persists between frames: the set eye height (the distance to the
//!   floor measured on the first call, or a chosen one) and the vertical velocity.
//! - [`height_error`] is the **eye-height ray**: the distance found under the eye less the set
//!   height (negative: too low, stand up; positive: fall).
//! - [`toe_hold_error`] is the **toe-hold ray** one fifth of the eye height ahead of the eye:
//!   its error is used only when the eye's error says fall and the forward one says a lesser
//!   fall or a rise, so a crack in the floor or the edge of a balcony does not drop the eye.
//! - [`gravity_step`] advances one fixed step: a rise by a proportion of the error (75 %);
//!   a constant-acceleration fall with the velocity kept from step to step (a parabolic arc
//!   when thrown up); a damped reflection of the velocity when a fall strikes the floor (the
//!   damping speed is subtracted from the reflected speed, so a small fall is cancelled
//!   outright and a storey's drop bounces); and the small-step rule: a fall from rest smaller
//!   than half the eye height is lowered proportionally instead, so the eye never oscillates
//!   about its set height.
//! - [`ElevatorCar`] is a car's state (current height, target stop, speed) and
//!   [`ElevatorCar::step`] moves it towards the target at constant speed.
//!
//! # Parameters (thesis §4.1, every one an option of the editor)
//! | parameter | default | thesis §4.1 |
//! |---|---|---|
//! | [`GravityParams::eye_height`] | the first distance measured | "stores the initial distance to the closest surface below the eye point" |
//! | [`GravityParams::rise_fraction`] | 0.75 | "a large percentage (user selectable, which defaults to 75 percent) of the error" |
//! | [`GravityParams::fall_acceleration`] | 9.8 m/s² | "a fixed acceleration term (also selectable)" |
//! | [`GravityParams::landing_damping`] | 4.5 m/s | "a damping term is applied, and the velocity is reflected about the floor surface" |
//! | [`GravityParams::small_step_fraction`] | 0.5 | "less than half of the user's height" |
//! | [`GravityParams::toe_hold_fraction`] | 0.2 | "one fifth of the height of the user in front of the eye point" |
//!
//! Outside the model (no floor under the eye at all) there is nothing to fall onto: the eye
//! keeps its height and the velocity is dropped, so walking out of a building's door does not
//! fall forever.

mod elevator;
mod params;
mod state;
mod step;
mod toe_hold;

pub use elevator::ElevatorCar;
pub use params::GravityParams;
pub use state::GravityState;
pub use step::{gravity_step, Phase, RESTING_ERROR};
pub use toe_hold::{height_error, toe_hold_error};
