//! Progress of long load stages, reported to whoever shows it (a terminal bar, a log, nothing).
//!
//! The load pipeline names each stage as it starts, reports how far it is when the work is
//! countable, and says how long it took. Timing uses `std::time::Instant`: load timings are
//! reports for people, never inputs to the simulation, so determinism is unaffected.

use std::time::Duration;

/// Receives progress reports of a long operation.
pub trait Progress {
    /// A stage starts.
    fn begin(&mut self, stage: &str);
    /// `done` of `total` units of the current stage are finished.
    fn advance(&mut self, done: usize, total: usize);
    /// The current stage finished after `elapsed`.
    fn end(&mut self, stage: &str, elapsed: Duration);
}

/// Progress that goes nowhere.
#[derive(Default, Debug, Clone, Copy)]
pub struct Silent;

impl Progress for Silent {
    fn begin(&mut self, _: &str) {}
    fn advance(&mut self, _: usize, _: usize) {}
    fn end(&mut self, _: &str, _: Duration) {}
}

/// One timed stage of a load.
#[derive(Clone, Debug, PartialEq)]
pub struct StageTime {
    /// The stage's name.
    pub name: String,
    /// How long it took.
    pub elapsed: Duration,
}

/// Runs `f` as a named stage: reports its start and end to `progress` and records its time.
pub fn stage<T>(
    progress: &mut dyn Progress,
    times: &mut Vec<StageTime>,
    name: &str,
    f: impl FnOnce(&mut dyn Progress) -> T,
) -> T {
    progress.begin(name);
    let start = std::time::Instant::now();
    let result = f(progress);
    let elapsed = start.elapsed();
    progress.end(name, elapsed);
    times.push(StageTime {
        name: name.to_string(),
        elapsed,
    });
    result
}
