//! The AST a preset hands out is exactly what its files say: a small reader of the scene
//! statements (independent of the real parser) follows the includes from the root file,
//! numbers the files in the order it meets them and rebuilds every statement with its file,
//! line and column; the result must equal `Generated::ast`.

use std::path::PathBuf;

use glam::{Vec2, Vec3};
use walkedit_engine::building::plan::{
    Direction, DoorLeaf, Elevator, LeafEnd, Opening, OpeningKind, Rect, Stairs, Storey, Swing, Wall,
};
use walkedit_engine::generate::{generate, Generated, Preset};
use walkedit_engine::scene::{
    Axis, BehaviorDef, ClassDef, ClassSource, FileId, InstanceDef, JointDef, JointKind, SceneAst,
    SourcePos, TransformOp, UpAxis,
};

struct Reader<'a> {
    g: &'a Generated,
    order: Vec<String>,
    ast: SceneAst,
}

fn num(s: &str) -> f32 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s}"))
}

fn key<'t>(tok: &'t str, name: &str) -> &'t str {
    tok.strip_prefix(name)
        .and_then(|t| t.strip_prefix('='))
        .unwrap_or_else(|| panic!("expected {name}=…, got {tok}"))
}

fn rect(t: &[&str], at: SourcePos) -> Rect {
    let (a, b) = (
        Vec2::new(num(t[0]), num(t[1])),
        Vec2::new(num(t[2]), num(t[3])),
    );
    Rect {
        min: a.min(b),
        max: a.max(b),
        at,
    }
}

fn axis(s: &str) -> Axis {
    match s {
        "x" => Axis::X,
        "y" => Axis::Y,
        "z" => Axis::Z,
        _ => panic!("axis {s}"),
    }
}

impl Reader<'_> {
    fn storey(&mut self) -> &mut Storey {
        self.ast
            .storeys
            .last_mut()
            .expect("a storey before its plan")
    }

    fn read(&mut self, path: &str) {
        let id = self.order.len();
        assert_eq!(
            self.g.files.get(id).map(|f| f.path.as_str()),
            Some(path),
            "file {id} is not the {id}th file met"
        );
        self.order.push(path.to_string());
        let text = self.g.files[id].text.clone();
        let dir = path.rsplit_once('/').map_or("", |(d, _)| d);
        for (n, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap();
            let col = line.len() - line.trim_start().len() + 1;
            let t: Vec<&str> = line.split_whitespace().collect();
            if t.is_empty() {
                continue;
            }
            let at = SourcePos {
                file: FileId(id as u32),
                line: n as u32 + 1,
                column: col as u32,
            };
            let unquote = |s: &str| s.trim_matches('"').to_string();
            match t[0] {
                "include" => {
                    let p = unquote(t[1]);
                    let full = if dir.is_empty() {
                        p
                    } else {
                        format!("{dir}/{p}")
                    };
                    self.read(&full);
                }
                "storey" => self.ast.storeys.push(Storey {
                    name: t[1].into(),
                    z: num(t[2]),
                    height: num(t[3]),
                    walls: vec![],
                    openings: vec![],
                    slabs: vec![],
                    holes: vec![],
                    stairs: vec![],
                    elevators: vec![],
                    at,
                }),
                "wall" => {
                    let w = Wall {
                        a: Vec2::new(num(t[1]), num(t[2])),
                        b: Vec2::new(num(t[3]), num(t[4])),
                        thickness: num(key(t[5], "thickness")),
                        at,
                    };
                    self.storey().walls.push(w);
                }
                "door" | "window" => {
                    let kind = if t[0] == "door" {
                        OpeningKind::Door {
                            head: num(key(t[5], "head")),
                        }
                    } else {
                        OpeningKind::Window {
                            sill: num(key(t[5], "sill")),
                            head: num(key(t[6], "head")),
                        }
                    };
                    // `leaf=<start|end> swing=<left|right> open=<deg>` after the head.
                    let leaf = (t[0] == "door" && t.len() > 6).then(|| DoorLeaf {
                        hinge: match key(t[6], "leaf") {
                            "start" => LeafEnd::Start,
                            _ => LeafEnd::End,
                        },
                        swing: match key(t[7], "swing") {
                            "left" => Swing::Left,
                            _ => Swing::Right,
                        },
                        open: num(key(t[8], "open")),
                    });
                    let o = Opening {
                        a: Vec2::new(num(t[1]), num(t[2])),
                        b: Vec2::new(num(t[3]), num(t[4])),
                        kind,
                        leaf,
                        at,
                    };
                    self.storey().openings.push(o);
                }
                "slab" => {
                    let r = rect(&t[1..5], at);
                    self.storey().slabs.push(r);
                }
                "hole" => {
                    let r = rect(&t[1..5], at);
                    self.storey().holes.push(r);
                }
                "stairs" => {
                    let dir = match key(t[5], "dir") {
                        "+x" => Direction::PosX,
                        "-x" => Direction::NegX,
                        "+y" => Direction::PosY,
                        "-y" => Direction::NegY,
                        d => panic!("dir {d}"),
                    };
                    let s = Stairs {
                        rect: rect(&t[1..5], at),
                        dir,
                        steps: key(t[6], "steps").parse().unwrap(),
                    };
                    self.storey().stairs.push(s);
                }
                "elevator" => {
                    let e = Elevator {
                        name: t[1].into(),
                        rect: rect(&t[2..6], at),
                        stops: key(t[6], "stops").split(',').map(num).collect(),
                    };
                    self.storey().elevators.push(e);
                }
                "mesh" => {
                    let mut up = UpAxis::Z;
                    let mut scale = 1.0;
                    for opt in &t[3..] {
                        if let Some(v) = opt.strip_prefix("up=") {
                            up = if v == "y" { UpAxis::Y } else { UpAxis::Z };
                        } else {
                            scale = num(key(opt, "scale"));
                        }
                    }
                    self.ast.classes.push(ClassDef {
                        name: t[1].into(),
                        source: ClassSource::Mesh {
                            path: PathBuf::from(unquote(t[2])),
                            up,
                            scale,
                        },
                        at,
                    });
                }
                "box" | "wedge" => {
                    let (w, d, h) = (num(t[2]), num(t[3]), num(t[4]));
                    let source = if t[0] == "box" {
                        ClassSource::Box { w, d, h }
                    } else {
                        ClassSource::Wedge { w, d, h }
                    };
                    self.ast.classes.push(ClassDef {
                        name: t[1].into(),
                        source,
                        at,
                    });
                }
                "cylinder" => self.ast.classes.push(ClassDef {
                    name: t[1].into(),
                    source: ClassSource::Cylinder {
                        r: num(t[2]),
                        h: num(t[3]),
                        sides: key(t[4], "sides").parse().unwrap(),
                    },
                    at,
                }),
                "joint" => self.ast.joints.push(JointDef {
                    class: t[1].into(),
                    part: t[2].into(),
                    kind: JointKind::Slide,
                    axis: axis(t[4]),
                    min: num(t[5]),
                    max: num(t[6]),
                    at,
                }),
                "behave" => self.ast.behaviors.push(BehaviorDef {
                    class: t[1].into(),
                    relocation: t[2].into(),
                    associations: t[3..].iter().map(|s| (*s).to_string()).collect(),
                    at,
                }),
                "instance" => {
                    let mut ops = Vec::new();
                    let mut i = 3;
                    while i < t.len() {
                        match t[i] {
                            "translate" => {
                                ops.push(TransformOp::Translate(Vec3::new(
                                    num(t[i + 1]),
                                    num(t[i + 2]),
                                    num(t[i + 3]),
                                )));
                                i += 4;
                            }
                            "rotate" => {
                                ops.push(TransformOp::Rotate(axis(t[i + 1]), num(t[i + 2])));
                                i += 3;
                            }
                            "mirror" => {
                                ops.push(TransformOp::Mirror(axis(t[i + 1])));
                                i += 2;
                            }
                            op => panic!("op {op}"),
                        }
                    }
                    self.ast.instances.push(InstanceDef {
                        name: t[1].into(),
                        class: t[2].into(),
                        ops,
                        joints: Vec::new(),
                        at,
                    });
                }
                other => panic!("{path}:{}: unknown statement {other}", n + 1),
            }
        }
    }
}

