//! Each kind of scene error: the exact `file:line:column` and a key phrase of the reason.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};

use walkedit_engine::scene::{load_scene_with, parse_file, FileId, Scene, SceneError};

/// Parses one file alone and returns its error.
fn parse_error(text: &str) -> SceneError {
    match parse_file(text, FileId(0), "main.walk") {
        Ok(parsed) => panic!("expected an error for {text:?}, got {parsed:?}"),
        Err(e) => e,
    }
}

/// Asserts `text` fails at `line:column` with a message containing `phrase`.
#[track_caller]
fn assert_parse_error(text: &str, line: u32, column: u32, phrase: &str) {
    let e = parse_error(text);
    assert_eq!(
        (e.file.as_str(), e.line, e.column),
        ("main.walk", line, column),
        "position of {e} for {text:?}"
    );
    assert!(
        e.message.contains(phrase),
        "{e:?} for {text:?} should mention {phrase:?}"
    );
    assert_eq!(
        e.to_string(),
        format!("main.walk:{line}:{column}: {}", e.message)
    );
}

/// An in-memory file system under `/v`.
fn memory(files: &[(&str, &str)]) -> impl FnMut(&Path) -> io::Result<String> {
    let map: BTreeMap<PathBuf, String> = files
        .iter()
        .map(|(p, t)| (Path::new("/v").join(p), (*t).to_string()))
        .collect();
    move |p: &Path| {
        map.get(p)
            .cloned()
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file"))
    }
}

fn load(files: &[(&str, &str)]) -> Result<Scene, SceneError> {
    let mut read = memory(files);
    load_scene_with(Path::new("/v/main.walk"), &mut read)
}

#[track_caller]
fn assert_load_error(files: &[(&str, &str)], expected: &str) {
    match load(files) {
        Ok(scene) => panic!("expected {expected}, loaded {:?}", scene.ast),
        Err(e) => assert_eq!(e.to_string(), expected),
    }
}

#[test]
fn bad_numbers() {
    assert_parse_error("storey g 0 3\nwall 0 0 x 1\n", 2, 10, "bad number `x`");
    assert_parse_error("storey g 0 3\nwall 0 0 1e99 1\n", 2, 10, "not finite");
    assert_parse_error("storey g 0 3\nwall 0 0 inf 1\n", 2, 10, "not finite");
    assert_parse_error("storey g 0 3\nwall 0 0 NaN 1\n", 2, 10, "not finite");
    assert_parse_error("storey g 0 3\nwall 0 0 1,5 1\n", 2, 10, "bad number");
    assert_parse_error("box b 1 \"2\" 3\n", 1, 9, "found a quoted string");
    assert_parse_error(
        "storey g 0 3\nwall 0 0 1 0 thickness=abc\n",
        2,
        14,
        "bad number",
    );
    assert_parse_error("cylinder c 1 1 sides=4000000000\n", 1, 16, "from 3 to 1024");
    assert_parse_error(
        "cylinder c 1 1 sides=99999999999999999999999999\n",
        1,
        16,
        "from 3 to 1024",
    );
    assert_parse_error("cylinder c 1 1 sides=2\n", 1, 16, "from 3 to 1024");
    assert_parse_error("cylinder c 1 1 sides=8.5\n", 1, 16, "whole number");
    assert_parse_error(
        "storey g 0 3\nstairs 0 0 1 1 dir=+x steps=0\n",
        2,
        23,
        "from 1 to 1000",
    );
    assert_parse_error(
        "storey g 0 3\nstairs 0 0 1 1 dir=+x steps=1001\n",
        2,
        23,
        "from 1 to 1000",
    );
}

