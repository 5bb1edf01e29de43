//! PNG encoding and atomic PNG files (`NAME.tmpPID` in the same folder, then a rename).
use std::io::Write;
use std::path::Path;

use crate::render::output::{OutputError, RgbaImage};

/// Encode `image` as an 8-bit RGBA PNG with `compression` (`Fast` for frame sequences).
pub fn encode_png(
    image: &RgbaImage,
    compression: png::Compression,
    path_for_errors: &Path,
) -> Result<Vec<u8>, OutputError> {
    encode_png_rgba((image.width, image.height), &image.pixels, compression, path_for_errors)
}

/// Encode `width x height` straight-alpha RGBA bytes as an 8-bit RGBA PNG.
pub fn encode_png_rgba(
    (width, height): (u32, u32),
    pixels: &[u8],
    compression: png::Compression,
    path_for_errors: &Path,
) -> Result<Vec<u8>, OutputError> {
    let expected = width as usize * height as usize * 4;
    if pixels.len() != expected || width == 0 || height == 0 {
        return Err(OutputError::BadImage { path: path_for_errors.to_path_buf(), width, height, len: pixels.len() });
    }
    let png_error = |e: png::EncodingError| OutputError::Png {
        action: "encoding",
        path: path_for_errors.to_path_buf(),
        message: e.to_string(),
    };
    let mut bytes = Vec::with_capacity(expected / 4);
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(compression);
        let mut writer = encoder.write_header().map_err(png_error)?;
        writer.write_image_data(pixels).map_err(png_error)?;
        writer.finish().map_err(png_error)?;
    }
    Ok(bytes)
}

/// Write `bytes` to `path` atomically: to `NAME.tmpPID` in the same folder, flushed to disk, then
/// renamed over `path`, so a reader never sees a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_atomic_with(path, bytes, true)
}

/// [`write_atomic`], optionally without flushing to disk before the rename: frame sequences
/// skip the flush (a reader still never sees a partial file under the final name; only a power
/// cut could leave an empty one).
pub(crate) fn write_atomic_with(path: &Path, bytes: &[u8], sync: bool) -> Result<(), OutputError> {
    // Dropped on an error, the pending path removes the partial temporary file.
    let pending = crate::output::PendingPath::new(path);
    let io = |action: &'static str, p: &Path| {
        let p = p.to_path_buf();
        move |source| OutputError::Io { action, path: p, source }
    };
    let mut file = std::fs::File::create(pending.tmp()).map_err(io("creating", pending.tmp()))?;
    file.write_all(bytes).map_err(io("writing", pending.tmp()))?;
    drop(file);
    pending.commit(sync).map_err(io("renaming into", path))
}

/// Encode `image` and write it to `path` atomically.
pub fn write_png_atomic(path: &Path, image: &RgbaImage, compression: png::Compression) -> Result<(), OutputError> {
    let bytes = encode_png(image, compression, path)?;
    write_atomic(path, &bytes)
}

/// Read a PNG file as 8-bit RGBA, through the `image` crate: grey, RGB and palette images are
/// expanded (alpha 255 where the file has none), 16-bit channels rounded to 8 bits.
pub fn read_png(path: &Path) -> Result<RgbaImage, OutputError> {
    let file = std::fs::File::open(path).map_err(|source| OutputError::Io {
        action: "opening",
        path: path.to_path_buf(),
        source,
    })?;
    let reader = ::image::ImageReader::with_format(std::io::BufReader::new(file), ::image::ImageFormat::Png);
    let decoded = reader.decode().map_err(|e| OutputError::Png {
        action: "decoding",
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let rgba = decoded.into_rgba8();
    Ok(RgbaImage { width: rgba.width(), height: rgba.height(), pixels: rgba.into_raw() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip_and_no_tmp_left() {
        let dir = std::env::temp_dir().join(format!("bdmp_png_test_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.png");
        let image = RgbaImage { width: 3, height: 2, pixels: (0..24).map(|i| (i * 10) as u8).collect() };
        write_png_atomic(&path, &image, png::Compression::Fast).unwrap();
        assert_eq!(read_png(&path).unwrap(), image, "round trip");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, vec![std::ffi::OsString::from("a.png")], "only the PNG: its temporary was renamed away");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Grey, grey with alpha, RGB and palette files read as RGBA the way the former decoder of
    /// the project read them (each grey level or colour repeated, alpha 255 where none).
    #[test]
    fn other_colour_types_expand_to_rgba() {
        let dir = std::env::temp_dir().join(format!("bdmp_png_types_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let write = |name: &str, color: png::ColorType, data: &[u8], palette: Option<&[u8]>| {
            let path = dir.join(name);
            let mut bytes = Vec::new();
            {
                let mut encoder = png::Encoder::new(&mut bytes, 2, 1);
                encoder.set_color(color);
                encoder.set_depth(png::BitDepth::Eight);
                if let Some(p) = palette {
                    encoder.set_palette(p.to_vec());
                }
                let mut writer = encoder.write_header().unwrap();
                writer.write_image_data(data).unwrap();
            }
            std::fs::write(&path, bytes).unwrap();
            read_png(&path).unwrap().pixels
        };
        assert_eq!(write("g.png", png::ColorType::Grayscale, &[7, 200], None), [7, 7, 7, 255, 200, 200, 200, 255]);
        assert_eq!(
            write("ga.png", png::ColorType::GrayscaleAlpha, &[7, 9, 200, 0], None),
            [7, 7, 7, 9, 200, 200, 200, 0]
        );
        assert_eq!(write("rgb.png", png::ColorType::Rgb, &[1, 2, 3, 4, 5, 6], None), [1, 2, 3, 255, 4, 5, 6, 255]);
        let palette = [10, 20, 30, 40, 50, 60];
        assert_eq!(
            write("p.png", png::ColorType::Indexed, &[1, 0], Some(&palette)),
            [40, 50, 60, 255, 10, 20, 30, 255]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Every golden of `golden/` reads to the very bytes the `png` crate decodes (what the
    /// project's own reader returned for these 8-bit RGBA files): the goldens compare as before.
    #[test]
    fn goldens_read_as_the_png_crate_decodes_them() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("golden");
        let mut checked = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "png") {
                continue;
            }
            let mut decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
            decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
            let mut reader = decoder.read_info().unwrap();
            let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
            let info = reader.next_frame(&mut buffer).unwrap();
            assert_eq!(info.color_type, png::ColorType::Rgba, "{}", path.display());
            buffer.truncate(info.buffer_size());
            let read = read_png(&path).unwrap();
            assert_eq!((read.width, read.height), (info.width, info.height), "{}", path.display());
            assert!(read.pixels == buffer, "{}: other pixels", path.display());
            checked += 1;
        }
        assert!(checked >= 16, "{checked} goldens");
    }

    #[test]
    fn missing_folder_error_names_path_and_hint() {
        let path = Path::new("/nonexistent_bdmp_dir/x.png");
        let image = RgbaImage { width: 1, height: 1, pixels: vec![0; 4] };
        let message = write_png_atomic(path, &image, png::Compression::Fast).unwrap_err().to_string();
        assert!(message.contains("/nonexistent_bdmp_dir/x.png.tmp"), "{message}");
        assert!(message.contains("does the folder exist"), "{message}");
    }

    #[test]
    fn wrong_byte_count_is_an_error() {
        let image = RgbaImage { width: 2, height: 2, pixels: vec![0; 3] };
        assert!(encode_png(&image, png::Compression::Fast, Path::new("x.png")).is_err());
    }
}
