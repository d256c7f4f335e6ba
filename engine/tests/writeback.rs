//! Writeback into the scene files (thesis §3.6–3.7): edits written into a scene of three files
//! in a temporary folder and read back; consolidation's property test; the failure cases
//! (a failed write part way, a file changed on disk) and the files left alone.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use glam::{Affine3A, Quat, Vec3};
use proptest::prelude::*;
use walkedit_engine::database::{load_path, Loaded};
use walkedit_engine::progress::Silent;
use walkedit_engine::scene::consolidate::{
    compose, consolidate, consolidate_exact, placements_match,
};
use walkedit_engine::scene::write::instance_line;
use walkedit_engine::scene::writeback::{
    write_back, write_back_with, Disk, InstanceChange, InstanceCopy, SceneFiles, WritebackError,
    WritebackOptions,
};
use walkedit_engine::scene::{parse_file, Axis, FileId, InstanceDef, SourcePos, TransformOp};

const MAIN: &str = "\
# The main file: classes, an include and four objects.
box desk 1.6 0.8 0.75
box chair 0.5 0.5 0.9
include \"rooms/a.walk\"
include \"rooms/b.walk\"

instance desk1 desk translate 1 1 0   # by the window
instance chair1 chair rotate z 90 translate 2 1 0
  instance lamp1 chair scale 0.5 translate 3 3 0
instance spare chair translate 5 5 0
";

const ROOM_A: &str = "\
box shelf 1 0.4 2\r
# hand-made, with redundant turns\r
\tinstance shelf1 shelf rotate z 45 translate 0 4 0 rotate z 10 # kept\r
instance shelf2 shelf translate 6 0 0\r
instance desk2 desk mirror y translate 8 0 0\r
";

const ROOM_B: &str = "\
# Nothing here changes.
box lamp 0.3 0.3 1.5
instance lamp2 lamp translate 9 9 0
";

