//! Writeback (thesis §3.6.3): an editing session's result written into the scene's own files.
//!
//! The input is one modification per object ([`InstanceChange`], the thesis's "modification
//! node"): the object's original `instance` statement and what stands in its place — no copy
//! (deleted), one (moved and/or renamed) or several (copies made of it), each with its name,
//! class and final placement. Objects new to the scene (no statement: loaded from a file into
//! the knapsack, or copies whose statement is unknown) are **appended to the root file**: the
//! root is the one file every scene has, and a copy's own statement already takes its other
//! copies in place, so only objects with no statement at all land there.
//!
//! The sweep visits the scene's files in load order (the root, then its includes depth first,
//! as `load` numbered them). In each file, each affected statement — one line — is replaced by
//! one `instance` line per surviving copy, in the copies' order: the first keeps the line's
//! indentation and its trailing comment, the others follow it with the same indentation. A
//! deleted object's line goes (a trailing comment stays, alone on its line). Every other byte
//! of the file is kept as it was, line endings included.
//!
//! With consolidation on ([`WritebackOptions::consolidate`], the default; thesis §3.7) a
//! rewritten statement's operations are its placement [`consolidate`]d; off, the statement
//! keeps its own operations and the motion since load (`placement · original⁻¹`,
//! consolidated) is appended. A placement consolidation cannot rebuild (a shear) keeps the
//! original operations and appends the motion even with consolidation on.
//!
//! The changes are checked before anything is written: each statement named exists and is
//! named once, every name is a valid bare name and unique in the scene as written, every class
//! is declared. Then the files are checked: each file to be written must still hold the
//! text it was loaded with (or, after an earlier writeback of the same load, the text that one
//! wrote: [`WritebackOptions::written_before`]), otherwise nothing is written and the error
//! names the file. A file whose new text equals what is on disk is not touched at all. Every
//! changed file's new text is first written to a temporary file in its folder and synced (all
//! of them, several at once); only when all are staged is each renamed over its file (an
//! atomic replacement), and each folder written into is synced at the end. A failure while
//! staging (a full disk, a read-only folder) leaves every file as it was; a failed rename
//! leaves every file whole, those before it new, it and those after it old.
//!
//! Writeback always edits the texts the scene was **loaded** with, and every change is
//! relative to the load, so saving again after more edits rewrites the files from the same
//! base and never applies an edit twice.

use std::collections::{BTreeMap, BTreeSet};
use std::io;
use std::path::{Path, PathBuf};

use glam::Affine3A;

use crate::scene::consolidate::{consolidate, consolidate_exact, placements_match};
use crate::scene::parse::is_valid_name;
use crate::scene::write::instance_line;
use crate::scene::{FileId, InstanceDef, JointValue, Scene, SourcePos, TransformOp};

/// Where appended statements are said to be.
const APPENDED: SourcePos = SourcePos {
    file: FileId(0),
    line: APPEND,
    column: 1,
};

/// How close a copy's placement must stay to its statement's to leave the line untouched.
const UNMOVED_TOLERANCE: f32 = 1e-6;

/// One surviving copy of an object: the `instance` line written for it.
#[derive(Clone, Debug, PartialEq)]
pub struct InstanceCopy {
    /// The instance name (a valid bare name, unique in the scene).
    pub name: String,
    /// Its class name.
    pub class: String,
    /// World from local.
    pub placement: Affine3A,
    /// The values of its parts' joints (part name, value), in the class's part order.
    pub joints: Vec<(String, f32)>,
}

/// What became of one object of the scene since it was loaded (thesis §3.6.3).
#[derive(Clone, Debug, PartialEq)]
pub struct InstanceChange {
    /// Its original `instance` statement, or `None` for an object new to the scene.
    pub statement: Option<SourcePos>,
    /// What stands in its place, in the order written: none when it was deleted, one when it
    /// was moved or renamed, several when copies were made of it.
    pub copies: Vec<InstanceCopy>,
}

