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

fn pause(ms: u64) {
    std::thread::sleep(Duration::from_millis(ms));
}

#[test]
fn shift_click_del_and_ctrl_s_through_the_window_write_the_deletion_back() {
    assert!(
        std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty()),
        "DISPLAY is not set: the window needs an X server; run `cargo xtask test` or under Xvfb"
    );
    let dir = std::env::temp_dir().join(format!("walkedit-window-input-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("room.walk");
    std::fs::write(&scene, SCENE).unwrap();
    // Where crate1's top appears from the window's start pose.
    let db = load_path(&scene, &mut Silent).unwrap().0;
    let pose = start_pose(&db);
    let camera = Camera {
        eye: pose.eye,
        yaw_deg: pose.yaw_deg,
        pitch_deg: pose.pitch_deg,
        fov_y_deg: pose.fov_y_deg,
    };
    let viewport = Viewport::new(START_SIZE.0, START_SIZE.1);
    let target = db.instances[0].bounds.center();
    let [x, y] = world_to_pixel(&camera, viewport, Vec3::new(target.x, target.y, target.z))
        .unwrap_or_else(|| panic!("crate1 is not in front of the start pose {pose:?}"));
    assert!(
        x > 50.0 && x < START_SIZE.0 as f32 - 50.0 && y > 60.0 && y < START_SIZE.1 as f32 - 60.0,
        "crate1 at ({x}, {y}) is not well inside the start view from {pose:?}"
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .arg(&scene)
        .args(["--exit-after", "640"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("walkedit starts");
    let window = xdotool(&["search", "--sync", "--onlyvisible", "--name", "^WalkEdit$"]);
    let window = window.lines().next().unwrap_or_default().to_owned();
    xdotool(&["windowfocus", "--sync", &window]);
    pause(1500);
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
    let stderr = String::from_utf8_lossy(&out.stderr);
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
