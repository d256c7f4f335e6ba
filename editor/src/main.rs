//! The `walkedit` binary.
fn main() {}
