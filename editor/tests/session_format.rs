//! The session, state and hashes formats of DESIGN §13: the example parses to the events it
//! spells, canonical text round-trips, every error points at the offending value, and the
//! format document lists every command, option and key.

use std::path::Path;

use glam::Vec3;
use proptest::prelude::*;
use walkedit::commands::{COMMANDS, OPTIONS};
use walkedit::input::{Button, CameraMode, CameraPose, Event, Mods};
use walkedit::session::hashes::{self, FrameHash};
use walkedit::session::state::{state_of, AvatarState, StateDoc};
use walkedit::session::{Frame, Session, KEYS};
use walkedit_engine::database::load_generated;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;

/// The example of DESIGN §13, as written there.
const EXAMPLE: &str = r#"{ "version": 1,
  "viewport": { "width": 960, "height": 540 },
  "camera": { "eye": [2.0, -3.0, 1.6], "yaw_deg": 90, "pitch_deg": -25, "fov_y_deg": 60, "mode": "fly" },
  "frames": [
    { "events": [ { "pointer": [480, 300] } ] },
    { "events": [ { "pointer_world": [1.0, 0.5, 0.75] }, { "down": "left", "mods": ["shift"] } ] },
    { "repeat": 30, "events": [] },
    { "events": [ { "up": "left" }, { "command": "undo" } ] }
  ] }"#;

fn doc_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/session-format.md");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Panics unless `line:column` lies inside `text` (a column may be one past its line's end).
fn assert_inside(line: u32, column: u32, text: &str) {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    assert!(line >= 1 && column >= 1);
    let Some(l) = text.split('\n').nth(line as usize - 1) else {
        panic!("line {line} past the end of {text:?}");
    };
    let l = l.strip_suffix('\r').unwrap_or(l);
    assert!(
        column as usize <= l.chars().count() + 1,
        "column {column} past the end of line {line} {l:?}"
    );
}

#[test]
fn the_design_example_parses_to_its_events() {
    let s = Session::parse(EXAMPLE, "example.json").unwrap();
    assert_eq!(s.version, 1);
    assert_eq!(s.viewport, (960, 540));
    assert_eq!(
        s.camera,
        CameraPose {
            eye: Vec3::new(2.0, -3.0, 1.6),
            yaw_deg: 90.0,
            pitch_deg: -25.0,
            fov_y_deg: 60.0,
            mode: CameraMode::Fly,
        }
    );
    let shift = Mods {
        shift: true,
        ..Mods::NONE
    };
    assert_eq!(
        s.frames,
        vec![
            Frame {
                events: vec![Event::Pointer([480.0, 300.0])],
                repeat: 1
            },
            Frame {
                events: vec![
                    Event::PointerWorld(Vec3::new(1.0, 0.5, 0.75)),
                    Event::Down(Button::Left, shift)
                ],
                repeat: 1
            },
            Frame {
                events: vec![],
                repeat: 30
            },
            Frame {
                events: vec![
                    Event::Up(Button::Left, Mods::NONE),
                    Event::Command("undo".into())
                ],
                repeat: 1
            },
        ]
    );
    let frames: Vec<&[Event]> = s.frames_expanded().collect();
    assert_eq!(frames.len(), 33);
    assert_eq!(s.frame_count(), 33);
    assert!(frames[2..32].iter().all(|f| f.is_empty()));
    assert_eq!(frames[32].len(), 2);
    let text = s.to_json();
    assert_eq!(Session::parse(&text, "canonical.json").unwrap(), s);
    assert_eq!(Session::parse(&text, "again.json").unwrap().to_json(), text);
    // A byte-order mark and CRLF line ends read the same.
    let crlf = format!("\u{feff}{}", EXAMPLE.replace('\n', "\r\n"));
    assert_eq!(Session::parse(&crlf, "crlf.json").unwrap(), s);
}

