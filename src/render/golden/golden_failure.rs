//! Why a golden comparison failed, naming the adapter and how to re-bless.
use std::path::PathBuf;

/// What differed between a rendered image and its golden.
#[derive(Debug, thiserror::Error)]
pub enum Mismatch {
    /// The images have different sizes.
    #[error("size {actual_w}x{actual_h} differs from the golden's {expected_w}x{expected_h}")]
    Size {
        /// Rendered width.
        actual_w: u32,
        /// Rendered height.
        actual_h: u32,
        /// Golden width.
        expected_w: u32,
        /// Golden height.
        expected_h: u32,
    },
    /// Software adapter: too many pixels differ by more than the allowed channel delta, or too
    /// many differ at all.
    #[error(
        "{over_delta} of {total} pixels differ by more than {allowed_delta} in a channel (allowed: \
         {allowed_over_delta}); {differing} of {total} pixels differ at all (allowed: \
         {allowed_differing}); largest channel difference {max_delta}"
    )]
    Pixels {
        /// Pixels over the channel delta.
        over_delta: usize,
        /// How many may be over it.
        allowed_over_delta: usize,
        /// The allowed channel difference.
        allowed_delta: u8,
        /// Pixels that differ at all.
        differing: usize,
        /// How many may differ at all.
        allowed_differing: usize,
        /// All pixels.
        total: usize,
        /// Largest channel difference seen.
        max_delta: u8,
    },
    /// Hardware adapter: FLIP mean error above the threshold.
    #[error("FLIP mean error {mean:.5} is above {threshold}")]
    Flip {
        /// Mean FLIP error.
        mean: f32,
        /// Threshold.
        threshold: f32,
    },
    /// There is no golden file yet.
    #[error("golden file `{0}` does not exist")]
    Missing(PathBuf),
    /// The golden could not be read or the diff images written.
    #[error("{0}")]
    Output(#[from] crate::render::output::OutputError),
}

/// A failed golden check: which case, on which adapter, what differed, which files to look at.
#[derive(Debug, thiserror::Error)]
#[error(
    "golden `{case}` failed on adapter {adapter}: {mismatch}.{files} If the new picture is right, \
     `BDMP_BLESS=1 cargo test --test golden` rewrites the goldens."
)]
pub struct GoldenFailure {
    /// Case name (the golden's file stem).
    pub case: String,
    /// The adapter that rendered the image.
    pub adapter: String,
    /// What differed.
    pub mismatch: Box<Mismatch>,
    /// ` Wrote actual/expected/diff images: ...` or empty.
    pub files: String,
    /// The diff image (software: red where over the delta, pink where off by up to it, grey
    /// elsewhere; hardware: FLIP error map), if made.
    pub diff: Option<Box<crate::render::output::RgbaImage>>,
}
