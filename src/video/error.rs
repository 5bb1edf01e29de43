//! Why a video could not be written, and how to fix it.

use crate::scenario::Shown;
use std::path::PathBuf;

/// Why a video could not be written. Every message says what, where and how to fix it; no
/// partial video is ever left under the requested name.
#[derive(Debug, thiserror::Error)]
pub enum VideoError {
    /// The extension names no format this crate writes.
    #[error(
        "cannot tell the video format of {path}: the name must end in .png (animated PNG, lossless), .gif or .mp4 \
         (H.264, needs ffmpeg); fix: rename the output"
    )]
    UnknownFormat {
        /// The requested output.
        path: PathBuf,
    },
    /// The frame rate is not a positive number.
    #[error(
        "frame rate {} is not a positive number of frames per second; fix: give --fps a value such as 10",
        Shown(*.fps)
    )]
    BadFrameRate {
        /// What was given.
        fps: f64,
    },
    /// The frame rate is positive but above what any player shows.
    #[error(
        "frame rate {} frames/s is above the limit of {max} frames/s; fix: give --fps at most {max} (for real \
         time at a short period, draw fewer frames with --every)",
        Shown(*.fps)
    )]
    FrameRateTooHigh {
        /// What was given.
        fps: f64,
        /// The limit.
        max: f64,
    },
    /// A file or folder could not be created or written (a full disk, permissions).
    #[error("cannot write {path}: {source}; fix: free disk space or choose another output (nothing was left under that name)")]
    Write {
        /// The file (the temporary one where that is the one that failed).
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The encoder rejected a frame or could not finish the file.
    #[error("cannot encode {path}: {message}")]
    Encode {
        /// The output.
        path: PathBuf,
        /// The encoder's words.
        message: String,
    },
    /// A frame's pixel buffer does not hold `width * height` RGBA8 pixels.
    #[error("a {width}x{height} frame for {path} needs {expected} bytes of RGBA8 pixels but has {actual}")]
    FrameBuffer {
        /// The output.
        path: PathBuf,
        /// Frame width, px.
        width: u32,
        /// Frame height, px.
        height: u32,
        /// `4 * width * height`.
        expected: usize,
        /// What was given.
        actual: usize,
    },
    /// A frame is empty or larger than the format allows.
    #[error("a {width}x{height} frame cannot go into {path}: {limit}; fix: render frames of another size")]
    FrameDimensions {
        /// The output.
        path: PathBuf,
        /// Frame width, px.
        width: u32,
        /// Frame height, px.
        height: u32,
        /// The rule broken.
        limit: String,
    },
    /// Frames of one video must all have the first frame's size.
    #[error(
        "frame {index} for {path} is {width}x{height} but the video is {video_width}x{video_height} (its first frame); \
         fix: render every frame at one size"
    )]
    FrameSizeChanged {
        /// The output.
        path: PathBuf,
        /// Zero-based index of the frame.
        index: u64,
        /// Its width, px.
        width: u32,
        /// Its height, px.
        height: u32,
        /// The video's width, px.
        video_width: u32,
        /// The video's height, px.
        video_height: u32,
    },
    /// `finish` was called before any frame was pushed.
    #[error("no frames were given for {path}, so nothing was written; fix: check that the run or folder has frames")]
    NoFrames {
        /// The output.
        path: PathBuf,
    },
    /// `.mp4` needs ffmpeg, which is not on PATH.
    #[error(
        "writing {path} needs the `{program}` program, which is not on PATH ({source}); fix: install the Debian package \
         `ffmpeg` (apt-get install ffmpeg), or write an animated PNG (.png, lossless) or a GIF (.gif), which need nothing"
    )]
    FfmpegMissing {
        /// The output.
        path: PathBuf,
        /// The program looked for (`ffmpeg`, or what `BDMP_FFMPEG` names).
        program: String,
        /// Why it could not be started.
        source: std::io::Error,
    },
    /// ffmpeg ran but failed.
    #[error("ffmpeg could not write {path} ({status}): {stderr}")]
    FfmpegFailed {
        /// The output.
        path: PathBuf,
        /// Its exit status.
        status: String,
        /// The end of what it printed.
        stderr: String,
    },
    /// Ctrl-C (or SIGTERM) stopped the encoding.
    #[error("interrupted: {path} was not written (its temporary file was removed)")]
    Interrupted {
        /// The output.
        path: PathBuf,
    },
    /// A folder of frames could not be listed.
    #[error(
        "cannot list frames in {dir}: {source}; fix: give the folder that holds frame_*.png (e.g. out/NAME/frames)"
    )]
    ListFrames {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A folder holds no `frame_*.png`.
    #[error("no frame_*.png in {dir}; fix: give the folder that holds the frames (e.g. out/NAME/frames, written by `bdmp run --frames`)")]
    NoFrameFiles {
        /// The folder.
        dir: PathBuf,
    },
    /// A frame file could not be read or decoded.
    #[error("cannot read frame {path}: {message}; fix: re-render it or remove it from the folder")]
    ReadFrame {
        /// The frame file.
        path: PathBuf,
        /// Why.
        message: String,
    },
}
