//! SVG (and from it PDF) figures written from the same draw list the GPU draws: every
//! [`Item`] of a [`Scene`] becomes the SVG element that covers the pixels the GPU covers (in the
//! same pixel coordinates, y down), in the same order, clipped to the same panel rectangles, with
//! all text on top. Text is shaped by the same shaper as the GPU text layer (bundled DejaVu
//! only) and written as glyph outlines, so the SVG needs no font and shows exactly the PNG's
//! glyphs. Colours are the draw list's sRGB bytes as they are (see [`Rgba`]): an SVG viewer
//! blends them in sRGB as the GPU does.
//!
//! PDF: [`svg_to_pdf`] reads that SVG with usvg (no text support built in: no font is ever
//! looked up) and writes it with svg2pdf, one page of the figure's size.
use std::f64::consts::{FRAC_1_SQRT_2, PI, SQRT_2, TAU};
use std::fmt::Write as _;

use cosmic_text::Command;

use crate::render::draw::{
    clip_polygon_half_plane, fit_dash_to_loop, Item, MarkerKind, Rgba, Scene, Stroke, TextPos, WorldToPixel,
};
use crate::render::gpu::{
    check_item, panel_map, scissor_px, TextJob, TextShaper, ARROW_HEAD_HALF_WIDTH, ARROW_SHAFT_OVERLAP,
};
use crate::render::RenderError;

/// The largest image side an SVG is written for, px (as the renderer's limit).
const MAX_SIDE_PX: u32 = 8192;
/// The star marker's inner radius as a fraction of its outer radius (as `sdf.wgsl`'s `fs_star`).
const STAR_INNER: f64 = 0.45;

/// Writes scenes as SVG; keeps its text shaper (fonts loaded once) across scenes.
pub struct SvgWriter {
    shaper: TextShaper,
}

impl std::fmt::Debug for SvgWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SvgWriter").finish_non_exhaustive()
    }
}

impl Default for SvgWriter {
    fn default() -> Self {
        SvgWriter::new()
    }
}

/// A number for SVG: at most three decimals, no trailing zeros.
fn num(v: f64) -> String {
    let mut s = format!("{v:.3}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".to_string();
    }
    s
}

/// ` fill="#rrggbb"` (and its opacity when not opaque), or the same for `stroke`.
fn paint(attribute: &str, color: Rgba, opacity: f64) -> String {
    let [r, g, b, a] = color.0;
    let alpha = f64::from(a) / 255.0 * opacity;
    let mut s = format!(" {attribute}=\"#{r:02x}{g:02x}{b:02x}\"");
    if alpha < 1.0 {
        let _ = write!(s, " {attribute}-opacity=\"{}\"", num(alpha));
    }
    s
}

/// Path data of a polyline or polygon.
fn path_data(points: &[[f64; 2]], closed: bool) -> String {
    let mut d = String::new();
    for (i, p) in points.iter().enumerate() {
        let _ = write!(d, "{}{} {}", if i == 0 { "M" } else { " L" }, num(p[0]), num(p[1]));
    }
    if closed {
        d.push_str(" Z");
    }
    d
}

/// The stroke attributes of a line `width_px` wide: lines thinner than a pixel are drawn one
/// pixel wide and fainter, as the GPU's segments are.
fn stroke_attributes(color: Rgba, width_px: f32, dash: Option<[f32; 2]>) -> String {
    let width = f64::from(width_px);
    let (width, fade) = if width < 1.0 { (1.0, width) } else { (width, 1.0) };
    let mut s = paint("stroke", color, fade);
    let _ = write!(s, " stroke-width=\"{}\" stroke-linejoin=\"round\"", num(width));
    match dash {
        // Dashes end square across the line, as the GPU's dash coverage does.
        Some([on, off]) => {
            let _ = write!(s, " stroke-linecap=\"butt\" stroke-dasharray=\"{} {}\"", num(on.into()), num(off.into()));
        }
        None => s.push_str(" stroke-linecap=\"round\""),
    }
    s
}

impl SvgWriter {
    /// A writer with the bundled fonts loaded.
    pub fn new() -> SvgWriter {
        SvgWriter { shaper: TextShaper::new() }
    }

