//! Loading a scene: the root file and everything it includes, merged and checked.
//!
//! Files are read depth first: a file is parsed whole, then its `include`s are followed in the
//! order written, each included file's statements taking the place of its `include` line (as
//! in C). Files are numbered ([`FileId`]) in that load order, the root file being 0, so the
//! first error found is also the first in file order. After every file is read, the checks
//! that span files run (unique names, known classes; see `check.rs`).
//!
//! Include rules: a path is relative to the including file's folder; paths are normalised
//! (and, on disk, canonicalised, so symbolic links are followed); a file outside the root
//! file's folder, a missing or unreadable file, a cycle and a file included a second time (a
//! diamond) are errors, each naming the whole include chain from the root file.

use std::collections::BTreeMap;
use std::io;
use std::iter;
use std::path::{Component, Path, PathBuf};

use crate::scene::check::check_scene;
use crate::scene::parse::{parse_file, IncludeDef, NameSite, ParsedFile};
use crate::scene::{
    ClassSource, FileId, Located, PluginDef, Scene, SceneAst, SceneError, SourceFile, SourcePos,
};

/// How deep includes may nest below the root file.
pub const MAX_INCLUDE_DEPTH: usize = 64;

/// Reads the scene at `path` and every file it includes from disk.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let root = std::fs::canonicalize(path).map_err(|e| root_error(path, &e))?;
    let mut read = |p: &Path| std::fs::read_to_string(p);
    Loader::new(&root, &mut read, Resolve::Canonical).run(root)
}

/// Reads the scene at `path` through `read`, which returns a file's text (an in-memory file
/// system for tests and fuzzing). Paths are normalised lexically, without touching the disk.
pub fn load_scene_with(
    path: &Path,
    read: &mut dyn FnMut(&Path) -> io::Result<String>,
) -> Result<Scene, SceneError> {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let root = normalize(&absolute);
    Loader::new(&root, read, Resolve::Lexical).run(root)
}

/// `path` with `.` and `..` components resolved lexically (`..` at the root stays there).
#[must_use]
pub fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => match out.components().next_back() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(".."),
            },
            other => out.push(other.as_os_str()),
        }
    }
    out
}

fn root_error(path: &Path, err: &io::Error) -> SceneError {
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    SceneError::in_file(&name, 1, 1, format!("cannot read scene file: {err}"))
}

/// How an include's path becomes the path of the file read.
#[derive(Clone, Copy)]
enum Resolve {
    /// `std::fs::canonicalize`: follows links; the file must exist.
    Canonical,
    /// Lexical normalisation only.
    Lexical,
}

struct Loader<'r> {
    read: &'r mut dyn FnMut(&Path) -> io::Result<String>,
    resolve: Resolve,
    root_dir: PathBuf,
    files: Vec<SourceFile>,
    texts: Vec<String>,
    by_path: BTreeMap<PathBuf, FileId>,
    /// The files being loaded, root first.
    stack: Vec<FileId>,
    /// The `include` statements that led to the file being loaded.
    chain: Vec<SourcePos>,
    ast: SceneAst,
    names: Vec<NameSite>,
}

impl<'r> Loader<'r> {
    fn new(
        root: &Path,
        read: &'r mut dyn FnMut(&Path) -> io::Result<String>,
        resolve: Resolve,
    ) -> Self {
        Self {
            read,
            resolve,
            root_dir: root.parent().map(Path::to_path_buf).unwrap_or_default(),
            files: Vec::new(),
            texts: Vec::new(),
            by_path: BTreeMap::new(),
            stack: Vec::new(),
            chain: Vec::new(),
            ast: SceneAst::default(),
            names: Vec::new(),
        }
    }

    fn run(mut self, root: PathBuf) -> Result<Scene, SceneError> {
        let text = (self.read)(&root).map_err(|e| root_error(&root, &e))?;
        self.load(root, None, &text)?;
        check_scene(&mut self.ast, &self.names, &self.files)?;
        Ok(Scene {
            root_dir: self.root_dir,
            files: self.files,
            texts: self.texts,
            ast: self.ast,
        })
    }

