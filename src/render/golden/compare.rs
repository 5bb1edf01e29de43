//! The comparison rule: near-exact on software rasterisers (llvmpipe/lavapipe), perceptual
//! (FLIP) on real GPUs.
//!
//! The software budget is what the goldens measure, with a margin. Measured with
//! `BDMP_GOLDEN_STATS=1 cargo test --test golden` (Mesa 22.3.6, LLVM 15.0.6; goldens blessed on
//! Vulkan lavapipe), on all 12 goldens:
//! - Vulkan lavapipe: every golden identical, pixel for pixel.
//! - GL llvmpipe: no channel differs by more than 1 anywhere; pixels off by 1:
//!   `decision_panel_alone` 251 of 129 600 (0.194 %, the largest share), `frame_three_robots`
//!   118, `frame_static_obstacle` 58, `frame_moving_obstacle` 45 (of 204 800 each),
//!   `paper_fig11` 19, `paper_fig12` and `paper_fig13` 4, `figure_crossing_mover` and
//!   `paper_fig14` 1, the others none. FLIP mean at most 0.00015. The same on every run.
//!
//! So on a software adapter: no more than [`MAX_DIFFERING_PIXELS`] pixels may differ by more
//! than [`MAX_CHANNEL_DELTA`] (measured: none; 8 leaves room for a different Mesa's rounding of
//! an edge pixel or two), and no more than [`MAX_TOUCHED_FRACTION`] of the pixels may differ at
//! all (measured at most 0.194 %; 1 % is five times that, and fails a whole-image shift by 1
//! such as a changed blend or colour conversion). Negative controls, fixtures edited by hand:
//! one candidate dot left out of `decision_panel_alone` makes 27 to 29 pixels differ by more
//! than 1, and R1 of `frame_static_obstacle` moved by 0.3 mm 85: both fail now, and both passed
//! the former rule (0.1 % of the pixels over 1: 129 and 204 pixels).
//!
//! Hardware adapters (an NVIDIA GPU, say) rasterise and antialias edges their own way: FLIP mean
//! error below [`MAX_FLIP_MEAN`], unchanged (not measured here: the development machine has no
//! GPU; `BDMP_GOLDEN_STATS=1` prints the FLIP mean of every case, to measure it on one). It is
//! loose: the missing dot above has a FLIP mean of 0.0002 to 0.0004 and would pass it.
use crate::render::golden::{GoldenFailure, Mismatch};
use crate::render::gpu::AdapterSummary;
use crate::render::output::RgbaImage;
use ::image::buffer::ConvertBuffer;

/// Unchanged pixels in a diff image: the expected image's brightness faded to light grey,
/// `DIFF_GREY_BASE + brightness / DIFF_GREY_DIVISOR` (200 to 251), so that the changed pixels
/// stand out in colour while the picture stays readable.
const DIFF_GREY_BASE: u8 = 200;
/// See [`DIFF_GREY_BASE`].
const DIFF_GREY_DIVISOR: u16 = 5;

/// Software adapters: a pixel "differs" when a channel differs by more than this (GL llvmpipe
/// rounds some edge pixels 1 away from Vulkan lavapipe).
pub const MAX_CHANNEL_DELTA: u8 = 1;
/// Software adapters: at most this many pixels may differ by more than [`MAX_CHANNEL_DELTA`].
pub const MAX_DIFFERING_PIXELS: usize = 8;
/// Software adapters: at most this fraction of the pixels may differ at all (1 %).
pub const MAX_TOUCHED_FRACTION: f64 = 0.01;
/// Hardware adapters: the FLIP mean error must stay below this.
pub const MAX_FLIP_MEAN: f32 = 0.01;

/// How two images of the same size differ, pixel by pixel (a pixel's difference is its largest
/// channel difference).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DiffStats {
    /// All pixels.
    pub total: usize,
    /// Pixels that differ at all.
    pub differing: usize,
    /// Pixels that differ by more than [`MAX_CHANNEL_DELTA`].
    pub over_delta: usize,
    /// The largest channel difference.
    pub max_delta: u8,
}

impl std::fmt::Display for DiffStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} pixels differ, {} by more than {MAX_CHANNEL_DELTA}; largest channel difference {}",
            self.differing, self.total, self.over_delta, self.max_delta
        )
    }
}