#[test]
fn values_out_of_range() {
    assert_parse_error("box b 1 0 3\n", 1, 9, "greater than 0");
    assert_parse_error("wedge b 1 1 -3\n", 1, 13, "greater than 0");
    assert_parse_error("storey g 0 0\n", 1, 12, "greater than 0");
    assert_parse_error("mesh m \"a.obj\" scale=0\n", 1, 16, "greater than 0");
    assert_parse_error("mesh m \"a.obj\" up=x\n", 1, 16, "y or z");
    assert_parse_error(
        "storey g 0 3\nwall 0 0 1 0 thickness=0\n",
        2,
        14,
        "greater than 0",
    );
    assert_parse_error(
        "storey g 0 3\nwindow 0 0 1 0 sill=2 head=1\n",
        2,
        23,
        "above sill",
    );
    assert_parse_error(
        "storey g 0 3\nwindow 0 0 1 0 sill=-1 head=1\n",
        2,
        16,
        "negative",
    );
    assert_parse_error(
        "storey g 0 3\ndoor 0 0 1 0 head=0\n",
        2,
        14,
        "greater than 0",
    );
    assert_parse_error(
        "storey g 0 3\nstairs 0 0 1 1 dir=up steps=3\n",
        2,
        16,
        "+x, -x, +y or -y",
    );
    assert_parse_error("storey g 0 3\nslab 0 0 0 5\n", 2, 6, "zero-area");
    assert_parse_error("storey g 0 3\nwall 1 1 1 1\n", 2, 6, "zero-length");
    assert_parse_error("instance i b scale 0\n", 1, 20, "must not be 0");
}

#[test]
fn elevator_stops() {
    let e = "storey g 0 3\nelevator e 0 0 1 1 stops=";
    assert_parse_error(&format!("{e}0\n"), 2, 20, "at least 2 stops");
    assert_parse_error(&format!("{e}0,3,3\n"), 2, 20, "ascending");
    assert_parse_error(&format!("{e}3,0\n"), 2, 20, "ascending");
    assert_parse_error(&format!("{e}0,,3\n"), 2, 20, "bad number");
    let many: Vec<String> = (0..257).map(|i| i.to_string()).collect();
    assert_parse_error(&format!("{e}{}\n", many.join(",")), 2, 20, "at most 256");
}

#[test]
fn unknown_statement() {
    assert_parse_error(
        "# x\n\n  walls 0 0 1 1\n",
        3,
        3,
        "unknown statement `walls`",
    );
    assert_parse_error("\"box\" b 1 1 1\n", 1, 1, "expected a statement");
}

#[test]
fn unknown_option() {
    assert_parse_error(
        "storey g 0 3\nwall 0 0 1 0 thick=2\n",
        2,
        14,
        "unknown option `thick` for `wall`",
    );
    assert_parse_error("box b 1 1 1 sides=3\n", 1, 13, "unknown option `sides`");
    assert_parse_error(
        "instance i b translate 1 2 3 at=4\n",
        1,
        30,
        "unknown option `at`",
    );
    assert_parse_error("behave b on-horizontal x=y\n", 1, 24, "unknown option `x`");
    assert_parse_error(
        "storey g 0 3\ndoor 0 0 1 0 head=2 head=3\n",
        2,
        21,
        "given twice",
    );
    assert_parse_error("storey g 0 3\ndoor 0 0 1 0 head=\n", 2, 14, "needs a value");
}

#[test]
fn missing_argument() {
    assert_parse_error("storey g 0 3\nwall 0 0 1\n", 2, 11, "missing argument");
    assert_parse_error(
        "storey g 0 3\nwall 0 0 1 thickness=3\n",
        2,
        12,
        "missing argument",
    );
    assert_parse_error("storey g 0 3\nwindow 0 0 1 0 head=2\n", 2, 22, "sill=");
    assert_parse_error("storey g 0 3\nstairs 0 0 1 1 steps=2\n", 2, 23, "dir=");
    assert_parse_error("storey g 0 3\nelevator e 0 0 1 1\n", 2, 19, "stops=");
    assert_parse_error("include\n", 1, 8, "missing argument");
    assert_parse_error("include other.walk\n", 1, 9, "quoted string");
    assert_parse_error("behave b\n", 1, 9, "relocation");
    assert_parse_error("instance i\n", 1, 11, "class name");
    assert_parse_error("instance i b translate 1 2\n", 1, 27, "translate z");
    assert_parse_error("instance i b rotate 90\n", 1, 21, "axis");
    assert_parse_error("instance i b scale 1 2\n", 1, 23, "scale z");
    assert_parse_error("instance i b mirror\n", 1, 20, "axis");
    assert_parse_error("mesh m\n", 1, 7, "OBJ file");
    assert_parse_error("mesh m a.obj\n", 1, 8, "quoted string");
}

