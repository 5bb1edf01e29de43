//! Vector figures: a paper figure drawn as PNG (GPU) and as SVG (the same draw list) must look
//! the same (the SVG rasterised by resvg at the PNG's size, FLIP mean below 0.05); its PDF
//! must open (`pdftoppm`, Debian's poppler-utils, turns it into a PNG of the figure's aspect);
//! `bdmp run --figure-format` and `bdmp figures --format` write the formats asked for and
//! refuse unknown ones; the paper style keys of `[render]` are checked with located errors.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use bdmp::frame::figure_of_run;
use bdmp::render::compose::{figure_scene_styled, FigureStyle, PaletteKind};
use bdmp::render::draw::{FontFamily, Scene};
use bdmp::render::golden::flip_mean;
use bdmp::render::gpu::{BackendChoice, Renderer};
use bdmp::render::output::{read_png, RgbaImage};
use bdmp::render::svg::{scene_to_svg, svg_to_pdf};
use bdmp::render::RenderError;
use bdmp::scenario::load_file;

/// The largest FLIP mean allowed between the PNG and the rasterised SVG of a figure.
const MAX_FLIP_MEAN: f32 = 0.05;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bdmp-vector-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The renderer, or `None` when there is no adapter and `BDMP_SKIP_GPU=1` asks to skip.
fn renderer() -> Option<Renderer> {
    match Renderer::new(BackendChoice::Auto) {
        Ok(r) => Some(r),
        Err(RenderError::NoAdapter { .. }) if std::env::var("BDMP_SKIP_GPU").is_ok_and(|v| v == "1") => {
            eprintln!("BDMP_SKIP_GPU=1 and no adapter: skipping");
            None
        }
        Err(e) => panic!("{e}"),
    }
}

/// `svg` rasterised by resvg at `width` x `height` pixels (whatever its declared size).
fn rasterise(svg: &str, width: u32, height: u32) -> RgbaImage {
    let tree = resvg::usvg::Tree::from_str(svg, &resvg::usvg::Options::default()).expect("resvg reads the SVG");
    let mut pixmap = resvg::tiny_skia::Pixmap::new(width, height).expect("pixmap");
    let size = tree.size();
    let transform = resvg::tiny_skia::Transform::from_scale(width as f32 / size.width(), height as f32 / size.height());
    resvg::render(&tree, transform, &mut pixmap.as_mut());
    let pixels = pixmap.pixels().iter().flat_map(|p| {
        let c = p.demultiply();
        [c.red(), c.green(), c.blue(), c.alpha()]
    });
    RgbaImage { width, height, pixels: pixels.collect() }
}

/// `pdftoppm -png -r 72 -singlefile` of `pdf`: the first page as a PNG. Fails (never skips)
/// without poppler-utils.
fn pdf_page_png(pdf: &Path) -> RgbaImage {
    let prefix = pdf.with_extension("");
    let out = match Command::new("pdftoppm").args(["-png", "-r", "72", "-singlefile"]).arg(pdf).arg(&prefix).output() {
        Ok(out) => out,
        Err(e) => panic!(
            "cannot run pdftoppm ({e}): install poppler-utils (`apt-get install poppler-utils`; CI's .ci/setup \
             installs it) to check that the PDF figures open"
        ),
    };
    assert!(out.status.success(), "pdftoppm failed on {}: {}", pdf.display(), String::from_utf8_lossy(&out.stderr));
    let png = prefix.with_extension("png");
    assert!(std::fs::metadata(&png).map(|m| m.len()).unwrap_or(0) > 0, "pdftoppm wrote no PNG for {}", pdf.display());
    read_png(&png).unwrap_or_else(|e| panic!("{e}"))
}

/// Draws `scene` as PNG and SVG, compares them with FLIP, writes the PDF and opens it.
fn check_vector_figure(renderer: &mut Renderer, case: &str, scene: &Scene, size_cm: Option<[f64; 2]>) -> f32 {
    let dir = temp_dir(case);
    let png = renderer.render(scene).unwrap_or_else(|e| panic!("{case}: {e}"));
    let svg = scene_to_svg(scene, size_cm).unwrap_or_else(|e| panic!("{case}: {e}"));
    assert!(!svg.contains("<text") && !svg.contains("<image"), "{case}: vector shapes and outlines only");
    let raster = rasterise(&svg, png.width, png.height);
    let mean = flip_mean(&raster, &png);
    eprintln!("{case}: {}x{} px, FLIP mean of the rasterised SVG against the PNG: {mean:.4}", png.width, png.height);
    // BDMP_VECTOR_KEEP=DIR keeps both images and the SVG to look at (a failure keeps them too).
    let keep = std::env::var_os("BDMP_VECTOR_KEEP").map(PathBuf::from);
    if keep.is_some() || mean >= MAX_FLIP_MEAN {
        let keep = keep.unwrap_or_else(|| std::env::temp_dir().join("bdmp-vector-failed")).join(case);
        let _ = std::fs::create_dir_all(&keep);
        let _ = bdmp::render::output::write_png_atomic(&keep.join("png.png"), &png, png::Compression::Fast);
        let _ = bdmp::render::output::write_png_atomic(&keep.join("svg.png"), &raster, png::Compression::Fast);
        let _ = std::fs::write(keep.join("figure.svg"), &svg);
        assert!(mean < MAX_FLIP_MEAN, "{case}: FLIP mean {mean:.4} >= {MAX_FLIP_MEAN} (images in {})", keep.display());
    }
    let pdf_path = dir.join(format!("{case}.pdf"));
    std::fs::write(&pdf_path, svg_to_pdf(&svg).unwrap_or_else(|e| panic!("{case}: {e}"))).expect("write pdf");
    let page = pdf_page_png(&pdf_path);
    assert!(page.width > 0 && page.height > 0 && page.pixels.iter().any(|&c| c < 128), "{case}: an empty page");
    let (aspect, expected) = (page.width as f64 / page.height as f64, png.width as f64 / png.height as f64);
    assert!((aspect / expected - 1.0).abs() < 0.02, "{case}: page aspect {aspect:.3}, figure {expected:.3}");
    if let Some([w_cm, _]) = size_cm {
        let expected_px = w_cm / 2.54 * 72.0;
        assert!((f64::from(page.width) - expected_px).abs() <= 2.0, "{case}: {} px wide at 72 dpi", page.width);
    }
    std::fs::remove_dir_all(&dir).expect("clean up");
    mean
}