    /// `scene` as an SVG document of `width_px` x `height_px` user units (pixels); with
    /// `size_cm`, the document declares that physical size (`width="8.5cm"`), otherwise pixels
    /// (1/96 in each).
    pub fn write(&mut self, scene: &Scene, size_cm: Option<[f64; 2]>) -> Result<String, RenderError> {
        let (w, h) = (scene.width_px, scene.height_px);
        if w == 0 || h == 0 || w > MAX_SIDE_PX || h > MAX_SIDE_PX {
            return Err(RenderError::invalid(
                "scene width_px/height_px",
                format!("image size {w}x{h} is outside 1..={MAX_SIDE_PX} pixels"),
                format!("give a width and height between 1 and {MAX_SIDE_PX}"),
            ));
        }
        let (width, height) = match size_cm {
            Some([cw, ch]) => (format!("{}cm", num(cw)), format!("{}cm", num(ch))),
            None => (w.to_string(), h.to_string()),
        };
        let mut out = String::with_capacity(64 * 1024);
        let _ = writeln!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{width}\" height=\"{height}\" \
             viewBox=\"0 0 {w} {h}\">"
        );
        let _ = writeln!(out, "<!-- bdmp figure; text as {} glyph outlines -->", scene.font.name());
        if scene.background.0[3] > 0 {
            let _ = writeln!(out, "<rect width=\"{w}\" height=\"{h}\"{}/>", paint("fill", scene.background, 1.0));
        }
        // Text is drawn last, over every shape: (job, the clip path it lies in).
        let mut texts: Vec<(TextJob, Option<usize>)> = Vec::new();
        let mut clip_ids = 0usize;
        for (index, panel) in scene.panels.iter().enumerate() {
            let (rect, map) = panel_map(index, panel)?;
            let [x0, y0, x1, y1] = scissor_px(rect, w, h);
            if x1 > x0 && y1 > y0 {
                let _ = writeln!(
                    out,
                    "<clipPath id=\"panel{index}\"><rect x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\"/></clipPath>",
                    x1 - x0,
                    y1 - y0
                );
                let _ = writeln!(out, "<g clip-path=\"url(#panel{index})\">");
                if let Some(color) = panel.background {
                    let _ = writeln!(
                        out,
                        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"{}/>",
                        num(rect.x.into()),
                        num(rect.y.into()),
                        num(rect.w.into()),
                        num(rect.h.into()),
                        paint("fill", color, 1.0)
                    );
                }
                let clip = [x0 as i32, y0 as i32, x1 as i32, y1 as i32];
                for (item_index, item) in panel.items.iter().enumerate() {
                    let location = format!("panels[{index}].items[{item_index}] ({})", item.kind_name());
                    let context = ItemContext { map: &map, clip, clip_path: Some(index), font: scene.font };
                    self.item(&mut out, &mut texts, &mut clip_ids, item, &context, &location)?;
                }
                out.push_str("</g>\n");
            }
            for (item_index, item) in panel.decorations.iter().enumerate() {
                let location = format!("panels[{index}].decorations[{item_index}] ({})", item.kind_name());
                let context =
                    ItemContext { map: &map, clip: [0, 0, w as i32, h as i32], clip_path: None, font: scene.font };
                self.item(&mut out, &mut texts, &mut clip_ids, item, &context, &location)?;
            }
        }
        self.text(&mut out, &texts);
        out.push_str("</svg>\n");
        Ok(out)
    }

    fn item(
        &mut self,
        out: &mut String,
        texts: &mut Vec<(TextJob, Option<usize>)>,
        clip_ids: &mut usize,
        item: &Item,
        context: &ItemContext<'_>,
        location: &str,
    ) -> Result<(), RenderError> {
        check_item(item, location)?;
        let map = context.map;
        let px = |points: &[[f64; 2]]| -> Vec<[f64; 2]> { points.iter().map(|p| map.map(*p)).collect() };
        match item {
            Item::Line { points, width_px, color, dash, closed } => {
                if *width_px <= 0.0 || color.0[3] == 0 || points.is_empty() {
                    return Ok(());
                }
                let points = px(points);
                if points.len() == 1 {
                    let r = 0.5 * f64::from(width_px.max(1.0));
                    let fade = f64::from(width_px.min(1.0));
                    circle(out, points[0], r, &paint("fill", *color, fade));
                } else {
                    let closed = *closed && points.len() > 2;
                    let _ = writeln!(
                        out,
                        "<path d=\"{}\" fill=\"none\"{}/>",
                        path_data(&points, closed),
                        stroke_attributes(*color, *width_px, *dash)
                    );
                }
            }
            Item::Arrow { from, to, width_px, head_px, color } => {
                arrow(out, map.map(*from), map.map(*to), *width_px, *head_px, *color);
            }
            Item::Disc { center, radius, fill, stroke } => disc(out, map, *center, *radius, *fill, *stroke),
            Item::Polygon { points, fill, stroke } => {
                let points = px(points);
                if points.len() < 2 {
                    return Ok(());
                }
                let fill = fill.map_or(" fill=\"none\"".to_string(), |c| paint("fill", c, 1.0));
                let stroke = stroke.filter(|s| s.width_px > 0.0 && s.color.0[3] > 0);
                let stroke = stroke.map_or(String::new(), |s| stroke_attributes(s.color, s.width_px, s.dash));
                let _ = writeln!(out, "<path d=\"{}\"{fill}{stroke}/>", path_data(&points, true));
            }
            Item::HalfPlane { normal, offset, color } => half_planes(out, map, &[(*normal, *offset)], *color),
            Item::Band { normal, lo, hi, color } => {
                let minus = [-normal[0], -normal[1]];
                half_planes(out, map, &[(*normal, *hi), (minus, -*lo)], *color);
            }
            Item::Hatch { points, spacing_px, width_px, color } => {
                if *spacing_px <= 0.0 || *width_px <= 0.0 || color.0[3] == 0 || points.len() < 3 {
                    return Ok(());
                }
                let points = px(points);
                hatch(out, clip_ids, &points, f64::from(*spacing_px), *width_px, *color);
            }
            Item::Marker { pos, kind, size_px, color } => marker(out, map.map(*pos), *kind, *size_px, *color),
            Item::Text { pos, text, size_px, color, anchor } => {
                let pos_px = match pos {
                    TextPos::World(p) => map.map_f32(*p),
                    TextPos::Px(p) => *p,
                };
                if !pos_px[0].is_finite() || !pos_px[1].is_finite() {
                    return Err(RenderError::invalid(
                        location,
                        "the position is not finite",
                        "give finite coordinates and sizes (check for NaN or infinity upstream)",
                    ));
                }
                if *size_px > 0.0 && !text.is_empty() && color.0[3] > 0 {
                    let job = TextJob {
                        text: text.clone(),
                        pos_px,
                        size_px: *size_px,
                        color: *color,
                        anchor: *anchor,
                        clip: context.clip,
                        family: context.font,
                    };
                    texts.push((job, context.clip_path));
                }
            }
        }
        Ok(())
    }

    /// Every text job as one path of glyph outlines, placed as the GPU places the glyph masks.
    fn text(&mut self, out: &mut String, texts: &[(TextJob, Option<usize>)]) {
        let jobs: Vec<TextJob> = texts.iter().map(|(job, _)| job.clone()).collect();
        let placements = self.shaper.shape(&jobs);
        for (index, ((job, clip_path), placement)) in texts.iter().zip(&placements).enumerate() {
            let mut d = String::new();
            for glyph in self.shaper.glyphs(index, *placement, job.clip) {
                let Some(commands) =
                    self.shaper.swash_cache.get_outline_commands(&mut self.shaper.font_system, glyph.key)
                else {
                    continue;
                };
                // Outlines are y up from the pen position; the mask is rasterised shifted by the
                // subpixel bin along x.
                let ox = f64::from(glyph.x) + f64::from(glyph.key.x_bin.as_float());
                let oy = f64::from(glyph.y) + f64::from(glyph.key.y_bin.as_float());
                let p = |x: f32, y: f32| format!("{} {}", num(ox + f64::from(x)), num(oy - f64::from(y)));
                for command in commands {
                    match *command {
                        Command::MoveTo(a) => {
                            let _ = write!(d, "M{}", p(a.x, a.y));
                        }
                        Command::LineTo(a) => {
                            let _ = write!(d, "L{}", p(a.x, a.y));
                        }
                        Command::QuadTo(a, b) => {
                            let _ = write!(d, "Q{} {}", p(a.x, a.y), p(b.x, b.y));
                        }
                        Command::CurveTo(a, b, c) => {
                            let _ = write!(d, "C{} {} {}", p(a.x, a.y), p(b.x, b.y), p(c.x, c.y));
                        }
                        Command::Close => d.push('Z'),
                    }
                }
            }
            if d.is_empty() {
                continue;
            }
            let fill = paint("fill", job.color, 1.0);
            match clip_path {
                Some(id) => {
                    let _ = writeln!(out, "<path clip-path=\"url(#panel{id})\"{fill} d=\"{d}\"/>");
                }
                None => {
                    let _ = writeln!(out, "<path{fill} d=\"{d}\"/>");
                }
            }
        }
    }
}

