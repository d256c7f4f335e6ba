//! walkedit-systems: the per-frame systems of WalkEdit.
