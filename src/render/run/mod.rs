//! Pictures of a run: frames while it runs, the paper-style figure at its end, option parsing.
mod picture_options;
mod run_pictures;

pub use picture_options::{parse_size, resolve_focus, PictureOptions};
pub use run_pictures::{RunPictures, RunPicturesSummary};
