//! The `save` session command writes the edits back into the scene's files during a replay,
//! exactly as Ctrl+S does in the window; reloading the scene gives the edited poses, and lines
//! the edit did not touch stay byte-for-byte.

use std::process::Command;

use walkedit_engine::database::load_path;
use walkedit_engine::progress::Silent;

const SCENE: &str = "\
# a crate and a cup
storey ground 0 3
slab 0 0 6 6
box crate 0.3 0.3 0.3
box cup 0.08 0.08 0.1
instance crate1 crate translate 2 2 0   # the crate
instance cup1 cup translate 4 4 0
";

#[test]
fn a_replayed_save_writes_the_edits_back_into_the_scene() {
    let dir = std::env::temp_dir().join(format!("walkedit-save-replay-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("room.walk");
    std::fs::write(&scene, SCENE).unwrap();
    let session = dir.join("edit.json");
    std::fs::write(
        &session,
        r#"{ "version": 1, "viewport": { "width": 320, "height": 180 },
  "camera": { "eye": [2, 0.5, 1.6], "yaw_deg": 90, "pitch_deg": -30, "fov_y_deg": 60, "mode": "fly" },
  "frames": [
    { "events": [ { "pointer_world": [2, 2, 0.3] }, { "down": "left", "mods": ["shift"] }, { "up": "left" } ] },
    { "events": [ { "command": "selection.offset=1,0.5,0" } ] },
    { "events": [ { "command": "save" } ] }
  ] }"#,
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .arg("replay")
        .arg(&scene)
        .arg(&session)
        .output()
        .expect("running walkedit replay");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("frame 3"), "the save is reported: {stderr}");
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(
        text.contains("instance cup1 cup translate 4 4 0\n"),
        "untouched: {text}"
    );
    assert!(
        text.starts_with("# a crate and a cup\nstorey ground 0 3\n"),
        "{text}"
    );
    assert!(text.contains("# the crate"), "the comment is kept: {text}");
    let db = load_path(&scene, &mut Silent)
        .expect("the saved scene loads")
        .0;
    let crate1 = db.instances.iter().find(|i| i.name == "crate1").unwrap();
    let p = crate1.placement.translation;
    assert!(
        (p.x - 3.0).abs() < 1e-5 && (p.y - 2.5).abs() < 1e-5 && p.z.abs() < 1e-5,
        "{p}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
