//! The scene format (`.walk`): a line-oriented, hand-editable description of a building —
//! storeys and their plans, object classes, behaviours and instances — split over files joined
//! by `include`. See `docs/scene-format.md` for the grammar.
//!
//! Loading goes in three steps, one module each: [`parse`] turns one file's text into
//! statements (a pure function, fuzzed), [`load`] follows the includes from the root file and
//! merges every file's statements in place of their `include` lines, and a final check over
//! all files makes sure names are unique and classes are known. Every failure is a
//! [`SceneError`] naming `file:line:column`.

pub mod ast;
mod check;
pub mod consolidate;
pub mod error;
mod lexer;
pub mod load;
pub mod parse;
pub mod source;
pub mod write;
pub mod writeback;

use std::path::PathBuf;

pub use ast::{
    Axis, BehaviorDef, ClassDef, ClassSource, InstanceDef, JointDef, JointKind, JointValue,
    PluginDef, SceneAst, SceneWarning, TransformOp, UpAxis,
};
pub use error::SceneError;
pub use load::{load_scene, load_scene_with};
pub use parse::{parse_file, ParsedFile};
pub use source::{FileId, Located, SourceFile, SourcePos};

/// A loaded scene: its files and every statement in them.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The root file's folder (canonical when loaded from disk); includes may not leave it.
    pub root_dir: PathBuf,
    /// The files read, in load order; file 0 is the root file.
    pub files: Vec<SourceFile>,
    /// The text of each file as read, indexed like `files` (writeback edits it and checks
    /// that the file on disk still holds it).
    pub texts: Vec<String>,
    /// The statements of all files, includes expanded in place.
    pub ast: SceneAst,
}

impl Scene {
    /// `pos` as `file:line:column` with this scene's file names.
    #[must_use]
    pub fn located(&self, pos: SourcePos) -> Located<'_> {
        Located {
            files: &self.files,
            pos,
        }
    }
}
