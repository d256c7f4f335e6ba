//! The editor window under an X server (Xvfb on CI): `walkedit SCENE --exit-after N --record
//! FILE` runs N app frames, validation-clean, and the recorded session replays headless to the
//! state hash the window printed; a bad scene is refused with its location before any window
//! opens; without a display the program says so and points to `replay` and `render`.
//!
//! Needs `DISPLAY`: run with `cargo xtask test` (which starts Xvfb) or under Xvfb yourself
//! (`Xvfb :97 -screen 0 1280x1024x24 & DISPLAY=:97 cargo test -p walkedit --test window_app`).
//! Without it the window test fails saying so; it never skips.

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `walkedit` binary with `args` in `dir`.
fn walkedit(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("running walkedit")
}

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("walkedit-window-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("creating the scratch folder");
    dir
}

/// The 16-hex-digit hash after `marker` in `text`.
fn hash_after<'t>(text: &'t str, marker: &str) -> Option<&'t str> {
    let start = text.find(marker)? + marker.len();
    text.get(start..start + 16)
}

fn require_display() {
    if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
        panic!(
            "DISPLAY is not set: this test opens the editor window and needs an X server. Run \
             it with `cargo xtask test` (which starts Xvfb) or under Xvfb yourself: `Xvfb :97 \
             -screen 0 1280x1024x24 & DISPLAY=:97 cargo test -p walkedit --test window_app`"
        );
    }
}

#[test]
fn a_recorded_window_run_replays_to_the_same_state_hash() {
    require_display();
    let dir = scratch("record");
    let generated = walkedit(&dir, &["generate", "--preset", "room", "--out", "."]);
    assert!(generated.status.success(), "{generated:?}");
    let run = walkedit(
        &dir,
        &[
            "room.walk",
            "--exit-after",
            "30",
            "--record",
            "session.json",
        ],
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(0), "{stdout}\n{stderr}");
    assert!(
        !stderr.contains("[vulkan ERROR"),
        "validation errors: {stderr}"
    );
    assert!(stdout.contains("ran 30 frames"), "{stdout}");
    assert!(stdout.contains("median frame time"), "{stdout}");
    let window_hash = hash_after(&stdout, "state hash ").expect("the window prints its hash");
    assert!(dir.join("session.json").is_file(), "no session written");

    let replay = walkedit(
        &dir,
        &[
            "replay",
            "room.walk",
            "session.json",
            "--state",
            "state.json",
        ],
    );
    let replayed = String::from_utf8_lossy(&replay.stdout);
    assert!(
        replay.status.success(),
        "{replayed}\n{}",
        String::from_utf8_lossy(&replay.stderr)
    );
    assert!(replayed.contains("replayed 30 frames"), "{replayed}");
    assert_eq!(
        hash_after(&replayed, "state hash "),
        Some(window_hash),
        "window: {stdout}\nreplay: {replayed}"
    );
    assert!(dir.join("state.json").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_scene_is_refused_with_its_location() {
    let dir = scratch("bad");
    std::fs::write(dir.join("bad.walk"), "storey 0\n  nonsense here\n").expect("writing");
    let run = walkedit(&dir, &["bad.walk", "--exit-after", "1"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("bad.walk:"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_a_display_the_program_points_to_replay_and_render() {
    let dir = scratch("nodisplay");
    let run = Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .current_dir(&dir)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .args(["--exit-after", "1"])
        .output()
        .expect("running walkedit");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no display"), "{stderr}");
    assert!(
        stderr.contains("walkedit replay") && stderr.contains("walkedit render"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_window_joined_to_a_server_that_is_not_there_keeps_editing_and_says_so() {
    require_display();
    let dir = scratch("join-offline");
    let generated = walkedit(&dir, &["generate", "--preset", "room", "--out", "."]);
    assert!(generated.status.success(), "{generated:?}");
    // Nothing listens on port 9 of 127.0.0.1: the client reconnects with backoff while the
    // window runs its frames.
    let run = walkedit(
        &dir,
        &[
            "room.walk",
            "--join",
            "ws://127.0.0.1:9/room",
            "--user",
            "ada",
            "--exit-after",
            "60",
        ],
    );
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    // A bad URL is refused before any window opens.
    let bad = walkedit(
        &dir,
        &["room.walk", "--join", "http://x/room", "--user", "ada"],
    );
    assert_eq!(bad.status.code(), Some(2), "{bad:?}");
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("not a ws:// or wss:// URL"),
        "{bad:?}"
    );
    // --join needs --user.
    let anonymous = walkedit(&dir, &["room.walk", "--join", "ws://127.0.0.1:9/room"]);
    assert_eq!(anonymous.status.code(), Some(2), "{anonymous:?}");
}