#[test]
fn extra_argument() {
    assert_parse_error("storey g 0 3 4\n", 1, 14, "extra argument `4`");
    assert_parse_error("box b 1 1 1 1\n", 1, 13, "extra argument");
    assert_parse_error("include \"a.walk\" \"b.walk\"\n", 1, 18, "extra argument");
    assert_parse_error("storey g 0 3\nslab 0 0 1 1 2\n", 2, 14, "extra argument");
    assert_parse_error(
        "instance i b spin 3\n",
        1,
        14,
        "unknown transform operation `spin`",
    );
}

#[test]
fn invalid_names_and_lexical_errors() {
    assert_parse_error("box my/box 1 1 1\n", 1, 5, "invalid name");
    assert_parse_error("box \"b\" 1 1 1\n", 1, 5, "bare words");
    assert_parse_error("mesh m \"a.obj\n", 1, 8, "unterminated");
    assert_parse_error("mesh m \"a\\qobj\"\n", 1, 10, "escape");
    assert_parse_error("mesh m \"\"\n", 1, 8, "empty mesh path");
}

#[test]
fn plan_statement_before_storey() {
    assert_parse_error("box b 1 1 1\n wall 0 0 1 0\n", 2, 2, "before any `storey`");
    // The storey of another file does not count: plans belong to their own file's storey.
    assert_load_error(
        &[
            ("main.walk", "storey g 0 3\ninclude \"a.walk\"\n"),
            ("a.walk", "door 0 0 1 0\n"),
        ],
        "a.walk:1:1: `door` before any `storey` in this file (plan statements belong to the most recent storey of their file)",
    );
}

#[test]
fn unknown_class() {
    assert_load_error(
        &[("main.walk", "box b 1 1 1\ninstance i1 c translate 0 0 0\n")],
        "main.walk:2:13: unknown class `c` in `instance` (declare it with mesh, box, cylinder or wedge)",
    );
    assert_load_error(
        &[("main.walk", "box b 1 1 1\nbehave  bb on-surface\n")],
        "main.walk:2:9: unknown class `bb` in `behave` (declare it with mesh, box, cylinder or wedge)",
    );
}

#[test]
fn duplicates() {
    assert_load_error(
        &[("main.walk", "box b 1 1 1\ninstance i b\n\ninstance  i b\n")],
        "main.walk:4:11: duplicate instance `i` (first declared at main.walk:2:10)",
    );
    assert_load_error(
        &[
            ("main.walk", "box b 1 1 1\ninclude \"a.walk\"\n"),
            ("a.walk", "# again\ncylinder b 1 1\n"),
        ],
        "a.walk:2:10: duplicate class `b` (first declared at main.walk:1:5)",
    );
    assert_load_error(
        &[("main.walk", "storey g 0 3\nstorey g 3 3\n")],
        "main.walk:2:8: duplicate storey `g` (first declared at main.walk:1:8)",
    );
    assert_load_error(
        &[(
            "main.walk",
            "storey g 0 3\nelevator e 0 0 1 1 stops=0,3\nstorey h 3 3\nelevator e 2 2 3 3 stops=3,6\n",
        )],
        "main.walk:4:10: duplicate elevator `e` (first declared at main.walk:2:10)",
    );
}

#[test]
fn the_first_error_in_file_order_is_reported() {
    // Both instances name unknown classes; the later line's error must not win, nor the
    // duplicate found after it.
    assert_load_error(
        &[(
            "main.walk",
            "instance a x\ninstance b y\ninstance a z\n",
        )],
        "main.walk:1:12: unknown class `x` in `instance` (declare it with mesh, box, cylinder or wedge)",
    );
}