/// How to write back.
#[derive(Clone, Debug, PartialEq)]
pub struct WritebackOptions {
    /// Rewrite each changed statement's operations as its consolidated placement (thesis
    /// §3.7); off, keep its operations and append the motion. On by default.
    pub consolidate: bool,
    /// The text an earlier writeback of this same load left in each file it wrote (merge
    /// every [`WritebackReport::texts`] in): what those files are expected to hold on disk.
    /// Files not named are expected to hold the text they were loaded with.
    pub written_before: BTreeMap<FileId, String>,
    /// Classes the scene does not declare (loaded into the editor at run time), with the
    /// statements that declare them; those an appended object uses are appended first.
    pub new_classes: Vec<NewClass>,
    /// Door leaves as they stand (the `door` statement, degrees open): a statement whose
    /// `open=` differs (by more than [`JOINT_TOLERANCE`]) is rewritten with the new angle.
    pub doors: Vec<(SourcePos, f32)>,
    /// The storeys' plans as the scene was loaded, when live structure editing changed the
    /// scene's plans (`scene.ast.storeys` then holds them as they stand; empty: no plan
    /// edits). Each wall, door and window statement is matched by its position: a moved one's
    /// line is rewritten in place, a deleted one's removed, and the statements drawn in the
    /// session ([`crate::building::plan::DRAWN_FILE`]) are appended after the storey's last
    /// plan statement, walls then openings, in plan order.
    pub loaded_plans: Vec<crate::building::plan::Storey>,
}

/// A class to declare in the root file, before the objects appended there that use it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NewClass {
    /// The class name.
    pub name: String,
    /// Its statements: the class line (`mesh`, `box`, …) and its `behave` line, if any.
    pub lines: Vec<String>,
}

impl Default for WritebackOptions {
    fn default() -> Self {
        Self {
            consolidate: true,
            written_before: BTreeMap::new(),
            new_classes: Vec::new(),
            doors: Vec::new(),
            loaded_plans: Vec::new(),
        }
    }
}

/// What a writeback did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct WritebackReport {
    /// The files replaced, in load order.
    pub files_written: Vec<PathBuf>,
    /// Statements rewritten in place (moved, renamed or copied objects).
    pub replaced: usize,
    /// `instance` lines added: copies beyond the first, and new objects.
    pub added: usize,
    /// Statements removed (deleted objects).
    pub removed: usize,
    /// The new text of every file written (for [`WritebackOptions::written_before`]).
    pub texts: BTreeMap<FileId, String>,
}

/// Why a writeback wrote nothing, or stopped.
#[derive(Debug, thiserror::Error)]
pub enum WritebackError {
    /// A file to be written no longer holds the text it was loaded with; nothing was written.
    #[error("{file}: changed on disk since the scene was loaded; nothing was written (reload the scene first)")]
    ChangedOnDisk {
        /// The file.
        file: PathBuf,
    },
    /// A file to be written cannot be read back for the check; nothing was written.
    #[error("{file}: cannot read it to check it before writing: {source}; nothing was written")]
    Unreadable {
        /// The file.
        file: PathBuf,
        /// The reason.
        source: io::Error,
    },
    /// Writing a file failed; it was left as it was, and so were the files after it (and all
    /// files, when it failed before any was replaced: `written` is then empty).
    #[error("{file}: cannot write it: {source} ({} file(s) before it were written)", written.len())]
    Unwritable {
        /// The file.
        file: PathBuf,
        /// The reason.
        source: io::Error,
        /// The files already replaced, in order.
        written: Vec<PathBuf>,
        /// Their new texts (for [`WritebackOptions::written_before`], as a report's).
        texts: BTreeMap<FileId, String>,
    },
    /// A change names a position where the scene has no `instance` statement.
    #[error("{at}: no instance statement here to write back")]
    NoStatement {
        /// The position, as `file:line:column`.
        at: String,
    },
    /// Two changes name the same statement.
    #[error("{at}: two changes for the same instance statement")]
    TwoChanges {
        /// The position, as `file:line:column`.
        at: String,
    },
    /// A copy's name or class is not a valid bare name.
    #[error("`{name}` is not a valid instance or class name (letters, digits, `_.:-`)")]
    BadName {
        /// The name.
        name: String,
    },
    /// A copy names a class the scene does not declare.
    #[error("instance `{name}`: unknown class `{class}` (the scene declares no such class)")]
    UnknownClass {
        /// The instance.
        name: String,
        /// The class.
        class: String,
    },
    /// Two instances of the written scene would have the same name.
    #[error("two instances would be named `{name}`")]
    DuplicateName {
        /// The name.
        name: String,
    },
}

