//! walkedit-tests: integration tests.