#[test]
fn include_missing() {
    assert_load_error(
        &[
            ("main.walk", "# root\ninclude \"rooms/a.walk\"\n"),
            ("rooms/a.walk", "\n\ninclude \"b.walk\"\n"),
        ],
        "rooms/a.walk:3:1: included file not found: main.walk:2:1 → rooms/a.walk:3:1 → rooms/b.walk",
    );
}

#[test]
fn include_cycle() {
    assert_load_error(
        &[
            ("main.walk", "# root\ninclude \"rooms/a.walk\"\n"),
            ("rooms/a.walk", "\n\ninclude \"../main.walk\"\n"),
        ],
        "rooms/a.walk:3:1: include cycle: main.walk:2:1 → rooms/a.walk:3:1 → main.walk",
    );
    assert_load_error(
        &[("main.walk", "include \"./main.walk\"\n")],
        "main.walk:1:1: include cycle: main.walk:1:1 → main.walk",
    );
}

#[test]
fn include_escaping_the_root() {
    assert_load_error(
        &[
            ("main.walk", "include \"rooms/a.walk\"\n"),
            ("rooms/a.walk", "include \"../../other/x.walk\"\n"),
        ],
        "rooms/a.walk:1:1: include leaves the scene's root folder: main.walk:1:1 → rooms/a.walk:1:1 → /other/x.walk",
    );
}

#[test]
fn include_diamond() {
    assert_load_error(
        &[
            ("main.walk", "include \"a.walk\"\ninclude \"b.walk\"\n"),
            ("a.walk", "include \"shared.walk\"\n"),
            ("b.walk", "\ninclude \"./shared.walk\"\n"),
            ("shared.walk", "box s 1 1 1\n"),
        ],
        "b.walk:2:1: file included twice, first from a.walk:1:1: main.walk:2:1 → b.walk:2:1 → shared.walk",
    );
}

#[test]
fn missing_root_file() {
    assert_load_error(&[], "main.walk:1:1: cannot read scene file: no such file");
}

#[test]
fn unreadable_included_file() {
    let mut read = |p: &Path| {
        if p.ends_with("main.walk") {
            Ok("include \"bin.walk\"\n".to_string())
        } else {
            Err(io::Error::new(io::ErrorKind::InvalidData, "not UTF-8"))
        }
    };
    let e = load_scene_with(Path::new("/v/main.walk"), &mut read).unwrap_err();
    assert_eq!(
        e.to_string(),
        "main.walk:1:1: cannot read included file (not UTF-8): main.walk:1:1 → bin.walk"
    );
}

#[test]
fn a_syntax_error_in_an_included_file_names_that_file() {
    assert_load_error(
        &[
            ("main.walk", "include \"sub/a.walk\"\n"),
            ("sub/a.walk", "box b 1 1\n"),
        ],
        "sub/a.walk:1:10: missing argument: `box` needs the height h",
    );
}

