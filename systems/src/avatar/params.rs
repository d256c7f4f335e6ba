//! [`GravityParams`]: the tunable constants of the gravity model (thesis §4.1).

/// The constants of the gravity model; [`Default`] gives the thesis's values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GravityParams {
    /// The set eye height over the floor in metres; `None` keeps the first distance measured.
    pub eye_height: Option<f32>,
    /// The part of a negative height error removed each step (0..=1; the thesis's 75 %).
    pub rise_fraction: f32,
    /// The downward acceleration of a fall, metres per second squared.
    pub fall_acceleration: f32,
    /// The speed taken off a fall's reflected velocity when it strikes the floor, m/s.
    pub landing_damping: f32,
    /// A fall from rest smaller than this part of the eye height is lowered proportionally.
    pub small_step_fraction: f32,
    /// How far ahead of the eye the toe-hold ray is cast, as a part of the eye height.
    pub toe_hold_fraction: f32,
}

impl Default for GravityParams {
    fn default() -> Self {
        Self {
            eye_height: None,
            rise_fraction: 0.75,
            fall_acceleration: 9.8,
            landing_damping: 4.5,
            small_step_fraction: 0.5,
            toe_hold_fraction: 0.2,
        }
    }
}

impl GravityParams {
    /// These parameters with every value made usable: non-finite values become the defaults,
    /// fractions are clamped to 0..=1 and speeds and accelerations to zero or more.
    #[must_use]
    pub fn sanitized(self) -> Self {
        let d = Self::default();
        let pick = |v: f32, dv: f32, lo: f32, hi: f32| {
            if v.is_finite() {
                v.clamp(lo, hi)
            } else {
                dv
            }
        };
        Self {
            eye_height: self.eye_height.filter(|h| h.is_finite() && *h > 0.0),
            rise_fraction: pick(self.rise_fraction, d.rise_fraction, 0.0, 1.0),
            fall_acceleration: pick(self.fall_acceleration, d.fall_acceleration, 0.0, 1e3),
            landing_damping: pick(self.landing_damping, d.landing_damping, 0.0, 1e3),
            small_step_fraction: pick(self.small_step_fraction, d.small_step_fraction, 0.0, 1.0),
            toe_hold_fraction: pick(self.toe_hold_fraction, d.toe_hold_fraction, 0.0, 1.0),
        }
    }
}
