//! Progress as an indicatif bar on stderr.

use super::Progress;
use indicatif::{ProgressBar, ProgressStyle};

/// A terminal progress bar (indicatif draws it on stderr, at most 20 times a second).
#[derive(Debug)]
pub struct BarProgress {
    bar: ProgressBar,
    unit: String,
}

impl BarProgress {
    /// A bar for `label`, counted in `unit`, out of `total` (a spinner with a count when unknown).
    pub fn new(label: &str, unit: &str, total: Option<u64>) -> BarProgress {
        let (bar, template) = match total {
            Some(n) => (ProgressBar::new(n), "{prefix:>12} [{bar:40}] {pos}/{len} {msg} ({elapsed}, eta {eta})"),
            None => (ProgressBar::new_spinner(), "{prefix:>12} {spinner} {pos} {msg} ({elapsed})"),
        };
        let style = ProgressStyle::with_template(template)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        bar.set_style(style);
        bar.set_prefix(label.to_string());
        bar.set_message(unit.to_string());
        BarProgress { bar, unit: unit.to_string() }
    }
}

impl Progress for BarProgress {
    fn set_position(&mut self, done: u64) {
        self.bar.set_position(done);
    }

    fn finish(&mut self, message: &str) {
        let done = self.bar.position();
        self.bar.set_length(done.max(1));
        self.bar.finish_with_message(format!("{}, {message}", self.unit));
    }
}

impl Drop for BarProgress {
    fn drop(&mut self) {
        if !self.bar.is_finished() {
            self.bar.abandon();
        }
    }
}
