//! Golden-image tests: exact-ish comparison on software rasterisers, FLIP on real GPUs.
mod check;
mod compare;
mod golden_failure;

pub use check::{check_golden, golden_diff_dir, golden_path, BLESS_ENV};
pub use compare::{compare, MAX_CHANNEL_DELTA, MAX_DIFFERING_FRACTION, MAX_FLIP_MEAN};
pub use golden_failure::{GoldenFailure, Mismatch};
