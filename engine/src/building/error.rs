//! Errors and warnings about floor plans.
//!
//! Every problem carries the [`SourcePos`] of the statement at fault, so the caller can render
//! `file:line:column` with [`crate::scene::Located`]. A problem that involves two statements
//! (two walls crossing) also names the second one in `related`.

use crate::scene::{Located, SourceFile, SourcePos};

/// A floor plan that cannot be built.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct PlanError {
    /// The statement at fault.
    pub at: SourcePos,
    /// What is wrong, in words (positions of other statements as `line L, column C`).
    pub message: String,
    /// A second statement involved, if any (the other wall of a crossing).
    pub related: Option<SourcePos>,
}

impl PlanError {
    /// An error at `at`.
    #[must_use]
    pub fn new(at: SourcePos, message: impl Into<String>) -> Self {
        Self {
            at,
            message: message.into(),
            related: None,
        }
    }

    /// The error of an edit naming storey `storey`, which the building lacks.
    #[must_use]
    pub fn no_storey(storey: usize) -> Self {
        let at = SourcePos {
            file: crate::scene::FileId(0),
            line: 0,
            column: 0,
        };
        Self::new(at, format!("there is no storey {storey}"))
    }

    /// An error at `at` that also involves the statement at `related`.
    #[must_use]
    pub fn with_related(at: SourcePos, related: SourcePos, message: impl Into<String>) -> Self {
        Self {
            at,
            message: message.into(),
            related: Some(related),
        }
    }

    /// The error as `file:line:column: message`, with the related statement's position.
    #[must_use]
    pub fn render(&self, files: &[SourceFile]) -> String {
        let at = Located {
            files,
            pos: self.at,
        };
        match self.related {
            Some(pos) => format!("{at}: {} (see {})", self.message, Located { files, pos }),
            None => format!("{at}: {}", self.message),
        }
    }
}

/// A floor plan that builds but probably does not say what its author meant.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanWarning {
    /// The statement concerned.
    pub at: SourcePos,
    /// What looks wrong, in words.
    pub message: String,
}

impl PlanWarning {
    /// A warning at `at`.
    #[must_use]
    pub fn new(at: SourcePos, message: impl Into<String>) -> Self {
        Self {
            at,
            message: message.into(),
        }
    }

    /// The warning as `file:line:column: message`.
    #[must_use]
    pub fn render(&self, files: &[SourceFile]) -> String {
        format!(
            "{}: {}",
            Located {
                files,
                pos: self.at
            },
            self.message
        )
    }
}

/// `line L, column C` (and the file index when it differs from `here`), for messages that name
/// a second statement.
#[must_use]
pub(crate) fn describe(pos: SourcePos, here: SourcePos) -> String {
    if pos.file == super::plan::DRAWN_FILE {
        format!("the one drawn in this session (#{})", pos.line)
    } else if pos.file == here.file {
        format!("line {}, column {}", pos.line, pos.column)
    } else {
        format!(
            "line {}, column {} of file #{}",
            pos.line, pos.column, pos.file.0
        )
    }
}