#[test]
fn recording_merges_idle_frames_into_repeat() {
    let mut s = Session::new(
        (64, 48),
        CameraPose {
            eye: Vec3::ZERO,
            yaw_deg: 0.0,
            pitch_deg: 0.0,
            fov_y_deg: 60.0,
            mode: CameraMode::Walk,
        },
    );
    s.push_frame(vec![]);
    s.push_frame(vec![Event::Command("redo".into())]);
    s.push_frame(vec![]);
    s.push_frame(vec![]);
    assert_eq!(s.frames.len(), 2);
    assert_eq!((s.frames[0].repeat, s.frames[1].repeat), (1, 3));
    assert_eq!(s.frame_count(), 4);
    assert!(s
        .to_json()
        .contains("{ \"repeat\": 3, \"events\": [ { \"command\": \"redo\" } ] }"));
}

/// A session whose line 5 is `frame` (which starts at column 5).
fn with_frame(frame: &str) -> String {
    format!(
        "{{ \"version\": 1,\n  \"viewport\": {{ \"width\": 960, \"height\": 540 }},\n  \
         \"camera\": {{ \"eye\": [0, 0, 1.6], \"yaw_deg\": 0, \"pitch_deg\": 0, \"fov_y_deg\": 60, \"mode\": \"walk\" }},\n  \
         \"frames\": [\n    {frame}\n  ] }}"
    )
}

fn error_of(text: &str) -> (u32, u32, String) {
    let e = Session::parse(text, "s.json").expect_err("the session should be refused");
    assert_eq!(
        e.to_string(),
        format!("s.json:{}:{}: {}", e.line, e.column, e.message)
    );
    assert_inside(e.line, e.column, text);
    (e.line, e.column, e.message)
}

#[test]
fn frame_errors_name_the_line_and_column_of_the_bad_value() {
    let base = with_frame("{ \"events\": [] }");
    assert!(Session::parse(&base, "s.json").is_ok(), "{base}");
    let cases: &[(&str, u32, &str)] = &[
        (
            "{ \"events\": [ { \"jump\": 1 } ] }",
            21,
            "unknown event kind \"jump\"",
        ),
        (
            "{ \"events\": [ { \"down\": \"lefty\" } ] }",
            29,
            "unknown button \"lefty\"",
        ),
        (
            "{ \"events\": [ { \"down\": \"left\", \"mods\": [\"shift\", \"hyper\"] } ] }",
            55,
            "unknown modifier \"hyper\"",
        ),
        (
            "{ \"events\": [ { \"pointer\": [1e39, 0] } ] }",
            33,
            "not a finite 32-bit number",
        ),
        (
            "{ \"repeat\": 0, \"events\": [] }",
            17,
            "repeat must be at least 1",
        ),
        ("{ \"repeat\": 2.5, \"events\": [] }", 17, "whole number"),
        (
            "{ \"events\": [ { \"pointer\": [1e400, 0] } ] }",
            37,
            "JSON syntax: number out of range",
        ),
        (
            "{ \"events\": [ { \"command\": \"undoo\" } ] }",
            32,
            "unknown command \"undoo\"",
        ),
        (
            "{ \"events\": [ { \"command\": \"option.grouping=maybe\" } ] }",
            32,
            "option \"grouping\" takes on or off",
        ),
        (
            "{ \"events\": [ { \"pointer\": \"here\" } ] }",
            32,
            "must be an array, not a string",
        ),
        (
            "{ \"events\": [ { \"pointer\": [1] } ] }",
            32,
            "must be 2 numbers",
        ),
        (
            "{ \"events\": [ { \"up\": \"left\" }, ] }",
            37,
            "JSON syntax",
        ),
        (
            "{ \"events\": [ { \"down\": \"left\", \"up\": \"left\" } ] }",
            37,
            "one kind",
        ),
        (
            "{ \"events\": [ { \"pointer\": [1, 2], \"mods\": [] } ] }",
            40,
            "\"mods\" goes with",
        ),
        ("{ \"events\": [ { \"key\": \"a\" } ] }", 28, "upper case"),
        (
            "{ \"events\": [ { \"key\": \"F13\" } ] }",
            28,
            "unknown key",
        ),
        ("{ \"repeats\": 3 }", 7, "unknown field \"repeats\""),
        ("{ \"events\": [], \"events\": [] }", 21, "appears twice"),
        ("{ \"events\": [ 5 ] }", 19, "an event must be an object"),
        ("{ \"events\": [ {} ] }", 19, "an event needs one of"),
        ("[]", 5, "frames[0] must be an object"),
    ];
    for (frame, column, message) in cases {
        let (l, c, m) = error_of(&with_frame(frame));
        assert_eq!((l, c), (5, *column), "{frame}: {m}");
        assert!(m.contains(message), "{frame}: {m:?} lacks {message:?}");
    }
}

