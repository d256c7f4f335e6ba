//! Helpers shared by the app tests: the `room` preset, poses, and object lookups by name.
#![allow(dead_code)]

use glam::Vec3;
use walkedit::app::App;
use walkedit::input::{Button, CameraMode, CameraPose, Event, Mods};
use walkedit_engine::database::{load_generated, load_text, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;

/// The viewport of the tests.
pub const VIEWPORT: (u32, u32) = (320, 180);

/// The `room` preset, seed 1.
pub fn room() -> Loaded {
    load_generated(&generate(Preset::Room, 1), &mut Silent)
        .expect("the room preset loads")
        .0
}

/// A pose at `eye` looking along `yaw_deg`, `pitch_deg`, 60° field of view.
pub fn pose(eye: Vec3, yaw_deg: f32, pitch_deg: f32, mode: CameraMode) -> CameraPose {
    CameraPose {
        eye,
        yaw_deg,
        pitch_deg,
        fov_y_deg: 60.0,
        mode,
    }
}

/// A scene given as text, as if read from `file`.
pub fn scene(file: &str, text: &str) -> Loaded {
    load_text(std::path::Path::new(file), text).expect("the scene loads")
}

/// A 6 × 4 m room of one storey, 3 m high, walled and floored, followed by `rest` (more scene
/// lines).
pub fn walled_room(rest: &str) -> String {
    format!(
        "storey ground 0 3\n\
         wall 0 0 6 0\nwall 6 0 6 4\nwall 6 4 0 4\nwall 0 4 0 0\n\
         slab 0 0 6 4\n{rest}"
    )
}

/// A flying pose at `eye` looking along `yaw_deg`, `pitch_deg`.
pub fn fly(eye: Vec3, yaw_deg: f32, pitch_deg: f32) -> CameraPose {
    pose(eye, yaw_deg, pitch_deg, CameraMode::Fly)
}

/// The app on a scene given as text, seen at 640×480 from a flying `camera`.
pub fn app_on(file: &str, text: &str, camera: CameraPose) -> App {
    App::new(scene(file, text), (640, 480), camera)
}

/// The app on the room, in the office's north-west part looking north at the desk.
pub fn app_in_room() -> App {
    App::new(
        room(),
        VIEWPORT,
        pose(Vec3::new(1.0, 1.6, 1.6), 90.0, -30.0, CameraMode::Walk),
    )
}

/// The index of the object named `ground_office_<name>`.
pub fn object(app: &App, name: &str) -> usize {
    let full = format!("ground_office_{name}");
    app.object_row(&full)
        .unwrap_or_else(|| panic!("the room has no {full}"))
}

/// The centre of an object's world box.
pub fn centre(app: &App, index: usize) -> Vec3 {
    app.object_record(index).expect("an object").bounds.center()
}

/// Shift held.
pub const SHIFT: Mods = Mods {
    shift: true,
    alt: false,
    ctrl: false,
};

/// Alt held.
pub const ALT: Mods = Mods {
    shift: false,
    alt: true,
    ctrl: false,
};

/// The events of a click with `mods` at the world point `at`, released at once.
pub fn click_at(at: Vec3, mods: Mods) -> Vec<Event> {
    vec![
        Event::PointerWorld(at),
        Event::Down(Button::Left, mods),
        Event::Up(Button::Left, mods),
    ]
}
