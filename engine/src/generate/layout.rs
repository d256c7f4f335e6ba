//! The file layout of a generated building, like the thesis's database (§3.6.1): the root
//! `<preset>.walk` — the only scene file at the top of the folder (DESIGN §13) — includes
//! `models/classes.walk` (every class and its `behave` line, beside the models), one structure
//! file per storey (`storeys/<storey>.walk`: the storey statement and its plan) and one contents
//! file per furnished room (`rooms/<storey>/<room>.walk`: its instances). Class meshes go to
//! `models/<class>.obj` with `models/<class>.mtl`.
//!
//! Statement text comes from [`crate::scene::write`]; while the text is assembled, every
//! statement's file, line and column is recorded, so the [`SceneAst`] handed out is exactly what
//! parsing the files gives. Writing to disk replaces each file atomically (a temporary file in
//! the same folder, then a rename).

/// The file of class statements, beside the OBJ models it names.
pub const CLASSES_FILE: &str = "models/classes.walk";

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use glam::Vec2;

use crate::building::plan::{Opening, Storey};
use crate::scene::write;
use crate::scene::{BehaviorDef, ClassDef, ClassSource, FileId, InstanceDef, SceneAst, SourcePos};

use super::catalogue::Catalogue;
use super::obj_write::obj_files;
use super::place::Placed;
use super::{Generated, GeneratedFile, Preset};

/// A room's contents before they are written.
#[derive(Clone, Debug)]
pub struct RoomContents {
    /// The storey's name.
    pub storey: String,
    /// The room's name (its file name).
    pub room: String,
    /// Its instances, in order.
    pub placed: Vec<Placed>,
}

/// Everything a preset decides, before the text is laid out.
#[derive(Clone, Debug, Default)]
pub struct Model {
    /// The classes.
    pub catalogue: Catalogue,
    /// The storeys (their source positions are filled in by [`assemble`]).
    pub storeys: Vec<Storey>,
    /// The rooms' contents.
    pub rooms: Vec<RoomContents>,
}

/// A placeholder position, overwritten when the statement is laid out.
pub const UNPLACED: SourcePos = SourcePos {
    file: FileId(u32::MAX),
    line: 0,
    column: 0,
};

/// A file being written, statement by statement.
struct FileText {
    id: FileId,
    text: String,
    line: u32,
}

impl FileText {
    fn new(id: usize) -> Self {
        Self {
            id: FileId(u32::try_from(id).expect("fewer than 2^32 files")),
            text: String::new(),
            line: 0,
        }
    }

    fn comment(&mut self, text: &str) {
        self.raw(&format!("# {text}"));
    }

    fn blank(&mut self) {
        self.raw("");
    }

    fn raw(&mut self, line: &str) {
        self.text.push_str(line);
        self.text.push('\n');
        self.line += 1;
    }

    /// Writes a statement at column 1 and returns where it is.
    fn statement(&mut self, line: &str) -> SourcePos {
        self.raw(line);
        SourcePos {
            file: self.id,
            line: self.line,
            column: 1,
        }
    }
}

/// Whether plan point `p` lies on the segment `a`–`b` (within 1 mm).
fn on_segment(p: Vec2, a: Vec2, b: Vec2) -> bool {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return p.distance(a) < 1e-3;
    }
    let t = (p - a).dot(ab) / len2;
    (-1e-6..=1.0 + 1e-6).contains(&t) && (a + ab * t).distance(p) < 1e-3
}

/// Writes a storey's plan, each wall followed by the openings on it; returns the storey with
/// every position filled in (and its openings in the order written).
fn storey_file(f: &mut FileText, storey: &Storey) -> Storey {
    let mut s = storey.clone();
    s.at = f.statement(&write::storey_line(&s));
    let mut pending: Vec<Opening> = s.openings.clone();
    let mut openings = Vec::with_capacity(pending.len());
    if !s.walls.is_empty() {
        f.blank();
        f.comment("walls, each followed by the doors and windows in it");
    }
    for wall in &mut s.walls {
        wall.at = f.statement(&write::wall_line(wall));
        let (on, rest): (Vec<Opening>, Vec<Opening>) = pending
            .into_iter()
            .partition(|o| on_segment(o.a, wall.a, wall.b) && on_segment(o.b, wall.a, wall.b));
        pending = rest;
        for mut o in on {
            o.at = f.statement(&write::opening_line(&o));
            openings.push(o);
        }
    }
    for mut o in pending {
        o.at = f.statement(&write::opening_line(&o));
        openings.push(o);
    }
    s.openings = openings;
    if !s.slabs.is_empty() || !s.holes.is_empty() {
        f.blank();
        f.comment("floor slab and the holes cut through it");
    }
    for slab in &mut s.slabs {
        slab.at = f.statement(&write::slab_line(slab));
    }
    for hole in &mut s.holes {
        hole.at = f.statement(&write::hole_line(hole));
    }
    if !s.stairs.is_empty() || !s.elevators.is_empty() {
        f.blank();
        f.comment("stairs up to the next storey, elevators");
    }
    for st in &mut s.stairs {
        st.rect.at = f.statement(&write::stairs_line(st));
    }
    for e in &mut s.elevators {
        e.rect.at = f.statement(&write::elevator_line(e));
    }
    s
}