#[test]
fn header_errors_name_the_line_and_column_of_the_bad_value() {
    let base = with_frame("{}");
    let cases: &[(&str, &str, u32, u32, &str)] = &[
        (
            "\"version\": 1",
            "\"version\": 2",
            1,
            14,
            "version 2 is not supported",
        ),
        ("\"width\": 960", "\"width\": 0", 2, 26, "at least 1 pixel"),
        (
            "\"height\": 540",
            "\"height\": 100000",
            2,
            41,
            "too large (at most 16384)",
        ),
        (
            "\"mode\": \"walk\"",
            "\"mode\": \"swim\"",
            3,
            90,
            "unknown camera mode \"swim\"",
        ),
        (
            "\"fov_y_deg\": 60",
            "\"fov_y_deg\": 0",
            3,
            78,
            "fov_y_deg 0 is outside",
        ),
        (
            "\"pitch_deg\": 0",
            "\"pitch_deg\": 95",
            3,
            62,
            "outside -90..90",
        ),
        (", \"mode\": \"walk\"", "", 3, 13, "camera has no \"mode\""),
        (
            "\"version\": 1,",
            "",
            1,
            1,
            "the session has no \"version\"",
        ),
        (
            "\"eye\": [0, 0, 1.6]",
            "\"eye\": [0, 0, null]",
            3,
            29,
            "must be a number, not null",
        ),
    ];
    for (from, to, line, column, message) in cases {
        let text = base.replacen(from, to, 1);
        assert_ne!(text, base, "{from} not in the template");
        let (l, c, m) = error_of(&text);
        assert_eq!((l, c), (*line, *column), "{to}: {m}");
        assert!(m.contains(message), "{to}: {m:?} lacks {message:?}");
    }
    let (l, c, m) = error_of("{ \"version\": 1,\n  \"viewport\": ");
    assert_eq!((l, c), (2, 14), "{m}");
    assert!(m.starts_with("JSON syntax: EOF"), "{m}");
}

