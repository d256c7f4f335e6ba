//! Every scene statement parsed into the expected AST, positions included.

use std::path::PathBuf;

use glam::{Vec2, Vec3};
use walkedit_engine::building::plan::{
    Direction, Elevator, Opening, OpeningKind, Rect, Stairs, Storey, Wall, DEFAULT_DOOR_HEAD,
    DEFAULT_WALL_THICKNESS,
};
use walkedit_engine::scene::parse::{NameKind, NameSite};
use walkedit_engine::scene::{
    parse_file, Axis, BehaviorDef, ClassDef, ClassSource, FileId, InstanceDef, JointDef, JointKind,
    JointValue, ParsedFile, PluginDef, SceneAst, SourcePos, TransformOp, UpAxis,
};

fn parse(text: &str) -> ParsedFile {
    parse_file(text, FileId(3), "t.walk").unwrap_or_else(|e| panic!("{e}"))
}

fn at(line: u32, column: u32) -> SourcePos {
    SourcePos {
        file: FileId(3),
        line,
        column,
    }
}

fn rect(x0: f32, y0: f32, x1: f32, y1: f32, pos: SourcePos) -> Rect {
    Rect {
        min: Vec2::new(x0, y0),
        max: Vec2::new(x1, y1),
        at: pos,
    }
}

const EVERY_STATEMENT: &str = r#"# A scene with one of every statement.
storey ground 0 3.5
wall 0 0 10 0
  wall 10 0 10 8 thickness=0.3   # indented
door 2 0 3 0
door 10 2 10 3 head=2.4
window 5 0 7 0 sill=0.9 head=2.1
slab 10 8 0 0
hole 1 1 2 3
stairs 4 1 6 5 dir=+y steps=16
elevator lift.a 8 6 9 7 stops=0,3.5,7

storey first 3.5 3
wall -1e1 0 1.5E1 0
mesh chair "models/my chair.obj" up=y scale=0.01
mesh lamp "lamp.obj"
box desk-3.12 1.6 0.8 0.75
cylinder cup 0.04 0.1
cylinder column 0.2 3 sides=8
wedge ramp 1 2 0.5
behave chair on-horizontal pseudo-gravity stop-at-wall
behave lamp on-surface
instance chair1 chair
instance desk:1 desk-3.12 translate 1 2 0 rotate z 90 rotate x -5 scale 2 scale 1 2 3 mirror y translate 0 0 0.5 joint drawer 0.25 joint door -30
plugin "plugins/grid snap.luau"
joint desk-3.12 drawer slide y 0 0.4
joint desk-3.12 door hinge z 0.4 -0.3 0 -90 0
"#;

