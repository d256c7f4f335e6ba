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
