//! `walkedit replay`: a recorded session on the `room` preset, headless — deterministic state
//! hashes, states and frames (also across lavapipe thread counts), the selection it makes, and
//! bad sessions refused before anything runs or is written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A session: look at the desk corner, shift-click the chair, then walk and turn a little.
const SESSION: &str = r#"{ "version": 1,
  "viewport": { "width": 160, "height": 90 },
  "camera": { "eye": [3.0, 2.0, 1.7], "yaw_deg": 136, "pitch_deg": -22, "fov_y_deg": 60, "mode": "walk" },
  "frames": [
    { "events": [ { "pointer_world": [0.96, 3.51, 0.45] }, { "down": "left", "mods": ["shift"] } ] },
    { "events": [ { "up": "left", "mods": ["shift"] } ] },
    { "events": [ { "key": "Shift" } ] },
    { "repeat": 12, "events": [ { "walk": { "forward": 0.5, "turn_deg": 1.5 } } ] },
    { "events": [ { "command": "view.selection_wireframe" } ] }
  ] }"#;

/// A fresh folder under the system temp folder.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("walkedit-replay-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `walkedit replay --preset room SESSION` with outputs in `dir` (and `LP_NUM_THREADS`).
fn replay(dir: &Path, session: &Path, threads: Option<&str>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_walkedit"));
    command.args([
        "replay",
        "--preset",
        "room",
        session.to_str().unwrap(),
        "--state",
        dir.join("state.json").to_str().unwrap(),
        "--hashes",
        dir.join("hashes.txt").to_str().unwrap(),
        "--frames",
        dir.join("frames").to_str().unwrap(),
        "--every",
        "5",
    ]);
    if let Some(n) = threads {
        command.env("LP_NUM_THREADS", n);
    }
    command.output().expect("running walkedit")
}

/// The files of `dir/frames`, sorted, with their bytes.
fn frames(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir.join("frames"))
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn a_session_replays_identically_and_its_state_names_the_selection() {
    let dir = folder("twice");
    let session = dir.join("session.json");
    std::fs::write(&session, SESSION).unwrap();
    let (a, b) = (dir.join("a"), dir.join("b"));
    for (out, threads) in [(&a, Some("1")), (&b, Some("2"))] {
        std::fs::create_dir_all(out).unwrap();
        let output = replay(out, &session, threads);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{stderr}");
        assert!(
            String::from_utf8_lossy(&output.stdout).contains("replayed 16 frames"),
            "{}",
            String::from_utf8_lossy(&output.stdout)
        );
    }
    let read = |d: &Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    // One hash line per frame; both runs (one and two rasteriser threads) agree exactly.
    let hashes = read(&a, "hashes.txt");
    assert_eq!(hashes.lines().count(), 16, "{hashes}");
    assert_eq!(hashes, read(&b, "hashes.txt"));
    assert_eq!(read(&a, "state.json"), read(&b, "state.json"));
    let (fa, fb) = (frames(&a), frames(&b));
    let names: Vec<&str> = fa.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "frame-000001.png",
            "frame-000006.png",
            "frame-000011.png",
            "frame-000016.png"
        ]
    );
    assert!(fa == fb, "frames differ between LP_NUM_THREADS=1 and 2");
    // The walk of frame 3 changes the state; the empty frames repeated after it do not
    // (`repeat` runs the events once); the click selected the chair.
    let lines: Vec<&str> = hashes.lines().collect();
    let hash = |i: usize| lines[i].split(' ').nth(1);
    assert_ne!(hash(2), hash(3));
    assert_eq!(hash(3), hash(9));
    let state = read(&a, "state.json");
    assert!(
        state.contains(r#""selection": ["ground_office_chair1"]"#)
            || state.contains(r#""selection":["ground_office_chair1"]"#),
        "{state}"
    );
    assert!(
        state.contains(r#""frame": 16"#) || state.contains(r#""frame":16"#),
        "{state}"
    );
    let last = lines.last().unwrap().split(' ').nth(1).unwrap();
    assert!(
        state.contains(last),
        "the state's hash is not the last frame's: {last}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_session_is_refused_before_anything_runs() {
    let dir = folder("bad");
    let session = dir.join("session.json");
    let bad = SESSION.replace("view.selection_wireframe", "view.selection_sparkly");
    std::fs::write(&session, &bad).unwrap();
    let output = replay(&dir, &session, None);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    let line = bad
        .lines()
        .position(|l| l.contains("sparkly"))
        .map(|i| i + 1)
        .unwrap();
    assert!(
        stderr.contains(&format!("session.json:{line}:")),
        "no location in {stderr}"
    );
    assert!(stderr.contains("unknown command"), "{stderr}");
    for written in ["state.json", "hashes.txt", "frames"] {
        assert!(!dir.join(written).exists(), "{written} was written");
    }
    // Never over an input file.
    let output = Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .args(["replay", "--preset", "room"])
        .arg(&session)
        .arg("--state")
        .arg(&session)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&session).unwrap(), bad);
    std::fs::remove_dir_all(&dir).unwrap();
}