/// The error lines shown in `docs/scene-format.md` are what the reader says.
#[test]
fn documented_errors_are_real() {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/scene-format.md"),
    )
    .unwrap();
    let cases: &[&[(&str, &str)]] = &[
        &[("main.walk", "storey g 0 3\nwall 0 0 1,5 1\n")],
        &[("main.walk", "# x\n\n  walls 0 0 1 1\n")],
        &[("main.walk", "storey g 0 3\n\n\nwall 0 0 1 0 thick=2\n")],
        &[("main.walk", "storey g 0 3\nwall 0 0 1\n")],
        &[("main.walk", "storey g 0 3 4\n")],
        &[
            ("main.walk", "storey g 0 3\ninclude \"a.walk\"\n"),
            ("a.walk", "door 0 0 1 0\n"),
        ],
        &[("main.walk", "box b 1 1 1\ninstance i1 c translate 0 0 0\n")],
        &[("main.walk", "box b 1 1 1\ninstance i b\n\ninstance  i b\n")],
        &[("main.walk", "cylinder c 1 1 sides=4000000000\n")],
        &[
            ("main.walk", "# root\ninclude \"rooms/a.walk\"\n"),
            ("rooms/a.walk", "\n\ninclude \"../main.walk\"\n"),
        ],
        &[
            ("main.walk", "# root\ninclude \"rooms/a.walk\"\n"),
            ("rooms/a.walk", "\n\ninclude \"b.walk\"\n"),
        ],
        &[
            ("main.walk", "include \"rooms/a.walk\"\n"),
            ("rooms/a.walk", "include \"../../other/x.walk\"\n"),
        ],
        &[
            ("main.walk", "include \"a.walk\"\ninclude \"b.walk\"\n"),
            ("a.walk", "include \"shared.walk\"\n"),
            ("b.walk", "\ninclude \"./shared.walk\"\n"),
            ("shared.walk", "box s 1 1 1\n"),
        ],
    ];
    for files in cases {
        let e = load(files).expect_err("an error");
        let line = e.to_string();
        assert!(
            doc.lines().any(|l| l == line),
            "docs/scene-format.md should show the error line {line:?}"
        );
    }
}

/// The example scene in `docs/scene-format.md` loads.
#[test]
fn documented_example_loads() {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/scene-format.md"),
    )
    .unwrap();
    let example = doc
        .split("## A complete example")
        .nth(1)
        .expect("an example section");
    let blocks: Vec<&str> = example
        .split("```")
        .skip(1)
        .step_by(2)
        .map(|b| b.trim_start_matches('\n'))
        .collect();
    assert_eq!(blocks.len(), 2, "office.walk and furniture.walk");
    let scene = load(&[("main.walk", blocks[0]), ("furniture.walk", blocks[1])])
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.files.len(), 2);
    assert_eq!(scene.ast.storeys.len(), 2);
    assert_eq!(scene.ast.instances.len(), 6);
    assert_eq!(scene.ast.classes.len(), 6);
    assert!(scene.ast.warnings.is_empty());
}

#[test]
fn joint_statements_are_checked() {
    assert_parse_error("joint desk drawer slide w 0 1\n", 1, 25, "axis x, y or z");
    assert_parse_error(
        "joint desk drawer turn z 0 1\n",
        1,
        19,
        "`slide` or `hinge`",
    );
    assert_parse_error(
        "joint desk drawer slide y 0.5 0.1\n",
        1,
        31,
        "least value 0.5 is above its greatest 0.1",
    );
    assert_parse_error("joint desk door hinge z 0 0 0 1\n", 1, 32, "greatest value");
    assert_parse_error(
        "instance d desk joint drawer 0.1 translate 1 0 0\n",
        1,
        34,
        "transform operations come first",
    );
    assert_parse_error(
        "instance d desk joint drawer 0.1 joint drawer 0.2\n",
        1,
        40,
        "given a joint value twice",
    );
    assert_load_error(
        &[("main.walk", "box b 1 1 1\njoint bb lid hinge x 0 0 1 0 90\n")],
        "main.walk:2:7: unknown class `bb` in `joint` (declare it with mesh, box, cylinder or wedge)",
    );
}

