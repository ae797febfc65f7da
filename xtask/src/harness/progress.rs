//! Progress on a terminal: one bar of harness steps. Where standard
//! error is no terminal (CI, a log file) indicatif hides the bar, and each
//! step's wall-clock time is printed there instead when it ends, so that a
//! log says where a reproduction's time went.

use indicatif::{ProgressBar, ProgressStyle};
use std::sync::Mutex;
use std::time::Instant;

/// The harness's steps, shown as a bar with the current step's name.
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    /// The running step's name and start.
    current: Mutex<Option<(String, Instant)>>,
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
            current: Mutex::new(None),
        }
    }

    /// Ends the running step (its time printed where the bar is hidden)
    /// and starts `next`.
    fn end_step(&self, next: Option<&str>) {
        let now = Instant::now();
        let mut current = self.current.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((name, t0)) = current.take()
            && self.bar.is_hidden()
        {
            eprintln!("  {:7.1} s  {name}", (now - t0).as_secs_f64());
        }
        *current = next.map(|n| (n.to_string(), now));
    }

    /// Start the next step.
    pub fn step(&self, name: &str) {
        if self.bar.position() > 0 || !self.bar.message().is_empty() {
            self.bar.inc(1);
        }
        self.bar.set_message(name.to_string());
        self.end_step(Some(name));
    }

    /// Finish; returns the elapsed seconds.
    pub fn finish(&self) -> f64 {
        self.bar.inc(1);
        self.end_step(None);
        self.bar.finish_and_clear();
        self.start.elapsed().as_secs_f64()
    }
}