/// Where writeback reads and writes the scene's files: the disk, or a stand-in for tests.
///
/// Writing goes in two phases: [`stage`](SceneFiles::stage) puts every new text beside its
/// file, durably, without touching the file; then [`commit`](SceneFiles::commit) swaps each
/// in (a rename), and [`finish`](SceneFiles::finish) makes the swaps durable. A failure while
/// staging leaves every file as it was ([`discard`](SceneFiles::discard) removes what was
/// staged).
pub trait SceneFiles {
    /// The text of `path` now.
    ///
    /// # Errors
    /// It cannot be read.
    fn read(&mut self, path: &Path) -> io::Result<String>;
    /// Writes each new text beside its file and syncs it, leaving the files themselves alone.
    ///
    /// # Errors
    /// The index in `files` of a file that could not be staged, and why.
    fn stage(&mut self, files: &[(&Path, &[u8])]) -> Result<(), (usize, io::Error)>;
    /// Replaces `path` with its staged text, atomically (all old or all new).
    ///
    /// # Errors
    /// It cannot be replaced (it is then unchanged).
    fn commit(&mut self, path: &Path) -> io::Result<()>;
    /// Removes whatever was staged and not committed.
    fn discard(&mut self);
    /// Makes the commits durable (syncs the folders written into).
    fn finish(&mut self);
}

/// The real file system: each new text staged as a temporary file in its file's folder and
/// synced (several at once, on up to [`STAGE_THREADS`] threads: the syncs are most of the
/// time, spent waiting on the disk), renamed over its file, then each folder written into
/// synced once.
#[derive(Clone, Debug, Default)]
pub struct Disk {
    /// Target and temporary file of each staged text not yet committed.
    staged: BTreeMap<PathBuf, PathBuf>,
    /// The folders of the files replaced so far.
    folders: BTreeSet<PathBuf>,
}

/// The most threads [`Disk`] stages files on.
pub const STAGE_THREADS: usize = 8;

impl SceneFiles for Disk {
    fn read(&mut self, path: &Path) -> io::Result<String> {
        std::fs::read_to_string(path)
    }

    fn stage(&mut self, files: &[(&Path, &[u8])]) -> Result<(), (usize, io::Error)> {
        let mut temps = Vec::with_capacity(files.len());
        for (n, (path, _)) in files.iter().enumerate() {
            temps.push(crate::atomic_write::temp_beside(path).map_err(|e| (n, e))?);
        }
        // The work is waiting on the disk, not computing: more threads than cores help.
        let threads = STAGE_THREADS.min(files.len()).max(1);
        let chunk = files.len().div_ceil(threads).max(1);
        let results: Vec<io::Result<()>> = std::thread::scope(|scope| {
            let handles: Vec<_> = files
                .chunks(chunk)
                .zip(temps.chunks(chunk))
                .map(|(files, temps)| {
                    let handle = scope.spawn(move || {
                        files
                            .iter()
                            .zip(temps)
                            .map(|((_, bytes), temp)| {
                                crate::atomic_write::write_synced(temp, bytes)
                            })
                            .collect::<Vec<_>>()
                    });
                    (handle, files.len())
                })
                .collect();
            handles
                .into_iter()
                .flat_map(|(handle, len)| {
                    handle.join().unwrap_or_else(|_| {
                        (0..len)
                            .map(|_| Err(io::Error::other("a staging thread panicked")))
                            .collect()
                    })
                })
                .collect()
        });
        for ((path, _), temp) in files.iter().zip(&temps) {
            self.staged.insert(path.to_path_buf(), temp.clone());
        }
        let failed = results
            .into_iter()
            .enumerate()
            .find_map(|(n, r)| r.err().map(|e| (n, e)));
        if let Some(failed) = failed {
            self.discard();
            return Err(failed);
        }
        Ok(())
    }

    fn commit(&mut self, path: &Path) -> io::Result<()> {
        let temp = self.staged.remove(path).ok_or_else(|| {
            io::Error::new(io::ErrorKind::NotFound, "no new text was staged for it")
        })?;
        if let Err(e) = std::fs::rename(&temp, path) {
            let _ = std::fs::remove_file(&temp);
            return Err(e);
        }
        if let Some(dir) = path.parent() {
            self.folders.insert(dir.to_path_buf());
        }
        Ok(())
    }

    fn discard(&mut self) {
        for temp in std::mem::take(&mut self.staged).into_values() {
            let _ = std::fs::remove_file(temp);
        }
    }

    fn finish(&mut self) {
        for dir in std::mem::take(&mut self.folders) {
            crate::atomic_write::sync_folder(&dir);
        }
    }
}

/// Writes `changes` back into the scene's files on disk (see the module docs).
///
/// # Errors
/// See [`WritebackError`]: a stale or unreadable file, a bad change or name (nothing written),
/// or a failed write (the files before it written, the rest untouched).
pub fn write_back(
    scene: &Scene,
    changes: &[InstanceChange],
    options: &WritebackOptions,
) -> Result<WritebackReport, WritebackError> {
    write_back_with(scene, changes, options, &mut Disk::default())
}

