//! Real X input into the window (under Xvfb, driven by `xdotool`): shift-click selects the
//! crate under the pointer, Del deletes it, Ctrl+S writes the deletion back into the scene
//! file — the same path a user's mouse and keyboard take.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use glam::Vec3;
use walkedit::app::{world_to_pixel, Viewport};
use walkedit::window::{start::start_pose, START_SIZE};
use walkedit_engine::database::load_path;
use walkedit_engine::progress::Silent;
use walkedit_engine::view::Camera;

const SCENE: &str = "\
storey ground 0 3
wall 0 0 6 0
wall 6 0 6 6
wall 6 6 0 6
wall 0 6 0 0
slab 0 0 6 6
box crate 0.6 0.6 1.5
instance crate1 crate translate 5.2 3 0
instance crate2 crate translate 1 1 0
";

/// Runs `xdotool` with `args`; its standard output.
fn xdotool(args: &[&str]) -> String {
    let out = Command::new("xdotool")
        .args(args)
        .output()
        .expect("xdotool runs (`apt-get install xdotool`; `cargo xtask setup` installs it)");
    assert!(
        out.status.success(),
        "xdotool {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).trim().to_owned()
}

/// The display's one keyboard and pointer: the tests of this file take turns at them.
static X_INPUT: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn pause(ms: u64) {
    std::thread::sleep(Duration::from_millis(ms));
}

/// A fresh folder holding `room.walk` with `text`, once the display is known to be there;
/// the folder and the scene's path.
fn scene_folder(tag: &str, text: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    assert!(
        std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty()),
        "DISPLAY is not set: the window needs an X server; run `cargo xtask test` or under Xvfb"
    );
    let dir = std::env::temp_dir().join(format!("walkedit-window-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("room.walk");
    std::fs::write(&scene, text).unwrap();
    (dir, scene)
}

/// The pixel of the start view of `db` where `p` appears, checked to lie well inside it.
fn start_pixel(db: &walkedit_engine::database::Loaded, p: Vec3) -> (f32, f32) {
    let pose = start_pose(db);
    let camera = Camera {
        eye: pose.eye,
        yaw_deg: pose.yaw_deg,
        pitch_deg: pose.pitch_deg,
        fov_y_deg: pose.fov_y_deg,
    };
    let viewport = Viewport::new(START_SIZE.0, START_SIZE.1);
    let [x, y] = world_to_pixel(&camera, viewport, p)
        .unwrap_or_else(|| panic!("{p} is not in front of the start pose {pose:?}"));
    assert!(
        x > 50.0 && x < START_SIZE.0 as f32 - 50.0 && y > 60.0 && y < START_SIZE.1 as f32 - 60.0,
        "{p} at ({x}, {y}) is not well inside the start view from {pose:?}"
    );
    (x, y)
}

/// The editor's window, found and focused once it shows.
fn focused_window() -> String {
    let window = xdotool(&["search", "--sync", "--onlyvisible", "--name", "^WalkEdit$"]);
    let window = window.lines().next().unwrap_or_default().to_owned();
    xdotool(&["windowfocus", "--sync", &window]);
    pause(1500);
    window
}

/// Waits (at most two minutes) for the editor to quit; its exit status and stderr.
fn wait_for_exit(mut child: std::process::Child) -> (std::process::ExitStatus, String) {
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "the window did not quit"
        );
        pause(200);
    };
    let out = child.wait_with_output().unwrap();
    (status, String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn shift_click_del_and_ctrl_s_through_the_window_write_the_deletion_back() {
    let _turn = X_INPUT
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let (dir, scene) = scene_folder("input", SCENE);
    // Where crate1's top appears from the window's start pose.
    let db = load_path(&scene, &mut Silent).unwrap().0;
    let target = db.instances[0].bounds.center();
    let (x, y) = start_pixel(&db, target);
    let child = Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .arg(&scene)
        .args(["--exit-after", "640"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("walkedit starts");
    let window = focused_window();
    let (x, y) = (format!("{}", x.round()), format!("{}", y.round()));
    xdotool(&["mousemove", "--window", &window, &x, &y]);
    pause(300);
    xdotool(&["keydown", "shift"]);
    pause(200);
    xdotool(&["click", "1"]);
    pause(200);
    xdotool(&["keyup", "shift"]);
    pause(500);
    xdotool(&["key", "Delete"]);
    pause(500);
    xdotool(&["key", "ctrl+s"]);
    let (status, stderr) = wait_for_exit(child);
    assert!(status.success(), "{stderr}");
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(
        !text.contains("instance crate1"),
        "crate1 is written out of the scene:\n{text}\n{stderr}"
    );
    assert!(
        text.contains("instance crate2 crate translate 1 1 0\n"),
        "{text}"
    );
    let journal = Path::new(&dir).join("room.walk.journal");
    assert!(!journal.exists(), "everything was saved: no journal left");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A room with one crate whose behaviour ends in the run-time plug-in's `pin`.
const PIN_SCENE: &str = "\
storey ground 0 3
wall 0 0 8 0
wall 8 0 8 8
wall 8 8 0 8
wall 0 8 0 0
slab 0 0 8 8
box crate 0.6 0.6 1
behave crate on-horizontal pin pseudo-gravity
instance crate1 crate translate 6.5 4 0
";

/// `pin` puts the object at x = `x` whatever the pointer does.
fn pin(x: f32) -> String {
    format!(
        "walkedit.association('pin', function(adp)\n  local p = adp.placement.position\n  \
         adp:translate(vector.create({x} - p.x, 0, 0))\nend)\n"
    )
}

/// Shift-drags with the left button from pixel `(x, y)` a few steps to the right.
fn shift_drag(window: &str, x: f32, y: f32) {
    let at = |dx: f32| (format!("{}", (x + dx).round()), format!("{}", y.round()));
    let (sx, sy) = at(0.0);
    xdotool(&["mousemove", "--window", window, &sx, &sy]);
    pause(300);
    xdotool(&["keydown", "shift"]);
    pause(200);
    xdotool(&["mousedown", "1"]);
    pause(200);
    for dx in [10.0, 20.0, 30.0] {
        let (mx, my) = at(dx);
        xdotool(&["mousemove", "--window", window, &mx, &my]);
        pause(150);
    }
    xdotool(&["mouseup", "1"]);
    pause(200);
    xdotool(&["keyup", "shift"]);
    pause(300);
}

#[test]
fn a_plugin_changed_on_disk_is_reloaded_and_the_next_drag_uses_it() {
    let _turn = X_INPUT
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let (dir, scene) = scene_folder("reload", PIN_SCENE);
    let plugin = dir.join("pin.luau");
    std::fs::write(&plugin, pin(6.0)).unwrap();
    let db = load_path(&scene, &mut Silent).unwrap().0;
    // The crate's top, where it starts and where version 1 pins it.
    let first = start_pixel(&db, Vec3::new(6.5, 4.0, 1.0));
    let second = start_pixel(&db, Vec3::new(6.0, 4.0, 1.0));
    let child = Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .arg(&scene)
        .args(["--plugin", plugin.to_str().unwrap(), "--exit-after", "1100"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("walkedit starts");
    let window = focused_window();
    shift_drag(&window, first.0, first.1);
    // Version 2, with a later modification time.
    std::fs::write(&plugin, pin(7.0)).unwrap();
    std::fs::File::options()
        .write(true)
        .open(&plugin)
        .unwrap()
        .set_modified(std::time::SystemTime::now() + Duration::from_secs(5))
        .unwrap();
    pause(1500);
    shift_drag(&window, second.0, second.1);
    xdotool(&["key", "ctrl+s"]);
    let (status, stderr) = wait_for_exit(child);
    assert!(status.success(), "{stderr}");
    assert!(stderr.contains("reloaded the plug-in"), "{stderr}");
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(
        text.contains("instance crate1 crate translate 7 "),
        "the second drag used version 2 (x = 7):\n{text}\n{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
