//! [`Avatar`]: the user's eye in the world (its pose and walk/fly mode), and [`Viewport`], the
//! size of the picture it looks through.

use walkedit_ecs::{StateHash, StateHasher};
use walkedit_engine::view::Camera;

use super::events::{CameraMode, CameraPose};

/// The eye height the walking capsule and gravity assume before one is measured, metres.
pub const DEFAULT_EYE_HEIGHT: f32 = 1.6;

/// The largest pitch up or down, in degrees.
pub const MAX_PITCH_DEG: f32 = 89.0;

/// The avatar: where the user stands and looks, and how it moves (resource).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Avatar {
    /// The eye pose and the walk/fly mode.
    pub pose: CameraPose,
}

impl Avatar {
    /// An avatar at `pose`, its pitch clamped to ±[`MAX_PITCH_DEG`].
    #[must_use]
    pub fn new(pose: CameraPose) -> Self {
        Self {
            pose: clamped(pose),
        }
    }

    /// The camera of a rendered frame from this pose.
    #[must_use]
    pub fn camera(&self) -> Camera {
        camera_of(&self.pose)
    }
}

/// `pose` with its pitch clamped to ±[`MAX_PITCH_DEG`] (a non-finite pitch becomes level).
#[must_use]
pub fn clamped(mut pose: CameraPose) -> CameraPose {
    pose.pitch_deg = if pose.pitch_deg.is_finite() {
        pose.pitch_deg.clamp(-MAX_PITCH_DEG, MAX_PITCH_DEG)
    } else {
        0.0
    };
    pose
}

/// The renderer's camera for `pose`.
#[must_use]
pub fn camera_of(pose: &CameraPose) -> Camera {
    Camera {
        eye: pose.eye,
        yaw_deg: pose.yaw_deg,
        pitch_deg: pose.pitch_deg,
        fov_y_deg: pose.fov_y_deg,
    }
}

impl StateHash for CameraMode {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(self.name());
    }
}

impl StateHash for CameraPose {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.eye.to_array());
        hasher.add(&self.yaw_deg);
        hasher.add(&self.pitch_deg);
        hasher.add(&self.fov_y_deg);
        hasher.add(&self.mode);
    }
}

impl StateHash for Avatar {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.pose);
    }
}

/// The size in pixels of the frames the avatar's view is drawn into (resource).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Viewport {
    /// Width in pixels (at least 1).
    pub width: u32,
    /// Height in pixels (at least 1).
    pub height: u32,
}

impl Viewport {
    /// A viewport of `width`×`height` pixels; zero sizes become 1.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width: width.max(1),
            height: height.max(1),
        }
    }

    /// Width over height.
    #[must_use]
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }
}
