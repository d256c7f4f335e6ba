//! Parsing one scene file's text into statements.
//!
//! [`parse_file`] is a pure function of one file's text: it knows nothing of other files or of
//! the disk, so it can be fuzzed and tested alone. It checks everything that one line (and the
//! file's own storey order) can tell — statement and option names, argument counts, numbers,
//! limits — and records, for the loader, where each `include` sits among the other statements
//! and where each name is declared or used. Checks that need every file (unique names, known
//! classes) are the loader's, in `check.rs`.
//!
//! Plan statements (`wall door window slab hole stairs elevator`) belong to the most recent
//! `storey` of the same file. Mesh paths are kept as written; the loader resolves them against
//! the declaring file's folder.

use std::path::PathBuf;

use glam::{Vec2, Vec3};

use crate::building::plan::{
    Direction, DoorLeaf, Elevator, LeafEnd, Opening, OpeningKind, Rect, Stairs, Storey, Swing,
    Wall, DEFAULT_DOOR_HEAD, DEFAULT_WALL_THICKNESS, MAX_DOOR_OPEN,
};
use crate::scene::error::shown;
use crate::scene::lexer::{tokenize, Token, TokenKind};
use crate::scene::{
    Axis, BehaviorDef, ClassDef, ClassSource, FileId, InstanceDef, JointDef, JointKind, JointValue,
    PluginDef, SceneAst, SceneError, SourcePos, TransformOp, UpAxis,
};

/// The default number of sides of a `cylinder`.
pub const DEFAULT_CYLINDER_SIDES: u32 = 24;
/// The most sides a `cylinder` may have.
pub const MAX_CYLINDER_SIDES: u32 = 1024;
/// The most steps a flight of `stairs` may have.
pub const MAX_STAIRS_STEPS: u32 = 1000;
/// The most stops an `elevator` may have.
pub const MAX_ELEVATOR_STOPS: usize = 256;

/// Every statement keyword, for messages.
const STATEMENTS: &str =
    "include, plugin, storey, wall, door, window, slab, hole, stairs, elevator, mesh, box, cylinder, wedge, behave, joint, instance";

/// What a name in the source declares or refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum NameKind {
    /// The name of a `storey`.
    Storey,
    /// The name of an `elevator`.
    Elevator,
    /// The name of a class (`mesh`, `box`, `cylinder`, `wedge`).
    Class,
    /// The name of an `instance`.
    Instance,
    /// A class named by an `instance`.
    InstanceClass,
    /// A class named by a `behave` line.
    BehaviorClass,
    /// A class named by a `joint` line.
    JointClass,
}

/// A name token in the source: what it is, its text and where it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NameSite {
    /// Declaration or reference, and of what.
    pub kind: NameKind,
    /// The name.
    pub name: String,
    /// The name token's position.
    pub at: SourcePos,
}

/// How many statements of each list came before a point in a file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StatementCounts {
    /// Storeys.
    pub storeys: usize,
    /// Classes.
    pub classes: usize,
    /// Behaviour lines.
    pub behaviors: usize,
    /// Joint lines.
    pub joints: usize,
    /// Instances.
    pub instances: usize,
    /// Name sites.
    pub names: usize,
    /// Warnings.
    pub warnings: usize,
}

/// An `include` statement.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IncludeDef {
    /// The path as written (relative to the including file's folder).
    pub path: String,
    /// Where the statement is.
    pub at: SourcePos,
    /// How many statements of the file came before it: the included file's statements go
    /// there.
    pub before: StatementCounts,
}

/// One file's statements.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParsedFile {
    /// The statements of this file alone; mesh paths as written.
    pub ast: SceneAst,
    /// Its `include` statements, in order.
    pub includes: Vec<IncludeDef>,
    /// Every declared or referenced name, in order.
    pub names: Vec<NameSite>,
}

/// A problem on one line, before the file's display name is attached.
struct LineError {
    column: u32,
    message: String,
}