#[test]
fn an_unknown_command_fails_at_load_naming_the_file() {
    let dir = std::env::temp_dir().join(format!("walkedit-session-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.json");
    std::fs::write(
        &path,
        with_frame("{ \"events\": [ { \"command\": \"knapsack.cutt\" } ] }"),
    )
    .unwrap();
    let e = Session::load(&path).unwrap_err();
    assert_eq!(e.file, path.display().to_string());
    assert_eq!((e.line, e.column), (5, 32));
    assert!(
        e.message.contains("unknown command \"knapsack.cutt\""),
        "{e}"
    );
    let missing = Session::load(&dir.join("none.json")).unwrap_err();
    assert!(
        missing.to_string().contains("none.json:1:1: cannot read"),
        "{missing}"
    );
    let good = dir.join("good.json");
    Session::parse(EXAMPLE, "x").unwrap().save(&good).unwrap();
    assert_eq!(
        Session::load(&good).unwrap(),
        Session::parse(EXAMPLE, "x").unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn room_state_lists_every_object_and_reads_back() {
    let generated = generate(Preset::Room, 1);
    let (db, _) = load_generated(&generated, &mut Silent).expect("room preset loads");
    let avatar = AvatarState {
        eye: Vec3::new(1.0, 2.0, 1.6),
        mode: CameraMode::Walk,
    };
    let state = state_of(&db, 7, avatar, &[0, 2, 999]);
    assert_eq!(state.objects.len(), 46);
    let names: Vec<&str> = state.objects.iter().map(|o| o.name.as_str()).collect();
    let scene: Vec<&str> = generated
        .ast
        .instances
        .iter()
        .map(|i| i.name.as_str())
        .collect();
    assert_eq!(names, scene);
    assert_eq!(state.selection, [scene[0], scene[2]]);
    for (o, i) in state.objects.iter().zip(&generated.ast.instances) {
        assert_eq!(o.class, i.class);
        assert!(o.rests_on.is_empty() && !o.stowed);
    }
    let text = state.to_json();
    let back = StateDoc::parse(&text, "state.json").unwrap();
    assert_eq!(back, state);
    assert_eq!(back.compute_hash(), state.hash);
    assert_eq!(back.to_json(), text);
    // Equal states, byte-identical files; the hash depends on the poses.
    assert_eq!(state_of(&db, 7, avatar, &[0, 2]).to_json(), text);
    let mut moved = state.clone();
    moved.objects[45].position.z += 1e-3;
    assert_ne!(moved.compute_hash(), state.hash);
    assert!(
        text.starts_with("{\n  \"frame\": 7,\n  \"hash\": \""),
        "{text}"
    );
}

#[test]
fn hashes_file_is_written_and_read_back() {
    let dir = std::env::temp_dir().join(format!("walkedit-hashes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("hashes.txt");
    let list: Vec<FrameHash> = (1..=5)
        .map(|frame| FrameHash {
            frame,
            hash: frame.wrapping_mul(0x9e37_79b9_7f4a_7c15),
        })
        .collect();
    hashes::save(&path, &list).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().count(), 5);
    assert_eq!(text.lines().next().unwrap(), "1 9e3779b97f4a7c15");
    assert_eq!(hashes::parse(&text, "hashes.txt").unwrap(), list);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_format_document_lists_every_command_option_and_key_and_its_examples_parse() {
    let doc = doc_text();
    for c in COMMANDS {
        assert!(
            doc.contains(&format!("`{}`", c.name)),
            "docs lack command {}",
            c.name
        );
    }
    for o in OPTIONS {
        for v in o.values {
            let setting = format!("option.{}={v}", o.name);
            assert!(doc.contains(&setting), "docs lack {setting}");
        }
        if o.number.is_some() {
            let takes = format!("| `{}` | {} (", o.name, o.takes());
            assert!(doc.contains(&takes), "docs lack the range {takes}");
        }
    }
    for k in KEYS {
        assert!(doc.contains(&format!("`{k}`")), "docs lack key {k}");
    }
    let mut examples = 0;
    for block in doc.split("```json\n").skip(1) {
        let block = &block[..block.find("```").expect("closed block")];
        if block.contains("\"version\"") {
            Session::parse(block, "docs/session-format.md").unwrap();
            examples += 1;
        } else if block.contains("\"objects\"") {
            StateDoc::parse(block, "docs/session-format.md").unwrap();
            examples += 1;
        }
    }
    assert!(examples >= 2, "{examples} examples");
    assert!(
        doc.contains(EXAMPLE),
        "the DESIGN §13 example is not in the docs"
    );
}

fn finite() -> impl Strategy<Value = f32> {
    any::<f32>().prop_filter("finite", |v| v.is_finite())
}

fn mods() -> impl Strategy<Value = Mods> {
    (any::<bool>(), any::<bool>(), any::<bool>()).prop_map(|(shift, alt, ctrl)| Mods {
        shift,
        alt,
        ctrl,
    })
}

fn pose() -> impl Strategy<Value = CameraPose> {
    (
        [finite(), finite(), finite()],
        finite(),
        -90.0f32..=90.0,
        0.01f32..179.0,
        any::<bool>(),
    )
        .prop_map(|(eye, yaw_deg, pitch_deg, fov_y_deg, fly)| CameraPose {
            eye: Vec3::from_array(eye),
            yaw_deg,
            pitch_deg,
            fov_y_deg,
            mode: if fly {
                CameraMode::Fly
            } else {
                CameraMode::Walk
            },
        })
}

fn command() -> impl Strategy<Value = String> {
    let mut names: Vec<String> = COMMANDS.iter().map(|c| c.name.to_string()).collect();
    for o in OPTIONS {
        names.extend(o.values.iter().map(|v| format!("option.{}={v}", o.name)));
    }
    prop::sample::select(names)
}

fn event() -> impl Strategy<Value = Event> {
    let button = prop::sample::select(vec![Button::Left, Button::Middle, Button::Right]);
    prop_oneof![
        [finite(), finite()].prop_map(Event::Pointer),
        [finite(), finite(), finite()].prop_map(|p| Event::PointerWorld(Vec3::from_array(p))),
        (button.clone(), mods()).prop_map(|(b, m)| Event::Down(b, m)),
        (button, mods()).prop_map(|(b, m)| Event::Up(b, m)),
        (prop::sample::select(KEYS), mods()).prop_map(|(k, m)| Event::Key(k.to_string(), m)),
        pose().prop_map(Event::Camera),
        (finite(), finite(), finite(), finite()).prop_map(
            |(forward, strafe, turn_deg, pitch_deg)| {
                Event::Walk {
                    forward,
                    strafe,
                    turn_deg,
                    pitch_deg,
                }
            }
        ),
        command().prop_map(Event::Command),
    ]
}

fn session() -> impl Strategy<Value = Session> {
    let frame = (prop::collection::vec(event(), 0..4), 1u32..=1_000_000)
        .prop_map(|(events, repeat)| Frame { events, repeat });
    (
        1u32..=16_384,
        1u32..=16_384,
        pose(),
        prop::collection::vec(frame, 0..6),
    )
        .prop_map(|(w, h, camera, frames)| Session {
            version: 1,
            viewport: (w, h),
            camera,
            frames,
        })
}

/// One edit of a byte string.
#[derive(Clone, Debug)]
enum Edit {
    Insert(usize, u8),
    Delete(usize),
    Replace(usize, u8),
}

fn edit() -> impl Strategy<Value = Edit> {
    let byte = prop::sample::select(b"{}[]\":,0123456789.e-+ \nabtrufl\\\xc3\xa9\x00".to_vec());
    prop_oneof![
        (any::<usize>(), byte.clone()).prop_map(|(i, b)| Edit::Insert(i, b)),
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), byte).prop_map(|(i, b)| Edit::Replace(i, b)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn canonical_text_round_trips(s in session()) {
        let text = s.to_json();
        let back = Session::parse(&text, "gen.json").map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(&back, &s);
        prop_assert_eq!(back.to_json(), text);
    }

    #[test]
    fn mutated_sessions_never_panic_and_errors_point_inside(edits in prop::collection::vec(edit(), 1..6)) {
        let mut bytes = EXAMPLE.as_bytes().to_vec();
        for e in edits {
            match e {
                Edit::Insert(i, b) => bytes.insert(i % (bytes.len() + 1), b),
                Edit::Delete(i) if !bytes.is_empty() => { bytes.remove(i % bytes.len()); }
                Edit::Replace(i, b) if !bytes.is_empty() => { let n = bytes.len(); bytes[i % n] = b; }
                _ => {}
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        match Session::parse(&text, "m.json") {
            Ok(s) => prop_assert_eq!(Session::parse(&s.to_json(), "c.json").unwrap(), s),
            Err(e) => {
                assert_inside(e.line, e.column, &text);
                prop_assert!(!e.to_string().contains('\n'));
            }
        }
        if let Err(e) = StateDoc::parse(&text, "m.json") {
            assert_inside(e.line, e.column, &text);
        }
        if let Err(e) = hashes::parse(&text, "m.txt") {
            assert_inside(e.line, e.column, &text);
        }
    }
}

#[test]
fn the_fuzz_seeds_read_as_their_names_say() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus/session_parser");
    let read = |name: &str| {
        let path = dir.join(name);
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    };
    for good in [
        "seed-example.json",
        "seed-every-event.json",
        "seed-unicode-crlf.json",
    ] {
        let s = Session::parse(&read(good), good).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(Session::parse(&s.to_json(), good).unwrap(), s);
    }
    let every = Session::parse(&read("seed-every-event.json"), "every").unwrap();
    assert_eq!(every.frame_count(), 1_000_006);
    for bad in ["seed-bad-repeat.json", "seed-bad-command.json"] {
        assert!(Session::parse(&read(bad), bad).is_err(), "{bad}");
    }
    StateDoc::parse(&read("seed-state.json"), "state").unwrap();
    assert_eq!(
        hashes::parse(&read("seed-hashes.txt"), "h").unwrap().len(),
        3
    );
}
