//! The one error type of scene loading: a message pinned to `file:line:column`.
//!
//! Every problem — a bad token, an unknown class, an include cycle, an unreadable file — ends
//! up as a [`SceneError`] whose `Display` is a single line `file:line:column: reason`, the form
//! compilers use, so editors and terminals can jump to it. The parts stay accessible as fields
//! for tools that want them separately.

use crate::scene::{SourceFile, SourcePos};

/// A scene that cannot be loaded: where and why.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}")]
pub struct SceneError {
    /// The file, relative to the scene's root folder with `/` separators.
    pub file: String,
    /// 1-based line.
    pub line: u32,
    /// 1-based character column of the offending token.
    pub column: u32,
    /// What is wrong (one line; names the include chain where relevant).
    pub message: String,
}

impl SceneError {
    /// An error at `pos`, naming the file by its display path in `files`.
    #[must_use]
    pub fn at(files: &[SourceFile], pos: SourcePos, message: impl Into<String>) -> Self {
        let file = files
            .get(pos.file.0 as usize)
            .map_or_else(|| "<unknown>".to_string(), |f| f.display.clone());
        Self::in_file(&file, pos.line, pos.column, message)
    }

    /// An error in the file shown as `file` at `line`, `column`.
    #[must_use]
    pub fn in_file(file: &str, line: u32, column: u32, message: impl Into<String>) -> Self {
        let message = one_line(message);
        Self {
            file: file.to_string(),
            line: line.max(1),
            column: column.max(1),
            message,
        }
    }
}

/// `message` with line breaks turned into spaces, so an error's Display stays on one line
/// whatever an OS error message or a quoted token holds.
#[must_use]
pub fn one_line(message: impl Into<String>) -> String {
    message
        .into()
        .chars()
        .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
        .collect()
}

/// Source text as shown inside a message: at most 40 characters, control characters escaped.
/// Every file format's errors quote their input through this.
#[must_use]
pub fn shown(text: &str) -> String {
    const MAX: usize = 40;
    let mut out = String::new();
    for (count, c) in text.chars().enumerate() {
        if count == MAX {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_is_file_line_column_reason() {
        let e = SceneError::in_file("rooms/a.walk", 3, 7, "bad\nthing");
        assert_eq!(e.to_string(), "rooms/a.walk:3:7: bad thing");
        assert_eq!((e.line, e.column), (3, 7));
    }

    #[test]
    fn shown_truncates_and_escapes() {
        assert_eq!(shown("a\tb"), "a\\tb");
        let long = "x".repeat(100);
        assert_eq!(shown(&long).chars().count(), 41);
    }
}
