//! The video formats, chosen by the output's extension.

use super::VideoError;
use std::path::Path;

/// A video format bdmp writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VideoFormat {
    /// Animated PNG (`.png`, also `.apng`): lossless, written in-process by the png crate.
    Apng,
    /// GIF (`.gif`): 256 colours per frame, written in-process by the gif crate.
    Gif,
    /// MP4 (`.mp4`): H.264, written by the system `ffmpeg` from piped raw frames.
    Mp4,
}

impl VideoFormat {
    /// The format named by `path`'s extension (case-insensitive).
    pub fn from_path(path: &Path) -> Result<VideoFormat, VideoError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png" | "apng") => Ok(VideoFormat::Apng),
            Some("gif") => Ok(VideoFormat::Gif),
            Some("mp4") => Ok(VideoFormat::Mp4),
            _ => Err(VideoError::UnknownFormat { path: path.to_path_buf() }),
        }
    }

    /// A short name for messages.
    pub fn name(self) -> &'static str {
        match self {
            VideoFormat::Apng => "animated PNG",
            VideoFormat::Gif => "GIF",
            VideoFormat::Mp4 => "MP4 (H.264)",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extension_picks_format() {
        assert_eq!(VideoFormat::from_path(Path::new("a/b.png")).ok(), Some(VideoFormat::Apng), "png");
        assert_eq!(VideoFormat::from_path(Path::new("b.GIF")).ok(), Some(VideoFormat::Gif), "gif, any case");
        assert_eq!(VideoFormat::from_path(Path::new("b.mp4")).ok(), Some(VideoFormat::Mp4), "mp4");
        let e = VideoFormat::from_path(Path::new("b.avi")).expect_err("avi is not written");
        let text = e.to_string();
        assert!(text.contains(".png") && text.contains(".gif") && text.contains(".mp4"), "lists formats: {text}");
        assert!(VideoFormat::from_path(Path::new("noext")).is_err(), "no extension");
    }
}
