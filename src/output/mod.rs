//! Writing run outputs: atomic files (temporary name, renamed when complete) and the run's
//! data files (`trajectory.csv`, `obstacles.csv`, `decisions.jsonl`, `metrics.json`).

mod atomic;
mod run_files;

pub use atomic::{write_atomic, AtomicFile, OutputError, PendingPath};
pub use run_files::{run_to_files, RunOptions, RunSummary};
