//! [`GravityState`]: what the gravity model keeps from one step to the next.

/// The avatar's gravity state: its set eye height and vertical velocity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GravityState {
    /// The set eye height over the floor, once known (metres).
    pub eye_height: Option<f32>,
    /// The vertical velocity, metres per second (positive up).
    pub velocity: f32,
}

impl GravityState {
    /// Whether the avatar is in the air (moving up or down ballistically).
    #[must_use]
    pub fn airborne(&self) -> bool {
        self.velocity != 0.0
    }

    /// Forgets the set height and the velocity (a new pose, a change of mode).
    pub fn reset(&mut self) {
        *self = Self::default();
    }
}
