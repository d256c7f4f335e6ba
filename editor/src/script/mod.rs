//! Edit scripts (thesis §3.3; `docs/script-format.md`): the operation log written as text, by
//! object *name*, so a script saved in one session can be redone onto the same scene in a later
//! one, or onto a copy of the scene elsewhere.
//!
//! # Design
//! A [`Script`] is a list of [`ScriptOp`]s — `move` (the object's placement after the
//! operation, as its 3×4 matrix, exactly), `copy`, `delete`, `restore`, `rename`, and the
//! structure edits of a storey's plan (`move-wall`, `add-wall`, …) — with `chunk` marks
//! closing each gesture. [`Script::parse`] reads the text with `file:line:column` errors (the
//! session's error type) and never panics; [`Script::to_text`] writes the canonical text, which
//! reads back to the same script (floats in their shortest exact form).

mod parse;
mod write;

use glam::Affine3A;

/// The first line of every script.
pub const HEADER: &str = "walkedit-script 1";

/// One operation of a script.
#[derive(Clone, Debug, PartialEq)]
pub enum ScriptOp {
    /// The object called `name` takes `placement`.
    Move {
        /// The object.
        name: String,
        /// Its placement after the operation.
        placement: Affine3A,
    },
    /// A copy of `source` (same class and placement) called `name`.
    Copy {
        /// The object copied.
        source: String,
        /// The copy's name.
        name: String,
    },
    /// The object is deleted (stowed until the session ends).
    Delete {
        /// The object.
        name: String,
    },
    /// The deleted (stowed) object comes back where it was stowed (a paste from the
    /// knapsack writes `restore` and then the `move` of the warp).
    Restore {
        /// The object.
        name: String,
    },
    /// The object `from` is called `to` from now on.
    Rename {
        /// The old name.
        from: String,
        /// The new name.
        to: String,
    },
    /// A structure edit of storey `storey`'s plan (`move-wall`, `add-wall`, `delete-wall`,
    /// `add-door`, `add-window`, `move-opening`, `delete-opening`). An added statement's
    /// position is not written: redone, it is drawn anew.
    Structure {
        /// The storey's name.
        storey: String,
        /// The edit.
        edit: walkedit_engine::building::PlanEdit,
    },
    /// The end of one gesture: undo and redo step from mark to mark.
    Chunk,
}

/// An edit script.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Script {
    /// The operations in order.
    pub ops: Vec<ScriptOp>,
}

impl Script {
    /// The number of gestures (chunk marks).
    #[must_use]
    pub fn chunks(&self) -> usize {
        self.ops.iter().filter(|op| **op == ScriptOp::Chunk).count()
    }
}