fn reread(g: &Generated) -> (SceneAst, Vec<String>) {
    let mut r = Reader {
        g,
        order: Vec::new(),
        ast: SceneAst::default(),
    };
    r.read(&g.files[0].path);
    (r.ast, r.order)
}

#[test]
fn every_preset_rereads_to_its_ast() {
    for preset in Preset::ALL {
        let g = generate(preset, 5);
        assert_eq!(g.files[0].path, format!("{preset}.walk"));
        let (ast, order) = reread(&g);
        assert_eq!(
            order.len(),
            g.files.len(),
            "{preset}: a file is not included"
        );
        assert_eq!(ast.storeys, g.ast.storeys, "{preset}: storeys differ");
        assert_eq!(ast.classes, g.ast.classes, "{preset}: classes differ");
        assert_eq!(
            ast.behaviors, g.ast.behaviors,
            "{preset}: behaviours differ"
        );
        assert_eq!(
            ast.instances.len(),
            g.ast.instances.len(),
            "{preset}: instance count"
        );
        for (a, b) in ast.instances.iter().zip(&g.ast.instances) {
            assert_eq!(a, b, "{preset}");
        }
        assert!(g.ast.warnings.is_empty());
    }
}

#[test]
fn the_layout_is_root_classes_storeys_rooms() {
    let g = generate(Preset::Hall, 1);
    assert_eq!(g.files[1].path, "models/classes.walk");
    let storeys: Vec<&str> = g.files[2..2 + g.ast.storeys.len()]
        .iter()
        .map(|f| f.path.as_str())
        .collect();
    for (path, s) in storeys.iter().zip(&g.ast.storeys) {
        assert_eq!(*path, format!("storeys/{}.walk", s.name));
    }
    for f in &g.files[2 + g.ast.storeys.len()..] {
        assert!(f.path.starts_with("rooms/"), "{}", f.path);
        assert_eq!(f.path.matches('/').count(), 2, "{}", f.path);
    }
    // Every instance statement is in a room file, every class in classes.walk.
    let rooms_from = 2 + g.ast.storeys.len() as u32;
    assert!(g.ast.instances.iter().all(|i| i.at.file.0 >= rooms_from));
    assert!(g.ast.classes.iter().all(|c| c.at.file == FileId(1)));
}
