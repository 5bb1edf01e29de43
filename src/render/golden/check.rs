//! `check_golden`: compare a rendered image with `golden/<case>.png`, bless, write diff images.
use std::path::PathBuf;

use crate::render::golden::{compare, diff_stats, flip_mean, GoldenFailure, Mismatch};
use crate::render::gpu::Renderer;
use crate::render::output::{read_png, write_png_atomic, RgbaImage};

/// Set this environment variable to `1` to rewrite the goldens with the rendered images.
pub const BLESS_ENV: &str = "BDMP_BLESS";
/// Set this environment variable to `1` to print, for every case, how the rendered image
/// differs from its golden (`GOLDEN STATS: <case> on <adapter>: ...`): how the budgets of
/// [`compare`] were measured, and how to measure them on another adapter.
pub const STATS_ENV: &str = "BDMP_GOLDEN_STATS";

/// `golden/<case>.png` under the crate root.
pub fn golden_path(case: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("golden").join(format!("{case}.png"))
}

/// Where failing checks write their images: `target/golden-diff` (or `$CARGO_TARGET_DIR/...`).
pub fn golden_diff_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"))
        .join("golden-diff")
}

/// Compare `image` (rendered by `renderer`) with `golden/<case>.png` by [`compare`]'s rule.
///
/// With `BDMP_BLESS=1` the golden is (re)written instead. On failure the rendered, expected and
/// diff images go to `target/golden-diff/<case>-<adapter>-{actual,expected,diff}.png`.
pub fn check_golden(case: &str, image: &RgbaImage, renderer: &Renderer) -> Result<(), GoldenFailure> {
    let adapter = renderer.adapter_info();
    let path = golden_path(case);
    let fail = |mismatch: Mismatch| GoldenFailure {
        case: case.to_string(),
        adapter: adapter.to_string(),
        mismatch: Box::new(mismatch),
        files: String::new(),
        diff: None,
    };
    if std::env::var(BLESS_ENV).is_ok_and(|v| v == "1") {
        if let Some(folder) = path.parent() {
            std::fs::create_dir_all(folder).map_err(|source| {
                fail(Mismatch::Output(crate::render::output::OutputError::Io {
                    action: "creating folder",
                    path: folder.to_path_buf(),
                    source,
                }))
            })?;
        }
        return write_png_atomic(&path, image, png::Compression::High).map_err(|e| fail(Mismatch::Output(e)));
    }
    if !path.exists() {
        let mut failure = fail(Mismatch::Missing(path));
        let actual = golden_diff_dir().join(format!("{case}-{}-actual.png", adapter.slug()));
        let written = std::fs::create_dir_all(golden_diff_dir())
            .is_ok()
            .then(|| write_png_atomic(&actual, image, png::Compression::Fast).is_ok());
        if written == Some(true) {
            failure.files = format!(" Wrote {}.", actual.display());
        }
        return Err(failure);
    }
    let expected = read_png(&path).map_err(|e| fail(Mismatch::Output(e)))?;
    if std::env::var(STATS_ENV).is_ok_and(|v| v == "1") {
        if let Some(stats) = diff_stats(image, &expected) {
            // Straight to stderr, past the test harness's capture: a measurement to read.
            let flip = flip_mean(image, &expected);
            let line = format!("GOLDEN STATS: {case} on {adapter}: {stats}; FLIP mean {flip:.6}\n");
            let _ = std::io::Write::write_all(&mut std::io::stderr(), line.as_bytes());
        }
    }
    let Err(mut failure) = compare(image, &expected, adapter) else {
        return Ok(());
    };
    failure.case = case.to_string();
    let folder = golden_diff_dir();
    let stem = format!("{case}-{}", adapter.slug());
    let mut written = Vec::new();
    let mut outputs: Vec<(&str, &RgbaImage)> = vec![("actual", image), ("expected", &expected)];
    if let Some(diff) = failure.diff.as_deref() {
        outputs.push(("diff", diff));
    }
    if std::fs::create_dir_all(&folder).is_ok() {
        for (suffix, img) in outputs {
            let file = folder.join(format!("{stem}-{suffix}.png"));
            if write_png_atomic(&file, img, png::Compression::Fast).is_ok() {
                written.push(file.display().to_string());
            }
        }
    }
    if !written.is_empty() {
        failure.files = format!(" Wrote {}.", written.join(", "));
    }
    Err(failure)
}