/// The difference statistics of two images of the same size (`None` for different sizes).
pub fn diff_stats(actual: &RgbaImage, expected: &RgbaImage) -> Option<DiffStats> {
    let total = actual.width as usize * actual.height as usize;
    if (actual.width, actual.height) != (expected.width, expected.height)
        || actual.pixels.len() != total * 4
        || expected.pixels.len() != total * 4
    {
        return None;
    }
    let mut stats = DiffStats { total, ..DiffStats::default() };
    for (a, e) in actual.pixels.chunks_exact(4).zip(expected.pixels.chunks_exact(4)) {
        let delta = (0..4).map(|c| a[c].abs_diff(e[c])).max().unwrap_or(0);
        stats.differing += usize::from(delta > 0);
        stats.over_delta += usize::from(delta > MAX_CHANNEL_DELTA);
        stats.max_delta = stats.max_delta.max(delta);
    }
    Some(stats)
}

fn failure(adapter: &AdapterSummary, mismatch: Mismatch, diff: Option<RgbaImage>) -> GoldenFailure {
    GoldenFailure {
        case: String::new(),
        adapter: adapter.to_string(),
        mismatch: Box::new(mismatch),
        files: String::new(),
        diff: diff.map(Box::new),
    }
}

/// Compare `actual` with `expected` by the rule for `adapter`: on software adapters
/// (llvmpipe/lavapipe) at most 8 pixels may differ by more than 1 in a channel and at most 1 % of
/// the pixels by 1; on other adapters the FLIP mean error must be below 0.01 (module doc).
pub fn compare(actual: &RgbaImage, expected: &RgbaImage, adapter: &AdapterSummary) -> Result<(), GoldenFailure> {
    let total = actual.width as usize * actual.height as usize;
    if actual.width != expected.width
        || actual.height != expected.height
        || actual.pixels.len() != total * 4
        || expected.pixels.len() != total * 4
    {
        return Err(failure(
            adapter,
            Mismatch::Size {
                actual_w: actual.width,
                actual_h: actual.height,
                expected_w: expected.width,
                expected_h: expected.height,
            },
            None,
        ));
    }
    if adapter.is_software {
        compare_exactish(actual, expected, adapter, total)
    } else {
        compare_flip(actual, expected, adapter)
    }
}

fn compare_exactish(
    actual: &RgbaImage,
    expected: &RgbaImage,
    adapter: &AdapterSummary,
    total: usize,
) -> Result<(), GoldenFailure> {
    let mut stats = DiffStats { total, ..DiffStats::default() };
    let mut diff = Vec::with_capacity(total * 4);
    for (a, e) in actual.pixels.chunks_exact(4).zip(expected.pixels.chunks_exact(4)) {
        let delta = (0..4).map(|c| a[c].abs_diff(e[c])).max().unwrap_or(0);
        stats.max_delta = stats.max_delta.max(delta);
        stats.differing += usize::from(delta > 0);
        if delta > MAX_CHANNEL_DELTA {
            stats.over_delta += 1;
            diff.extend_from_slice(&[255, 255 - delta, 0, 255]);
        } else if delta > 0 {
            diff.extend_from_slice(&[255, 160, 255, 255]);
        } else {
            let grey =
                DIFF_GREY_BASE + ((u16::from(e[0]) + u16::from(e[1]) + u16::from(e[2])) / 3 / DIFF_GREY_DIVISOR) as u8;
            diff.extend_from_slice(&[grey, grey, grey, 255]);
        }
    }
    let touched_allowed = (MAX_TOUCHED_FRACTION * total as f64).floor() as usize;
    if stats.over_delta <= MAX_DIFFERING_PIXELS && stats.differing <= touched_allowed {
        return Ok(());
    }
    Err(failure(
        adapter,
        Mismatch::Pixels {
            over_delta: stats.over_delta,
            allowed_over_delta: MAX_DIFFERING_PIXELS,
            allowed_delta: MAX_CHANNEL_DELTA,
            differing: stats.differing,
            allowed_differing: touched_allowed,
            total,
            max_delta: stats.max_delta,
        },
        Some(RgbaImage { width: actual.width, height: actual.height, pixels: diff }),
    ))
}

/// `image`'s RGB bytes (alpha dropped: goldens are opaque), converted by the `image` crate.
fn rgb8(image: &RgbaImage) -> nv_flip::FlipImageRgb8 {
    let rgb: ::image::RgbImage =
        match ::image::ImageBuffer::<::image::Rgba<u8>, &[u8]>::from_raw(image.width, image.height, &image.pixels) {
            Some(rgba) => rgba.convert(),
            // A buffer of the wrong length (callers check sizes first): FLIP of an empty image.
            None => ::image::RgbImage::new(image.width, image.height),
        };
    nv_flip::FlipImageRgb8::with_data(image.width, image.height, rgb.as_raw())
}

/// The FLIP mean error of `actual` against `expected` (images of the same size).
pub fn flip_mean(actual: &RgbaImage, expected: &RgbaImage) -> f32 {
    let error_map = nv_flip::flip(rgb8(expected), rgb8(actual), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&error_map).mean()
}

