//! walkedit-engine: the world database and services of WalkEdit.
