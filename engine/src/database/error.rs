//! Why a world database could not be loaded: always `file:line:column: reason`.

use crate::scene::SceneError;

/// A load failure, located in the scene's source files.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{location}: {message}")]
pub struct LoadError {
    /// `file:line:column` of the statement at fault.
    pub location: String,
    /// What is wrong.
    pub message: String,
}

impl From<SceneError> for LoadError {
    fn from(e: SceneError) -> Self {
        Self {
            location: format!("{}:{}:{}", e.file, e.line, e.column),
            message: e.message,
        }
    }
}
