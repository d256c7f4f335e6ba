//! `walkedit generate` writes a building that `walkedit stats` loads back from disk with the same
//! counts as the in-memory preset.

use std::process::Command;

fn walkedit(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .args(args)
        .output()
        .expect("running walkedit")
}

fn counts(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON report");
    report["counts"].clone()
}

#[test]
fn generated_files_load_like_the_preset_in_memory() {
    let dir = std::env::temp_dir().join(format!("walkedit-generate-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for preset in ["storeys", "corner"] {
        let out_dir = dir.join(preset);
        let out = walkedit(&[
            "generate",
            "--preset",
            preset,
            "--out",
            out_dir.to_str().unwrap(),
            "--seed",
            "3",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        // Exactly one scene file at the top of the folder: `<preset>.walk`.
        let top: Vec<String> = std::fs::read_dir(&out_dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".walk"))
            .collect();
        assert_eq!(top, [format!("{preset}.walk")]);
        let root = out_dir.join(format!("{preset}.walk"));
        let from_disk = counts(&walkedit(&["stats", root.to_str().unwrap(), "--json"]));
        let in_memory = counts(&walkedit(&[
            "stats", "--preset", preset, "--seed", "3", "--json",
        ]));
        assert_eq!(from_disk, in_memory, "{preset}");
        assert!(from_disk["objects"].as_u64().unwrap() > 0);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_preset_is_refused() {
    let out = walkedit(&[
        "generate",
        "--preset",
        "castle",
        "--out",
        "/tmp/never-written",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("castle"));
    assert!(!std::path::Path::new("/tmp/never-written").exists());
}
