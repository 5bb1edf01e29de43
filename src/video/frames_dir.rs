//! A folder of `frame_*.png` files, read one frame at a time.

use super::VideoError;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

/// One decoded frame: RGBA8, rows top to bottom. Reused from frame to frame.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FrameImage {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// `4 * width * height` bytes.
    pub rgba: Vec<u8>,
}

/// The `frame_*.png` files in `dir`, in frame order: by the number after `frame_` where there
/// is one (so `frame_9` comes before `frame_10`), else by name. Only names are held.
pub fn list_frames(dir: &Path) -> Result<Vec<PathBuf>, VideoError> {
    let list_error = |source| VideoError::ListFrames { dir: dir.to_path_buf(), source };
    let mut frames = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(list_error)? {
        let path = entry.map_err(list_error)?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if name.starts_with("frame_") && name.ends_with(".png") && path.is_file() {
            frames.push(path);
        }
    }
    if frames.is_empty() {
        return Err(VideoError::NoFrameFiles { dir: dir.to_path_buf() });
    }
    frames.sort_by_cached_key(|p| {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
        let number =
            name.strip_prefix("frame_").and_then(|n| n.strip_suffix(".png")).and_then(|n| n.parse::<u64>().ok());
        (number, name)
    });
    Ok(frames)
}

/// Decodes the PNG at `path` into `frame` as RGBA8 (grey, RGB, palette and 16-bit PNGs are
/// converted), reusing its buffer.
pub fn read_frame(path: &Path, frame: &mut FrameImage) -> Result<(), VideoError> {
    let fail = |message: String| VideoError::ReadFrame { path: path.to_path_buf(), message };
    let file = File::open(path).map_err(|e| fail(e.to_string()))?;
    let mut decoder = png::Decoder::new(BufReader::new(file));
    decoder.set_transformations(png::Transformations::normalize_to_color8() | png::Transformations::ALPHA);
    let mut reader = decoder.read_info().map_err(|e| fail(e.to_string()))?;
    let size = reader.output_buffer_size().ok_or_else(|| fail("the image is too large".to_string()))?;
    let (color, _) = reader.output_color_type();
    let mut raw = std::mem::take(&mut frame.rgba);
    raw.resize(size, 0);
    let info = reader.next_frame(&mut raw).map_err(|e| fail(e.to_string()))?;
    raw.truncate(info.buffer_size());
    let (width, height) = (info.width, info.height);
    frame.rgba = match color {
        png::ColorType::Rgba => raw,
        png::ColorType::Rgb => raw.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect(),
        png::ColorType::GrayscaleAlpha => raw.chunks_exact(2).flat_map(|p| [p[0], p[0], p[0], p[1]]).collect(),
        png::ColorType::Grayscale => raw.iter().flat_map(|&g| [g, g, g, 255]).collect(),
        png::ColorType::Indexed => return Err(fail("a palette image was not expanded".to_string())),
    };
    frame.width = width;
    frame.height = height;
    Ok(())
}
