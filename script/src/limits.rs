//! [`Limits`]: what one call into a plug-in may spend — memory, interrupts and time — and the
//! [`Budget`] that enforces them through Luau's interrupt.
//!
//! # Design
//! Luau calls the interrupt at safepoints: every loop back edge, call and return. The budget
//! counts those (a deterministic measure of work: the same script on the same input stops at
//! the same safepoint on every run) and, every [`CLOCK_EVERY`] of them, also looks at the
//! clock, so a call that is slow for any other reason stops within the time budget too. A call
//! past either bound fails with an error naming the bound; the host then treats the procedure
//! as failed. Memory is capped per plug-in state by Luau's allocator
//! ([`mlua::Lua::set_memory_limit`]): an allocation past the cap fails the call.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How many safepoints pass between two looks at the clock.
pub const CLOCK_EVERY: u64 = 1024;

/// What one plug-in may spend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Bytes the plug-in's state may hold (64 MiB by default).
    pub memory: usize,
    /// Wall time one call may take (5 ms by default).
    pub call_time: Duration,
    /// Safepoints one call may pass (loop back edges, calls, returns; 2,000,000 by default).
    pub call_steps: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            memory: 64 << 20,
            call_time: Duration::from_millis(5),
            call_steps: 2_000_000,
        }
    }
}

/// The running call's budget, shared with the interrupt callback.
#[derive(Debug, Default)]
pub struct Budget {
    steps: AtomicU64,
    started: Mutex<Option<Instant>>,
}

impl Budget {
    /// A budget, no call running.
    #[must_use]
    pub fn new() -> Arc<Self> {
        Arc::new(Self::default())
    }

    /// Starts a call: the counters start again.
    pub fn start(&self) {
        self.steps.store(0, Ordering::Relaxed);
        *self
            .started
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner) = Some(Instant::now());
    }

    /// One safepoint passed: `Err` with the bound that was crossed, if one was.
    pub fn tick(&self, limits: &Limits) -> Result<(), String> {
        let steps = self.steps.fetch_add(1, Ordering::Relaxed) + 1;
        if steps > limits.call_steps {
            return Err(format!(
                "the call passed its budget of {} steps (loop iterations and calls)",
                limits.call_steps
            ));
        }
        if steps.is_multiple_of(CLOCK_EVERY) {
            let started = *self
                .started
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            if started.is_some_and(|t| t.elapsed() > limits.call_time) {
                return Err(format!(
                    "the call ran past its budget of {} ms",
                    limits.call_time.as_secs_f64() * 1e3
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_bound_stops_a_call_and_a_new_call_starts_again() {
        let limits = Limits {
            call_steps: 10,
            ..Limits::default()
        };
        let budget = Budget::new();
        budget.start();
        for _ in 0..10 {
            assert!(budget.tick(&limits).is_ok());
        }
        let err = budget.tick(&limits).expect_err("the 11th step is over");
        assert!(err.contains("10 steps"), "{err}");
        budget.start();
        assert!(budget.tick(&limits).is_ok());
    }
}
