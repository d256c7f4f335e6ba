//! Includes: statements merged in place, files numbered in load order, paths resolved against
//! the declaring file, on real files in a temporary folder and on an in-memory file system.

use std::collections::BTreeMap;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use walkedit_engine::scene::{
    load_scene, load_scene_with, ClassSource, FileId, SourceFile, SourcePos,
};

/// A fresh folder under the system's temporary folder, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "walkedit-scene-{tag}-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    fn write(&self, rel: &str, text: &str) -> PathBuf {
        let path = self.0.join(rel);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(&path, text).unwrap();
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

const MAIN: &str = "\
# the root
box desk 1 1 1
include \"rooms/office.walk\"
instance d1 desk
include \"lobby.walk\"
instance last chair
";
const OFFICE: &str = "\
storey ground 0 3
wall 0 0 5 0
include \"furniture/chairs.walk\"
wall 5 0 5 5
instance d2 desk
";
const CHAIRS: &str = "mesh chair \"../../models/chair.obj\" up=y\nbehave chair on-horizontal\n";
const LOBBY: &str = "storey first 3 3\nslab 0 0 5 5\nmesh plant \"plant.obj\"\n";

fn check_merged(scene: &walkedit_engine::scene::Scene, root: &Path) {
    let displays: Vec<&str> = scene.files.iter().map(|f| f.display.as_str()).collect();
    assert_eq!(
        displays,
        [
            "main.walk",
            "rooms/office.walk",
            "rooms/furniture/chairs.walk",
            "lobby.walk"
        ]
    );
    let pos = |file, line, column| SourcePos {
        file: FileId(file),
        line,
        column,
    };
    let from: Vec<Option<SourcePos>> = scene.files.iter().map(|f| f.included_from).collect();
    assert_eq!(
        from,
        [
            None,
            Some(pos(0, 3, 1)),
            Some(pos(1, 3, 1)),
            Some(pos(0, 5, 1))
        ]
    );
    assert_eq!(scene.root_dir, root);
    assert_eq!(
        scene.files[2].path,
        root.join("rooms/furniture/chairs.walk")
    );

    let ast = &scene.ast;
    // Included statements take the place of their include line.
    let classes: Vec<(&str, FileId)> = ast
        .classes
        .iter()
        .map(|c| (c.name.as_str(), c.at.file))
        .collect();
    assert_eq!(
        classes,
        [
            ("desk", FileId(0)),
            ("chair", FileId(2)),
            ("plant", FileId(3))
        ]
    );
    let instances: Vec<&str> = ast.instances.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(instances, ["d2", "d1", "last"]);
    // The second wall follows its own file's storey, across the include.
    let storeys: Vec<(&str, usize, usize)> = ast
        .storeys
        .iter()
        .map(|s| (s.name.as_str(), s.walls.len(), s.slabs.len()))
        .collect();
    assert_eq!(storeys, [("ground", 2, 0), ("first", 0, 1)]);
    assert_eq!(ast.storeys[0].walls[1].at, pos(1, 4, 1));
    // Mesh paths are resolved against the declaring file's folder.
    let ClassSource::Mesh { path, .. } = &ast.classes[1].source else {
        panic!("chair is a mesh")
    };
    assert_eq!(path, &root.join("models/chair.obj"));
    let ClassSource::Mesh { path, .. } = &ast.classes[2].source else {
        panic!("plant is a mesh")
    };
    assert_eq!(path, &root.join("plant.obj"));
    assert_eq!(ast.behaviors.len(), 1);
    assert!(ast.warnings.is_empty());
}

#[test]
fn includes_on_real_files() {
    let tmp = TempDir::new("real");
    let main = tmp.write("main.walk", MAIN);
    tmp.write("rooms/office.walk", OFFICE);
    tmp.write("rooms/furniture/chairs.walk", CHAIRS);
    tmp.write("lobby.walk", LOBBY);
    let root = fs::canonicalize(&tmp.0).unwrap();
    let scene = load_scene(&main).unwrap_or_else(|e| panic!("{e}"));
    check_merged(&scene, &root);
    // The same through a path with `.` and `..` in it.
    let odd = tmp.0.join("rooms/../././main.walk");
    let again = load_scene(&odd).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(again, scene);
}

#[test]
fn includes_in_memory() {
    let files: BTreeMap<PathBuf, &str> = [
        ("main.walk", MAIN),
        ("rooms/office.walk", OFFICE),
        ("rooms/furniture/chairs.walk", CHAIRS),
        ("lobby.walk", LOBBY),
    ]
    .into_iter()
    .map(|(p, t)| (Path::new("/mem/scene").join(p), t))
    .collect();
    let mut opened = Vec::new();
    let mut read = |p: &Path| {
        opened.push(p.to_path_buf());
        files
            .get(p)
            .map(|t| (*t).to_string())
            .ok_or_else(|| io::Error::from(io::ErrorKind::NotFound))
    };
    let scene = load_scene_with(Path::new("/mem/scene/main.walk"), &mut read)
        .unwrap_or_else(|e| panic!("{e}"));
    check_merged(&scene, Path::new("/mem/scene"));
    // Each file is read once, in load order.
    let paths: Vec<PathBuf> = scene
        .files
        .iter()
        .map(|f: &SourceFile| f.path.clone())
        .collect();
    assert_eq!(opened, paths);
}

