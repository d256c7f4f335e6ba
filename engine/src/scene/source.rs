//! Where a statement came from: file and position, for errors and for writeback.

use std::fmt;
use std::path::PathBuf;

/// Index of a source file in [`crate::scene::Scene::files`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FileId(pub u32);

/// A position in a source file: 1-based line and column (in characters).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SourcePos {
    /// The file.
    pub file: FileId,
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub column: u32,
}

/// One loaded scene file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceFile {
    /// The path as opened (absolute, normalised).
    pub path: PathBuf,
    /// The path relative to the scene's root folder, with `/` separators, for messages.
    pub display: String,
    /// The file that included this one, and where; `None` for the root file.
    pub included_from: Option<SourcePos>,
}

/// A source position rendered as `file:line:column`.
pub struct Located<'a> {
    /// The files of the scene.
    pub files: &'a [SourceFile],
    /// The position.
    pub pos: SourcePos,
}

impl fmt::Display for Located<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self
            .files
            .get(self.pos.file.0 as usize)
            .map_or("<unknown>", |s| s.display.as_str());
        write!(f, "{name}:{}:{}", self.pos.line, self.pos.column)
    }
}