/// Where an item is drawn: its panel's mapping and clip, and the scene's font.
struct ItemContext<'a> {
    map: &'a WorldToPixel,
    clip: [i32; 4],
    clip_path: Option<usize>,
    font: crate::render::draw::FontFamily,
}

fn circle(out: &mut String, c: [f64; 2], r: f64, attributes: &str) {
    let _ = writeln!(out, "<circle cx=\"{}\" cy=\"{}\" r=\"{}\"{attributes}/>", num(c[0]), num(c[1]), num(r));
}

/// A straight arrow: the shaft (a segment into the head) and the triangular head, as
/// `lower.rs` builds them.
fn arrow(out: &mut String, from: [f64; 2], to: [f64; 2], width_px: f32, head_px: f32, color: Rgba) {
    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
    let length = crate::math::hypot(dx, dy);
    if length <= 1e-6 || color.0[3] == 0 {
        return;
    }
    let dir = [dx / length, dy / length];
    let normal = [-dir[1], dir[0]];
    let head = f64::from(head_px).max(0.0).min(length);
    let base = [to[0] - dir[0] * head, to[1] - dir[1] * head];
    if length - head > 1e-3 && width_px > 0.0 {
        let overlap = (f64::from(ARROW_SHAFT_OVERLAP) * head).min(1.0);
        let end = [base[0] + dir[0] * overlap, base[1] + dir[1] * overlap];
        let _ = writeln!(
            out,
            "<path d=\"{}\" fill=\"none\"{}/>",
            path_data(&[from, end], false),
            stroke_attributes(color, width_px, None)
        );
    }
    if head > 0.0 {
        let half = f64::from(ARROW_HEAD_HALF_WIDTH) * head;
        let left = [base[0] + normal[0] * half, base[1] + normal[1] * half];
        let right = [base[0] - normal[0] * half, base[1] - normal[1] * half];
        let _ = writeln!(out, "<path d=\"{}\"{}/>", path_data(&[to, left, right], true), paint("fill", color, 1.0));
    }
}