type LineResult<T> = Result<T, LineError>;

fn fail<T>(column: u32, message: impl Into<String>) -> LineResult<T> {
    Err(LineError {
        column,
        message: message.into(),
    })
}

/// Parses one file's text. `file` fills every position; `display` names the file in errors.
/// Stops at the first error. Never panics, whatever the text.
pub fn parse_file(text: &str, file: FileId, display: &str) -> Result<ParsedFile, SceneError> {
    let mut parser = FileParser {
        file,
        out: ParsedFile::default(),
        current_storey: None,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (index, raw) in text.split('\n').enumerate() {
        let line = u32::try_from(index.saturating_add(1)).unwrap_or(u32::MAX);
        let raw = raw.strip_suffix('\r').unwrap_or(raw);
        parser
            .line(raw, line)
            .map_err(|e| SceneError::in_file(display, line, e.column, e.message))?;
    }
    Ok(parser.out)
}

struct FileParser {
    file: FileId,
    out: ParsedFile,
    /// Index into `out.ast.storeys` of this file's most recent storey.
    current_storey: Option<usize>,
}

impl FileParser {
    fn line(&mut self, raw: &str, line: u32) -> LineResult<()> {
        let lexed = tokenize(raw).map_err(|e| LineError {
            column: e.column,
            message: e.message,
        })?;
        let mut tokens = lexed.tokens.into_iter();
        let Some(first) = tokens.next() else {
            return Ok(());
        };
        let at = SourcePos {
            file: self.file,
            line,
            column: first.column,
        };
        let keyword = match first.kind {
            TokenKind::Word(w) => w,
            TokenKind::Quoted(_) => {
                return fail(first.column, "expected a statement, found a quoted string")
            }
        };
        let mut args = Args {
            keyword,
            tokens: tokens.collect(),
            next: 0,
            end_column: lexed.end_column,
            file: self.file,
            line,
        };
        match keyword {
            "include" => self.include(&mut args, at),
            "plugin" => self.plugin(&mut args, at),
            "storey" => self.storey(&mut args, at),
            "wall" | "door" | "window" | "slab" | "hole" | "stairs" | "elevator" => {
                self.plan(&mut args, at)
            }
            "mesh" | "box" | "cylinder" | "wedge" => self.class(&mut args, at),
            "behave" => self.behave(&mut args, at),
            "joint" => self.joint(&mut args, at),
            "instance" => self.instance(&mut args, at),
            other => fail(
                at.column,
                format!(
                    "unknown statement `{}` (expected one of {STATEMENTS})",
                    shown(other)
                ),
            ),
        }
    }

    fn counts(&self) -> StatementCounts {
        let ast = &self.out.ast;
        StatementCounts {
            storeys: ast.storeys.len(),
            classes: ast.classes.len(),
            behaviors: ast.behaviors.len(),
            joints: ast.joints.len(),
            instances: ast.instances.len(),
            names: self.out.names.len(),
            warnings: ast.warnings.len(),
        }
    }

    fn site(&mut self, kind: NameKind, name: &str, at: SourcePos) {
        self.out.names.push(NameSite {
            kind,
            name: name.to_string(),
            at,
        });
    }

    fn include(&mut self, args: &mut Args, at: SourcePos) -> LineResult<()> {
        let (path, column) = args.quoted("the file to include")?;
        args.finish()?;
        if path.is_empty() {
            return fail(column, "empty include path");
        }
        let before = self.counts();
        self.out.includes.push(IncludeDef { path, at, before });
        Ok(())
    }

    fn plugin(&mut self, args: &mut Args, at: SourcePos) -> LineResult<()> {
        let (path, column) = args.quoted("the plug-in file")?;
        args.finish()?;
        if !path.ends_with(".luau") {
            return fail(
                column,
                format!("a plug-in is a `.luau` file, not `{}`", shown(&path)),
            );
        }
        self.out.ast.plugins.push(PluginDef {
            path: PathBuf::from(path),
            at,
        });
        Ok(())
    }

    fn storey(&mut self, args: &mut Args, at: SourcePos) -> LineResult<()> {
        let (name, name_at) = args.name("a storey name")?;
        let z = args.number("the floor height z")?;
        let height = args.positive("the storey height")?;
        args.finish()?;
        self.site(NameKind::Storey, &name, name_at);
        self.current_storey = Some(self.out.ast.storeys.len());
        self.out.ast.storeys.push(Storey {
            name,
            z,
            height,
            walls: Vec::new(),
            openings: Vec::new(),
            slabs: Vec::new(),
            holes: Vec::new(),
            stairs: Vec::new(),
            elevators: Vec::new(),
            at,
        });
        Ok(())
    }

    fn plan(&mut self, args: &mut Args, at: SourcePos) -> LineResult<()> {
        let Some(index) = self.current_storey else {
            return fail(
                at.column,
                format!(
                    "`{}` before any `storey` in this file (plan statements belong to the most recent storey of their file)",
                    args.keyword
                ),
            );
        };
        let mut elevator_site = None;
        let item = match args.keyword {
            "wall" => {
                let (a, b) = args.segment(at)?;
                let opts = args.options(&["thickness"])?;
                let thickness = opts
                    .positive("thickness")?
                    .unwrap_or(DEFAULT_WALL_THICKNESS);
                PlanItem::Wall(Wall {
                    a,
                    b,
                    thickness,
                    at,
                })
            }
            "door" => {
                let (a, b) = args.segment(at)?;
                let opts = args.options(&["head", "leaf", "swing", "open"])?;
                let head = opts.positive("head")?.unwrap_or(DEFAULT_DOOR_HEAD);
                PlanItem::Opening(Opening {
                    a,
                    b,
                    kind: OpeningKind::Door { head },
                    leaf: door_leaf(&opts)?,
                    at,
                })
            }
            "window" => {
                let (a, b) = args.segment(at)?;
                let opts = args.options(&["sill", "head"])?;
                let sill = opts.required(args, "sill", Opts::number)?;
                let head = opts.required(args, "head", Opts::number)?;
                if sill < 0.0 {
                    return fail(opts.column("sill"), "sill must not be negative");
                }
                if sill >= head {
                    return fail(
                        opts.column("head"),
                        format!("head ({head}) must be above sill ({sill})"),
                    );
                }
                PlanItem::Opening(Opening {
                    a,
                    b,
                    kind: OpeningKind::Window { sill, head },
                    leaf: None,
                    at,
                })
            }
            "slab" => {
                let rect = args.rect(at)?;
                args.finish()?;
                PlanItem::Slab(rect)
            }
            "hole" => {
                let rect = args.rect(at)?;
                args.finish()?;
                PlanItem::Hole(rect)
            }
            "stairs" => {
                let rect = args.rect(at)?;
                let opts = args.options(&["dir", "steps"])?;
                let dir = opts.required(args, "dir", Opts::direction)?;
                let steps =
                    opts.required(args, "steps", |o, k| o.integer(k, 1, MAX_STAIRS_STEPS))?;
                PlanItem::Stairs(Stairs { rect, dir, steps })
            }
            _ => {
                let (name, name_at) = args.name("an elevator name")?;
                let rect = args.rect(at)?;
                let opts = args.options(&["stops"])?;
                let stops = opts.required(args, "stops", Opts::stops)?;
                elevator_site = Some((name.clone(), name_at));
                PlanItem::Elevator(Elevator { name, rect, stops })
            }
        };
        if let Some((name, name_at)) = elevator_site {
            self.site(NameKind::Elevator, &name, name_at);
        }
        let Some(storey) = self.out.ast.storeys.get_mut(index) else {
            return fail(at.column, "internal error: storey index out of range");
        };
        match item {
            PlanItem::Wall(w) => storey.walls.push(w),
            PlanItem::Opening(o) => storey.openings.push(o),
            PlanItem::Slab(r) => storey.slabs.push(r),
            PlanItem::Hole(r) => storey.holes.push(r),
            PlanItem::Stairs(s) => storey.stairs.push(s),
            PlanItem::Elevator(e) => storey.elevators.push(e),
        }
        Ok(())
    }

    fn class(&mut self, args: &mut Args, at: SourcePos) -> LineResult<()> {
        let (name, name_at) = args.name("a class name")?;
        let source = match args.keyword {
            "mesh" => {
                let (path, column) = args.quoted("the OBJ file")?;
                if path.is_empty() {
                    return fail(column, "empty mesh path");
                }
                let opts = args.options(&["up", "scale"])?;
                let up = opts.optional("up", Opts::up_axis)?.unwrap_or(UpAxis::Z);
                let scale = opts.positive("scale")?.unwrap_or(1.0);
                ClassSource::Mesh {
                    path: PathBuf::from(path),
                    up,
                    scale,
                }
            }
            "box" | "wedge" => {
                let w = args.positive("the width w")?;
                let d = args.positive("the depth d")?;
                let h = args.positive("the height h")?;
                args.finish()?;
                if args.keyword == "box" {
                    ClassSource::Box { w, d, h }
                } else {
                    ClassSource::Wedge { w, d, h }
                }
            }
            _ => {
                let r = args.positive("the radius r")?;
                let h = args.positive("the height h")?;
                let opts = args.options(&["sides"])?;
                let sides = opts
                    .optional("sides", |o, k| o.integer(k, 3, MAX_CYLINDER_SIDES))?
                    .unwrap_or(DEFAULT_CYLINDER_SIDES);
                ClassSource::Cylinder { r, h, sides }
            }
        };
        self.site(NameKind::Class, &name, name_at);
        self.out.ast.classes.push(ClassDef { name, source, at });
        Ok(())
    }

    fn behave(&mut self, args: &mut Args, at: SourcePos) -> LineResult<()> {
        let (class, class_at) = args.name("a class name")?;
        let (relocation, _) = args.name("a relocation name")?;
        let mut associations = Vec::new();
        while let Some(token) = args.peek() {
            if let Some((key, _)) = token.option() {
                return fail(
                    token.column,
                    format!(
                        "unknown option `{}` for `behave` (it takes none)",
                        shown(key)
                    ),
                );
            }
            let (association, _) = args.name("an association name")?;
            associations.push(association);
        }
        self.site(NameKind::BehaviorClass, &class, class_at);
        self.out.ast.behaviors.push(BehaviorDef {
            class,
            relocation,
            associations,
            at,
        });
        Ok(())
    }

    fn joint(&mut self, args: &mut Args, at: SourcePos) -> LineResult<()> {
        let (class, class_at) = args.name("a class name")?;
        let (part, _) = args.name("a part name (an OBJ group of the class)")?;
        let kind_token = args.positional("`slide` or `hinge`")?;
        let kind = match kind_token.word() {
            Some("slide") => JointKind::Slide,
            Some("hinge") => JointKind::Hinge { pivot: Vec3::ZERO },
            other => {
                return fail(
                    kind_token.column,
                    format!(
                        "expected `slide` or `hinge`, found `{}`",
                        shown(other.unwrap_or("\"...\""))
                    ),
                )
            }
        };
        let word = if kind == JointKind::Slide {
            "slide"
        } else {
            "hinge"
        };
        let axis = args.axis(word)?;
        let kind = match kind {
            JointKind::Slide => kind,
            JointKind::Hinge { .. } => JointKind::Hinge {
                pivot: Vec3::new(
                    args.number("the hinge point x")?,
                    args.number("the hinge point y")?,
                    args.number("the hinge point z")?,
                ),
            },
        };
        let min = args.number("the least value")?;
        let max_column = args.peek().map_or(args.end_column, |t| t.column);
        let max = args.number("the greatest value")?;
        args.finish()?;
        if min > max {
            return fail(
                max_column,
                format!("the joint's least value {min} is above its greatest {max}"),
            );
        }
        self.site(NameKind::JointClass, &class, class_at);
        self.out.ast.joints.push(JointDef {
            class,
            part,
            kind,
            axis,
            min,
            max,
            at,
        });
        Ok(())
    }

    fn instance(&mut self, args: &mut Args, at: SourcePos) -> LineResult<()> {
        let (name, name_at) = args.name("an instance name")?;
        let (class, class_at) = args.name("a class name")?;
        let mut ops = Vec::new();
        let mut joints: Vec<JointValue> = Vec::new();
        while let Some(token) = args.take() {
            if token.word() == Some("joint") {
                let (part, part_at) = args.name("a part name after `joint`")?;
                if joints.iter().any(|j| j.part == part) {
                    return fail(
                        part_at.column,
                        format!("part `{part}` is given a joint value twice"),
                    );
                }
                let value = args.number("the joint's value")?;
                joints.push(JointValue {
                    part,
                    value,
                    at: part_at,
                });
                continue;
            }
            if !joints.is_empty() {
                return fail(
                    token.column,
                    "expected `joint <part> <value>` (the transform operations come first)",
                );
            }
            let op = match token.word() {
                Some("translate") => TransformOp::Translate(Vec3::new(
                    args.number("translate x")?,
                    args.number("translate y")?,
                    args.number("translate z")?,
                )),
                Some("rotate") => {
                    let axis = args.axis("rotate")?;
                    TransformOp::Rotate(axis, args.number("the rotation in degrees")?)
                }
                Some("scale") => {
                    let x = args.nonzero("the scale")?;
                    if args.peek_is_number() {
                        let y = args.nonzero("scale y")?;
                        let z = args.nonzero("scale z")?;
                        TransformOp::Scale(Vec3::new(x, y, z))
                    } else {
                        TransformOp::Scale(Vec3::splat(x))
                    }
                }
                Some("mirror") => TransformOp::Mirror(args.axis("mirror")?),
                Some(w) if w.contains('=') => {
                    let key = w.split_once('=').map_or(w, |(k, _)| k);
                    return fail(
                        token.column,
                        format!("unknown option `{}` for `instance`", shown(key)),
                    );
                }
                Some(w) => {
                    return fail(
                        token.column,
                        format!(
                            "unknown transform operation `{}` (expected translate, rotate, scale, mirror or joint)",
                            shown(w)
                        ),
                    )
                }
                None => {
                    return fail(
                        token.column,
                        "unexpected quoted string (expected translate, rotate, scale or mirror)",
                    )
                }
            };
            ops.push(op);
        }
        self.site(NameKind::Instance, &name, name_at);
        self.site(NameKind::InstanceClass, &class, class_at);
        self.out.ast.instances.push(InstanceDef {
            name,
            class,
            ops,
            joints,
            at,
        });
        Ok(())
    }
}

/// The leaf of a `door` statement's options: `leaf=start|end` (required for a leaf),
/// `swing=left|right` (left) and `open=<deg>` (0, at most [`MAX_DOOR_OPEN`]).
fn door_leaf(opts: &Opts<'_>) -> LineResult<Option<DoorLeaf>> {
    let Some((hinge, column)) = opts.get("leaf") else {
        for key in ["swing", "open"] {
            if opts.get(key).is_some() {
                return fail(
                    opts.column(key),
                    format!("`{key}=` needs a door leaf: give `leaf=start` or `leaf=end`"),
                );
            }
        }
        return Ok(None);
    };
    let hinge = match hinge {
        "start" => LeafEnd::Start,
        "end" => LeafEnd::End,
        other => {
            return fail(
                column,
                format!("leaf must be `start` or `end`, not `{}`", shown(other)),
            )
        }
    };
    let swing = match opts.get("swing") {
        None | Some(("left", _)) => Swing::Left,
        Some(("right", _)) => Swing::Right,
        Some((other, column)) => {
            return fail(
                column,
                format!("swing must be `left` or `right`, not `{}`", shown(other)),
            )
        }
    };
    let open = opts.optional("open", Opts::number)?.unwrap_or(0.0);
    if !(0.0..=MAX_DOOR_OPEN).contains(&open) {
        return fail(
            opts.column("open"),
            format!("open must be from 0 to {MAX_DOOR_OPEN} degrees, not {open}"),
        );
    }
    Ok(Some(DoorLeaf { hinge, swing, open }))
}

enum PlanItem {
    Wall(Wall),
    Opening(Opening),
    Slab(Rect),
    Hole(Rect),
    Stairs(Stairs),
    Elevator(Elevator),
}

/// Whether `name` is a valid bare name: `[A-Za-z0-9_.:-]+`.
#[must_use]
pub fn is_valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | ':' | '-'))
}

