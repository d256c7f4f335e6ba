//! [`EditLog`]: the undo log (thesis §3.3) as far as manipulation needs it — every gesture
//! (a drag from grab to release, a warp, a numeric move) closes one chunk holding each moved
//! object's placement and links before and after. `undo` puts the befores back, `redo` the
//! afters; a new chunk drops what was undone.

use glam::Affine3A;
use walkedit_ecs::{StateHash, StateHasher};
use walkedit_systems::association::Links;

/// One object's change in a chunk.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectEdit {
    /// Index into `WorldDb::instances`.
    pub object: usize,
    /// Placement before.
    pub before: Affine3A,
    /// Placement after.
    pub after: Affine3A,
    /// Links before.
    pub links_before: Links,
    /// Links after.
    pub links_after: Links,
}

/// One gesture's edits: undone and redone as a whole.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Chunk {
    /// What the gesture was (`drag`, `warp`, `selection.offset`, …).
    pub label: String,
    /// The objects it changed, ascending.
    pub edits: Vec<ObjectEdit>,
}

/// The undo log (resource).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EditLog {
    /// Chunks done, oldest first.
    pub done: Vec<Chunk>,
    /// Chunks undone, most recently undone last.
    pub undone: Vec<Chunk>,
}

impl EditLog {
    /// Closes a chunk (one that changes nothing is dropped) and forgets what was undone.
    pub fn push(&mut self, chunk: Chunk) {
        let changes = chunk
            .edits
            .iter()
            .any(|e| e.before != e.after || e.links_before != e.links_after);
        if changes {
            self.done.push(chunk);
            self.undone.clear();
        }
    }

    /// Takes the last chunk done, to put its befores back.
    pub fn undo(&mut self) -> Option<&Chunk> {
        let chunk = self.done.pop()?;
        self.undone.push(chunk);
        self.undone.last()
    }

    /// Takes the last chunk undone, to put its afters back.
    pub fn redo(&mut self) -> Option<&Chunk> {
        let chunk = self.undone.pop()?;
        self.done.push(chunk);
        self.done.last()
    }
}

impl StateHash for EditLog {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.done.len());
        hasher.add(&self.undone.len());
    }
}
