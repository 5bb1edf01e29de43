//! GIF through the gif crate, streamed frame by frame; each frame gets its own 256-colour
//! palette (see [`super::gif_palette`]).

use super::gif_palette::GifPalette;
use super::pending_file::PendingFile;
use super::{FrameRate, VideoError};
use std::borrow::Cow;
use std::fs::File;
use std::io::BufWriter;

/// A GIF being written; made by [`super::VideoWriter::create`].
pub(crate) struct GifWriter {
    // Before `file`: dropped first, so the encoder is closed before the temporary file goes.
    encoder: Option<gif::Encoder<BufWriter<File>>>,
    file: PendingFile,
    frame_rate: FrameRate,
    palette: GifPalette,
    indices: Vec<u8>,
}

impl GifWriter {
    pub(crate) fn new(file: PendingFile, frame_rate: FrameRate) -> GifWriter {
        GifWriter { encoder: None, file, frame_rate, palette: GifPalette::default(), indices: Vec::new() }
    }

    fn encode_error(&self, e: impl std::fmt::Display) -> VideoError {
        VideoError::Encode { path: self.file.path().to_path_buf(), message: e.to_string() }
    }

    /// Quantises and writes one frame (already checked: RGBA8, the video's size, at most 65535 px a side).
    pub(crate) fn push_frame(&mut self, width: u32, height: u32, rgba: &[u8]) -> Result<(), VideoError> {
        let (w, h) = (width as u16, height as u16);
        if self.encoder.is_none() {
            let out = BufWriter::new(self.file.create()?);
            let mut encoder = gif::Encoder::new(out, w, h, &[]).map_err(|e| self.encode_error(e))?;
            encoder.set_repeat(gif::Repeat::Infinite).map_err(|e| self.encode_error(e))?;
            self.encoder = Some(encoder);
        }
        let palette = self.palette.quantize(rgba, &mut self.indices);
        let frame = gif::Frame {
            width: w,
            height: h,
            delay: self.frame_rate.gif_delay_cs(),
            palette: Some(palette),
            buffer: Cow::Borrowed(&self.indices),
            ..gif::Frame::default()
        };
        let result = match self.encoder.as_mut() {
            Some(encoder) => encoder.write_frame(&frame),
            None => Ok(()),
        };
        result.map_err(|e| self.encode_error(e))
    }

    /// Writes the trailer and renames the file into place.
    pub(crate) fn finish(mut self) -> Result<(), VideoError> {
        let Some(encoder) = self.encoder.take() else {
            return Err(VideoError::NoFrames { path: self.file.path().to_path_buf() });
        };
        let out = encoder.into_inner().map_err(|e| self.encode_error(e))?;
        out.into_inner()
            .map_err(|e| VideoError::Write { path: self.file.tmp().to_path_buf(), source: e.into_error() })?;
        self.file.commit()
    }
}
