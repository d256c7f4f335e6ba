//! `walkedit stats`: counts and stage times of a scene, and clear errors for bad ones.

use std::path::PathBuf;
use std::process::Command;

fn scene_dir(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("walkedit-stats-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (path, text) in files {
        let path = dir.join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    dir
}

fn walkedit(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_walkedit"))
        .args(args)
        .output()
        .expect("running walkedit")
}

/// The names of the report's load stages, in order.
fn stage_names(report: &serde_json::Value) -> Vec<&str> {
    report["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect()
}

#[test]
fn stats_counts_objects_classes_and_triangles() {
    let dir = scene_dir(
        "ok",
        &[
            ("main.walk", "include \"things.walk\"\nbox crate 1 1 1\ninstance a crate\ninstance b crate translate 2 0 0\n"),
            ("things.walk", "cylinder can 0.1 0.3 sides=8\ninstance c can translate 0 3 0\n"),
        ],
    );
    let out = walkedit(&["stats", dir.join("main.walk").to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON report");
    assert_eq!(report["counts"]["objects"], 3);
    assert_eq!(report["counts"]["classes"], 2);
    // Two boxes of 12 triangles and one 8-sided cylinder of 32.
    assert_eq!(report["counts"]["object_triangles"], 2 * 12 + 32);
    // No floor plan: the scene gets a grid of cells.
    assert!(report["counts"]["cells"].as_u64().unwrap() >= 1, "{report}");
    let stages = stage_names(&report);
    assert!(
        stages.contains(&"parse scene") && stages.contains(&"classes"),
        "{stages:?}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn stats_builds_structure_and_cells_from_a_floor_plan() {
    let plan = "storey ground 0 3\nwall 0 0 6 0\nwall 6 0 6 4\nwall 6 4 0 4\nwall 0 4 0 0\n\
                door 2 0 3 0\nslab 0 0 6 4\nbox crate 1 1 1\ninstance a crate translate 3 2 0\n";
    let dir = scene_dir("plan", &[("main.walk", plan)]);
    let out = walkedit(&["stats", dir.join("main.walk").to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON report");
    assert_eq!(report["counts"]["storeys"], 1);
    assert!(
        report["counts"]["structure_triangles"].as_u64().unwrap() > 12,
        "{report}"
    );
    // The room and the outdoors, joined by the door.
    assert_eq!(report["counts"]["cells"], 2, "{report}");
    assert_eq!(report["counts"]["portals"], 1, "{report}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn crossing_walls_are_an_error_at_the_wall() {
    let plan = "storey ground 0 3\nwall 0 0 4 4\nwall 0 4 4 0\n";
    let dir = scene_dir("cross", &[("main.walk", plan)]);
    let out = walkedit(&["stats", dir.join("main.walk").to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("main.walk:3:1") || stderr.contains("main.walk:2:1"),
        "{stderr}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_bad_scene_exits_2_naming_file_line_and_column() {
    let dir = scene_dir(
        "bad",
        &[(
            "main.walk",
            "box crate 1 1 1\ninstance a crate translate 1 x 0\n",
        )],
    );
    let out = walkedit(&["stats", dir.join("main.walk").to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("main.walk:2:"), "{stderr}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_missing_obj_file_is_an_error_at_its_mesh_statement() {
    let dir = scene_dir(
        "noobj",
        &[("main.walk", "# models\n  mesh chair \"models/chair.obj\"\n")],
    );
    let out = walkedit(&["stats", dir.join("main.walk").to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("main.walk:2:3"), "{stderr}");
    assert!(stderr.contains("chair.obj"), "{stderr}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn stats_counts_the_entities_of_the_default_building() {
    let out = walkedit(&["stats", "--preset", "hall", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON report");
    let objects = report["counts"]["objects"].as_u64().unwrap();
    let entities = report["entities"].as_u64().unwrap();
    // One entity per object and per structure piece at least.
    assert!(entities >= 17_400, "{entities} entities");
    assert!(entities > objects, "{entities} entities, {objects} objects");
    assert!(report["archetypes"].as_u64().unwrap() >= 4, "{report}");
    let stages = stage_names(&report);
    assert!(stages.contains(&"entities"), "{stages:?}");
}
