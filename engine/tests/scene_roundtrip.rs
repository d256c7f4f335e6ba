//! Writing a scene with `scene::write` and parsing it back gives the same AST, positions
//! included: this checks the writer and the parser against each other.

use std::path::PathBuf;

use glam::{Vec2, Vec3};
use proptest::prelude::*;
use walkedit_engine::building::plan::{
    Direction, Elevator, Opening, OpeningKind, Rect, Stairs, Storey, Wall,
};
use walkedit_engine::scene::write::{
    behavior_line, class_line, instance_line, joint_line, plugin_line, storey_block,
};
use walkedit_engine::scene::{
    parse_file, Axis, BehaviorDef, ClassDef, ClassSource, FileId, InstanceDef, JointDef, JointKind,
    PluginDef, SceneAst, SourcePos, TransformOp, UpAxis,
};

const NOWHERE: SourcePos = SourcePos {
    file: FileId(0),
    line: 0,
    column: 0,
};

/// The scene's text, in the order `number_lines` assumes.
fn write(ast: &SceneAst) -> String {
    let mut text = String::from("# written by the round-trip test\n");
    for p in &ast.plugins {
        text.push_str(&plugin_line(&p.path.to_string_lossy()));
        text.push('\n');
    }
    for s in &ast.storeys {
        text.push_str(&storey_block(s));
    }
    for c in &ast.classes {
        text.push_str(&class_line(c, None));
        text.push('\n');
    }
    for b in &ast.behaviors {
        text.push_str(&behavior_line(b));
        text.push('\n');
    }
    for j in &ast.joints {
        text.push_str(&joint_line(j));
        text.push('\n');
    }
    for i in &ast.instances {
        text.push_str(&instance_line(i));
        text.push('\n');
    }
    text
}

/// Gives every statement the position `write` puts it at (after one comment line).
fn number_lines(ast: &mut SceneAst) {
    let mut line = 1;
    let mut next = || {
        line += 1;
        SourcePos {
            file: FileId(0),
            line,
            column: 1,
        }
    };
    ast.plugins.iter_mut().for_each(|p| p.at = next());
    for s in &mut ast.storeys {
        s.at = next();
        s.walls.iter_mut().for_each(|w| w.at = next());
        s.openings.iter_mut().for_each(|o| o.at = next());
        s.slabs.iter_mut().for_each(|r| r.at = next());
        s.holes.iter_mut().for_each(|r| r.at = next());
        s.stairs.iter_mut().for_each(|st| st.rect.at = next());
        s.elevators.iter_mut().for_each(|e| e.rect.at = next());
    }
    ast.classes.iter_mut().for_each(|c| c.at = next());
    ast.behaviors.iter_mut().for_each(|b| b.at = next());
    ast.joints.iter_mut().for_each(|j| j.at = next());
    ast.instances.iter_mut().for_each(|i| i.at = next());
}

fn assert_round_trip(mut ast: SceneAst) {
    number_lines(&mut ast);
    let text = write(&ast);
    let parsed = parse_file(&text, FileId(0), "rt.walk")
        .unwrap_or_else(|e| panic!("{e}\n--- text ---\n{text}"));
    assert_eq!(parsed.ast, ast, "--- text ---\n{text}");
}

fn rect(x0: f32, y0: f32, x1: f32, y1: f32) -> Rect {
    Rect {
        min: Vec2::new(x0, y0),
        max: Vec2::new(x1, y1),
        at: NOWHERE,
    }
}