fn compare_flip(actual: &RgbaImage, expected: &RgbaImage, adapter: &AdapterSummary) -> Result<(), GoldenFailure> {
    let error_map = nv_flip::flip(rgb8(expected), rgb8(actual), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mean = nv_flip::FlipPool::from_image(&error_map).mean();
    if mean < MAX_FLIP_MEAN {
        return Ok(());
    }
    let colored = error_map.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    // The magma-coloured error map as an opaque RGBA diff image, converted by the `image` crate.
    let pixels = match ::image::RgbImage::from_raw(actual.width, actual.height, colored) {
        Some(rgb) => ::image::DynamicImage::ImageRgb8(rgb).into_rgba8().into_raw(),
        None => vec![255; actual.width as usize * actual.height as usize * 4],
    };
    let diff = RgbaImage { width: actual.width, height: actual.height, pixels };
    Err(failure(adapter, Mismatch::Flip { mean, threshold: MAX_FLIP_MEAN }, Some(diff)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn software() -> AdapterSummary {
        AdapterSummary {
            name: "llvmpipe (test)".to_string(),
            backend: wgpu::Backend::Gl,
            device_type: wgpu::DeviceType::Cpu,
            driver: String::new(),
            is_software: true,
        }
    }

    fn image(value: u8) -> RgbaImage {
        RgbaImage { width: 100, height: 100, pixels: vec![value; 100 * 100 * 4] }
    }

    #[test]
    fn off_by_one_on_one_percent_passes_everywhere_fails() {
        // 100 of 10 000 pixels (1 %) off by 1 pass; 101 fail, and so does all of the image.
        let expected = image(100);
        let mut actual = image(100);
        for i in 0..100 {
            actual.pixels[i * 4 + 1] = 101;
        }
        assert!(compare(&actual, &expected, &software()).is_ok(), "1 % off by 1 allowed");
        actual.pixels[100 * 4 + 1] = 99;
        let failure = compare(&actual, &expected, &software()).unwrap_err();
        assert!(failure.to_string().contains("101 of 10000 pixels differ at all"), "{failure}");
        assert!(compare(&image(101), &expected, &software()).is_err(), "the whole image off by 1");
    }

    #[test]
    fn eight_big_differences_pass_nine_fail() {
        let expected = image(100);
        let mut actual = image(100);
        for i in 0..8 {
            actual.pixels[i * 4] = 0;
        }
        assert!(compare(&actual, &expected, &software()).is_ok(), "8 pixels allowed");
        actual.pixels[8 * 4] = 98;
        let failure = compare(&actual, &expected, &software()).unwrap_err();
        let message = failure.to_string();
        assert!(message.contains("9 of 10000 pixels differ by more than 1 in a channel (allowed: 8)"), "{message}");
        assert!(message.contains("llvmpipe (test)"), "{message}");
        assert!(message.contains("BDMP_BLESS=1 cargo test --test golden"), "{message}");
        assert!(failure.diff.is_some(), "diff image made");
    }

    #[test]
    fn stats_count_each_kind_of_difference() {
        let expected = image(100);
        let mut actual = image(100);
        actual.pixels[0] = 101;
        actual.pixels[4 * 7 + 3] = 90;
        let stats = diff_stats(&actual, &expected).expect("same size");
        assert_eq!(stats, DiffStats { total: 10_000, differing: 2, over_delta: 1, max_delta: 10 });
        assert_eq!(diff_stats(&actual, &RgbaImage { width: 1, height: 1, pixels: vec![0; 4] }), None);
    }

    /// The `image` crate's RGBA to RGB conversion (FLIP's input) drops alpha and keeps the
    /// bytes, as the project's own loop did.
    #[test]
    fn rgb_conversion_keeps_the_bytes() {
        let pixels: Vec<u8> = (0..=255u8).cycle().take(7 * 5 * 4).collect();
        let rgba = RgbaImage { width: 7, height: 5, pixels };
        let own: Vec<u8> = rgba.pixels.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
        let converted: ::image::RgbImage =
            ::image::ImageBuffer::<::image::Rgba<u8>, &[u8]>::from_raw(7, 5, &rgba.pixels).expect("sized").convert();
        assert_eq!(converted.as_raw(), &own);
        assert_eq!(flip_mean(&rgba, &rgba), 0.0);
    }

    #[test]
    fn size_mismatch_fails() {
        let mut small = image(0);
        small.width = 50;
        small.pixels.truncate(50 * 100 * 4);
        assert!(compare(&small, &image(0), &software()).is_err());
    }
}
