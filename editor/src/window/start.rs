//! Where the window starts: an eye inside the building, walking, with a 60° field of view.

use glam::Vec3;
use walkedit_engine::database::Loaded;
use walkedit_engine::visibility::walk_path;

use crate::input::{CameraMode, CameraPose};

/// The vertical field of view the window starts with, degrees.
pub const START_FOV_DEG: f32 = 60.0;

/// The start pose: the first camera of the scripted walk through storey 0 for plan buildings,
/// else a point outside the objects' bounds looking at their centre; walk mode.
#[must_use]
pub fn start_pose(db: &Loaded) -> CameraPose {
    if let Some(camera) = walk_path(db, 0, 1).first() {
        return CameraPose {
            eye: camera.eye,
            yaw_deg: camera.yaw_deg,
            pitch_deg: camera.pitch_deg,
            fov_y_deg: START_FOV_DEG,
            mode: CameraMode::Walk,
        };
    }
    let mut bounds = db.instances.iter().map(|i| i.bounds);
    let (min, max) = match bounds.next() {
        Some(first) => bounds.fold((first.min, first.max), |(lo, hi), b| {
            (lo.min(b.min), hi.max(b.max))
        }),
        None => (Vec3::ZERO, Vec3::ZERO),
    };
    let centre = (min + max) * 0.5;
    let eye = Vec3::new(min.x - 2.0 - (max.x - min.x) * 0.5, centre.y, max.z + 1.0);
    let pitch = (centre.z - eye.z).atan2(centre.x - eye.x).to_degrees();
    CameraPose {
        eye,
        yaw_deg: 0.0,
        pitch_deg: pitch.clamp(-80.0, 80.0),
        fov_y_deg: START_FOV_DEG,
        mode: CameraMode::Walk,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use walkedit_engine::database::load_generated;
    use walkedit_engine::generate::{generate, Preset};
    use walkedit_engine::progress::Silent;

    #[test]
    fn the_room_starts_inside_at_eye_height() {
        let db = load_generated(&generate(Preset::Room, 1), &mut Silent)
            .expect("the room loads")
            .0;
        let pose = start_pose(&db);
        assert_eq!(pose.mode, CameraMode::Walk);
        assert!((pose.fov_y_deg - 60.0).abs() < 1e-6);
        assert!(pose.eye.z > 1.0 && pose.eye.z < 2.5, "{pose:?}");
    }
}
