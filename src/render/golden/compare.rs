//! The comparison rule: near-exact on llvmpipe/lavapipe, perceptual (FLIP) on real GPUs.
use crate::render::golden::{GoldenFailure, Mismatch};
use crate::render::gpu::AdapterSummary;
use crate::render::output::RgbaImage;

/// Software adapters: a pixel "differs" when a channel differs by more than this.
pub const MAX_CHANNEL_DELTA: u8 = 1;
/// Software adapters: at most this fraction of pixels may differ (0.1%).
pub const MAX_DIFFERING_FRACTION: f64 = 0.001;
/// Other adapters: the FLIP mean error must stay below this.
pub const MAX_FLIP_MEAN: f32 = 0.01;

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
/// (llvmpipe/lavapipe) at most 0.1% of pixels may differ by more than 1 in any channel; on other
/// adapters the FLIP mean error must be below 0.01.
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
    let mut differing = 0usize;
    let mut max_delta = 0u8;
    let mut diff = Vec::with_capacity(total * 4);
    for (a, e) in actual.pixels.chunks_exact(4).zip(expected.pixels.chunks_exact(4)) {
        let delta = (0..4).map(|c| a[c].abs_diff(e[c])).max().unwrap_or(0);
        max_delta = max_delta.max(delta);
        if delta > MAX_CHANNEL_DELTA {
            differing += 1;
            diff.extend_from_slice(&[255, 255 - delta, 0, 255]);
        } else {
            let grey = 200 + ((u16::from(e[0]) + u16::from(e[1]) + u16::from(e[2])) / 3 / 5) as u8;
            diff.extend_from_slice(&[grey, grey, grey, 255]);
        }
    }
    if differing as f64 <= MAX_DIFFERING_FRACTION * total as f64 {
        return Ok(());
    }
    Err(failure(
        adapter,
        Mismatch::Pixels {
            differing,
            total,
            percent: 100.0 * differing as f64 / total as f64,
            allowed_percent: 100.0 * MAX_DIFFERING_FRACTION,
            allowed_delta: MAX_CHANNEL_DELTA,
            max_delta,
        },
        Some(RgbaImage { width: actual.width, height: actual.height, pixels: diff }),
    ))
}

fn rgb8(image: &RgbaImage) -> nv_flip::FlipImageRgb8 {
    let rgb: Vec<u8> = image.pixels.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    nv_flip::FlipImageRgb8::with_data(image.width, image.height, &rgb)
}

fn compare_flip(actual: &RgbaImage, expected: &RgbaImage, adapter: &AdapterSummary) -> Result<(), GoldenFailure> {
    let error_map = nv_flip::flip(rgb8(expected), rgb8(actual), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mean = nv_flip::FlipPool::from_image(&error_map).mean();
    if mean < MAX_FLIP_MEAN {
        return Ok(());
    }
    let colored = error_map.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    let diff = RgbaImage {
        width: actual.width,
        height: actual.height,
        pixels: colored.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect(),
    };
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
    fn off_by_one_everywhere_passes_on_software() {
        assert!(compare(&image(100), &image(101), &software()).is_ok());
    }

    #[test]
    fn ten_big_differences_pass_eleven_fail() {
        let expected = image(100);
        let mut actual = image(100);
        for i in 0..10 {
            actual.pixels[i * 4] = 0;
        }
        assert!(compare(&actual, &expected, &software()).is_ok(), "0.1% allowed");
        actual.pixels[10 * 4] = 0;
        let failure = compare(&actual, &expected, &software()).unwrap_err();
        let message = failure.to_string();
        assert!(message.contains("llvmpipe (test)"), "{message}");
        assert!(message.contains("BDMP_BLESS=1 cargo test --test golden"), "{message}");
        assert!(failure.diff.is_some(), "diff image made");
    }

    #[test]
    fn size_mismatch_fails() {
        let mut small = image(0);
        small.width = 50;
        small.pixels.truncate(50 * 100 * 4);
        assert!(compare(&small, &image(0), &software()).is_err());
    }
}