#[test]
fn every_statement_parses_into_the_expected_ast() {
    let parsed = parse(EVERY_STATEMENT);
    let expected = SceneAst {
        plugins: vec![PluginDef {
            path: "plugins/grid snap.luau".into(),
            at: at(25, 1),
        }],
        storeys: vec![
            Storey {
                name: "ground".into(),
                z: 0.0,
                height: 3.5,
                walls: vec![
                    Wall {
                        a: Vec2::new(0.0, 0.0),
                        b: Vec2::new(10.0, 0.0),
                        thickness: DEFAULT_WALL_THICKNESS,
                        at: at(3, 1),
                    },
                    Wall {
                        a: Vec2::new(10.0, 0.0),
                        b: Vec2::new(10.0, 8.0),
                        thickness: 0.3,
                        at: at(4, 3),
                    },
                ],
                openings: vec![
                    Opening {
                        a: Vec2::new(2.0, 0.0),
                        b: Vec2::new(3.0, 0.0),
                        kind: OpeningKind::Door {
                            head: DEFAULT_DOOR_HEAD,
                        },
                        leaf: None,
                        at: at(5, 1),
                    },
                    Opening {
                        a: Vec2::new(10.0, 2.0),
                        b: Vec2::new(10.0, 3.0),
                        kind: OpeningKind::Door { head: 2.4 },
                        leaf: None,
                        at: at(6, 1),
                    },
                    Opening {
                        a: Vec2::new(5.0, 0.0),
                        b: Vec2::new(7.0, 0.0),
                        kind: OpeningKind::Window {
                            sill: 0.9,
                            head: 2.1,
                        },
                        leaf: None,
                        at: at(7, 1),
                    },
                ],
                // `slab 10 8 0 0` is normalised to min (0, 0), max (10, 8).
                slabs: vec![rect(0.0, 0.0, 10.0, 8.0, at(8, 1))],
                holes: vec![rect(1.0, 1.0, 2.0, 3.0, at(9, 1))],
                stairs: vec![Stairs {
                    rect: rect(4.0, 1.0, 6.0, 5.0, at(10, 1)),
                    dir: Direction::PosY,
                    steps: 16,
                }],
                elevators: vec![Elevator {
                    name: "lift.a".into(),
                    rect: rect(8.0, 6.0, 9.0, 7.0, at(11, 1)),
                    stops: vec![0.0, 3.5, 7.0],
                }],
                at: at(2, 1),
            },
            Storey {
                name: "first".into(),
                z: 3.5,
                height: 3.0,
                walls: vec![Wall {
                    a: Vec2::new(-10.0, 0.0),
                    b: Vec2::new(15.0, 0.0),
                    thickness: DEFAULT_WALL_THICKNESS,
                    at: at(14, 1),
                }],
                openings: vec![],
                slabs: vec![],
                holes: vec![],
                stairs: vec![],
                elevators: vec![],
                at: at(13, 1),
            },
        ],
        classes: vec![
            ClassDef {
                name: "chair".into(),
                source: ClassSource::Mesh {
                    path: PathBuf::from("models/my chair.obj"),
                    up: UpAxis::Y,
                    scale: 0.01,
                },
                at: at(15, 1),
            },
            ClassDef {
                name: "lamp".into(),
                source: ClassSource::Mesh {
                    path: PathBuf::from("lamp.obj"),
                    up: UpAxis::Z,
                    scale: 1.0,
                },
                at: at(16, 1),
            },
            ClassDef {
                name: "desk-3.12".into(),
                source: ClassSource::Box {
                    w: 1.6,
                    d: 0.8,
                    h: 0.75,
                },
                at: at(17, 1),
            },
            ClassDef {
                name: "cup".into(),
                source: ClassSource::Cylinder {
                    r: 0.04,
                    h: 0.1,
                    sides: 24,
                },
                at: at(18, 1),
            },
            ClassDef {
                name: "column".into(),
                source: ClassSource::Cylinder {
                    r: 0.2,
                    h: 3.0,
                    sides: 8,
                },
                at: at(19, 1),
            },
            ClassDef {
                name: "ramp".into(),
                source: ClassSource::Wedge {
                    w: 1.0,
                    d: 2.0,
                    h: 0.5,
                },
                at: at(20, 1),
            },
        ],
        behaviors: vec![
            BehaviorDef {
                class: "chair".into(),
                relocation: "on-horizontal".into(),
                associations: vec!["pseudo-gravity".into(), "stop-at-wall".into()],
                at: at(21, 1),
            },
            BehaviorDef {
                class: "lamp".into(),
                relocation: "on-surface".into(),
                associations: vec![],
                at: at(22, 1),
            },
        ],
        joints: vec![
            JointDef {
                class: "desk-3.12".into(),
                part: "drawer".into(),
                kind: JointKind::Slide,
                axis: Axis::Y,
                min: 0.0,
                max: 0.4,
                at: at(26, 1),
            },
            JointDef {
                class: "desk-3.12".into(),
                part: "door".into(),
                kind: JointKind::Hinge {
                    pivot: Vec3::new(0.4, -0.3, 0.0),
                },
                axis: Axis::Z,
                min: -90.0,
                max: 0.0,
                at: at(27, 1),
            },
        ],
        instances: vec![
            InstanceDef {
                name: "chair1".into(),
                class: "chair".into(),
                ops: vec![],
                joints: Vec::new(),
                at: at(23, 1),
            },
            InstanceDef {
                name: "desk:1".into(),
                class: "desk-3.12".into(),
                ops: vec![
                    TransformOp::Translate(Vec3::new(1.0, 2.0, 0.0)),
                    TransformOp::Rotate(Axis::Z, 90.0),
                    TransformOp::Rotate(Axis::X, -5.0),
                    TransformOp::Scale(Vec3::splat(2.0)),
                    TransformOp::Scale(Vec3::new(1.0, 2.0, 3.0)),
                    TransformOp::Mirror(Axis::Y),
                    TransformOp::Translate(Vec3::new(0.0, 0.0, 0.5)),
                ],
                joints: vec![
                    JointValue {
                        part: "drawer".into(),
                        value: 0.25,
                        at: at(24, 120),
                    },
                    JointValue {
                        part: "door".into(),
                        value: -30.0,
                        at: at(24, 138),
                    },
                ],
                at: at(24, 1),
            },
        ],
        warnings: vec![],
    };
    // Compare piece by piece first for readable failures, then the whole.
    assert_eq!(parsed.ast.storeys, expected.storeys);
    assert_eq!(parsed.ast.classes, expected.classes);
    assert_eq!(parsed.ast.behaviors, expected.behaviors);
    assert_eq!(parsed.ast.joints, expected.joints);
    assert_eq!(parsed.ast.instances, expected.instances);
    assert_eq!(parsed.ast, expected);
    assert!(parsed.includes.is_empty());
}