/// Lays a model out as files and the matching AST.
#[must_use]
pub fn assemble(preset: Preset, seed: u64, model: Model) -> Generated {
    let root_name = format!("{preset}.walk");
    let storey_path = |s: &Storey| format!("storeys/{}.walk", s.name);
    let room_path = |r: &RoomContents| format!("rooms/{}/{}.walk", r.storey, r.room);
    let rooms: Vec<&RoomContents> = model
        .rooms
        .iter()
        .filter(|r| !r.placed.is_empty())
        .collect();

    let mut files = Vec::with_capacity(2 + model.storeys.len() + rooms.len());
    let mut ast = SceneAst::default();

    let mut root = FileText::new(0);
    root.comment(&format!(
        "{root_name}: generated by `walkedit generate --preset {preset} --seed {seed}`"
    ));
    root.comment("classes, then one structure file per storey, then one contents file per room");
    root.blank();
    root.raw(&write::include_line(CLASSES_FILE));
    root.blank();
    for s in &model.storeys {
        root.raw(&write::include_line(&storey_path(s)));
    }
    root.blank();
    for r in &rooms {
        root.raw(&write::include_line(&room_path(r)));
    }
    files.push(GeneratedFile {
        path: root_name,
        text: root.text,
    });

    let mut classes = FileText::new(files.len());
    classes.comment("object classes and their default behaviours");
    for c in &model.catalogue.classes {
        let mut def = ClassDef {
            name: c.name.clone(),
            source: c.source.clone(),
            at: UNPLACED,
        };
        let shown = match &c.source {
            ClassSource::Mesh { path, .. } => Some(path.to_string_lossy().replace('\\', "/")),
            _ => None,
        };
        def.at = classes.statement(&write::class_line(&def, shown.as_deref()));
        let mut b = BehaviorDef {
            class: c.name.clone(),
            relocation: c.behaviour.relocation().to_string(),
            associations: c
                .behaviour
                .associations()
                .iter()
                .map(|a| (*a).to_string())
                .collect(),
            at: UNPLACED,
        };
        b.at = classes.statement(&write::behavior_line(&b));
        ast.classes.push(def);
        ast.behaviors.push(b);
        for j in &c.joints {
            let mut j = j.clone();
            j.at = classes.statement(&write::joint_line(&j));
            ast.joints.push(j);
        }
    }
    files.push(GeneratedFile {
        path: CLASSES_FILE.into(),
        text: classes.text,
    });

    for s in &model.storeys {
        let mut f = FileText::new(files.len());
        f.comment(&format!("storey {}: its plan", s.name));
        ast.storeys.push(storey_file(&mut f, s));
        files.push(GeneratedFile {
            path: storey_path(s),
            text: f.text,
        });
    }

    for r in &rooms {
        let mut f = FileText::new(files.len());
        f.comment(&format!("contents of {} on storey {}", r.room, r.storey));
        for p in &r.placed {
            let mut inst = InstanceDef {
                name: p.name.clone(),
                class: model.catalogue.get(p.class).name.clone(),
                ops: p.pose.ops(),
                joints: Vec::new(),
                at: UNPLACED,
            };
            inst.at = f.statement(&write::instance_line(&inst));
            ast.instances.push(inst);
        }
        files.push(GeneratedFile {
            path: room_path(r),
            text: f.text,
        });
    }

    let groups = model
        .catalogue
        .classes
        .iter()
        .filter(|c| !c.groups.of_triangle.is_empty())
        .map(|c| (c.name.clone(), c.groups.clone()))
        .collect();
    let meshes = model
        .catalogue
        .classes
        .into_iter()
        .filter_map(|c| c.mesh.map(|m| (c.name, m)))
        .collect();
    Generated {
        preset,
        seed,
        files,
        meshes,
        groups,
        ast,
    }
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, then a rename.
fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    fs::create_dir_all(dir)?;
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    fs::write(&tmp, bytes)?;
    fs::rename(&tmp, path).inspect_err(|_| {
        let _ = fs::remove_file(&tmp);
    })
}

/// Writes every scene file and every mesh class's OBJ and MTL under `dir`; returns the root
/// file's path.
pub fn write_all(g: &Generated, dir: &Path) -> io::Result<PathBuf> {
    for f in &g.files {
        write_atomic(&dir.join(&f.path), f.text.as_bytes())?;
    }
    for (name, mesh) in &g.meshes {
        let up = g
            .ast
            .classes
            .iter()
            .find_map(|c| match &c.source {
                ClassSource::Mesh { up, .. } if c.name == *name => Some(*up),
                _ => None,
            })
            .unwrap_or(crate::scene::UpAxis::Z);
        let mtl = format!("{name}.mtl");
        let text = obj_files(mesh, g.groups(name), name, &mtl, up);
        write_atomic(
            &dir.join("models").join(format!("{name}.obj")),
            text.obj.as_bytes(),
        )?;
        write_atomic(&dir.join("models").join(mtl), text.mtl.as_bytes())?;
    }
    Ok(dir.join(&g.files[0].path))
}