/// The arguments of one statement, consumed left to right.
struct Args<'l> {
    keyword: &'l str,
    tokens: Vec<Token<'l>>,
    next: usize,
    end_column: u32,
    file: FileId,
    line: u32,
}

impl<'l> Args<'l> {
    fn pos(&self, column: u32) -> SourcePos {
        SourcePos {
            file: self.file,
            line: self.line,
            column,
        }
    }

    fn peek(&self) -> Option<&Token<'l>> {
        self.tokens.get(self.next)
    }

    fn take(&mut self) -> Option<Token<'l>> {
        let token = self.tokens.get(self.next).cloned();
        if token.is_some() {
            self.next += 1;
        }
        token
    }

    fn peek_is_number(&self) -> bool {
        self.peek()
            .and_then(Token::word)
            .is_some_and(|w| w.parse::<f32>().is_ok())
    }

    /// The next token as a positional argument (not an option).
    fn positional(&mut self, what: &str) -> LineResult<Token<'l>> {
        let Some(token) = self.peek() else {
            return fail(
                self.end_column,
                format!("missing argument: `{}` needs {what}", self.keyword),
            );
        };
        if token.option().is_some() {
            return fail(
                token.column,
                format!(
                    "missing argument: `{}` needs {what} before its options",
                    self.keyword
                ),
            );
        }
        let token = token.clone();
        self.next += 1;
        Ok(token)
    }

    fn number(&mut self, what: &str) -> LineResult<f32> {
        let token = self.positional(what)?;
        let Some(word) = token.word() else {
            return fail(
                token.column,
                format!("expected a number for {what}, found a quoted string"),
            );
        };
        parse_number(word, token.column, what)
    }

    fn positive(&mut self, what: &str) -> LineResult<f32> {
        let column = self.peek().map_or(self.end_column, |t| t.column);
        let value = self.number(what)?;
        if value > 0.0 {
            Ok(value)
        } else {
            fail(
                column,
                format!("{what} must be greater than 0, not {value}"),
            )
        }
    }

    fn nonzero(&mut self, what: &str) -> LineResult<f32> {
        let column = self.peek().map_or(self.end_column, |t| t.column);
        let value = self.number(what)?;
        if value == 0.0 {
            fail(column, format!("{what} must not be 0 (use a small value)"))
        } else {
            Ok(value)
        }
    }

    fn name(&mut self, what: &str) -> LineResult<(String, SourcePos)> {
        let token = self.positional(what)?;
        let Some(word) = token.word() else {
            return fail(
                token.column,
                format!("expected {what}, found a quoted string (names are bare words)"),
            );
        };
        if !is_valid_name(word) {
            return fail(
                token.column,
                format!(
                    "invalid name `{}` for {what} (names use only letters, digits and `_ . : -`)",
                    shown(word)
                ),
            );
        }
        Ok((word.to_string(), self.pos(token.column)))
    }

    fn quoted(&mut self, what: &str) -> LineResult<(String, u32)> {
        let token = self.positional(what)?;
        match token.kind {
            TokenKind::Quoted(text) => Ok((text, token.column)),
            TokenKind::Word(w) => fail(
                token.column,
                format!(
                    "expected {what} as a quoted string, found `{}` (write it as \"...\")",
                    shown(w)
                ),
            ),
        }
    }

    fn axis(&mut self, op: &str) -> LineResult<Axis> {
        let token = self.positional(&format!("an axis (x, y or z) after `{op}`"))?;
        match token.word() {
            Some("x") => Ok(Axis::X),
            Some("y") => Ok(Axis::Y),
            Some("z") => Ok(Axis::Z),
            other => fail(
                token.column,
                format!(
                    "expected an axis x, y or z after `{op}`, found `{}`",
                    shown(other.unwrap_or("\"...\""))
                ),
            ),
        }
    }

    fn point(&mut self, x: &str, y: &str) -> LineResult<Vec2> {
        Ok(Vec2::new(self.number(x)?, self.number(y)?))
    }

    /// `x1 y1 x2 y2` of a wall or opening; a zero-length segment is an error.
    fn segment(&mut self, at: SourcePos) -> LineResult<(Vec2, Vec2)> {
        let column = self.peek().map_or(at.column, |t| t.column);
        let a = self.point("x1", "y1")?;
        let b = self.point("x2", "y2")?;
        if a == b {
            return fail(
                column,
                format!(
                    "zero-length `{}`: both ends are ({}, {})",
                    self.keyword, a.x, a.y
                ),
            );
        }
        Ok((a, b))
    }

    /// `x0 y0 x1 y1`, normalised so that min ≤ max; a zero-area rectangle is an error.
    fn rect(&mut self, at: SourcePos) -> LineResult<Rect> {
        let column = self.peek().map_or(at.column, |t| t.column);
        let a = self.point("x0", "y0")?;
        let b = self.point("x1", "y1")?;
        let (min, max) = (a.min(b), a.max(b));
        if min.x == max.x || min.y == max.y {
            return fail(
                column,
                format!("zero-area rectangle for `{}`", self.keyword),
            );
        }
        Ok(Rect { min, max, at })
    }

    /// Every remaining token as an option whose key is in `allowed`.
    fn options(&mut self, allowed: &[&'static str]) -> LineResult<Opts<'l>> {
        let mut opts = Opts { items: Vec::new() };
        while let Some(token) = self.take() {
            let Some((key, value)) = token.option() else {
                let text = token.word().map_or_else(|| "\"...\"".to_string(), shown);
                return fail(
                    token.column,
                    format!("extra argument `{text}` for `{}`", self.keyword),
                );
            };
            let Some(&key) = allowed.iter().find(|k| **k == key) else {
                let known = if allowed.is_empty() {
                    "it takes none".to_string()
                } else {
                    format!("expected {}", allowed.join(", "))
                };
                return fail(
                    token.column,
                    format!(
                        "unknown option `{}` for `{}` ({known})",
                        shown(key),
                        self.keyword
                    ),
                );
            };
            if value.is_empty() {
                return fail(token.column, format!("option `{key}` needs a value"));
            }
            if opts.items.iter().any(|(k, _, _)| *k == key) {
                return fail(token.column, format!("option `{key}` given twice"));
            }
            opts.items.push((key, value, token.column));
        }
        Ok(opts)
    }

    /// No arguments may remain.
    fn finish(&mut self) -> LineResult<()> {
        self.options(&[]).map(|_| ())
    }
}

fn parse_number(word: &str, column: u32, what: &str) -> LineResult<f32> {
    match word.parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => fail(
            column,
            format!("bad number `{}` for {what}: not finite", shown(word)),
        ),
        Err(_) => fail(column, format!("bad number `{}` for {what}", shown(word))),
    }
}