/// A circle (an ellipse in a stretched panel), filled and/or outlined.
fn disc(
    out: &mut String,
    map: &WorldToPixel,
    center: [f64; 2],
    radius: f64,
    fill: Option<Rgba>,
    stroke: Option<Stroke>,
) {
    if radius < 0.0 {
        return;
    }
    let c = map.map(center);
    let fill_attr = fill.filter(|f| f.0[3] > 0).map_or(" fill=\"none\"".to_string(), |f| paint("fill", f, 1.0));
    let stroke = stroke.filter(|s| s.width_px > 0.0 && s.color.0[3] > 0);
    let (rx, ry) = (radius * map.px_per_unit_x, radius * map.px_per_unit_y);
    if fill.is_none_or(|f| f.0[3] == 0) && stroke.is_none() {
        return;
    }
    let stroke_attr = stroke.map_or(String::new(), |s| {
        // The GPU stretches a ring's dashes to fit its circumference a whole number of times.
        let dash = s.dash.map(|[on, off]| {
            let radius_px = (radius * map.px_per_unit_x.max(map.px_per_unit_y)) as f32;
            fit_dash_to_loop(std::f32::consts::TAU * radius_px, on, off)
        });
        stroke_attributes(s.color, s.width_px, dash)
    });
    if map.is_isotropic() {
        circle(out, c, rx, &format!("{fill_attr}{stroke_attr}"));
    } else {
        let _ = writeln!(
            out,
            "<ellipse cx=\"{}\" cy=\"{}\" rx=\"{}\" ry=\"{}\"{fill_attr}{stroke_attr}/>",
            num(c[0]),
            num(c[1]),
            num(rx),
            num(ry)
        );
    }
}

