//! Choosing how progress is shown.

use super::{BarProgress, LineProgress, NoProgress, Progress};
use std::io::IsTerminal;

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProgressStyle {
    /// indicatif bars (stderr is a terminal).
    Bars,
    /// A plain line every tenth of the work (stderr is a file or a pipe: logs, CI).
    Lines,
    /// Nothing (`--quiet`).
    Quiet,
}

impl ProgressStyle {
    /// `Quiet` when asked, else `Bars` on a terminal and `Lines` elsewhere.
    pub fn detect(quiet: bool) -> ProgressStyle {
        if quiet {
            ProgressStyle::Quiet
        } else if std::io::stderr().is_terminal() {
            ProgressStyle::Bars
        } else {
            ProgressStyle::Lines
        }
    }

    /// Starts reporting `label` (e.g. "simulation") counted in `unit` (e.g. "periods") out of
    /// `total` steps (an upper bound where a loop may end early; `None`: unknown).
    pub fn start(self, label: &str, unit: &str, total: Option<u64>) -> Box<dyn Progress> {
        match self {
            ProgressStyle::Bars => Box::new(BarProgress::new(label, unit, total)),
            ProgressStyle::Lines => Box::new(LineProgress::new(label, unit, total, std::io::stderr())),
            ProgressStyle::Quiet => Box::new(NoProgress),
        }
    }
}