/// The options of one statement: `(key, value, column of the token)`.
struct Opts<'l> {
    items: Vec<(&'static str, &'l str, u32)>,
}

impl<'l> Opts<'l> {
    fn get(&self, key: &str) -> Option<(&'l str, u32)> {
        self.items
            .iter()
            .find(|(k, _, _)| *k == key)
            .map(|&(_, v, c)| (v, c))
    }

    fn column(&self, key: &str) -> u32 {
        self.get(key).map_or(1, |(_, c)| c)
    }

    fn optional<T>(
        &self,
        key: &'static str,
        parse: impl Fn(&Self, &'static str) -> LineResult<T>,
    ) -> LineResult<Option<T>> {
        if self.get(key).is_some() {
            parse(self, key).map(Some)
        } else {
            Ok(None)
        }
    }

    fn required<T>(
        &self,
        args: &Args,
        key: &'static str,
        parse: impl Fn(&Self, &'static str) -> LineResult<T>,
    ) -> LineResult<T> {
        match self.optional(key, parse)? {
            Some(v) => Ok(v),
            None => fail(
                args.end_column,
                format!(
                    "missing argument: `{}` needs the option {key}=...",
                    args.keyword
                ),
            ),
        }
    }

    fn number(&self, key: &'static str) -> LineResult<f32> {
        let (value, column) = self.get(key).unwrap_or(("", 1));
        parse_number(value, column, key)
    }

    fn positive(&self, key: &'static str) -> LineResult<Option<f32>> {
        let Some(v) = self.optional(key, Opts::number)? else {
            return Ok(None);
        };
        if v > 0.0 {
            Ok(Some(v))
        } else {
            fail(
                self.column(key),
                format!("{key} must be greater than 0, not {v}"),
            )
        }
    }

    fn integer(&self, key: &'static str, min: u32, max: u32) -> LineResult<u32> {
        let (value, column) = self.get(key).unwrap_or(("", 1));
        let parsed = if value.bytes().all(|b| b.is_ascii_digit()) {
            value.parse::<u64>().ok()
        } else {
            None
        };
        match parsed {
            Some(n) if n >= u64::from(min) && n <= u64::from(max) => {
                Ok(u32::try_from(n).unwrap_or(max))
            }
            _ => fail(
                column,
                format!(
                    "{key} must be a whole number from {min} to {max}, not `{}`",
                    shown(value)
                ),
            ),
        }
    }

    fn up_axis(&self, key: &'static str) -> LineResult<UpAxis> {
        match self.get(key) {
            Some(("y", _)) => Ok(UpAxis::Y),
            Some(("z", _)) => Ok(UpAxis::Z),
            Some((v, column)) => fail(column, format!("{key} must be y or z, not `{}`", shown(v))),
            None => fail(1, format!("missing option {key}")),
        }
    }

    fn direction(&self, key: &'static str) -> LineResult<Direction> {
        match self.get(key) {
            Some(("+x", _)) => Ok(Direction::PosX),
            Some(("-x", _)) => Ok(Direction::NegX),
            Some(("+y", _)) => Ok(Direction::PosY),
            Some(("-y", _)) => Ok(Direction::NegY),
            Some((v, column)) => fail(
                column,
                format!("{key} must be +x, -x, +y or -y, not `{}`", shown(v)),
            ),
            None => fail(1, format!("missing option {key}")),
        }
    }

    fn stops(&self, key: &'static str) -> LineResult<Vec<f32>> {
        let (value, column) = self.get(key).unwrap_or(("", 1));
        let mut stops = Vec::new();
        for part in value.split(',') {
            if stops.len() == MAX_ELEVATOR_STOPS {
                return fail(
                    column,
                    format!("too many stops (at most {MAX_ELEVATOR_STOPS})"),
                );
            }
            let z = parse_number(part, column, "an elevator stop")?;
            if stops.last().is_some_and(|&last| z <= last) {
                return fail(
                    column,
                    format!(
                        "elevator stops must be ascending: {z} comes after {}",
                        stops.last().copied().unwrap_or(z)
                    ),
                );
            }
            stops.push(z);
        }
        if stops.len() < 2 {
            return fail(column, "an elevator needs at least 2 stops");
        }
        Ok(stops)
    }
}