/// A scene of its own folder with an articulated OBJ class and `extra` statements.
fn articulated(name: &str, extra: &str) -> Result<walkedit_engine::database::Loaded, String> {
    let dir = std::env::temp_dir().join(format!("walkedit-joints-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let quad = |x: f32| {
        format!(
            "v {x} 0 0\nv {} 0 0\nv {} 1 0\nv {x} 1 0\n",
            x + 1.0,
            x + 1.0
        )
    };
    let obj = format!(
        "g body\n{}f 1 2 3 4\ng lid\n{}f 5 6 7 8\ng lid.knob\n{}f 9 10 11 12\n",
        quad(0.0),
        quad(2.0),
        quad(4.0)
    );
    std::fs::write(dir.join("chest.obj"), obj).unwrap();
    std::fs::write(
        dir.join("main.walk"),
        format!("mesh chest \"chest.obj\"\n{extra}"),
    )
    .unwrap();
    let out = walkedit_engine::database::load_path(
        &dir.join("main.walk"),
        &mut walkedit_engine::progress::Silent,
    )
    .map(|(l, _)| l)
    .map_err(|e| e.to_string().replace(&format!("{}/", dir.display()), ""));
    std::fs::remove_dir_all(&dir).unwrap();
    out
}

#[test]
fn joints_name_parts_the_mesh_has() {
    let e = articulated("nopart", "joint chest drawer slide y 0 1\n").unwrap_err();
    assert_eq!(
        e,
        "main.walk:2:1: class `chest` has no part `drawer` (its groups: body, lid, lid.knob)"
    );
    let e = articulated(
        "twice",
        "joint chest lid hinge x 0 0 0 0 90\njoint chest lid slide y 0 1\n",
    )
    .unwrap_err();
    assert_eq!(
        e,
        "main.walk:3:1: class `chest`: part `lid` is given a joint twice"
    );
    let e = articulated(
        "value",
        "joint chest lid hinge x 0 0 0 0 90\ninstance c chest joint lit 10\n",
    )
    .unwrap_err();
    assert_eq!(
        e,
        "main.walk:3:24: class `chest` has no part `lit` (its parts: lid)"
    );
    let e = articulated("box", "box b 1 1 1\njoint b lid slide z 0 1\n").unwrap_err();
    assert_eq!(
        e,
        "main.walk:3:1: class `b` has no part `lid` (its mesh has no OBJ `o`/`g` groups)"
    );
}

#[test]
fn parts_nest_by_name_and_take_their_joint_values() {
    let loaded = articulated(
        "nest",
        "joint chest lid hinge x 0 0 0 0 90\njoint chest lid.knob slide z 0 0.1\n\
         instance c chest translate 10 0 0 joint lid 90 joint lid.knob 0.5\n",
    )
    .unwrap();
    let chest = &loaded.classes[0];
    assert_eq!(
        chest.mesh.triangle_count(),
        2,
        "the body keeps group `body`"
    );
    let names: Vec<&str> = chest.parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["lid", "lid.knob"]);
    assert_eq!(chest.parts[1].parent, Some(0), "the knob hangs on the lid");
    assert_eq!(loaded.classes[chest.parts[0].class].name, "chest:lid");
    let rows: Vec<&str> = loaded.instances.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(rows, ["c", "c:lid", "c:lid.knob"]);
    // The knob's value was held to its limit (with a warning), and rides on the turned lid.
    assert_eq!(
        loaded.instances[0].joints,
        [("lid".to_owned(), 90.0), ("lid.knob".to_owned(), 0.1)]
    );
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.contains("held to its joint's limits")),
        "{:?}",
        loaded.warnings
    );
    let knob = &loaded.instances[2];
    assert_eq!(knob.part.map(|p| p.parent), Some(1));
    // The lid turned 90° about x: the knob's slide along local z points along world −y.
    let p = knob
        .placement
        .transform_point3(glam::Vec3::new(4.0, 0.0, 0.0));
    assert!(
        (p - glam::Vec3::new(14.0, -0.1, 0.0)).length() < 1e-5,
        "{p}"
    );
}

#[test]
fn door_leaves_are_checked() {
    let plan = "storey g 0 3\nwall 0 0 4 0\n";
    assert_parse_error(
        &format!("{plan}door 1 0 2 0 leaf=middle\n"),
        3,
        14,
        "leaf must be `start` or `end`",
    );
    assert_parse_error(
        &format!("{plan}door 1 0 2 0 leaf=start swing=up\n"),
        3,
        25,
        "swing must be `left` or `right`",
    );
    assert_parse_error(
        &format!("{plan}door 1 0 2 0 leaf=end open=120\n"),
        3,
        23,
        "open must be from 0 to 100 degrees",
    );
    assert_parse_error(
        &format!("{plan}door 1 0 2 0 open=30\n"),
        3,
        14,
        "needs a door leaf",
    );
}
