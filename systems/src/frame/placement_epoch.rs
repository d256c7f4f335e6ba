//! [`PlacementEpoch`]: a count that goes up whenever objects moved, so that what is derived
//! from the placements (a plug-in's checks, DESIGN §5) is recomputed only then.
//!
//! Every change of an object's placement or presence goes through a few places: the drag's
//! pending placements, drained by `sync_spatial` (and by `knapsack` before a command), and the
//! operations of the edit log (undo, redo, delete, cut, paste, copies, redone scripts). Each
//! bumps the epoch once when it changed something; a reader keeps the epoch it last saw and
//! compares. The epoch starts at 0, so a reader that has seen nothing yet (`None`) computes
//! once at start-up.

/// How many times objects' placements or presence changed (resource).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PlacementEpoch(u64);

impl PlacementEpoch {
    /// The epoch now.
    #[must_use]
    pub fn get(self) -> u64 {
        self.0
    }

    /// Records that objects moved (or were stowed, restored, copied).
    pub fn bump(&mut self) {
        self.0 = self.0.wrapping_add(1);
    }

    /// Whether something moved since a reader saw `seen` (always, when it saw nothing yet).
    #[must_use]
    pub fn changed_since(self, seen: Option<u64>) -> bool {
        seen != Some(self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::PlacementEpoch;

    #[test]
    fn a_reader_sees_each_change_once() {
        let mut epoch = PlacementEpoch::default();
        assert!(epoch.changed_since(None), "start-up");
        let seen = Some(epoch.get());
        assert!(!epoch.changed_since(seen));
        epoch.bump();
        assert!(epoch.changed_since(seen));
        assert!(!epoch.changed_since(Some(epoch.get())));
    }
}
