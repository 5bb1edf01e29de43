//! [`VideoWriter`]: one streaming interface over the three formats.

use super::apng::ApngWriter;
use super::gif_writer::GifWriter;
use super::mp4::{check_ffmpeg, Mp4Writer};
use super::pending_file::PendingFile;
use super::{FrameRate, VideoError, VideoFormat};
use std::path::{Path, PathBuf};

/// A video being written, frame by frame, in the format its file name asks for.
///
/// Frames are RGBA8, straight alpha, rows top to bottom, all of the first frame's size. Each
/// [`VideoWriter::push_frame`] encodes (or pipes) its frame before returning, so memory does not
/// grow with the number of frames. Nothing appears under the final name until
/// [`VideoWriter::finish`]; dropping the writer, or an interrupt (see [`crate::interrupt`]),
/// removes the temporary file.
///
/// ```
/// use bdmp::video::{FrameRate, VideoWriter};
/// let path = std::env::temp_dir().join(format!("bdmp-doc-{}.png", std::process::id()));
/// let mut video = VideoWriter::create(&path, FrameRate::new(10.0)?)?;
/// for shade in [0u8, 128, 255] {
///     video.push_frame(4, 2, &[shade; 4 * 4 * 2])?;
/// }
/// assert_eq!(video.finish()?, 3);
/// # std::fs::remove_file(&path).ok();
/// # Ok::<(), bdmp::video::VideoError>(())
/// ```
pub struct VideoWriter {
    encoder: Encoder,
    path: PathBuf,
    format: VideoFormat,
    size: Option<(u32, u32)>,
    frames: u64,
}

enum Encoder {
    Apng(ApngWriter),
    Gif(GifWriter),
    Mp4(Mp4Writer),
}

impl VideoWriter {
    /// Starts a video at `path`, its format from the extension (`.png`, `.gif`, `.mp4`), playing
    /// at `frame_rate`. Creates `path`'s folder. For `.mp4`, fails at once when `ffmpeg` is not
    /// on PATH, before any frame is made.
    pub fn create(path: &Path, frame_rate: FrameRate) -> Result<VideoWriter, VideoError> {
        let format = VideoFormat::from_path(path)?;
        let file = PendingFile::new(path)?;
        let encoder = match format {
            VideoFormat::Apng => Encoder::Apng(ApngWriter::new(file, frame_rate)),
            VideoFormat::Gif => Encoder::Gif(GifWriter::new(file, frame_rate)),
            VideoFormat::Mp4 => {
                check_ffmpeg(&file)?;
                Encoder::Mp4(Mp4Writer::new(file, frame_rate))
            }
        };
        Ok(VideoWriter { encoder, path: path.to_path_buf(), format, size: None, frames: 0 })
    }

    /// The format being written.
    pub fn format(&self) -> VideoFormat {
        self.format
    }

    /// The final name.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Frames pushed so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Encodes one `width` x `height` frame of RGBA8 pixels (`4 * width * height` bytes).
    /// Fails with [`VideoError::Interrupted`] once Ctrl-C has been received.
    pub fn push_frame(&mut self, width: u32, height: u32, rgba: &[u8]) -> Result<(), VideoError> {
        if crate::interrupt::requested() {
            return Err(VideoError::Interrupted { path: self.path.clone() });
        }
        self.check_frame(width, height, rgba)?;
        match &mut self.encoder {
            Encoder::Apng(w) => w.push_frame(width, height, rgba)?,
            Encoder::Gif(w) => w.push_frame(width, height, rgba)?,
            Encoder::Mp4(w) => w.push_frame(width, height, rgba)?,
        }
        self.size = Some((width, height));
        self.frames += 1;
        Ok(())
    }

    fn check_frame(&self, width: u32, height: u32, rgba: &[u8]) -> Result<(), VideoError> {
        let path = self.path.clone();
        let expected = 4 * width as usize * height as usize;
        if rgba.len() != expected {
            return Err(VideoError::FrameBuffer { path, width, height, expected, actual: rgba.len() });
        }
        if let Some((video_width, video_height)) = self.size {
            if (width, height) != (video_width, video_height) {
                let index = self.frames;
                return Err(VideoError::FrameSizeChanged { path, index, width, height, video_width, video_height });
            }
            return Ok(());
        }
        let limit = if width == 0 || height == 0 {
            Some("a frame needs at least one pixel".to_string())
        } else if self.format == VideoFormat::Gif && (width > 65535 || height > 65535) {
            Some("a GIF is at most 65535 pixels a side".to_string())
        } else {
            None
        };
        match limit {
            Some(limit) => Err(VideoError::FrameDimensions { path, width, height, limit }),
            None => Ok(()),
        }
    }

    /// Completes the file and renames it into place; returns the number of frames written.
    /// Without any frame, writes nothing and fails with [`VideoError::NoFrames`].
    pub fn finish(self) -> Result<u64, VideoError> {
        if crate::interrupt::requested() {
            return Err(VideoError::Interrupted { path: self.path });
        }
        match self.encoder {
            Encoder::Apng(w) => w.finish()?,
            Encoder::Gif(w) => w.finish()?,
            Encoder::Mp4(w) => w.finish()?,
        }
        Ok(self.frames)
    }
}

impl std::fmt::Debug for VideoWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VideoWriter").field("path", &self.path).finish_non_exhaustive()
    }
}
