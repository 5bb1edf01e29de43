//! `bdmp video`: frame files into one video, one frame in memory at a time.

use super::{read_frame, FrameImage, VideoError, VideoWriter};
use crate::progress::Progress;
use std::path::PathBuf;

/// What [`encode_frames`] wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EncodeSummary {
    /// Frames in the video.
    pub frames: u64,
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
}

/// Decodes the PNG files `frames` one at a time (e.g. from [`super::list_frames`]) and pushes
/// them into `video`, reporting frames encoded to `progress`, then finishes it. Stops with
/// [`VideoError::Interrupted`] on Ctrl-C, leaving no file under either name.
pub fn encode_frames(
    frames: &[PathBuf],
    mut video: VideoWriter,
    progress: &mut dyn Progress,
) -> Result<EncodeSummary, VideoError> {
    let mut frame = FrameImage::default();
    for (i, path) in frames.iter().enumerate() {
        if crate::interrupt::requested() {
            return Err(VideoError::Interrupted { path: video.path().to_path_buf() });
        }
        read_frame(path, &mut frame)?;
        video.push_frame(frame.width, frame.height, &frame.rgba)?;
        progress.set_position(i as u64 + 1);
    }
    let frames = video.finish()?;
    Ok(EncodeSummary { frames, width: frame.width, height: frame.height })
}