/// [`write_back`] through `files` instead of the disk.
///
/// # Errors
/// As [`write_back`].
pub fn write_back_with(
    scene: &Scene,
    changes: &[InstanceChange],
    options: &WritebackOptions,
    files: &mut dyn SceneFiles,
) -> Result<WritebackReport, WritebackError> {
    let plan = plan(scene, changes, options)?;
    let mut report = WritebackReport {
        replaced: plan.replaced,
        added: plan.added,
        removed: plan.removed,
        ..WritebackReport::default()
    };
    // The new text of every file that changes, in load order. Files an earlier writeback
    // changed are rebuilt even without edits now: they go back to the text loaded.
    let no_edits = BTreeMap::new();
    let touched: BTreeSet<FileId> = plan
        .edits
        .keys()
        .chain(options.written_before.keys())
        .copied()
        .collect();
    let mut writes: Vec<(FileId, &Path, String)> = Vec::new();
    for file in touched {
        let Some((source, loaded)) = scene
            .files
            .get(file.0 as usize)
            .zip(scene.texts.get(file.0 as usize))
        else {
            continue;
        };
        let edits = plan.edits.get(&file).unwrap_or(&no_edits);
        let text = edit_text(scene, loaded, edits)?;
        let expected = options.written_before.get(&file).unwrap_or(loaded);
        if text != *expected {
            writes.push((file, &source.path, text));
        }
    }
    for (file, path, _) in &writes {
        let expected = options
            .written_before
            .get(file)
            .or_else(|| scene.texts.get(file.0 as usize));
        let now = files
            .read(path)
            .map_err(|source| WritebackError::Unreadable {
                file: path.to_path_buf(),
                source,
            })?;
        if Some(&now) != expected {
            return Err(WritebackError::ChangedOnDisk {
                file: path.to_path_buf(),
            });
        }
    }
    let staged: Vec<(&Path, &[u8])> = writes
        .iter()
        .map(|(_, path, text)| (*path, text.as_bytes()))
        .collect();
    if let Err((n, source)) = files.stage(&staged) {
        files.discard();
        return Err(WritebackError::Unwritable {
            file: staged
                .get(n)
                .map_or_else(PathBuf::new, |(p, _)| p.to_path_buf()),
            source,
            written: Vec::new(),
            texts: BTreeMap::new(),
        });
    }
    for (file, path, text) in writes {
        if let Err(source) = files.commit(path) {
            files.discard();
            files.finish();
            return Err(WritebackError::Unwritable {
                file: path.to_path_buf(),
                source,
                written: report.files_written,
                texts: report.texts,
            });
        }
        report.files_written.push(path.to_path_buf());
        report.texts.insert(file, text);
    }
    files.finish();
    Ok(report)
}

/// What to do at one line: the statements that take its place (none: it goes), or, with
/// `keep`, the statements written after it (the line itself stays as it is).
#[derive(Debug)]
struct LineEdit {
    at: SourcePos,
    lines: Vec<String>,
    keep: bool,
}

/// The edits of every file, and the counts for the report.
#[derive(Debug, Default)]
struct Plan {
    /// Per file, per line number: the edit. New objects are under line `u32::MAX` of file 0.
    edits: BTreeMap<FileId, BTreeMap<u32, LineEdit>>,
    replaced: usize,
    added: usize,
    removed: usize,
}

impl Plan {
    /// Line `at` gives way to `lines` (none: it goes), counted as replaced, added or removed.
    fn replace(&mut self, at: SourcePos, lines: Vec<String>) {
        if lines.is_empty() {
            self.removed += 1;
        } else {
            self.replaced += 1;
            self.added += lines.len() - 1;
        }
        self.edits.entry(at.file).or_default().insert(
            at.line,
            LineEdit {
                at,
                lines,
                keep: false,
            },
        );
    }
}

/// Pseudo line number of the lines appended to the root file.
const APPEND: u32 = u32::MAX;

