//! walkedit: the WalkEdit program as a library.