#[test]
fn name_sites_point_at_the_name_tokens() {
    let parsed = parse("storey g 0 3\n  elevator e1 0 0 1 1 stops=0,3\nbox b 1 1 1\nbehave  b on-horizontal\ninstance i1   b\n");
    let site = |kind, name: &str, line, column| NameSite {
        kind,
        name: name.into(),
        at: at(line, column),
    };
    assert_eq!(
        parsed.names,
        vec![
            site(NameKind::Storey, "g", 1, 8),
            site(NameKind::Elevator, "e1", 2, 12),
            site(NameKind::Class, "b", 3, 5),
            site(NameKind::BehaviorClass, "b", 4, 9),
            site(NameKind::Instance, "i1", 5, 10),
            site(NameKind::InstanceClass, "b", 5, 15),
        ]
    );
}

#[test]
fn includes_record_their_place_among_the_statements() {
    let parsed =
        parse("box a 1 1 1\ninclude \"rooms/x y.walk\"\ninstance i a\ninclude \"b.walk\" # last\n");
    let places: Vec<_> = parsed
        .includes
        .iter()
        .map(|i| (i.path.as_str(), i.at, i.before.classes, i.before.instances))
        .collect();
    assert_eq!(
        places,
        vec![
            ("rooms/x y.walk", at(2, 1), 1, 0),
            ("b.walk", at(4, 1), 1, 1)
        ]
    );
}

#[test]
fn plan_statements_follow_the_most_recent_storey() {
    let parsed = parse("storey a 0 3\nstorey b 3 3\nwall 0 0 1 0\n");
    assert!(parsed.ast.storeys[0].walls.is_empty());
    assert_eq!(parsed.ast.storeys[1].walls.len(), 1);
}

#[test]
fn layout_details_blank_lines_crlf_tabs_and_bom() {
    let parsed = parse("\u{feff}# c\r\n\r\n\tbox\tb 1 2 3\r\n   \r\n");
    assert_eq!(parsed.ast.classes.len(), 1);
    assert_eq!(parsed.ast.classes[0].at, at(3, 2));
    // Options in any order, numbers in scientific notation and with signs.
    let parsed = parse("storey s -0.5 +3\nwindow 0 0 1e0 0 head=2 sill=.5\n");
    assert_eq!(
        parsed.ast.storeys[0].openings[0].kind,
        OpeningKind::Window {
            sill: 0.5,
            head: 2.0
        }
    );
    assert_eq!(parsed.ast.storeys[0].z, -0.5);
}

#[test]
fn stairs_directions_and_limits() {
    for (text, dir) in [
        ("+x", Direction::PosX),
        ("-x", Direction::NegX),
        ("+y", Direction::PosY),
        ("-y", Direction::NegY),
    ] {
        let parsed = parse(&format!(
            "storey s 0 3\nstairs 0 0 1 1 steps=1 dir={text}\n"
        ));
        assert_eq!(parsed.ast.storeys[0].stairs[0].dir, dir);
        assert_eq!(parsed.ast.storeys[0].stairs[0].steps, 1);
    }
    let parsed =
        parse("storey s 0 3\nstairs 0 0 1 1 dir=+x steps=1000\ncylinder c 1 1 sides=1024\n");
    assert_eq!(parsed.ast.storeys[0].stairs[0].steps, 1000);
    assert_eq!(
        parsed.ast.classes[0].source,
        ClassSource::Cylinder {
            r: 1.0,
            h: 1.0,
            sides: 1024
        }
    );
}

#[test]
fn elevator_with_the_most_stops() {
    let stops: Vec<String> = (0..256).map(|i| (i * 3).to_string()).collect();
    let parsed = parse(&format!(
        "storey s 0 3\nelevator e 0 0 1 1 stops={}\n",
        stops.join(",")
    ));
    assert_eq!(parsed.ast.storeys[0].elevators[0].stops.len(), 256);
}