/// Checks `changes` against the scene and turns them into line edits.
fn plan(
    scene: &Scene,
    changes: &[InstanceChange],
    options: &WritebackOptions,
) -> Result<Plan, WritebackError> {
    let statements: BTreeMap<SourcePos, &InstanceDef> =
        scene.ast.instances.iter().map(|d| (d.at, d)).collect();
    let located = |at: SourcePos| scene.located(at).to_string();
    let mut plan = Plan::default();
    let mut changed: BTreeSet<SourcePos> = BTreeSet::new();
    let mut appended: Vec<String> = Vec::new();
    let mut classes: BTreeSet<&str> = scene.ast.classes.iter().map(|c| c.name.as_str()).collect();
    let mut declared: Vec<String> = Vec::new();
    for class in &options.new_classes {
        if !is_valid_name(&class.name) {
            return Err(WritebackError::BadName {
                name: class.name.clone(),
            });
        }
        classes.insert(class.name.as_str());
    }
    for change in changes {
        for copy in &change.copies {
            for name in [&copy.name, &copy.class] {
                if !is_valid_name(name) {
                    return Err(WritebackError::BadName { name: name.clone() });
                }
            }
            if !classes.contains(copy.class.as_str()) {
                return Err(WritebackError::UnknownClass {
                    name: copy.name.clone(),
                    class: copy.class.clone(),
                });
            }
        }
        let Some(at) = change.statement else {
            for copy in &change.copies {
                let new = options.new_classes.iter().find(|c| c.name == copy.class);
                if let Some(class) = new.filter(|c| !declared.contains(&c.name)) {
                    declared.push(class.name.clone());
                    appended.extend(class.lines.iter().cloned());
                }
                appended.push(instance_line(&InstanceDef {
                    name: copy.name.clone(),
                    class: copy.class.clone(),
                    ops: consolidate(&copy.placement),
                    joints: joint_values(copy, APPENDED),
                    at: APPENDED,
                }));
            }
            plan.added += change.copies.len();
            continue;
        };
        let def = statements
            .get(&at)
            .ok_or_else(|| WritebackError::NoStatement { at: located(at) })?;
        if !changed.insert(at) {
            return Err(WritebackError::TwoChanges { at: located(at) });
        }
        if let [copy] = change.copies.as_slice() {
            if copy.name == def.name
                && copy.class == def.class
                && placements_match(&copy.placement, &def.placement(), UNMOVED_TOLERANCE)
                && joints_match(def, &copy.joints)
            {
                continue; // untouched: the line stays as it is
            }
        }
        let lines: Vec<String> = change
            .copies
            .iter()
            .map(|copy| copy_line(def, copy, options.consolidate))
            .collect();
        plan.replace(at, lines);
    }
    let handled = plan_statements(scene, options, &mut plan)?;
    for &(at, open) in &options.doors {
        if handled.contains(&at) {
            continue;
        }
        let Some(opening) = scene
            .ast
            .storeys
            .iter()
            .flat_map(|st| st.openings.iter())
            .find(|o| o.at == at)
        else {
            return Err(WritebackError::NoStatement { at: located(at) });
        };
        let Some(leaf) = opening.leaf else {
            return Err(WritebackError::NoStatement { at: located(at) });
        };
        if (leaf.open - open).abs() <= JOINT_TOLERANCE {
            continue;
        }
        let written = crate::building::plan::Opening {
            leaf: Some(crate::building::plan::DoorLeaf {
                open: joint_step(open),
                ..leaf
            }),
            ..*opening
        };
        plan.replace(at, vec![crate::scene::write::opening_line(&written)]);
    }
    check_names(scene, changes, &changed)?;
    if !appended.is_empty() {
        plan.edits.entry(FileId(0)).or_default().insert(
            APPEND,
            LineEdit {
                at: SourcePos {
                    file: FileId(0),
                    line: APPEND,
                    column: 1,
                },
                lines: appended,
                keep: false,
            },
        );
    }
    Ok(plan)
}

