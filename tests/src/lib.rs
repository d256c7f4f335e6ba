//! walkedit-tests: integration tests of the whole program (scenario replays, golden frames,
//! round trips). Shared helpers for the tests in `tests/tests/` live here.

pub mod blockworld;
pub mod collab_server;
pub mod golden;
pub mod scenario;
