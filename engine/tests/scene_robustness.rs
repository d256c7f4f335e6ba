//! No input makes the scene parser or loader panic, and every error points inside the text:
//! random bytes, random token soup, and random mutations of valid files.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use walkedit_engine::scene::{load_scene_with, parse_file, FileId, SceneError};

const VALID_MAIN: &str = r#"# a small valid scene
storey ground 0 3
wall 0 0 10 0 thickness=0.25
door 2 0 3 0 head=2.2
window 5 0 7 0 sill=0.9 head=2.1
slab 0 0 10 8
hole 1 1 2 3
stairs 4 1 6 5 dir=+y steps=16
elevator lift 8 6 9 7 stops=0,3,6
include "rooms/a.walk"
box desk 1.6 0.8 0.75
cylinder cup 0.04 0.1 sides=12
wedge ramp 1 2 0.5
behave desk on-horizontal pseudo-gravity
instance desk1 desk translate 1 2 0 rotate z 90 scale 2 mirror x
"#;

const VALID_ROOM: &str = r#"storey first 3 3
wall 0 0 0 5
mesh chair "../models/chair.obj" up=y scale=0.01
instance chair1 chair translate 1 1 3 scale 1 2 3
"#;

/// Asserts that `err` points at a line and column that exist in `text` (the column may be one
/// past the line's last character, where a missing argument would go).
fn assert_inside(err: &SceneError, text: &str) {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lines: Vec<&str> = text.split('\n').collect();
    assert!(err.line >= 1 && err.column >= 1, "{err}");
    let line = lines
        .get(err.line as usize - 1)
        .unwrap_or_else(|| panic!("{err}: line past the end ({} lines)", lines.len()));
    let line = line.strip_suffix('\r').unwrap_or(line);
    let width = line.chars().count() as u32;
    assert!(
        err.column <= width + 1,
        "{err}: column past the end of {line:?} ({width} characters)"
    );
    assert!(
        !err.message.is_empty() && !err.to_string().contains('\n'),
        "{err:?}"
    );
}

fn check_parse(text: &str) {
    if let Err(err) = parse_file(text, FileId(0), "f.walk") {
        assert_eq!(err.file, "f.walk");
        assert_inside(&err, text);
    }
}

/// Loads `main` (including `rooms/a.walk` = `room`) from memory and checks any error points
/// inside the file it names.
fn check_load(main: &str, room: &str) {
    let files: BTreeMap<PathBuf, &str> = [
        (PathBuf::from("/s/main.walk"), main),
        (PathBuf::from("/s/rooms/a.walk"), room),
    ]
    .into_iter()
    .collect();
    let mut read = |p: &Path| {
        files
            .get(p)
            .map(|t| (*t).to_string())
            .ok_or_else(|| io::Error::from(io::ErrorKind::NotFound))
    };
    if let Err(err) = load_scene_with(Path::new("/s/main.walk"), &mut read) {
        let text = match err.file.as_str() {
            "main.walk" => main,
            "rooms/a.walk" => room,
            other => panic!("{err}: unknown file {other}"),
        };
        assert_inside(&err, text);
    }
}

#[test]
fn the_valid_files_load() {
    let files: BTreeMap<PathBuf, &str> = [
        (PathBuf::from("/s/main.walk"), VALID_MAIN),
        (PathBuf::from("/s/rooms/a.walk"), VALID_ROOM),
    ]
    .into_iter()
    .collect();
    let mut read = |p: &Path| {
        files
            .get(p)
            .map(|t| (*t).to_string())
            .ok_or_else(|| io::Error::from(io::ErrorKind::NotFound))
    };
    let scene = load_scene_with(Path::new("/s/main.walk"), &mut read).unwrap();
    assert_eq!(scene.ast.instances.len(), 2);
}

/// Words that reach deep into the grammar, and characters that stress the lexer.
const VOCABULARY: &[&str] = &[
    "include",
    "storey",
    "wall",
    "door",
    "window",
    "slab",
    "hole",
    "stairs",
    "elevator",
    "mesh",
    "box",
    "cylinder",
    "wedge",
    "behave",
    "instance",
    "translate",
    "rotate",
    "scale",
    "mirror",
    "x",
    "y",
    "z",
    "0",
    "1",
    "-1",
    "2.5",
    "1e38",
    "1e39",
    "nan",
    "inf",
    "-0",
    "4000000000",
    "thickness=0.2",
    "head=2",
    "sill=1",
    "dir=+x",
    "steps=3",
    "steps=0",
    "stops=0,3",
    "stops=3,0",
    "stops=,",
    "up=y",
    "up=q",
    "scale=0",
    "sides=3",
    "sides=99999999999",
    "=",
    "a=",
    "=b",
    "\"",
    "\"a.obj\"",
    "\"rooms/a.walk\"",
    "\"../x.walk\"",
    "\"\\\"",
    "\\",
    "#",
    "é",
    "\u{feff}",
    "\t",
    "\r",
    "name",
    "a",
    "a.b:c-d",
    "on-horizontal",
];

fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec(
        (
            prop::sample::select(VOCABULARY),
            prop_oneof![Just(" "), Just(" "), Just("\n"), Just(""), Just("\r\n")],
        ),
        0..60,
    )
    .prop_map(|parts| parts.into_iter().flat_map(|(w, s)| [w, s]).collect())
}

#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize, usize),
    Insert(usize, String),
    Duplicate(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1usize..20).prop_map(|(at, n)| Mutation::Delete(at, n)),
        (
            any::<usize>(),
            prop::sample::select(VOCABULARY).prop_map(str::to_string)
        )
            .prop_map(|(at, s)| Mutation::Insert(at, s)),
        (any::<usize>(), ".{0,3}").prop_map(|(at, s)| Mutation::Insert(at, s)),
        (any::<usize>(), 1usize..60).prop_map(|(at, n)| Mutation::Duplicate(at, n)),
    ]
}

/// Applies mutations to `text` at character boundaries.
fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for m in mutations {
        let len = chars.len().max(1);
        match m {
            Mutation::Delete(at, n) => {
                let start = at % len;
                let end = (start + n).min(chars.len());
                if start < end {
                    chars.drain(start..end);
                }
            }
            Mutation::Insert(at, s) => {
                let at = (at % (chars.len() + 1)).min(chars.len());
                chars.splice(at..at, s.chars());
            }
            Mutation::Duplicate(at, n) => {
                let start = (at % len).min(chars.len());
                let end = (start + n).min(chars.len());
                let copy: Vec<char> = chars[start..end].to_vec();
                chars.splice(end..end, copy);
            }
        }
    }
    chars.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check_parse(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_text_never_panics(text in "(?s).{0,200}") {
        check_parse(&text);
    }

    #[test]
    fn token_soup_never_panics(text in soup()) {
        check_parse(&text);
        check_load(&text, VALID_ROOM);
    }

    #[test]
    fn mutated_valid_files_never_panic(
        main_mutations in prop::collection::vec(mutation(), 0..6),
        room_mutations in prop::collection::vec(mutation(), 0..6),
    ) {
        let main = mutate(VALID_MAIN, &main_mutations);
        let room = mutate(VALID_ROOM, &room_mutations);
        check_parse(&main);
        check_load(&main, &room);
    }
}