/// The line edits of live structure editing (see [`WritebackOptions::loaded_plans`]): the
/// openings handled (the door loop leaves them alone).
fn plan_statements(
    scene: &Scene,
    options: &WritebackOptions,
    plan: &mut Plan,
) -> Result<BTreeSet<SourcePos>, WritebackError> {
    use crate::building::plan::DRAWN_FILE;
    use crate::scene::write::{opening_line, wall_line};
    let mut handled = BTreeSet::new();
    if options.loaded_plans.is_empty() {
        return Ok(handled);
    }
    let located = |at: SourcePos| scene.located(at).to_string();
    let open_of = |at: SourcePos| options.doors.iter().find(|d| d.0 == at).map(|d| d.1);
    let edit = |plan: &mut Plan, at: SourcePos, lines: Vec<String>| plan.replace(at, lines);
    for (loaded, now) in options.loaded_plans.iter().zip(&scene.ast.storeys) {
        for w in &loaded.walls {
            match now.walls.iter().find(|x| x.at == w.at) {
                None => edit(plan, w.at, Vec::new()),
                Some(x) if x != w => edit(plan, w.at, vec![wall_line(x)]),
                Some(_) => {}
            }
        }
        for o in &loaded.openings {
            handled.insert(o.at);
            let Some(x) = now.openings.iter().find(|x| x.at == o.at) else {
                edit(plan, o.at, Vec::new());
                continue;
            };
            let mut x = *x;
            let mut leaf_moved = false;
            if let (Some(leaf), Some(open)) = (x.leaf.as_mut(), open_of(o.at)) {
                if (leaf.open - open).abs() > JOINT_TOLERANCE {
                    leaf.open = joint_step(open);
                    leaf_moved = true;
                }
            }
            if x.a != o.a || x.b != o.b || x.kind != o.kind || leaf_moved {
                edit(plan, o.at, vec![opening_line(&x)]);
            }
        }
        let mut drawn: Vec<String> = now
            .walls
            .iter()
            .filter(|w| w.at.file == DRAWN_FILE)
            .map(wall_line)
            .collect();
        drawn.extend(
            now.openings
                .iter()
                .filter(|o| o.at.file == DRAWN_FILE)
                .map(opening_line),
        );
        if drawn.is_empty() {
            continue;
        }
        // After the storey's last statement in its own file.
        let file = loaded.at.file;
        let anchor = std::iter::once(loaded.at)
            .chain(loaded.walls.iter().map(|w| w.at))
            .chain(loaded.openings.iter().map(|o| o.at))
            .chain(loaded.slabs.iter().map(|r| r.at))
            .chain(loaded.holes.iter().map(|r| r.at))
            .chain(loaded.stairs.iter().map(|t| t.rect.at))
            .chain(loaded.elevators.iter().map(|e| e.rect.at))
            .filter(|at| at.file == file)
            .max()
            .unwrap_or(loaded.at);
        if scene.files.get(file.0 as usize).is_none() {
            return Err(WritebackError::NoStatement {
                at: located(anchor),
            });
        }
        plan.added += drawn.len();
        let lines = plan.edits.entry(file).or_default();
        match lines.get_mut(&anchor.line) {
            Some(e) => e.lines.extend(drawn),
            None => {
                lines.insert(
                    anchor.line,
                    LineEdit {
                        at: anchor,
                        lines: drawn,
                        keep: true,
                    },
                );
            }
        }
    }
    Ok(handled)
}

/// Fails when a name would be declared twice in the written scene.
fn check_names(
    scene: &Scene,
    changes: &[InstanceChange],
    changed: &BTreeSet<SourcePos>,
) -> Result<(), WritebackError> {
    let kept = scene
        .ast
        .instances
        .iter()
        .filter(|d| !changed.contains(&d.at))
        .map(|d| d.name.as_str());
    let written = changes
        .iter()
        .filter(|c| c.statement.is_none() || c.statement.is_some_and(|at| changed.contains(&at)))
        .flat_map(|c| c.copies.iter().map(|copy| copy.name.as_str()));
    let mut seen = BTreeSet::new();
    for name in kept.chain(written) {
        if !seen.insert(name) {
            return Err(WritebackError::DuplicateName {
                name: name.to_string(),
            });
        }
    }
    Ok(())
}

/// The `instance` statement written for `copy` of the object of statement `def`.
fn copy_line(def: &InstanceDef, copy: &InstanceCopy, consolidated: bool) -> String {
    let exact = if consolidated {
        consolidate_exact(&copy.placement)
    } else {
        None
    };
    let ops = exact.unwrap_or_else(|| {
        let motion = copy.placement * def.placement().inverse();
        let mut ops: Vec<TransformOp> = def.ops.clone();
        if !placements_match(&motion, &Affine3A::IDENTITY, UNMOVED_TOLERANCE) {
            ops.extend(consolidate(&motion));
        }
        ops
    });
    instance_line(&InstanceDef {
        name: copy.name.clone(),
        class: copy.class.clone(),
        ops,
        joints: joint_values(copy, def.at),
        at: def.at,
    })
}

/// How close a joint's value must stay to its statement's to count as unchanged, and the
/// step values are written at (metres or degrees).
const JOINT_TOLERANCE: f32 = 1e-5;

/// The step joint values are written at, exactly ([`JOINT_TOLERANCE`] in f64).
const JOINT_STEP: f64 = 1e-5;

