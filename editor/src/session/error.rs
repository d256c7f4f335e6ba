//! The one error type of the session, state and hashes readers: a message pinned to
//! `file:line:column`, the form compilers use, so editors and terminals can jump to it.

use std::fmt;

/// A session, state or hashes file that cannot be read: where and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SessionError {
    /// The file as the caller named it.
    pub file: String,
    /// 1-based line.
    pub line: u32,
    /// 1-based character column of the offending value.
    pub column: u32,
    /// What is wrong (one line).
    pub message: String,
}

impl SessionError {
    /// An error in `file` at `line`, `column` (both at least 1; the message is kept on one line).
    #[must_use]
    pub fn in_file(file: &str, line: u32, column: u32, message: impl Into<String>) -> Self {
        let message = walkedit_engine::scene::error::one_line(message);
        Self {
            file: file.to_string(),
            line: line.max(1),
            column: column.max(1),
            message,
        }
    }
}

impl fmt::Display for SessionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.file, self.line, self.column, self.message
        )
    }
}

impl std::error::Error for SessionError {}

/// A problem at a place in the text, before the file name is attached.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Spot {
    /// 1-based line.
    pub line: u32,
    /// 1-based character column.
    pub column: u32,
    /// What is wrong.
    pub message: String,
}

impl Spot {
    /// The error this spot is in `file`.
    pub fn in_file(self, file: &str) -> SessionError {
        SessionError::in_file(file, self.line, self.column, self.message)
    }
}

pub(crate) use walkedit_engine::scene::error::shown;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_is_file_line_column_message_on_one_line() {
        let e = SessionError::in_file("s.json", 0, 7, "bad\nthing");
        assert_eq!(e.to_string(), "s.json:1:7: bad thing");
        assert_eq!(shown("a\tb"), "a\\tb");
        assert_eq!(shown(&"x".repeat(50)).chars().count(), 41);
    }
}
