//! Run-time plug-ins from the command line: `walkedit replay --plugin FILE` loads a plug-in
//! the scene does not name, `walkedit schedule` lists a scene plug-in's system with its file,
//! and a procedure name registered twice, a plug-in path leaving the root folder or a plug-in
//! that does not load are status 2 with a message naming the files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn walkedit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .args(args)
        .output()
        .expect("running walkedit")
}

/// A fresh folder with `files` (relative path, text) written into it.
fn folder(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("walkedit-plugin-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (rel, text) in files {
        let path = dir.join(rel);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, text).unwrap();
    }
    dir
}

const ROOM: &str = "storey ground 0 3\nslab 0 0 6 6\nbox crate 0.5 0.5 0.5\n\
                    behave crate on-horizontal lift pseudo-gravity\ninstance a crate translate 3 3 0\n";

/// `lift` raises the crate 1 m (pseudo-gravity then drops it again): it only has to exist.
const LIFT: &str =
    "walkedit.association('lift', function(adp) adp:translate(vector.create(0, 0, 1)) end)\n";

const SESSION: &str = r#"{ "version": 1, "viewport": { "width": 160, "height": 90 },
  "camera": { "eye": [3.0, 0.5, 1.6], "yaw_deg": 90, "pitch_deg": -20, "fov_y_deg": 60, "mode": "fly" },
  "frames": [
    { "events": [ { "pointer_world": [3.0, 2.75, 0.25] }, { "down": "left", "mods": ["shift"] } ] },
    { "events": [ { "pointer_world": [3.5, 2.75, 0.25] } ] },
    { "events": [ { "up": "left" } ] }
  ] }"#;

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn replay_loads_a_plugin_given_on_the_command_line() {
    let dir = folder(
        "replay",
        &[
            ("room.walk", ROOM),
            ("lift.luau", LIFT),
            ("session.json", SESSION),
        ],
    );
    let without = walkedit(&[
        "replay",
        path(&dir.join("room.walk")),
        path(&dir.join("session.json")),
    ]);
    assert_eq!(
        without.status.code(),
        Some(2),
        "`lift` is unknown without the plug-in"
    );
    let stderr = String::from_utf8_lossy(&without.stderr);
    assert!(
        stderr.contains("room.walk:4:1") && stderr.contains("lift"),
        "{stderr}"
    );

    let state = dir.join("state.json");
    let with = walkedit(&[
        "replay",
        path(&dir.join("room.walk")),
        path(&dir.join("session.json")),
        "--plugin",
        path(&dir.join("lift.luau")),
        "--state",
        path(&state),
    ]);
    assert!(
        with.status.success(),
        "{}",
        String::from_utf8_lossy(&with.stderr)
    );
    let json = std::fs::read_to_string(&state).unwrap();
    let at = json.find("\"position\": [").expect("a position") + 13;
    let xyz: Vec<f32> = json[at..json[at..].find(']').unwrap() + at]
        .split(',')
        .map(|v| v.trim().parse().unwrap())
        .collect();
    assert!(
        (xyz[0] - 3.5).abs() < 1e-4 && (xyz[1] - 3.0).abs() < 1e-4,
        "{json}"
    );
    assert!(
        xyz[2].abs() < 1e-4,
        "lifted by the plug-in, dropped by gravity: {json}"
    );
}

#[test]
fn schedule_lists_a_scene_plugins_system_with_its_file() {
    let system = "walkedit.system('tally', { after = 'sync_spatial', reads = { 'objects' } }, function(world) end)\n";
    let scene = format!("plugin \"checks/tally.luau\"\n{ROOM}");
    let dir = folder(
        "schedule",
        &[
            ("room.walk", &scene),
            ("checks/tally.luau", system),
            ("lift.luau", LIFT),
        ],
    );
    // The scene's behave line needs `lift`, which only --plugin gives: schedule has no
    // --plugin, so name the crate's behaviour with built-ins here.
    let scene = scene.replace(
        "on-horizontal lift pseudo-gravity",
        "on-horizontal pseudo-gravity",
    );
    std::fs::write(dir.join("room.walk"), scene).unwrap();
    let out = walkedit(&["schedule", path(&dir.join("room.walk"))]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8(out.stdout).unwrap();
    let row = table
        .lines()
        .find(|l| l.contains("| tally "))
        .unwrap_or_else(|| panic!("no row for the script's system:\n{table}"));
    assert!(row.contains("tally.luau"), "{row}");
    assert!(row.contains("WorldDb"), "{row}");
}

#[test]
fn a_name_registered_twice_and_bad_plugins_are_errors_naming_the_files() {
    let dir = folder(
        "clash",
        &[
            ("room.walk", &format!("plugin \"a/lift.luau\"\n{ROOM}")),
            ("a/lift.luau", LIFT),
            ("b/lift.luau", LIFT),
            (
                "gravity.luau",
                "walkedit.association('pseudo-gravity', function() end)\n",
            ),
            ("broken.luau", "walkedit.association('x', function()\n"),
            ("session.json", SESSION),
        ],
    );
    let run = |extra: &str| {
        walkedit(&[
            "replay",
            path(&dir.join("room.walk")),
            path(&dir.join("session.json")),
            "--plugin",
            extra,
        ])
    };
    let out = run(path(&dir.join("b/lift.luau")));
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("b/lift.luau")
            && stderr.contains("a/lift.luau")
            && stderr.contains("`lift`"),
        "{stderr}"
    );
    let out = run(path(&dir.join("gravity.luau")));
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("built-in"), "{stderr}");
    let out = run(path(&dir.join("broken.luau")));
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("broken.luau:2:"), "{stderr}");

    let escape = folder(
        "escape",
        &[
            ("scene/room.walk", "plugin \"../evil.luau\"\n"),
            ("evil.luau", LIFT),
        ],
    );
    let out = walkedit(&["schedule", path(&escape.join("scene/room.walk"))]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("room.walk:1:1") && stderr.contains("leaves the scene's root folder"),
        "{stderr}"
    );
}
