//! [`gravity_step`]: one fixed step of the gravity model (thesis §4.1; see the module docs of
//! [`crate::avatar`] for the rules and their parameters).

use super::params::GravityParams;
use super::state::GravityState;
use super::toe_hold::{height_error, toe_hold_error};

/// A height error within this many metres of zero, at rest, is no error (float noise from
/// rays cast from different points must not move the eye).
pub const RESTING_ERROR: f32 = 1e-4;

/// The lowest the eye comes to the floor, as a part of the set height (a fall never takes it
/// through the floor in one step).
const LOWEST: f32 = 0.1;

/// What a step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// At the set height and still.
    Rest,
    /// Too low: rose by a proportion of the error.
    Rise,
    /// A small step down from rest: lowered by a proportion of the error.
    Lower,
    /// In the air: the velocity kept, the acceleration applied.
    Fall,
    /// A fall struck the floor: the velocity reflected and damped, the eye rising.
    Struck,
    /// Nothing below (or no set height yet): the eye keeps its height.
    NoFloor,
}

/// One step of `dt` seconds for an eye at height `eye_z` that found `eye_distance` to the
/// floor straight down and `toe_distance` down from the toe-hold point (`None`: nothing
/// below). Updates `state` (the set height is fixed on the first step that finds a floor,
/// unless the parameters give one) and returns the new eye height and what the step did.
pub fn gravity_step(
    params: &GravityParams,
    state: &mut GravityState,
    eye_z: f32,
    eye_distance: Option<f32>,
    toe_distance: Option<f32>,
    dt: f32,
) -> (f32, Phase) {
    let p = params.sanitized();
    if !eye_z.is_finite() || !dt.is_finite() || dt <= 0.0 {
        return (eye_z, Phase::NoFloor);
    }
    if !state.velocity.is_finite() {
        state.velocity = 0.0;
    }
    if p.eye_height.is_some() {
        state.eye_height = p.eye_height;
    }
    if state.eye_height.is_none() {
        state.eye_height = eye_distance.filter(|d| d.is_finite() && *d > 0.0);
    }
    let Some(height) = state.eye_height else {
        state.velocity = 0.0;
        return (eye_z, Phase::NoFloor);
    };
    let eye = height_error(eye_distance, height);
    let toe = if p.toe_hold_fraction > 0.0 {
        height_error(toe_distance, height)
    } else {
        None
    };
    let Some(error) = toe_hold_error(eye, toe) else {
        state.velocity = 0.0;
        return (eye_z, Phase::NoFloor);
    };
    let distance = error + height;
    let mut v = state.velocity;
    let mut struck = false;
    if error <= 0.0 && v < 0.0 {
        // Struck the floor: the velocity reflected about it, less the damping.
        v = (-v - p.landing_damping).max(0.0);
        struck = true;
    }
    let (mut dz, phase) = if error < -RESTING_ERROR {
        let mut dz = p.rise_fraction * -error;
        if v > 0.0 {
            dz += v * dt;
            v -= p.fall_acceleration * dt;
        }
        (dz, if struck { Phase::Struck } else { Phase::Rise })
    } else if v == 0.0 && error <= RESTING_ERROR {
        (0.0, if struck { Phase::Struck } else { Phase::Rest })
    } else if v == 0.0 && error < p.small_step_fraction * height {
        (-p.rise_fraction * error, Phase::Lower)
    } else {
        v -= p.fall_acceleration * dt;
        (v * dt, if struck { Phase::Struck } else { Phase::Fall })
    };
    if dz < 0.0 {
        dz = dz.max((LOWEST * height - distance).min(0.0));
    }
    state.velocity = if v.is_finite() { v } else { 0.0 };
    (eye_z + dz, phase)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f32 = 1.0 / 64.0;

    /// Runs `frames` steps over a flat floor at `floor` from `eye`, returning the eye heights.
    fn run(
        params: &GravityParams,
        state: &mut GravityState,
        eye: f32,
        floor: f32,
        frames: usize,
    ) -> Vec<f32> {
        let mut z = eye;
        (0..frames)
            .map(|_| {
                let d = Some(z - floor);
                z = gravity_step(params, state, z, d, d, DT).0;
                z
            })
            .collect()
    }

    fn settled(state: &GravityState) -> GravityState {
        GravityState {
            eye_height: state.eye_height,
            velocity: 0.0,
        }
    }

    #[test]
    fn the_first_distance_is_the_set_height_and_a_flat_floor_keeps_it() {
        let mut state = GravityState::default();
        let p = GravityParams::default();
        let zs = run(&p, &mut state, 1.6, 0.0, 10);
        assert_eq!(state.eye_height, Some(1.6));
        assert!(zs.iter().all(|&z| z == 1.6), "{zs:?}");
        let (_, phase) = gravity_step(&p, &mut state, 1.6, Some(1.6), Some(1.6), DT);
        assert_eq!(phase, Phase::Rest);
    }

    #[test]
    fn a_step_up_rises_by_three_quarters_of_the_error_each_step() {
        let mut state = GravityState {
            eye_height: Some(1.6),
            velocity: 0.0,
        };
        let p = GravityParams::default();
        let zs = run(&p, &mut state, 1.6, 0.2, 8);
        assert!((zs[0] - 1.75).abs() < 1e-5, "75 % of 0.2: {zs:?}");
        assert!((zs[1] - 1.7875).abs() < 1e-5, "{zs:?}");
        assert!(zs.windows(2).all(|w| w[1] >= w[0]) && zs[7] <= 1.8 + 1e-6);
        assert_eq!(state.velocity, 0.0);
    }

    #[test]
    fn a_small_step_down_is_lowered_proportionally_without_a_bounce() {
        let mut state = GravityState {
            eye_height: Some(1.6),
            velocity: 0.0,
        };
        let p = GravityParams::default();
        let zs = run(&p, &mut state, 1.6, -0.3, 20);
        assert!((zs[0] - (1.6 - 0.225)).abs() < 1e-5, "{zs:?}");
        assert!(zs.windows(2).all(|w| w[1] <= w[0]), "never rises: {zs:?}");
        assert!((zs[19] - 1.3).abs() < 1e-3);
        assert_eq!(state.velocity, 0.0);
    }

    #[test]
    fn a_drop_of_a_storey_falls_with_constant_acceleration_bounces_and_settles() {
        let mut state = GravityState {
            eye_height: Some(1.6),
            velocity: 0.0,
        };
        let p = GravityParams::default();
        let zs = run(&p, &mut state, 4.6, 0.0, 256);
        // Free fall: the first steps drop by g·dt² more each step.
        let d1 = zs[1] - zs[2];
        let d0 = zs[0] - zs[1];
        assert!((d1 - d0 - 9.8 * DT * DT).abs() < 1e-4, "{d0} {d1}");
        let lowest = zs.iter().copied().fold(f32::INFINITY, f32::min);
        assert!(
            lowest < 1.6 && lowest > 0.16,
            "dips, never through the floor: {lowest}"
        );
        // A visible bounce: after the first landing the eye goes well above its set height.
        let first_low = zs.iter().position(|&z| z < 1.6).unwrap();
        let peak = zs[first_low..]
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max);
        assert!(peak > 1.9, "a pogo: {peak}");
        // Settled within 2 s (128 frames) and still.
        assert!(
            zs[128..].iter().all(|z| (z - 1.6).abs() < 1e-3),
            "{:?}",
            &zs[120..140]
        );
        assert_eq!(state, settled(&state));
    }

    #[test]
    fn a_fall_of_a_metre_does_not_bounce() {
        let mut state = GravityState {
            eye_height: Some(1.6),
            velocity: 0.0,
        };
        let p = GravityParams::default();
        let zs = run(&p, &mut state, 2.6, 0.0, 128);
        let first_low = zs.iter().position(|&z| z < 1.6).unwrap();
        let peak = zs[first_low..]
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max);
        assert!(peak <= 1.6 + 1e-3, "no bounce: {peak}");
    }

    #[test]
    fn thrown_up_it_flies_a_parabola() {
        let mut state = GravityState {
            eye_height: Some(1.6),
            velocity: 4.9,
        };
        let p = GravityParams::default();
        let zs = run(&p, &mut state, 1.6, 0.0, 64);
        let peak = zs.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        assert!((peak - (1.6 + 4.9 * 4.9 / 19.6)).abs() < 0.05, "{peak}");
        let top = zs.iter().position(|&z| z == peak).unwrap();
        assert!((28..=36).contains(&top), "half a second up: {top}");
    }

    #[test]
    fn a_crack_under_the_eye_is_bridged_by_the_toe_hold() {
        let mut state = GravityState {
            eye_height: Some(1.6),
            velocity: 0.0,
        };
        let p = GravityParams::default();
        let (z, _) = gravity_step(&p, &mut state, 1.6, Some(4.6), Some(1.6), DT);
        assert_eq!(z, 1.6);
        // Without the toe-hold it falls.
        let off = GravityParams {
            toe_hold_fraction: 0.0,
            ..p
        };
        let (z, phase) = gravity_step(&off, &mut state, 1.6, Some(4.6), Some(1.6), DT);
        assert!(z < 1.6 && phase == Phase::Fall);
    }

    #[test]
    fn nothing_below_keeps_the_height_and_bad_input_changes_nothing() {
        let p = GravityParams::default();
        let mut state = GravityState::default();
        assert_eq!(
            gravity_step(&p, &mut state, 1.6, None, None, DT),
            (1.6, Phase::NoFloor)
        );
        assert_eq!(state.eye_height, None);
        state.velocity = f32::NAN;
        let (z, _) = gravity_step(&p, &mut state, 1.6, Some(1.6), None, f32::NAN);
        assert_eq!(z, 1.6);
        let (z, _) = gravity_step(&p, &mut state, 1.6, Some(f32::INFINITY), None, DT);
        assert!(z.is_finite());
        let set = GravityParams {
            eye_height: Some(1.7),
            ..p
        };
        let mut state = GravityState::default();
        let (z, phase) = gravity_step(&set, &mut state, 1.6, Some(1.6), None, DT);
        assert_eq!(phase, Phase::Rise);
        assert!((z - 1.675).abs() < 1e-5);
    }
}
