//! [`Notice`]: what the last gesture or command could not do, said on the status line until the
//! next command or button press.

use walkedit_ecs::{StateHash, StateHasher};

/// What the last gesture or command could not do, for the status line (resource).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Notice(pub Option<String>);

impl StateHash for Notice {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.0);
    }
}