#[test]
fn a_varied_scene_round_trips() {
    let storey = |name: &str, z| Storey {
        name: name.into(),
        z,
        height: 3.25,
        walls: vec![],
        openings: vec![],
        slabs: vec![],
        holes: vec![],
        stairs: vec![],
        elevators: vec![],
        at: NOWHERE,
    };
    let mut ground = storey("ground_0.a:b-c", -0.0);
    ground.walls = vec![
        Wall {
            a: Vec2::new(0.0, 0.0),
            b: Vec2::new(12.5, 0.0),
            thickness: 0.2,
            at: NOWHERE,
        },
        Wall {
            a: Vec2::new(-1e-7, f32::MAX),
            b: Vec2::new(f32::MIN_POSITIVE, -f32::MAX),
            thickness: 1e-45,
            at: NOWHERE,
        },
    ];
    ground.openings = vec![
        Opening {
            a: Vec2::new(1.0, 0.0),
            b: Vec2::new(2.0, 0.0),
            kind: OpeningKind::Door { head: 2.1 },
            leaf: None,
            at: NOWHERE,
        },
        Opening {
            a: Vec2::new(2.5, 0.0),
            b: Vec2::new(3.4, 0.0),
            kind: OpeningKind::Door { head: 2.0 },
            leaf: Some(walkedit_engine::building::plan::DoorLeaf {
                hinge: walkedit_engine::building::plan::LeafEnd::End,
                swing: walkedit_engine::building::plan::Swing::Right,
                open: 37.5,
            }),
            at: NOWHERE,
        },
        Opening {
            a: Vec2::new(4.0, 0.0),
            b: Vec2::new(6.0 / 7.0, 0.1),
            kind: OpeningKind::Window {
                sill: 0.0,
                head: 1.0 / 3.0,
            },
            leaf: None,
            at: NOWHERE,
        },
    ];
    ground.slabs = vec![rect(0.0, 0.0, 12.5, 8.0), rect(-3.0, -2.0, -1.0, 1e30)];
    ground.holes = vec![rect(1.0, 1.0, 2.0, 3.0)];
    ground.stairs = vec![
        Stairs {
            rect: rect(1.0, 1.0, 2.0, 3.0),
            dir: Direction::PosY,
            steps: 17,
        },
        Stairs {
            rect: rect(5.0, 1.0, 7.0, 2.0),
            dir: Direction::NegX,
            steps: 1000,
        },
    ];
    ground.elevators = vec![Elevator {
        name: "lift-1".into(),
        rect: rect(9.0, 6.0, 10.5, 7.5),
        stops: vec![-3.0, 0.0, 3.25, 6.5],
    }];
    let mut upper = storey("upper", 3.25);
    upper.stairs = vec![
        Stairs {
            rect: rect(0.0, 0.0, 1.0, 1.0),
            dir: Direction::PosX,
            steps: 1,
        },
        Stairs {
            rect: rect(0.0, 0.0, 1.0, 1.0),
            dir: Direction::NegY,
            steps: 2,
        },
    ];
    let class = |name: &str, source| ClassDef {
        name: name.into(),
        source,
        at: NOWHERE,
    };
    let ast = SceneAst {
        plugins: vec![PluginDef {
            path: PathBuf::from(r#"plug-ins/my "best" snap\v2.luau"#),
            at: NOWHERE,
        }],
        storeys: vec![ground, upper, storey("empty", 100.0)],
        classes: vec![
            class(
                "chair",
                ClassSource::Mesh {
                    path: PathBuf::from(r#"models/my "best" chair\v2 #1.obj"#),
                    up: UpAxis::Y,
                    scale: 0.01,
                },
            ),
            class(
                "lamp",
                ClassSource::Mesh {
                    path: PathBuf::from("lamp.obj"),
                    up: UpAxis::Z,
                    scale: 1.0,
                },
            ),
            class(
                "desk",
                ClassSource::Box {
                    w: 1.6,
                    d: 0.8,
                    h: 0.75,
                },
            ),
            class(
                "cup",
                ClassSource::Cylinder {
                    r: 0.04,
                    h: 0.1,
                    sides: 3,
                },
            ),
            class(
                "ramp",
                ClassSource::Wedge {
                    w: 1.0,
                    d: 2.0,
                    h: 0.5,
                },
            ),
        ],
        behaviors: vec![
            BehaviorDef {
                class: "chair".into(),
                relocation: "on-horizontal".into(),
                associations: vec!["pseudo-gravity".into(), "stop-at-wall".into()],
                at: NOWHERE,
            },
            BehaviorDef {
                class: "lamp".into(),
                relocation: "on-surface".into(),
                associations: vec![],
                at: NOWHERE,
            },
        ],
        joints: vec![
            JointDef {
                class: "chair".into(),
                part: "seat.back".into(),
                kind: JointKind::Hinge {
                    pivot: Vec3::new(0.0, 0.2, 0.45),
                },
                axis: Axis::X,
                min: -15.0,
                max: 30.5,
                at: NOWHERE,
            },
            JointDef {
                class: "desk".into(),
                part: "drawer".into(),
                kind: JointKind::Slide,
                axis: Axis::Y,
                min: -0.4,
                max: 0.0,
                at: NOWHERE,
            },
        ],
        instances: vec![
            InstanceDef {
                name: "chair1".into(),
                class: "chair".into(),
                ops: vec![],
                joints: Vec::new(),
                at: NOWHERE,
            },
            InstanceDef {
                name: "desk.3:12".into(),
                class: "desk".into(),
                ops: vec![
                    TransformOp::Translate(Vec3::new(1.5, -2.25, 0.0)),
                    TransformOp::Rotate(Axis::Z, 90.0),
                    TransformOp::Rotate(Axis::Y, -0.1),
                    TransformOp::Scale(Vec3::splat(2.0)),
                    TransformOp::Scale(Vec3::new(1.0, -2.0, 3.0)),
                    TransformOp::Mirror(Axis::X),
                    TransformOp::Translate(Vec3::ZERO),
                ],
                joints: Vec::new(),
                at: NOWHERE,
            },
        ],
        warnings: vec![],
    };
    assert_round_trip(ast);
}

// ---- random scenes ----

fn finite() -> impl Strategy<Value = f32> {
    prop_oneof![
        any::<f32>().prop_filter("finite", |v| v.is_finite()),
        -1000.0f32..1000.0,
        (-100i32..100).prop_map(|i| i as f32 * 0.25),
    ]
}

fn positive() -> impl Strategy<Value = f32> {
    finite()
        .prop_map(f32::abs)
        .prop_filter("positive", |v| *v > 0.0)
}

fn nonzero() -> impl Strategy<Value = f32> {
    finite().prop_filter("non-zero", |v| *v != 0.0)
}

fn name() -> impl Strategy<Value = String> {
    "[A-Za-z0-9_.:-]{1,12}"
}

fn point() -> impl Strategy<Value = Vec2> {
    (finite(), finite()).prop_map(|(x, y)| Vec2::new(x, y))
}

fn segment() -> impl Strategy<Value = (Vec2, Vec2)> {
    (point(), point()).prop_filter("non-zero length", |(a, b)| a != b)
}

fn a_rect() -> impl Strategy<Value = Rect> {
    (point(), point())
        .prop_filter("non-zero area", |(a, b)| a.x != b.x && a.y != b.y)
        .prop_map(|(a, b)| Rect {
            min: a.min(b),
            max: a.max(b),
            at: NOWHERE,
        })
}

fn direction() -> impl Strategy<Value = Direction> {
    prop_oneof![
        Just(Direction::PosX),
        Just(Direction::NegX),
        Just(Direction::PosY),
        Just(Direction::NegY)
    ]
}

fn axis() -> impl Strategy<Value = Axis> {
    prop_oneof![Just(Axis::X), Just(Axis::Y), Just(Axis::Z)]
}

fn opening() -> impl Strategy<Value = Opening> {
    let door = positive().prop_map(|head| OpeningKind::Door { head });
    let window = (positive(), positive())
        .prop_filter("sill below head", |(s, h)| s != h)
        .prop_map(|(s, h)| OpeningKind::Window {
            sill: s.min(h),
            head: s.max(h),
        });
    let zero_sill = positive().prop_map(|head| OpeningKind::Window { sill: 0.0, head });
    (segment(), prop_oneof![door, window, zero_sill]).prop_map(|((a, b), kind)| Opening {
        a,
        b,
        kind,
        leaf: None,
        at: NOWHERE,
    })
}

fn storey() -> impl Strategy<Value = Storey> {
    let wall = (segment(), positive()).prop_map(|((a, b), thickness)| Wall {
        a,
        b,
        thickness,
        at: NOWHERE,
    });
    let stairs = (a_rect(), direction(), 1u32..=1000).prop_map(|(rect, dir, steps)| Stairs {
        rect,
        dir,
        steps,
    });
    let elevator = (
        name(),
        a_rect(),
        prop::collection::vec(finite(), 2..10).prop_map(|mut v| {
            v.sort_by(f32::total_cmp);
            v.dedup_by(|a, b| a == b);
            v
        }),
    )
        .prop_filter("two stops", |(_, _, stops)| stops.len() >= 2)
        .prop_map(|(name, rect, stops)| Elevator { name, rect, stops });
    (
        name(),
        finite(),
        positive(),
        prop::collection::vec(wall, 0..4),
        prop::collection::vec(opening(), 0..4),
        prop::collection::vec(a_rect(), 0..3),
        prop::collection::vec(a_rect(), 0..3),
        prop::collection::vec(stairs, 0..3),
        prop::collection::vec(elevator, 0..2),
    )
        .prop_map(
            |(name, z, height, walls, openings, slabs, holes, stairs, elevators)| Storey {
                name,
                z,
                height,
                walls,
                openings,
                slabs,
                holes,
                stairs,
                elevators,
                at: NOWHERE,
            },
        )
}

fn class() -> impl Strategy<Value = ClassDef> {
    let mesh = (
        r##"[A-Za-z0-9 _./\\"#=-]{1,24}"##,
        prop_oneof![Just(UpAxis::Y), Just(UpAxis::Z)],
        prop_oneof![Just(1.0f32), positive()],
    )
        .prop_map(|(path, up, scale)| ClassSource::Mesh {
            path: PathBuf::from(path),
            up,
            scale,
        });
    let boxed =
        (positive(), positive(), positive()).prop_map(|(w, d, h)| ClassSource::Box { w, d, h });
    let wedge =
        (positive(), positive(), positive()).prop_map(|(w, d, h)| ClassSource::Wedge { w, d, h });
    let cylinder = (positive(), positive(), 3u32..=1024)
        .prop_map(|(r, h, sides)| ClassSource::Cylinder { r, h, sides });
    (name(), prop_oneof![mesh, boxed, wedge, cylinder]).prop_map(|(name, source)| ClassDef {
        name,
        source,
        at: NOWHERE,
    })
}

fn behavior() -> impl Strategy<Value = BehaviorDef> {
    (name(), name(), prop::collection::vec(name(), 0..4)).prop_map(
        |(class, relocation, associations)| BehaviorDef {
            class,
            relocation,
            associations,
            at: NOWHERE,
        },
    )
}

fn joint() -> impl Strategy<Value = JointDef> {
    let slide = Just(JointKind::Slide);
    let hinge = (finite(), finite(), finite()).prop_map(|(x, y, z)| JointKind::Hinge {
        pivot: Vec3::new(x, y, z),
    });
    (
        name(),
        name(),
        prop_oneof![slide, hinge],
        axis(),
        finite(),
        finite(),
    )
        .prop_map(|(class, part, kind, axis, a, b)| JointDef {
            class,
            part,
            kind,
            axis,
            min: a.min(b),
            max: a.max(b),
            at: NOWHERE,
        })
}

fn op() -> impl Strategy<Value = TransformOp> {
    prop_oneof![
        (finite(), finite(), finite())
            .prop_map(|(x, y, z)| TransformOp::Translate(Vec3::new(x, y, z))),
        (axis(), finite()).prop_map(|(a, d)| TransformOp::Rotate(a, d)),
        nonzero().prop_map(|s| TransformOp::Scale(Vec3::splat(s))),
        (nonzero(), nonzero(), nonzero())
            .prop_map(|(x, y, z)| TransformOp::Scale(Vec3::new(x, y, z))),
        axis().prop_map(TransformOp::Mirror),
    ]
}

fn instance() -> impl Strategy<Value = InstanceDef> {
    (name(), name(), prop::collection::vec(op(), 0..6)).prop_map(|(name, class, ops)| InstanceDef {
        name,
        class,
        ops,
        joints: Vec::new(),
        at: NOWHERE,
    })
}

fn scene() -> impl Strategy<Value = SceneAst> {
    (
        prop::collection::vec(storey(), 0..3),
        prop::collection::vec(class(), 0..5),
        prop::collection::vec(behavior(), 0..3),
        prop::collection::vec(joint(), 0..3),
        prop::collection::vec(instance(), 0..5),
    )
        .prop_map(
            |(storeys, classes, behaviors, joints, instances)| SceneAst {
                plugins: vec![],
                storeys,
                classes,
                behaviors,
                joints,
                instances,
                warnings: vec![],
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_scenes_round_trip(ast in scene()) {
        assert_round_trip(ast);
    }
}
