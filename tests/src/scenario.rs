//! Scenario replays (DESIGN §11): a scene from `tests/scenes/`, a session written as the JSON
//! of DESIGN §13, replayed through the app exactly as `walkedit replay` does, and the state
//! document after it.

use std::path::PathBuf;

use glam::Vec3;
use walkedit::app::App;
use walkedit::replay::state_now;
use walkedit::session::state::{ObjectState, StateDoc};
use walkedit::session::Session;
use walkedit_engine::database::{load_path, Loaded};
use walkedit_engine::progress::Silent;

/// The scene `tests/scenes/<name>`, loaded.
#[must_use]
pub fn scene(name: &str) -> Loaded {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    load_path(&path, &mut Silent)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .0
}

/// A session's JSON: 960×540, flying camera at `eye` looking along `yaw_deg`, `pitch_deg`,
/// then `frames` (each a frame object's JSON).
#[must_use]
pub fn session(eye: Vec3, yaw_deg: f32, pitch_deg: f32, frames: &[String]) -> String {
    format!(
        "{{ \"version\": 1, \"viewport\": {{ \"width\": 960, \"height\": 540 }},\n  \"camera\": {{ \"eye\": [{}, {}, {}], \"yaw_deg\": {yaw_deg}, \"pitch_deg\": {pitch_deg}, \"fov_y_deg\": 60, \"mode\": \"fly\" }},\n  \"frames\": [\n    {}\n  ] }}",
        eye.x,
        eye.y,
        eye.z,
        frames.join(",\n    ")
    )
}

/// A frame with these events (each an event object's JSON).
#[must_use]
pub fn frame(events: &[String]) -> String {
    format!("{{ \"events\": [{}] }}", events.join(", "))
}

/// The pointer over the world point `p`.
#[must_use]
pub fn pointer(p: Vec3) -> String {
    format!("{{ \"pointer_world\": [{}, {}, {}] }}", p.x, p.y, p.z)
}

/// `button` pressed with `mods` (e.g. `["shift"]`).
#[must_use]
pub fn down(button: &str, mods: &[&str]) -> String {
    let mods: Vec<String> = mods.iter().map(|m| format!("\"{m}\"")).collect();
    format!(
        "{{ \"down\": \"{button}\", \"mods\": [{}] }}",
        mods.join(", ")
    )
}

/// `button` released.
#[must_use]
pub fn up(button: &str) -> String {
    format!("{{ \"up\": \"{button}\" }}")
}

/// A UI command.
#[must_use]
pub fn command(name: &str) -> String {
    format!("{{ \"command\": \"{name}\" }}")
}

/// The frames of a drag with `button` and `mods`: press over `from`, then the pointer over
/// each of `through` in turn (one frame each), then release where the last one was.
#[must_use]
pub fn drag(button: &str, mods: &[&str], from: Vec3, through: &[Vec3]) -> Vec<String> {
    let mut frames = vec![frame(&[pointer(from), down(button, mods)])];
    frames.extend(through.iter().map(|p| frame(&[pointer(*p)])));
    frames.push(frame(&[up(button)]));
    frames
}

/// The app on `db` after replaying the session `json`, as `walkedit replay` runs it.
#[must_use]
pub fn replay(db: Loaded, json: &str) -> App {
    let session = Session::parse(json, "scenario.json")
        .unwrap_or_else(|e| panic!("the scenario's session: {e}\n{json}"));
    let mut app = App::builder(db, session.viewport, session.camera)
        .bundled_plugins()
        .scene_plugins(&[])
        .and_then(walkedit::app::AppBuilder::build)
        .unwrap_or_else(|e| panic!("the scenario's scene: {e}"));
    for events in session.frames_expanded() {
        app.step(events);
    }
    app
}

/// The state after the app's last frame.
#[must_use]
pub fn state(app: &App) -> StateDoc {
    state_now(app)
}

/// The object called `name` in `state`.
#[must_use]
pub fn object<'a>(state: &'a StateDoc, name: &str) -> &'a ObjectState {
    state
        .objects
        .iter()
        .find(|o| o.name == name)
        .unwrap_or_else(|| panic!("no object {name} in the state"))
}

/// Asserts `a` and `b` agree to `tolerance` metres, naming `what`.
pub fn assert_near(what: &str, a: Vec3, b: Vec3, tolerance: f32) {
    assert!(
        (a - b).length() <= tolerance,
        "{what}: {a} is not within {tolerance} of {b}"
    );
}
