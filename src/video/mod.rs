//! Review videos, streamed: frames are encoded as they are pushed, one frame in memory at a time.
//!
//! [`VideoWriter::create`] picks the format from the file's extension: `.png` (animated PNG,
//! lossless), `.gif` (256 colours per frame) or `.mp4` (H.264 through the system `ffmpeg`).
//! Everything is written under a temporary name and renamed by [`VideoWriter::finish`]; a writer
//! dropped before that (an error, Ctrl-C) removes its temporary file.

mod apng;
mod encode_dir;
mod error;
mod format;
mod frame_rate;
mod frames_dir;
mod gif_palette;
mod gif_writer;
mod mp4;
mod pending_file;
mod real_time;
mod writer;

pub use encode_dir::{encode_frames, EncodeSummary};
pub use error::VideoError;
pub use format::VideoFormat;
pub use frame_rate::FrameRate;
pub use frames_dir::{list_frames, read_frame, FrameImage};
pub use mp4::FFMPEG_PROGRAM;
pub use real_time::real_time_rate;
pub use writer::VideoWriter;
