//! Progress of long loops (simulation periods, frames rendered, frames encoded): bars on a
//! terminal, plain lines otherwise, nothing with `--quiet`. Always on stderr, so stdout keeps
//! only results.
//!
//! A loop sees only the small [`Progress`] trait; [`ProgressStyle::start`] picks the display.

mod bar;
mod lines;
mod style;

pub use bar::BarProgress;
pub use lines::LineProgress;
pub use style::ProgressStyle;

/// What a long loop reports to.
pub trait Progress {
    /// `done` of the total steps are complete.
    fn set_position(&mut self, done: u64);
    /// The loop is over; `message` says how it ended (e.g. "done", "interrupted").
    fn finish(&mut self, message: &str);
}

/// Reports nothing (`--quiet`, library use).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn set_position(&mut self, _done: u64) {}
    fn finish(&mut self, _message: &str) {}
}
