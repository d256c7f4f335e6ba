//! The fixed-step clock: real time accumulates, and the app runs as many 1/64 s frames as are
//! due, at most [`MAX_STEPS`] per redraw (a slow frame drops the rest rather than spiralling).

use crate::app::FRAME_SECONDS;

/// The most app frames one redraw runs.
pub const MAX_STEPS: u32 = 4;

/// Real seconds not yet turned into app frames.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepClock {
    /// Seconds accumulated.
    pub pending: f64,
}

impl StepClock {
    /// Adds `elapsed` seconds and returns how many frames to run now (at most [`MAX_STEPS`]);
    /// time beyond that is dropped.
    pub fn advance(&mut self, elapsed: f64) -> u32 {
        let frame = f64::from(FRAME_SECONDS);
        self.pending += elapsed.max(0.0);
        let due = (self.pending / frame).floor();
        if due >= f64::from(MAX_STEPS) {
            self.pending = 0.0;
            return MAX_STEPS;
        }
        self.pending -= due * frame;
        // `due` is below MAX_STEPS here.
        due as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_due_at_the_fixed_rate_and_capped() {
        let mut clock = StepClock::default();
        assert_eq!(clock.advance(0.01), 0);
        assert_eq!(clock.advance(0.01), 1);
        assert_eq!(clock.advance(2.0 / 64.0), 2);
        assert_eq!(clock.advance(10.0), MAX_STEPS);
        assert!(clock.pending < 1e-9);
    }
}