/// The part of the panel where every `normal · p <= offset` (world units) holds.
fn half_planes(out: &mut String, map: &WorldToPixel, planes: &[([f64; 2], f64)], color: Rgba) {
    if color.0[3] == 0 {
        return;
    }
    let r = map.rect;
    let (x0, y0) = (f64::from(r.x), f64::from(r.y));
    let (x1, y1) = (x0 + f64::from(r.w), y0 + f64::from(r.h));
    let mut polygon = vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
    for &(normal, offset) in planes {
        // World n·p <= offset as the pixel-space plane a·q <= b.
        let a = [normal[0] / map.px_per_unit_x, -normal[1] / map.px_per_unit_y];
        let b = offset
            - (normal[1] * map.origin_px_y / map.px_per_unit_y - normal[0] * map.origin_px_x / map.px_per_unit_x);
        if crate::math::hypot(a[0], a[1]) <= 1e-300 {
            if offset < 0.0 {
                return;
            }
            continue;
        }
        polygon = clip_polygon_half_plane(&polygon, a, b);
    }
    if polygon.len() >= 3 {
        let _ = writeln!(out, "<path d=\"{}\"{}/>", path_data(&polygon, true), paint("fill", color, 1.0));
    }
}

/// Diagonal stripes (along the pixel diagonal x - y = const, `spacing_px` apart) inside a
/// polygon, as `fill.wgsl`'s `fs_hatch` draws them.
fn hatch(out: &mut String, clip_ids: &mut usize, points: &[[f64; 2]], spacing_px: f64, width_px: f32, color: Rgba) {
    let id = *clip_ids;
    *clip_ids += 1;
    let (mut bx0, mut by0, mut bx1, mut by1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in points {
        (bx0, by0, bx1, by1) = (bx0.min(p[0]), by0.min(p[1]), bx1.max(p[0]), by1.max(p[1]));
    }
    // Stripe centres at (x - y) / sqrt(2) = k * spacing.
    let step = spacing_px * SQRT_2;
    let (c0, c1) = (((bx0 - by1) / step).floor() as i64, ((bx1 - by0) / step).ceil() as i64);
    if c1 - c0 > 100_000 {
        return;
    }
    let mut d = String::new();
    let (ya, yb) = (by0 - 2.0, by1 + 2.0);
    for k in c0..=c1 {
        let c = k as f64 * step;
        let _ = write!(d, "M{} {} L{} {} ", num(ya + c), num(ya), num(yb + c), num(yb));
    }
    let _ = writeln!(out, "<clipPath id=\"hatch{id}\"><path d=\"{}\"/></clipPath>", path_data(points, true));
    let _ = writeln!(
        out,
        "<path clip-path=\"url(#hatch{id})\" d=\"{}\" fill=\"none\"{} stroke-width=\"{}\" stroke-linecap=\"butt\"/>",
        d.trim_end(),
        paint("stroke", color, 1.0),
        num(width_px.into())
    );
}

/// A marker of fixed pixel size, as `lower.rs` and `sdf.wgsl` draw it.
fn marker(out: &mut String, c: [f64; 2], kind: MarkerKind, size_px: f32, color: Rgba) {
    if size_px <= 0.0 || color.0[3] == 0 {
        return;
    }
    let half = 0.5 * f64::from(size_px);
    let fill = paint("fill", color, 1.0);
    let arm = (size_px / 6.0).max(1.5);
    let segments = |out: &mut String, ends: [[[f64; 2]; 2]; 2]| {
        let d = format!("{} {}", path_data(&ends[0], false), path_data(&ends[1], false));
        let _ = writeln!(out, "<path d=\"{d}\" fill=\"none\"{}/>", stroke_attributes(color, arm, None));
    };
    match kind {
        MarkerKind::Dot => circle(out, c, half, &fill),
        MarkerKind::Square => {
            let _ = writeln!(
                out,
                "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"{fill}/>",
                num(c[0] - half),
                num(c[1] - half),
                num(2.0 * half),
                num(2.0 * half)
            );
        }
        MarkerKind::Star => {
            // Five points up (screen y down), inner vertices at STAR_INNER of the radius.
            let points: Vec<[f64; 2]> = (0..10)
                .map(|i| {
                    let angle = -PI / 2.0 + i as f64 * TAU / 10.0;
                    let r = if i % 2 == 0 { half } else { half * STAR_INNER };
                    [c[0] + r * crate::math::cos(angle), c[1] + r * crate::math::sin(angle)]
                })
                .collect();
            let _ = writeln!(out, "<path d=\"{}\"{fill}/>", path_data(&points, true));
        }
        MarkerKind::Plus => {
            segments(out, [[[c[0] - half, c[1]], [c[0] + half, c[1]]], [[c[0], c[1] - half], [c[0], c[1] + half]]]);
        }
        MarkerKind::Cross => {
            let d = half * FRAC_1_SQRT_2;
            segments(out, [[[c[0] - d, c[1] - d], [c[0] + d, c[1] + d]], [[c[0] - d, c[1] + d], [c[0] + d, c[1] - d]]]);
        }
    }
}

/// `scene` as SVG (see [`SvgWriter::write`]), with a writer of its own.
pub fn scene_to_svg(scene: &Scene, size_cm: Option<[f64; 2]>) -> Result<String, RenderError> {
    SvgWriter::new().write(scene, size_cm)
}

/// The PDF of an SVG written by [`SvgWriter`]: one page of the SVG's size (its `cm` size, or
/// its pixels at 96 per inch), vector shapes and glyph outlines.
pub fn svg_to_pdf(svg: &str) -> Result<Vec<u8>, RenderError> {
    // No text support is built into usvg here and the SVG holds none: no font is looked up.
    let options = usvg::Options::default();
    let tree = usvg::Tree::from_str(svg, &options)
        .map_err(|e| RenderError::Pdf { stage: "reading the SVG (usvg)", reason: e.to_string() })?;
    svg2pdf::to_pdf(&tree, svg2pdf::ConversionOptions::default(), svg2pdf::PageOptions { dpi: 96.0 })
        .map_err(|e| RenderError::Pdf { stage: "writing the PDF (svg2pdf)", reason: e.to_string() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::draw::{Anchor, Panel};

    #[test]
    fn numbers_are_short() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(1.25), "1.25");
        assert_eq!(num(-0.0001), "0");
        assert_eq!(num(2.0 / 3.0), "0.667");
    }

    #[test]
    fn a_scene_becomes_svg_with_clipped_panels_and_outlined_text() {
        let mut panel = Panel::new((10.0, 10.0, 80.0, 80.0), (0.0, 1.0, 0.0, 1.0));
        panel.items.push(Item::Disc {
            center: [0.5, 0.5],
            radius: 0.25,
            fill: Some(Rgba::new(200, 10, 20, 128)),
            stroke: Some(Stroke::dashed(Rgba::BLACK, 1.0, 4.0, 2.0)),
        });
        panel.items.push(Item::Text {
            pos: TextPos::World([0.5, 0.5]),
            text: "Ag".to_string(),
            size_px: 12.0,
            color: Rgba::BLACK,
            anchor: Anchor::CENTER,
        });
        let scene = Scene {
            width_px: 100,
            height_px: 100,
            background: Rgba::WHITE,
            panels: vec![panel],
            font: Default::default(),
        };
        let svg = scene_to_svg(&scene, Some([5.0, 5.0])).expect("writes");
        assert!(svg.contains("width=\"5cm\"") && svg.contains("viewBox=\"0 0 100 100\""), "{svg}");
        assert!(svg.contains("fill=\"#c80a14\" fill-opacity=\"0.502\""), "sRGB bytes as they are: {svg}");
        assert!(svg.contains("<clipPath id=\"panel0\"><rect x=\"10\" y=\"10\" width=\"80\" height=\"80\"/>"), "{svg}");
        assert!(svg.contains("clip-path=\"url(#panel0)\" fill=\"#000000\" d=\"M"), "text as outlines: {svg}");
        assert!(!svg.contains("<text"), "no text elements");
        let pdf = svg_to_pdf(&svg).expect("converts");
        assert!(pdf.starts_with(b"%PDF-"), "a PDF");
    }

    #[test]
    fn bad_items_are_located_errors() {
        let mut panel = Panel::new((0.0, 0.0, 10.0, 10.0), (0.0, 1.0, 0.0, 1.0));
        panel.items.push(Item::Marker {
            pos: [f64::NAN, 0.0],
            kind: MarkerKind::Dot,
            size_px: 3.0,
            color: Rgba::BLACK,
        });
        let scene = Scene {
            width_px: 10,
            height_px: 10,
            background: Rgba::WHITE,
            panels: vec![panel],
            font: Default::default(),
        };
        let message = scene_to_svg(&scene, None).unwrap_err().to_string();
        assert!(message.contains("panels[0].items[0] (Marker)"), "{message}");
    }
}