#[test]
fn errors_on_real_files() {
    let tmp = TempDir::new("errors");
    let main = tmp.write("main.walk", "include \"sub/a.walk\"\n");
    tmp.write("sub/a.walk", "\ninclude \"missing.walk\"\n");
    let e = load_scene(&main).unwrap_err();
    assert_eq!(
        e.to_string(),
        "sub/a.walk:2:1: included file not found: main.walk:1:1 → sub/a.walk:2:1 → sub/missing.walk"
    );

    tmp.write("sub/a.walk", "include \"../main.walk\"\n");
    let e = load_scene(&main).unwrap_err();
    assert_eq!(
        e.to_string(),
        "sub/a.walk:1:1: include cycle: main.walk:1:1 → sub/a.walk:1:1 → main.walk"
    );

    let outside = TempDir::new("outside");
    outside.write("x.walk", "box x 1 1 1\n");
    let rel = format!(
        "../../{}/x.walk",
        outside.0.file_name().unwrap().to_string_lossy()
    );
    tmp.write("sub/a.walk", &format!("include \"{rel}\"\n"));
    let e = load_scene(&main).unwrap_err();
    assert_eq!((e.file.as_str(), e.line, e.column), ("sub/a.walk", 1, 1));
    assert!(
        e.message.starts_with(
            "include leaves the scene's root folder: main.walk:1:1 → sub/a.walk:1:1 → "
        ),
        "{e}"
    );

    // A folder is not a readable file.
    tmp.write("sub/dir/keep", "");
    tmp.write("sub/a.walk", "include \"dir\"\n");
    let e = load_scene(&main).unwrap_err();
    assert!(e.message.starts_with("cannot read included file ("), "{e}");

    let e = load_scene(&tmp.0.join("nope.walk")).unwrap_err();
    assert_eq!((e.file.as_str(), e.line, e.column), ("nope.walk", 1, 1));
    assert!(e.message.starts_with("cannot read scene file"), "{e}");
}

#[cfg(unix)]
#[test]
fn a_link_out_of_the_root_folder_is_refused() {
    let tmp = TempDir::new("link");
    let outside = TempDir::new("link-outside");
    let target = outside.write("x.walk", "box x 1 1 1\n");
    std::os::unix::fs::symlink(&target, tmp.0.join("x.walk")).unwrap();
    let main = tmp.write("main.walk", "include \"x.walk\"\n");
    let e = load_scene(&main).unwrap_err();
    assert_eq!((e.file.as_str(), e.line, e.column), ("main.walk", 1, 1));
    assert!(e.message.contains("through a link"), "{e}");
}

#[test]
fn a_repeated_behaviour_warns_and_the_later_wins() {
    let mut read = |p: &Path| -> io::Result<String> {
        if p.ends_with("main.walk") {
            Ok("box b 1 1 1\nbehave b on-horizontal\nbox c 1 1 1\nbehave c on-surface\n\nbehave b on-surface pseudo-gravity\n".into())
        } else {
            Err(io::ErrorKind::NotFound.into())
        }
    };
    let scene = load_scene_with(Path::new("/m/main.walk"), &mut read).unwrap();
    let kept: Vec<(&str, &str, u32)> = scene
        .ast
        .behaviors
        .iter()
        .map(|b| (b.class.as_str(), b.relocation.as_str(), b.at.line))
        .collect();
    assert_eq!(kept, [("c", "on-surface", 4), ("b", "on-surface", 6)]);
    assert_eq!(scene.ast.warnings.len(), 1);
    let w = &scene.ast.warnings[0];
    assert_eq!(scene.located(w.at).to_string(), "main.walk:6:1");
    assert!(
        w.message.contains("replaces the one at main.walk:2:1"),
        "{}",
        w.message
    );
}

#[test]
fn instances_may_come_before_their_class() {
    let mut read = |_: &Path| -> io::Result<String> {
        Ok("instance i c\nbehave c on-horizontal\ncylinder c 1 1\n".into())
    };
    let scene = load_scene_with(Path::new("/m/main.walk"), &mut read).unwrap();
    assert_eq!(scene.ast.instances[0].class, "c");
}

#[test]
fn plugin_paths_resolve_against_their_file_and_may_not_leave_the_root_folder() {
    let files = |text: &'static str| {
        move |p: &Path| -> io::Result<String> {
            if p.ends_with("main.walk") {
                Ok("include \"rooms/a.walk\"\nplugin \"grid-snap.luau\"\n".into())
            } else if p.ends_with("a.walk") {
                Ok(text.into())
            } else {
                Err(io::ErrorKind::NotFound.into())
            }
        }
    };
    let scene = load_scene_with(
        Path::new("/m/main.walk"),
        &mut files("plugin \"../plugins/door-clearance.luau\"\n"),
    )
    .expect("both paths stay inside /m");
    let paths: Vec<_> = scene.ast.plugins.iter().map(|p| p.path.clone()).collect();
    assert_eq!(
        paths,
        [
            PathBuf::from("/m/grid-snap.luau"),
            PathBuf::from("/m/plugins/door-clearance.luau"),
        ]
    );
    let err = load_scene_with(
        Path::new("/m/main.walk"),
        &mut files("\n  plugin \"../../elsewhere/evil.luau\"\n"),
    )
    .expect_err("leaves the root folder");
    let text = err.to_string();
    assert!(text.starts_with("rooms/a.walk:2:3:"), "{text}");
    assert!(text.contains("leaves the scene's root folder"), "{text}");
    let err = load_scene_with(Path::new("/m/main.walk"), &mut files("plugin \"x.lua\"\n"))
        .expect_err("not a .luau file");
    assert!(
        err.to_string().contains("a plug-in is a `.luau` file"),
        "{err}"
    );
}
