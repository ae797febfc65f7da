//! Progress on a terminal: one bar of harness steps (indicatif hides it
//! when standard error is not a terminal, e.g. in CI).

use indicatif::{ProgressBar, ProgressStyle};
use std::time::Instant;

/// The harness's steps, shown as a bar with the current step's name.
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
}

impl Progress {
    /// A bar of `steps` steps.
    pub fn new(steps: u64) -> Progress {
        let bar = ProgressBar::new(steps);
        if let Ok(style) =
            ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}")
        {
            bar.set_style(style);
        }
        bar.enable_steady_tick(std::time::Duration::from_millis(200));
        Progress {
            bar,
            start: Instant::now(),
        }
    }

    /// Start the next step.
    pub fn step(&self, name: &str) {
        if self.bar.position() > 0 || !self.bar.message().is_empty() {
            self.bar.inc(1);
        }
        self.bar.set_message(name.to_string());
    }

    /// Finish; returns the elapsed seconds.
    pub fn finish(&self) -> f64 {
        self.bar.inc(1);
        self.bar.finish_and_clear();
        self.start.elapsed().as_secs_f64()
    }
}