/// A joint value (or a door leaf's angle) at the written step: rounded in f64, so the f32
/// written is the one nearest the rounded decimal.
fn joint_step(v: f32) -> f32 {
    ((f64::from(v) / JOINT_STEP).round() * JOINT_STEP) as f32
}

/// The value of `part` a statement gives (0 when it names none).
fn written_value(def: &InstanceDef, part: &str) -> f32 {
    def.joints
        .iter()
        .find(|j| j.part == part)
        .map_or(0.0, |j| j.value)
}

/// Whether joint values `joints` (part, value) are those statement `def` gives (to
/// [`JOINT_TOLERANCE`]; a part it does not name is at 0).
#[must_use]
pub fn joints_match(def: &InstanceDef, joints: &[(String, f32)]) -> bool {
    joints
        .iter()
        .all(|(part, v)| (written_value(def, part) - v).abs() <= JOINT_TOLERANCE)
}

/// The `joint` operations written for `copy`: each part not at 0, at the written step.
fn joint_values(copy: &InstanceCopy, at: SourcePos) -> Vec<JointValue> {
    copy.joints
        .iter()
        .map(|(part, v)| (part, joint_step(*v)))
        .filter(|(_, v)| *v != 0.0)
        .map(|(part, value)| JointValue {
            part: part.clone(),
            value,
            at,
        })
        .collect()
}

/// `loaded` with `edits` made: each edited line replaced, new lines appended, the rest as is.
fn edit_text(
    scene: &Scene,
    loaded: &str,
    edits: &BTreeMap<u32, LineEdit>,
) -> Result<String, WritebackError> {
    let line_count = loaded.split_inclusive('\n').count();
    if let Some(edit) = edits
        .values()
        .find(|e| e.at.line != APPEND && e.at.line as usize > line_count)
    {
        // The scene's text is not the one its statements were parsed from.
        return Err(WritebackError::NoStatement {
            at: scene.located(edit.at).to_string(),
        });
    }
    let file_ending = if loaded.contains("\r\n") {
        "\r\n"
    } else {
        "\n"
    };
    let mut out = String::with_capacity(loaded.len() + 64 * edits.len());
    for (index, raw) in loaded.split_inclusive('\n').enumerate() {
        let number = u32::try_from(index + 1).unwrap_or(APPEND - 1);
        match edits.get(&number) {
            None => out.push_str(raw),
            Some(edit) => {
                replace_line(&mut out, raw, number == 1, file_ending, edit).ok_or_else(|| {
                    WritebackError::NoStatement {
                        at: scene.located(edit.at).to_string(),
                    }
                })?
            }
        }
    }
    if let Some(edit) = edits.get(&APPEND) {
        let ending = if loaded.contains("\r\n") {
            "\r\n"
        } else {
            "\n"
        };
        if !out.is_empty() && !out.ends_with('\n') {
            out.push_str(ending);
        }
        for line in &edit.lines {
            out.push_str(line);
            out.push_str(ending);
        }
    }
    Ok(out)
}

/// The statements writeback edits in place (the first word of the line at the edit's column).
const EDITABLE: &[&str] = &[
    "instance", "door", "window", "wall", "slab", "hole", "stairs", "elevator", "storey",
];

