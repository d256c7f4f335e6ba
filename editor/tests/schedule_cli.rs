//! `walkedit schedule`: the frame schedule as a table, the bundled plug-in's system marked
//! with its plug-in after the core systems it follows; `--help`; a bad scene is status 2.

use std::path::PathBuf;
use std::process::Command;

fn walkedit(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .args(args)
        .output()
        .expect("running walkedit")
}

fn scene(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("walkedit-schedule-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scene.walk");
    std::fs::write(&path, text).unwrap();
    path
}

/// The cells of a table row, trimmed.
fn cells(row: &str) -> Vec<&str> {
    row.trim_matches('|').split('|').map(str::trim).collect()
}

#[test]
fn the_table_lists_the_plugin_system_after_associate_with_its_plugin() {
    let path = scene("ok", "box crate 1 1 1\ninstance a crate\n");
    let out = walkedit(&["schedule", path.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let table = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(
        cells(lines[0]),
        ["#", "system", "reads", "writes", "added by"],
        "{table}"
    );
    let rows: Vec<Vec<&str>> = lines[2..].iter().map(|l| cells(l)).collect();
    let position = |name: &str| {
        rows.iter()
            .position(|r| r[1] == name)
            .unwrap_or_else(|| panic!("no row {name}:\n{table}"))
    };
    let (associate, sync, check) = (
        position("associate"),
        position("sync_spatial"),
        position("door_clearance"),
    );
    assert!(check > associate, "{table}");
    assert_eq!(check, sync + 1, "right after sync_spatial:\n{table}");
    let row = &rows[check];
    assert_eq!(row[4], "offset-from-wall", "{table}");
    assert!(
        row[2].contains("res WorldDb") && row[2].contains("res PlacementEpoch"),
        "{table}"
    );
    assert!(row[3].contains("res Warnings"), "{table}");
    assert_eq!(rows[associate][4], "-", "core systems have no plug-in");
    assert!(rows[0][1] == "input" && rows[0][3].contains("res InputFrame"));
    std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
}

#[test]
fn help_describes_the_subcommand() {
    let out = walkedit(&["schedule", "--help"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("schedule") && text.contains("--preset"),
        "{text}"
    );
    let out = walkedit(&["--help"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("schedule"));
}

#[test]
fn a_bad_scene_is_status_2_naming_its_line() {
    let path = scene("bad", "box crate 1 1\n");
    let out = walkedit(&["schedule", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("scene.walk:1:"), "{stderr}");
    std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
}