    /// `path` relative to the root folder with `/`, or the whole path if outside it.
    fn display(&self, path: &Path) -> String {
        match path.strip_prefix(&self.root_dir) {
            Ok(rel) => rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy())
                .collect::<Vec<_>>()
                .join("/"),
            Err(_) => path.display().to_string(),
        }
    }

    /// Parses one file and merges its statements, following its includes in place.
    fn load(
        &mut self,
        path: PathBuf,
        included_from: Option<SourcePos>,
        text: &str,
    ) -> Result<(), SceneError> {
        let Ok(index) = u32::try_from(self.files.len()) else {
            let at = included_from.unwrap_or(SourcePos {
                file: FileId(0),
                line: 1,
                column: 1,
            });
            return Err(SceneError::at(&self.files, at, "too many scene files"));
        };
        let id = FileId(index);
        let display = self.display(&path);
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        self.by_path.insert(path.clone(), id);
        self.files.push(SourceFile {
            path,
            display: display.clone(),
            included_from,
        });
        self.texts.push(text.to_owned());
        let ParsedFile {
            mut ast,
            includes,
            names,
        } = parse_file(text, id, &display)?;
        for class in &mut ast.classes {
            if let ClassSource::Mesh { path, .. } = &mut class.source {
                *path = normalize(&dir.join(&*path));
            }
        }
        for plugin in std::mem::take(&mut ast.plugins) {
            let path = self.plugin_path(&dir, &plugin)?;
            self.ast.plugins.push(PluginDef { path, ..plugin });
        }

        self.stack.push(id);
        let mut storeys = ast.storeys.into_iter();
        let mut classes = ast.classes.into_iter();
        let mut behaviors = ast.behaviors.into_iter();
        let mut joints = ast.joints.into_iter();
        let mut instances = ast.instances.into_iter();
        let mut warnings = ast.warnings.into_iter();
        let mut names = names.into_iter();
        let mut done = crate::scene::parse::StatementCounts::default();
        for include in &includes {
            let b = include.before;
            move_items(
                &mut storeys,
                &mut self.ast.storeys,
                b.storeys.saturating_sub(done.storeys),
            );
            move_items(
                &mut classes,
                &mut self.ast.classes,
                b.classes.saturating_sub(done.classes),
            );
            move_items(
                &mut behaviors,
                &mut self.ast.behaviors,
                b.behaviors.saturating_sub(done.behaviors),
            );
            move_items(
                &mut joints,
                &mut self.ast.joints,
                b.joints.saturating_sub(done.joints),
            );
            move_items(
                &mut instances,
                &mut self.ast.instances,
                b.instances.saturating_sub(done.instances),
            );
            move_items(
                &mut warnings,
                &mut self.ast.warnings,
                b.warnings.saturating_sub(done.warnings),
            );
            move_items(
                &mut names,
                &mut self.names,
                b.names.saturating_sub(done.names),
            );
            done = b;
            self.include(&dir, include)?;
        }
        self.ast.storeys.extend(storeys);
        self.ast.classes.extend(classes);
        self.ast.behaviors.extend(behaviors);
        self.ast.joints.extend(joints);
        self.ast.instances.extend(instances);
        self.ast.warnings.extend(warnings);
        self.names.extend(names);
        self.stack.pop();
        Ok(())
    }

    /// The file of a `plugin` statement in `dir`: inside the root folder (through links, on
    /// disk), or an error at the statement.
    fn plugin_path(&self, dir: &Path, plugin: &PluginDef) -> Result<PathBuf, SceneError> {
        let leaves = |this: &Self, path: &Path, how: &str| {
            SceneError::at(
                &this.files,
                plugin.at,
                format!(
                    "plug-in `{}` leaves the scene's root folder{how}",
                    this.display(path)
                ),
            )
        };
        let target = normalize(&dir.join(&plugin.path));
        if !target.starts_with(&self.root_dir) {
            return Err(leaves(self, &target, ""));
        }
        if let (Resolve::Canonical, Ok(resolved)) = (self.resolve, std::fs::canonicalize(&target)) {
            if !resolved.starts_with(&self.root_dir) {
                return Err(leaves(self, &resolved, " (through a link)"));
            }
            return Ok(resolved);
        }
        Ok(target)
    }

    /// The include chain from the root file through `at` to `target`.
    fn chain(&self, at: SourcePos, target: &Path) -> String {
        let mut text = String::new();
        for pos in self.chain.iter().chain(iter::once(&at)) {
            text.push_str(
                &Located {
                    files: &self.files,
                    pos: *pos,
                }
                .to_string(),
            );
            text.push_str(" → ");
        }
        text.push_str(&self.display(target));
        text
    }

    fn include(&mut self, dir: &Path, include: &IncludeDef) -> Result<(), SceneError> {
        let at = include.at;
        let error = |this: &Self, target: &Path, what: String| {
            SceneError::at(
                &this.files,
                at,
                format!("{what}: {}", this.chain(at, target)),
            )
        };
        let target = normalize(&dir.join(&include.path));
        if self.chain.len() >= MAX_INCLUDE_DEPTH {
            return Err(error(
                self,
                &target,
                format!("includes nested more than {MAX_INCLUDE_DEPTH} deep"),
            ));
        }
        if !target.starts_with(&self.root_dir) {
            return Err(error(
                self,
                &target,
                "include leaves the scene's root folder".to_string(),
            ));
        }
        let resolved = match self.resolve {
            Resolve::Lexical => target,
            Resolve::Canonical => match std::fs::canonicalize(&target) {
                Ok(p) => p,
                Err(e) => return Err(error(self, &target, read_problem(&e))),
            },
        };
        if !resolved.starts_with(&self.root_dir) {
            return Err(error(
                self,
                &resolved,
                "include leaves the scene's root folder (through a link)".to_string(),
            ));
        }
        if let Some(&id) = self.by_path.get(&resolved) {
            if self.stack.contains(&id) {
                return Err(error(self, &resolved, "include cycle".to_string()));
            }
            let first = self
                .files
                .get(id.0 as usize)
                .and_then(|f| f.included_from)
                .map_or_else(String::new, |pos| {
                    Located {
                        files: &self.files,
                        pos,
                    }
                    .to_string()
                });
            return Err(error(
                self,
                &resolved,
                format!("file included twice, first from {first}"),
            ));
        }
        let text = match (self.read)(&resolved) {
            Ok(text) => text,
            Err(e) => return Err(error(self, &resolved, read_problem(&e))),
        };
        self.chain.push(at);
        self.load(resolved, Some(at), &text)?;
        self.chain.pop();
        Ok(())
    }
}

fn read_problem(err: &io::Error) -> String {
    if err.kind() == io::ErrorKind::NotFound {
        "included file not found".to_string()
    } else {
        format!("cannot read included file ({err})")
    }
}

fn move_items<T>(from: &mut impl Iterator<Item = T>, to: &mut Vec<T>, count: usize) {
    to.extend(from.take(count));
}
