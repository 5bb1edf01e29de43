//! Golden-image tests: exact-ish comparison on software rasterisers, FLIP on real GPUs.
mod check;
mod compare;
mod golden_failure;

pub use check::{check_golden, golden_diff_dir, golden_path, BLESS_ENV, STATS_ENV};
pub use compare::{
    compare, diff_stats, flip_mean, DiffStats, MAX_CHANNEL_DELTA, MAX_DIFFERING_PIXELS, MAX_FLIP_MEAN,
    MAX_TOUCHED_FRACTION,
};
pub use golden_failure::{GoldenFailure, Mismatch};