/// The crowd figure (36 robots: colours, spaced snapshots, the legend panel) as SVG looks as
/// its PNG, and its PDF opens.
#[test]
fn crowd_svg_matches_png() {
    let Some(mut renderer) = renderer() else { return };
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/render/crowd_36.toml");
    let scenario = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let figure = figure_of_run(&scenario).expect("finite run");
    let scene = figure_scene_styled(&figure, 960, 600, &FigureStyle::default()).expect("composes");
    check_vector_figure(&mut renderer, "crowd_36", &scene, None);
}

/// The paper's Fig. 8 (the figure `bdmp figures` writes, at its size) and the same figure in a
/// paper style (DejaVu Serif, 9 pt, grey, 8.5 cm x 6 cm at 200 dpi).
#[test]
fn svg_matches_png_and_pdf_opens() {
    let Some(mut renderer) = renderer() else { return };
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper/fig08_u_shape.toml");
    let scenario = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let figure = figure_of_run(&scenario).expect("finite run");
    let (w, h) = bdmp::paper::paper_figure_size(figure.view, bdmp::paper::FIGURE_WIDTH_PX);
    let plain = figure_scene_styled(&figure, w, h, &FigureStyle::default()).expect("composes");
    check_vector_figure(&mut renderer, "fig08", &plain, None);

    let style = FigureStyle {
        font: FontFamily::Serif,
        font_size_pt: Some(9.0),
        line_width_scale: 1.5,
        palette: PaletteKind::Grey,
        size_cm: Some([8.5, 6.0]),
        dpi: 200.0,
    };
    let (w, h) = style.size_px((w, h));
    let styled = figure_scene_styled(&figure, w, h, &style).expect("composes");
    assert_eq!(styled.font, FontFamily::Serif);
    check_vector_figure(&mut renderer, "fig08_paper_style", &styled, style.size_cm);
}

fn bdmp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bdmp"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("bdmp runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn run_writes_the_figure_formats_asked_for() {
    let dir = temp_dir("run");
    let out = bdmp(&[
        "run",
        "scenarios/single_disc.toml",
        "--quiet",
        "--out",
        dir.to_str().expect("utf-8"),
        "--figure-format",
        "svg,pdf",
    ]);
    if !out.status.success() && stderr(&out).contains("no graphics adapter found") && renderer().is_none() {
        return;
    }
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!dir.join("figure.png").exists(), "png not asked for");
    let svg = std::fs::read_to_string(dir.join("figure.svg")).expect("figure.svg");
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "a whole SVG");
    let pdf = std::fs::read(dir.join("figure.pdf")).expect("figure.pdf");
    assert!(pdf.starts_with(b"%PDF-"), "a PDF");
    let left: Vec<String> = std::fs::read_dir(&dir)
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn unknown_formats_are_refused_naming_the_flag_the_value_and_the_choices() {
    for (args, flag) in [
        (vec!["run", "scenarios/single_disc.toml", "--figure-format", "svg,jpeg"], "--figure-format"),
        (vec!["figures", "--format", "jpeg"], "--format"),
    ] {
        let out = bdmp(&args);
        let err = stderr(&out);
        assert!(!out.status.success(), "{args:?} must fail");
        assert!(err.contains(flag) && err.contains("jpeg") && err.contains("png, svg or pdf"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn paper_style_values_out_of_range_are_located_errors() {
    let dir = temp_dir("style");
    let base = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/single_disc.toml"))
        .expect("scenario");
    assert!(!base.contains("[render]"), "the test appends its own [render] table");
    let cases = [
        ("font = \"Arial\"", "render.font", "DejaVu Serif"),
        ("palette = \"sepia\"", "render.palette", "grey"),
        ("font_size_pt = 0.5", "render.font_size_pt", "pt"),
        ("line_width_scale = 100.0", "render.line_width_scale", "0.25"),
        ("dpi = 5.0", "render.dpi", "dpi"),
        ("figure_size_cm = [-1.0, 5.0]", "render.figure_size_cm", "cm"),
        ("figure_size_cm = [500.0, 5.0]\ndpi = 600.0", "render.figure_size_cm", "pixels"),
    ];
    for (i, (lines, key, hint)) in cases.iter().enumerate() {
        let path = dir.join(format!("bad_{i}.toml"));
        std::fs::write(&path, format!("{base}\n[render]\n{lines}\n")).expect("write");
        let out = bdmp(&["check", path.to_str().expect("utf-8")]);
        let err = stderr(&out);
        assert!(!out.status.success(), "{lines}: must be refused");
        assert!(err.contains(key) && err.contains(hint) && err.contains(":"), "{lines}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let path = dir.join("good.toml");
    let good = "font = \"DejaVu Serif\"\nfont_size_pt = 9.0\nline_width_scale = 1.5\npalette = \"grey\"\n\
                figure_size_cm = [8.5, 6.0]\ndpi = 300.0";
    std::fs::write(&path, format!("{base}\n[render]\n{good}\n")).expect("write");
    let out = bdmp(&["check", path.to_str().expect("utf-8")]);
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).expect("clean up");
}