/// A fresh folder holding the three files; returns the root file's path.
fn scene_folder(test: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("walkedit-writeback-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("rooms")).unwrap();
    std::fs::write(dir.join("main.walk"), MAIN).unwrap();
    std::fs::write(dir.join("rooms/a.walk"), ROOM_A).unwrap();
    std::fs::write(dir.join("rooms/b.walk"), ROOM_B).unwrap();
    dir.join("main.walk")
}

fn load(path: &Path) -> Loaded {
    load_path(path, &mut Silent).expect("the scene loads").0
}

fn index(db: &Loaded, name: &str) -> usize {
    db.instances
        .iter()
        .position(|i| i.name == name)
        .unwrap_or_else(|| panic!("no instance {name}"))
}

fn class_name(db: &Loaded, i: usize) -> String {
    db.classes[db.instances[i].class].name.clone()
}

/// The change for instance `name`: its statement and `copies` as (name, placement).
fn change(db: &Loaded, name: &str, copies: &[(&str, Affine3A)]) -> InstanceChange {
    let i = index(db, name);
    InstanceChange {
        statement: Some(db.instances[i].at),
        copies: copies
            .iter()
            .map(|(n, p)| InstanceCopy {
                name: (*n).to_string(),
                class: class_name(db, i),
                placement: *p,
                joints: Vec::new(),
            })
            .collect(),
    }
}

/// Instance `name` turned about its own origin and moved by `by`.
fn moved(db: &Loaded, name: &str, by: Vec3, turn_deg: f32) -> Affine3A {
    Affine3A::from_translation(by)
        * db.instances[index(db, name)].placement
        * Affine3A::from_rotation_z(turn_deg.to_radians())
}

/// The session's edits: move three objects, rename one, copy one, delete one.
fn edits(db: &Loaded) -> (Vec<InstanceChange>, BTreeMap<String, Affine3A>) {
    let desk1 = moved(db, "desk1", Vec3::new(0.5, -0.25, 0.0), 30.0);
    let chair1 = moved(db, "chair1", Vec3::new(-1.0, 2.0, 0.0), -90.0);
    let shelf1 = moved(db, "shelf1", Vec3::new(0.0, 0.0, 0.75), 12.5);
    let shelf2 = db.instances[index(db, "shelf2")].placement;
    let desk2 = db.instances[index(db, "desk2")].placement;
    let desk2_copy = Affine3A::from_translation(Vec3::new(0.0, 3.0, 0.0)) * desk2;
    let changes = vec![
        change(db, "desk1", &[("desk1", desk1)]),
        change(db, "chair1", &[("chair1", chair1)]),
        change(db, "shelf1", &[("shelf1", shelf1)]),
        change(db, "shelf2", &[("bookcase", shelf2)]),
        change(db, "desk2", &[("desk2", desk2), ("desk2.copy", desk2_copy)]),
        change(db, "spare", &[]),
        // Untouched objects may come too: their lines stay as they are.
        change(
            db,
            "lamp1",
            &[("lamp1", db.instances[index(db, "lamp1")].placement)],
        ),
    ];
    let mut expected: BTreeMap<String, Affine3A> = db
        .instances
        .iter()
        .map(|i| (i.name.clone(), i.placement))
        .collect();
    expected.remove("spare");
    expected.remove("shelf2");
    expected.insert("desk1".into(), desk1);
    expected.insert("chair1".into(), chair1);
    expected.insert("shelf1".into(), shelf1);
    expected.insert("bookcase".into(), shelf2);
    expected.insert("desk2.copy".into(), desk2_copy);
    (changes, expected)
}

/// Every instance of `db` is in `expected` at the same pose within 1e-5, and none is missing.
fn assert_poses(db: &Loaded, expected: &BTreeMap<String, Affine3A>) {
    assert_eq!(db.instances.len(), expected.len(), "instance count");
    for i in &db.instances {
        let want = expected
            .get(&i.name)
            .unwrap_or_else(|| panic!("unexpected instance {}", i.name));
        assert!(
            placements_match(&i.placement, want, 1e-5),
            "{}: {:?} vs {:?}",
            i.name,
            i.placement,
            want
        );
    }
}

fn lines(text: &str) -> Vec<&str> {
    text.split_inclusive('\n').collect()
}

fn mtime(path: &Path) -> SystemTime {
    std::fs::metadata(path).unwrap().modified().unwrap()
}

#[test]
fn a_round_trip_keeps_poses_names_counts_comments_and_untouched_lines() {
    let root = scene_folder("round-trip");
    let dir = root.parent().unwrap().to_path_buf();
    let db = load(&root);
    let b_time = mtime(&dir.join("rooms/b.walk"));
    let (changes, expected) = edits(&db);
    let report = write_back(&db.scene, &changes, &WritebackOptions::default()).unwrap();
    assert_eq!(
        report.files_written,
        vec![
            db.scene.files[0].path.clone(),
            db.scene.files[1].path.clone()
        ]
    );
    assert_eq!((report.replaced, report.added, report.removed), (5, 1, 1));

    let again = load(&root);
    assert_poses(&again, &expected);
    assert_eq!(again.classes.len(), db.classes.len());

    // Untouched lines are byte for byte; the comments stay, the deleted line goes.
    let main = std::fs::read_to_string(&root).unwrap();
    let old = lines(MAIN);
    let new = lines(&main);
    assert_eq!(new.len(), old.len() - 1, "{main}");
    assert_eq!(new[..6], old[..6]);
    assert_eq!(new[8], old[8], "lamp1's line is untouched");
    assert_eq!(new[7], "instance chair1 chair translate 1 3 0\n");
    assert!(new[6].starts_with("instance desk1 desk "), "{}", new[6]);
    assert!(new[6].ends_with("   # by the window\n"), "{}", new[6]);
    assert!(
        new[6].contains("rotate z 30 translate 1.5 0.75 0"),
        "{}",
        new[6]
    );
    assert!(!main.contains("spare"));

    let a = std::fs::read_to_string(dir.join("rooms/a.walk")).unwrap();
    let (old, new) = (lines(ROOM_A), lines(&a));
    assert_eq!(new.len(), old.len() + 1, "{a}");
    assert_eq!(new[..2], old[..2]);
    assert!(
        new[2].starts_with("\tinstance shelf1 shelf rotate z 67.5 translate "),
        "{}",
        new[2]
    );
    assert!(new[2].ends_with(" # kept\r\n"), "{:?}", new[2]);
    assert!(
        new[3].starts_with("instance bookcase shelf translate 6 0 0\r\n"),
        "{}",
        new[3]
    );
    assert!(
        new[4].starts_with("instance desk2 desk mirror x rotate z 180 translate 8 0 0\r\n"),
        "{:?}",
        new[4]
    );
    assert!(
        new[5].starts_with("instance desk2.copy desk "),
        "{}",
        new[5]
    );

    // The file without changes was not touched.
    assert_eq!(
        std::fs::read_to_string(dir.join("rooms/b.walk")).unwrap(),
        ROOM_B
    );
    assert_eq!(mtime(&dir.join("rooms/b.walk")), b_time);
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_consolidation_the_motion_is_appended_and_reloads_to_the_same_poses() {
    let root = scene_folder("append");
    let db = load(&root);
    let (changes, expected) = edits(&db);
    let options = WritebackOptions {
        consolidate: false,
        ..WritebackOptions::default()
    };
    write_back(&db.scene, &changes, &options).unwrap();
    let again = load(&root);
    assert_poses(&again, &expected);
    let a = std::fs::read_to_string(root.parent().unwrap().join("rooms/a.walk")).unwrap();
    let shelf1 = a.lines().find(|l| l.contains("shelf1")).unwrap();
    assert!(
        shelf1.starts_with(
            "\tinstance shelf1 shelf rotate z 45 translate 0 4 0 rotate z 10 rotate z 12.5 translate "
        ),
        "{shelf1}"
    );
    let bookcase = a.lines().find(|l| l.contains("bookcase")).unwrap();
    assert_eq!(bookcase, "instance bookcase shelf translate 6 0 0");
    let _ = std::fs::remove_dir_all(root.parent().unwrap());
}

#[test]
fn saving_again_from_the_same_load_rewrites_from_the_loaded_text() {
    let root = scene_folder("again");
    let db = load(&root);
    let (changes, _) = edits(&db);
    let first = write_back(&db.scene, &changes, &WritebackOptions::default()).unwrap();
    // Without the first save's texts the disk looks edited by someone else.
    let stale = write_back(&db.scene, &changes[..1], &WritebackOptions::default()).unwrap_err();
    assert!(
        matches!(stale, WritebackError::ChangedOnDisk { .. }),
        "{stale}"
    );
    // With them, a second save of only the first change undoes the others.
    let options = WritebackOptions {
        written_before: first.texts.clone(),
        ..WritebackOptions::default()
    };
    let second = write_back(&db.scene, &changes[..1], &options).unwrap();
    assert_eq!(second.files_written.len(), 2);
    assert_eq!(
        std::fs::read_to_string(root.parent().unwrap().join("rooms/a.walk")).unwrap(),
        ROOM_A
    );
    let again = load(&root);
    assert_eq!(again.instances.len(), db.instances.len());
    assert!(again.instances.iter().any(|i| i.name == "spare"));
    let _ = std::fs::remove_dir_all(root.parent().unwrap());
}

/// The disk, except that the second file fails: while staging it, or when swapping it in.
struct FailSecond {
    at_stage: bool,
    commits: usize,
    disk: Disk,
}

impl FailSecond {
    fn new(at_stage: bool) -> Self {
        Self {
            at_stage,
            commits: 0,
            disk: Disk::default(),
        }
    }
}

impl SceneFiles for FailSecond {
    fn read(&mut self, path: &Path) -> io::Result<String> {
        self.disk.read(path)
    }

    fn stage(&mut self, files: &[(&Path, &[u8])]) -> Result<(), (usize, io::Error)> {
        assert_eq!(files.len(), 2, "the edits touch two files");
        if self.at_stage {
            // The first is staged, then the second fails.
            self.disk.stage(&files[..1])?;
            return Err((
                1,
                io::Error::new(io::ErrorKind::StorageFull, "no space left"),
            ));
        }
        self.disk.stage(files)
    }

    fn commit(&mut self, path: &Path) -> io::Result<()> {
        self.commits += 1;
        if self.commits == 2 {
            return Err(io::Error::new(io::ErrorKind::PermissionDenied, "read-only"));
        }
        self.disk.commit(path)
    }

    fn discard(&mut self) {
        self.disk.discard();
    }

    fn finish(&mut self) {
        self.disk.finish();
    }
}

fn temporaries(dir: &Path) -> Vec<std::ffi::OsString> {
    std::fs::read_dir(dir)
        .unwrap()
        .chain(std::fs::read_dir(dir.join("rooms")).unwrap())
        .map(|e| e.unwrap().file_name())
        .filter(|n| n.to_string_lossy().ends_with(".tmp"))
        .collect()
}

#[test]
fn a_failure_while_staging_the_second_file_leaves_both_old() {
    let root = scene_folder("fail-stage");
    let dir = root.parent().unwrap().to_path_buf();
    let db = load(&root);
    let (changes, _) = edits(&db);
    let e = write_back_with(
        &db.scene,
        &changes,
        &WritebackOptions::default(),
        &mut FailSecond::new(true),
    )
    .unwrap_err();
    match &e {
        WritebackError::Unwritable { file, written, .. } => {
            assert_eq!(*file, db.scene.files[1].path);
            assert!(written.is_empty());
        }
        other => panic!("expected a write failure, got {other}"),
    }
    assert!(e.to_string().contains("a.walk"), "{e}");
    assert_eq!(std::fs::read_to_string(&root).unwrap(), MAIN);
    assert_eq!(
        std::fs::read_to_string(dir.join("rooms/a.walk")).unwrap(),
        ROOM_A
    );
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failure_between_two_files_leaves_each_whole() {
    let root = scene_folder("fail");
    let dir = root.parent().unwrap().to_path_buf();
    let db = load(&root);
    let (changes, _) = edits(&db);
    let e = write_back_with(
        &db.scene,
        &changes,
        &WritebackOptions::default(),
        &mut FailSecond::new(false),
    )
    .unwrap_err();
    match &e {
        WritebackError::Unwritable { file, written, .. } => {
            assert_eq!(*file, db.scene.files[1].path);
            assert_eq!(*written, vec![db.scene.files[0].path.clone()]);
        }
        other => panic!("expected a write failure, got {other}"),
    }
    assert!(e.to_string().contains("a.walk"), "{e}");
    // The root file is whole and new, the room file whole and old; the scene still loads.
    let main = std::fs::read_to_string(&root).unwrap();
    assert_ne!(main, MAIN);
    assert!(!main.contains("spare"), "{main}");
    assert_eq!(
        std::fs::read_to_string(dir.join("rooms/a.walk")).unwrap(),
        ROOM_A
    );
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    let again = load(&root);
    assert_eq!(again.instances.len(), db.instances.len() - 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_file_edited_on_disk_since_load_is_refused_and_nothing_is_written() {
    let root = scene_folder("stale");
    let dir = root.parent().unwrap().to_path_buf();
    let db = load(&root);
    let main_time = mtime(&root);
    let edited = format!("{ROOM_A}# edited by hand meanwhile\n");
    std::fs::write(dir.join("rooms/a.walk"), &edited).unwrap();
    let (changes, _) = edits(&db);
    let e = write_back(&db.scene, &changes, &WritebackOptions::default()).unwrap_err();
    assert!(
        matches!(&e, WritebackError::ChangedOnDisk { file } if file.ends_with("rooms/a.walk")),
        "{e}"
    );
    assert!(e.to_string().contains("a.walk"), "{e}");
    assert_eq!(std::fs::read_to_string(&root).unwrap(), MAIN);
    assert_eq!(mtime(&root), main_time);
    assert_eq!(
        std::fs::read_to_string(dir.join("rooms/a.walk")).unwrap(),
        edited
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unchanged_objects_write_nothing_and_new_objects_go_to_the_root_file() {
    let root = scene_folder("untouched");
    let dir = root.parent().unwrap().to_path_buf();
    let db = load(&root);
    let times: Vec<SystemTime> = ["main.walk", "rooms/a.walk", "rooms/b.walk"]
        .iter()
        .map(|f| mtime(&dir.join(f)))
        .collect();
    let same: Vec<InstanceChange> = db
        .instances
        .iter()
        .map(|i| change(&db, &i.name, &[(&i.name, i.placement)]))
        .collect();
    let report = write_back(&db.scene, &same, &WritebackOptions::default()).unwrap();
    assert!(report.files_written.is_empty());
    assert_eq!((report.replaced, report.added, report.removed), (0, 0, 0));
    for (f, t) in ["main.walk", "rooms/a.walk", "rooms/b.walk"]
        .iter()
        .zip(&times)
    {
        assert_eq!(mtime(&dir.join(f)), *t, "{f} was touched");
    }

    let new = InstanceChange {
        statement: None,
        copies: vec![InstanceCopy {
            name: "visitor".into(),
            class: "lamp".into(),
            placement: Affine3A::from_translation(Vec3::new(1.0, 2.0, 0.0)),
            joints: Vec::new(),
        }],
    };
    let report = write_back(&db.scene, &[new], &WritebackOptions::default()).unwrap();
    assert_eq!(report.files_written, vec![db.scene.files[0].path.clone()]);
    assert_eq!(report.added, 1);
    let main = std::fs::read_to_string(&root).unwrap();
    assert_eq!(
        main,
        format!("{MAIN}instance visitor lamp translate 1 2 0\n")
    );
    assert_eq!(mtime(&dir.join("rooms/b.walk")), times[2]);
    let again = load(&root);
    assert_eq!(again.instances.len(), db.instances.len() + 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_changes_are_typed_errors_and_write_nothing() {
    let root = scene_folder("bad");
    let dir = root.parent().unwrap().to_path_buf();
    let db = load(&root);
    let p = db.instances[0].placement;
    let renamed_onto = change(&db, "desk1", &[("lamp2", p)]);
    let e = write_back(&db.scene, &[renamed_onto], &WritebackOptions::default()).unwrap_err();
    assert!(
        matches!(&e, WritebackError::DuplicateName { name } if name == "lamp2"),
        "{e}"
    );
    let spaced = change(&db, "desk1", &[("a desk", p)]);
    let e = write_back(&db.scene, &[spaced], &WritebackOptions::default()).unwrap_err();
    assert!(matches!(e, WritebackError::BadName { .. }), "{e}");
    let mut classless = change(&db, "desk1", &[("desk1", p)]);
    classless.copies[0].class = "sofa".into();
    let e = write_back(&db.scene, &[classless], &WritebackOptions::default()).unwrap_err();
    assert!(matches!(e, WritebackError::UnknownClass { .. }), "{e}");
    let nowhere = InstanceChange {
        statement: Some(SourcePos {
            file: FileId(0),
            line: 2,
            column: 1,
        }),
        copies: Vec::new(),
    };
    let e = write_back(&db.scene, &[nowhere], &WritebackOptions::default()).unwrap_err();
    assert!(e.to_string().starts_with("main.walk:2:1: "), "{e}");
    assert_eq!(std::fs::read_to_string(&root).unwrap(), MAIN);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A placement from the family consolidation writes: translate · rotate · scale · mirror.
fn placement(t: [f32; 3], q: [f32; 4], s: [f32; 3], mirror: u8) -> Affine3A {
    let q = Quat::from_xyzw(q[0], q[1], q[2], q[3]).normalize();
    let m = match mirror {
        1 => Vec3::new(-1.0, 1.0, 1.0),
        2 => Vec3::new(1.0, -1.0, 1.0),
        3 => Vec3::new(1.0, 1.0, -1.0),
        _ => Vec3::ONE,
    };
    Affine3A::from_scale_rotation_translation(Vec3::from(s) * m, q, Vec3::from(t))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn consolidated_operations_rebuild_the_placement_and_parse_back(
        t in prop::array::uniform3(-2000.0f32..2000.0),
        q in prop::array::uniform4(-1.0f32..1.0),
        s in prop::array::uniform3(0.2f32..5.0),
        uniform in any::<bool>(),
        mirror in 0u8..4,
    ) {
        prop_assume!(q.iter().map(|v| v * v).sum::<f32>() > 0.01);
        let s = if uniform { [s[0]; 3] } else { s };
        let p = placement(t, q, s, mirror);
        let ops = consolidate_exact(&p);
        prop_assert!(ops.is_some(), "{:?}", consolidate(&p));
        let ops = ops.unwrap_or_default();
        prop_assert!(placements_match(&compose(&ops), &p, 1e-5), "{ops:?}");
        // At most one mirror, one scale, one translation, one rotation per axis.
        let count = |f: fn(&TransformOp) -> bool| ops.iter().filter(|o| f(o)).count();
        prop_assert!(count(|o| matches!(o, TransformOp::Mirror(_))) <= 1);
        prop_assert!(count(|o| matches!(o, TransformOp::Scale(_))) <= 1);
        prop_assert!(count(|o| matches!(o, TransformOp::Translate(_))) <= 1);
        for axis in [Axis::X, Axis::Y, Axis::Z] {
            let turns = ops
                .iter()
                .filter(|o| matches!(o, TransformOp::Rotate(a, _) if *a == axis))
                .count();
            prop_assert!(turns <= 1, "{ops:?}");
        }
        let one_factor = ops
            .iter()
            .all(|o| !matches!(o, TransformOp::Scale(v) if v.x != v.y || v.y != v.z));
        prop_assert!(one_factor || !uniform, "{ops:?}");
        let def = InstanceDef {
            name: "x".into(),
            class: "c".into(),
            ops,
            joints: Vec::new(),
            at: SourcePos { file: FileId(0), line: 1, column: 1 },
        };
        let line = instance_line(&def);
        let parsed = parse_file(&format!("{line}\n"), FileId(0), "p.walk");
        prop_assert!(parsed.is_ok(), "{line}");
        let parsed = parsed.map(|f| f.ast.instances).unwrap_or_default();
        prop_assert_eq!(parsed.len(), 1);
        prop_assert!(placements_match(&parsed[0].placement(), &p, 1e-5), "{line}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn consolidation_holds_near_gimbal_lock(
        alpha in -180.0f32..180.0,
        gamma in -180.0f32..180.0,
        off in -0.01f32..0.01,
        up in any::<bool>(),
        t in prop::array::uniform3(-50.0f32..50.0),
    ) {
        let beta = if up { 90.0 + off } else { -90.0 + off };
        let p = Affine3A::from_translation(Vec3::from(t))
            * Affine3A::from_rotation_z(gamma.to_radians())
            * Affine3A::from_rotation_y(beta.to_radians())
            * Affine3A::from_rotation_x(alpha.to_radians());
        let ops = consolidate_exact(&p);
        prop_assert!(ops.is_some(), "{:?}", consolidate(&p));
    }
}

#[test]
fn the_documented_example_holds() {
    let dir = std::env::temp_dir().join(format!("walkedit-writeback-doc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let root = dir.join("doc.walk");
    let head = "box desk 1.6 0.8 0.75\nbox chair 0.5 0.5 0.9\n";
    std::fs::write(
        &root,
        format!(
            "{head}instance desk1 desk rotate z 90 translate 2 2 0 rotate z 10   # by the window\n\
             instance chair1 chair rotate z 180 translate 2 1.4 0\n"
        ),
    )
    .unwrap();
    let db = load(&root);
    let desk = Affine3A::from_translation(Vec3::new(2.5, 2.0, 0.0))
        * Affine3A::from_rotation_z(100f32.to_radians());
    let chair = db.instances[index(&db, "chair1")].placement;
    let copy = Affine3A::from_translation(Vec3::X) * chair;
    let changes = [
        change(&db, "desk1", &[("desk1", desk)]),
        change(&db, "chair1", &[("chair1", chair), ("chair1.2", copy)]),
    ];
    write_back(&db.scene, &changes, &WritebackOptions::default()).unwrap();
    assert_eq!(
        std::fs::read_to_string(&root).unwrap(),
        format!(
            "{head}instance desk1 desk rotate z 100 translate 2.5 2 0   # by the window\n\
             instance chair1 chair rotate z 180 translate 2 1.4 0\n\
             instance chair1.2 chair rotate z 180 translate 3 1.4 0\n"
        )
    );
    let _ = std::fs::remove_dir_all(&dir);
}