/// Writes into `out` what takes the place of line `raw` (with its line ending; lines added
/// after a last line without one end in `file_ending`); `None` when the line holds no
/// `instance` statement at the edit's column.
fn replace_line(
    out: &mut String,
    raw: &str,
    first_line: bool,
    file_ending: &str,
    edit: &LineEdit,
) -> Option<()> {
    let body = raw.strip_suffix('\n').unwrap_or(raw);
    let body = body.strip_suffix('\r').unwrap_or(body);
    let ending = &raw[body.len()..];
    // The parser counts columns after a byte-order mark.
    let bom = if first_line && body.starts_with('\u{feff}') {
        '\u{feff}'.len_utf8()
    } else {
        0
    };
    let skip = (edit.at.column as usize).checked_sub(1)?;
    let start = match body[bom..].char_indices().nth(skip) {
        Some((i, _)) => bom + i,
        None => return None,
    };
    let statement = &body[start..];
    // An `instance` line, a plan statement edited live, or a door whose leaf's angle changed.
    let after_keyword = EDITABLE
        .iter()
        .find_map(|keyword| statement.strip_prefix(keyword))?;
    if !after_keyword.is_empty() && !after_keyword.starts_with(char::is_whitespace) {
        return None;
    }
    let indent = &body[bom..start];
    if edit.keep {
        out.push_str(raw);
        if ending.is_empty() {
            out.push_str(file_ending);
        }
        for line in &edit.lines {
            out.push_str(indent);
            out.push_str(line);
            out.push_str(if ending.is_empty() {
                file_ending
            } else {
                ending
            });
        }
        // A last line without an ending stays without one after what follows it.
        if ending.is_empty() && out.ends_with(file_ending) {
            out.truncate(out.len() - file_ending.len());
        }
        return Some(());
    }
    // A trailing comment, with the spaces before it (neither line holds a quoted string).
    let comment = statement.find('#').map_or("", |hash| {
        let before = statement[..hash].trim_end().len();
        &statement[before..]
    });
    let between = if ending.is_empty() {
        file_ending
    } else {
        ending
    };
    if edit.lines.is_empty() {
        if !comment.is_empty() {
            out.push_str(&body[..start]);
            out.push_str(comment.trim_start());
            out.push_str(ending);
        }
        return Some(());
    }
    for (n, line) in edit.lines.iter().enumerate() {
        let last = n + 1 == edit.lines.len();
        if n == 0 {
            out.push_str(&body[..start]);
        } else {
            out.push_str(indent);
        }
        out.push_str(line);
        if n == 0 {
            out.push_str(comment);
        }
        out.push_str(if last { ending } else { between });
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load_scene_with;
    use glam::Vec3;

    /// One scene file in memory.
    struct Memory {
        path: PathBuf,
        text: String,
        staged: Option<String>,
    }

    impl SceneFiles for Memory {
        fn read(&mut self, _: &Path) -> io::Result<String> {
            Ok(self.text.clone())
        }

        fn stage(&mut self, files: &[(&Path, &[u8])]) -> Result<(), (usize, io::Error)> {
            assert_eq!(files.len(), 1);
            assert_eq!(files[0].0, self.path);
            self.staged = Some(String::from_utf8_lossy(files[0].1).into_owned());
            Ok(())
        }

        fn commit(&mut self, _: &Path) -> io::Result<()> {
            self.text = self.staged.take().unwrap_or_default();
            Ok(())
        }

        fn discard(&mut self) {
            self.staged = None;
        }

        fn finish(&mut self) {}
    }

    /// `text` written back with `edit` applied to its instances (name → copies).
    fn written(text: &str, edit: &dyn Fn(&InstanceDef) -> Option<Vec<InstanceCopy>>) -> String {
        let path = PathBuf::from("/mem/scene.walk");
        let scene = load_scene_with(&path, &mut |_| Ok(text.to_owned())).expect("it parses");
        let mut changes: Vec<InstanceChange> = scene
            .ast
            .instances
            .iter()
            .filter_map(|d| {
                edit(d).map(|copies| InstanceChange {
                    statement: Some(d.at),
                    copies,
                })
            })
            .collect();
        changes.push(InstanceChange {
            statement: None,
            copies: vec![copy("new", Affine3A::from_translation(Vec3::Z))],
        });
        let mut files = Memory {
            path,
            text: text.to_owned(),
            staged: None,
        };
        write_back_with(&scene, &changes, &WritebackOptions::default(), &mut files)
            .expect("writeback succeeds");
        files.text
    }

    fn copy(name: &str, placement: Affine3A) -> InstanceCopy {
        InstanceCopy {
            name: name.to_owned(),
            class: "c".to_owned(),
            placement,
            joints: Vec::new(),
        }
    }

    #[test]
    fn a_byte_order_mark_crlf_and_a_missing_final_newline_are_kept() {
        let text = "\u{feff}instance a c translate 1 0 0\r\nbox c 1 1 1\r\ninstance b c # last";
        let out = written(text, &|d| {
            let moved = Affine3A::from_translation(Vec3::X) * d.placement();
            Some(vec![
                copy(&d.name, moved),
                copy(&format!("{}2", d.name), moved),
            ])
        });
        assert_eq!(
            out,
            "\u{feff}instance a c translate 2 0 0\r\ninstance a2 c translate 2 0 0\r\n\
             box c 1 1 1\r\ninstance b c translate 1 0 0 # last\r\ninstance b2 c translate 1 0 0\r\n\
             instance new c translate 0 0 1\r\n"
        );
    }

    #[test]
    fn a_deleted_line_goes_but_its_comment_stays() {
        let text = "box c 1 1 1\n  instance a c   # the first\ninstance b c\ninstance d c\n";
        let out = written(text, &|d| (d.name != "d").then(Vec::new));
        assert_eq!(
            out,
            "box c 1 1 1\n  # the first\ninstance d c\ninstance new c translate 0 0 1\n"
        );
    }
}
