//! [`ScriptError`]: why a plug-in file did not load, with the file, line and column.

use std::fmt;
use std::path::PathBuf;

/// A plug-in that could not be loaded: its file, the position (1-based; 0 when the problem has
/// none, such as a file that cannot be read) and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScriptError {
    /// The plug-in file.
    pub file: PathBuf,
    /// The line, 1-based (0: the whole file).
    pub line: usize,
    /// The column, 1-based (0: the whole line).
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl ScriptError {
    /// An error about the whole of `file`.
    #[must_use]
    pub fn file(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            line: 0,
            column: 0,
            message: message.into(),
        }
    }
}

impl fmt::Display for ScriptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}:{}", self.line, self.column.max(1))?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for ScriptError {}
