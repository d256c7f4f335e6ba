//! A progress bar for long load stages on a terminal (stderr), silent otherwise.
//!
//! On a terminal each stage shows a bar that redraws in place and ends with the stage's time;
//! when stderr is not a terminal nothing is drawn (the timings still reach `stats`' report).

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

use walkedit_engine::progress::Progress;

/// Width of the bar in characters.
const WIDTH: usize = 30;
/// Redraw at most this often.
const REDRAW: Duration = Duration::from_millis(50);

/// Draws stage progress on stderr when it is a terminal.
pub struct ProgressBar {
    enabled: bool,
    stage: String,
    last_draw: Option<Instant>,
}

impl ProgressBar {
    /// A bar on stderr, drawn only if stderr is a terminal.
    #[must_use]
    pub fn stderr() -> Self {
        Self {
            enabled: std::io::stderr().is_terminal(),
            stage: String::new(),
            last_draw: None,
        }
    }

    fn draw(&mut self, line: &str) {
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r\x1b[2K{line}");
        let _ = err.flush();
    }
}

/// The text of a bar: `[#####.....]  50% stage`.
#[must_use]
pub fn bar_line(stage: &str, done: usize, total: usize) -> String {
    let fraction = if total == 0 {
        1.0
    } else {
        (done.min(total) as f64) / total as f64
    };
    let filled = (fraction * WIDTH as f64).round() as usize;
    format!(
        "[{}{}] {:>3}% {stage}",
        "#".repeat(filled),
        ".".repeat(WIDTH - filled),
        (fraction * 100.0).round() as u32
    )
}

impl Progress for ProgressBar {
    fn begin(&mut self, stage: &str) {
        self.stage = stage.to_string();
        self.last_draw = None;
        if self.enabled {
            let line = format!("{stage} ...");
            self.draw(&line);
        }
    }

    fn advance(&mut self, done: usize, total: usize) {
        if !self.enabled || self.last_draw.is_some_and(|t| t.elapsed() < REDRAW) {
            return;
        }
        self.last_draw = Some(Instant::now());
        let line = bar_line(&self.stage, done, total);
        self.draw(&line);
    }

    fn end(&mut self, stage: &str, elapsed: Duration) {
        if self.enabled {
            let line = format!("{stage}: {:.3} s\n", elapsed.as_secs_f64());
            self.draw(&line);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::bar_line;

    #[test]
    fn the_bar_fills_with_progress() {
        assert_eq!(
            bar_line("bvh", 0, 10),
            format!("[{}]   0% bvh", ".".repeat(30))
        );
        assert_eq!(
            bar_line("bvh", 5, 10),
            format!("[{}{}]  50% bvh", "#".repeat(15), ".".repeat(15))
        );
        assert_eq!(
            bar_line("bvh", 12, 10),
            format!("[{}] 100% bvh", "#".repeat(30))
        );
        assert_eq!(
            bar_line("bvh", 0, 0),
            format!("[{}] 100% bvh", "#".repeat(30))
        );
    }
}
