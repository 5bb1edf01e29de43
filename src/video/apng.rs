//! Animated PNG through the png crate, streamed, with the frame count patched in at the end.
//!
//! APNG's `acTL` chunk, written before the first frame, holds the number of frames. The count
//! of a run is not known until the run ends, so the file is written with the largest count
//! APNG allows, one frame at a time (nothing is held back), and [`ApngWriter::finish`] rewrites
//! the 8 bytes of `acTL`'s count and its CRC in place, in the temporary file, before renaming it.

use super::pending_file::PendingFile;
use super::{FrameRate, VideoError};
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};

/// The largest frame count APNG allows (2^31 - 1); declared until the true count is known.
const PLACEHOLDER_FRAMES: u32 = i32::MAX as u32;

/// Deflate effort per frame: `Fast` costs about 3 ms on a 1600x800 frame (175 KiB).
const COMPRESSION: png::Compression = png::Compression::Fast;

/// An animated PNG being written; made by [`super::VideoWriter::create`].
pub(crate) struct ApngWriter {
    // Before `file`: dropped first, so the encoder is closed before the temporary file goes.
    encoder: Option<png::Writer<BufWriter<File>>>,
    file: PendingFile,
    frame_rate: FrameRate,
    frames: u32,
}

impl ApngWriter {
    pub(crate) fn new(file: PendingFile, frame_rate: FrameRate) -> ApngWriter {
        ApngWriter { file, frame_rate, encoder: None, frames: 0 }
    }

    fn encode_error(&self, e: impl std::fmt::Display) -> VideoError {
        VideoError::Encode { path: self.file.path().to_path_buf(), message: e.to_string() }
    }

    fn start(&mut self, width: u32, height: u32) -> Result<png::Writer<BufWriter<File>>, VideoError> {
        let mut encoder = png::Encoder::new(BufWriter::new(self.file.create()?), width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(COMPRESSION);
        encoder.set_animated(PLACEHOLDER_FRAMES, 0).map_err(|e| self.encode_error(e))?;
        let (num, den) = self.frame_rate.apng_delay();
        encoder.set_frame_delay(num, den).map_err(|e| self.encode_error(e))?;
        encoder.write_header().map_err(|e| self.encode_error(e))
    }

    /// Encodes one frame (already checked to be `width * height` RGBA8 of the video's size).
    pub(crate) fn push_frame(&mut self, width: u32, height: u32, rgba: &[u8]) -> Result<(), VideoError> {
        if self.frames >= PLACEHOLDER_FRAMES {
            return Err(VideoError::FrameDimensions {
                path: self.file.path().to_path_buf(),
                width,
                height,
                limit: format!("an animated PNG holds at most {PLACEHOLDER_FRAMES} frames"),
            });
        }
        if self.encoder.is_none() {
            self.encoder = Some(self.start(width, height)?);
        }
        let result = match self.encoder.as_mut() {
            Some(encoder) => encoder.write_image_data(rgba),
            None => Ok(()),
        };
        result.map_err(|e| self.encode_error(e))?;
        self.frames += 1;
        Ok(())
    }

    /// Writes the end, patches the frame count into `acTL` and renames the file into place.
    pub(crate) fn finish(mut self) -> Result<(), VideoError> {
        let Some(encoder) = self.encoder.take() else {
            return Err(VideoError::NoFrames { path: self.file.path().to_path_buf() });
        };
        encoder.finish().map_err(|e| self.encode_error(e))?;
        patch_frame_count(&self.file, self.frames)?;
        self.file.commit()
    }
}

/// Rewrites the `num_frames` of the `acTL` chunk of the PNG at `file`'s temporary name, and the
/// chunk's CRC. `acTL` comes before the first frame, within the file's first few hundred bytes.
fn patch_frame_count(file: &PendingFile, frames: u32) -> Result<(), VideoError> {
    let path = file.tmp();
    let io = |source| VideoError::Write { path: path.to_path_buf(), source };
    let mut f = OpenOptions::new().read(true).write(true).open(path).map_err(io)?;
    let mut pos: u64 = 8; // after the signature
    loop {
        let mut head = [0u8; 8];
        f.seek(SeekFrom::Start(pos)).map_err(io)?;
        f.read_exact(&mut head).map_err(io)?;
        let len = u32::from_be_bytes([head[0], head[1], head[2], head[3]]);
        let kind = &head[4..8];
        if kind == b"acTL" && len == 8 {
            let mut data = [0u8; 8];
            f.read_exact(&mut data).map_err(io)?;
            data[..4].copy_from_slice(&frames.to_be_bytes());
            let mut crc = crc32fast::Hasher::new();
            crc.update(b"acTL");
            crc.update(&data);
            f.seek(SeekFrom::Start(pos + 8)).map_err(io)?;
            f.write_all(&data).map_err(io)?;
            f.write_all(&crc.finalize().to_be_bytes()).map_err(io)?;
            return f.sync_all().map_err(io);
        }
        if kind == b"IDAT" || kind == b"fcTL" || kind == b"IEND" {
            return Err(VideoError::Encode {
                path: file.path().to_path_buf(),
                message: "the png encoder wrote no acTL chunk before the first frame".to_string(),
            });
        }
        pos += 12 + u64::from(len);
    }
}
