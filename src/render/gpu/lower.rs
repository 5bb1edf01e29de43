//! Lowering a [`Scene`] to GPU-ready batches: SDF instances, fill triangles, text jobs, in order.
use std::ops::Range;

use lyon_tessellation::FillTessellator;

use crate::render::draw::{
    clip_polygon_half_plane, Anchor, FontFamily, Item, MarkerKind, Panel, PixelRect, Rgba, Scene, Stroke, TextPos,
    WorldToPixel,
};
use crate::render::gpu::fill_pipeline::{FillProgram, FillVertex, NO_PLANE};
use crate::render::gpu::sdf_pipeline::{kind, SdfInstance, SdfProgram};
use crate::render::gpu::tessellate::{fan_triangles_px, fill_triangles_px};
use crate::render::gpu::SceneWork;
use crate::render::RenderError;

/// An arrow's shaft runs this fraction of the head's length (at most 1 px) into the head, so
/// that no seam shows between them.
pub(crate) const ARROW_SHAFT_OVERLAP: f32 = 0.3;

/// Half the width of an arrow's head at its base, as a fraction of the head's length (a head
/// 0.7 times as wide as it is long).
pub(crate) const ARROW_HEAD_HALF_WIDTH: f32 = 0.35;

/// Vertices of the polygon standing in for a circle in a stretched (non equal-aspect) panel.
const ELLIPSE_VERTICES: usize = 128;
/// Largest distance (pixels) of a dropped polyline vertex from the simplified line.
const SIMPLIFY_TOLERANCE_PX: f32 = 0.25;
/// Circles larger than this radius (pixels) are drawn as polygons, not as SDF quads.
const LARGE_DISC_PX: f32 = 40.0;

/// Which pipeline a run of draws uses, and the range of its instances or vertices.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Batch {
    /// Instances of one SDF program's pipeline.
    Sdf(SdfProgram, Range<u32>),
    /// Vertices of one fill program's pipeline.
    Fill(FillProgram, Range<u32>),
}

/// A batch drawn with one scissor rectangle `[x, y, w, h]` in pixels.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct DrawRun {
    pub(crate) scissor: [u32; 4],
    pub(crate) batch: Batch,
}

/// One piece of text to lay out, in pixels, clipped to `clip` = `[left, top, right, bottom]`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TextJob {
    pub(crate) text: String,
    pub(crate) pos_px: [f32; 2],
    pub(crate) size_px: f32,
    pub(crate) color: Rgba,
    pub(crate) anchor: Anchor,
    pub(crate) clip: [i32; 4],
    pub(crate) family: FontFamily,
}

/// The whole scene as GPU-ready data; runs are in painter's order, text goes on top.
#[derive(Debug, Default)]
pub(crate) struct Lowered {
    pub(crate) sdf: Vec<SdfInstance>,
    pub(crate) fill: Vec<FillVertex>,
    pub(crate) runs: Vec<DrawRun>,
    pub(crate) texts: Vec<TextJob>,
    /// Per panel, the pixel box `[x0, y0, x1, y1]` of the shapes its decorations drew (`None`
    /// for none): decorations are clipped only to the image, so they may reach other panels.
    pub(crate) decoration_bounds: Vec<Option<[f32; 4]>>,
}

/// Which part of a scene to lower. The renderer caches a layer of the shapes that stay the same
/// from frame to frame (see `Renderer`'s layer cache) and draws the rest over a copy of it.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Part<'a> {
    /// Everything, in painter's order.
    All,
    /// The cached layer: every panel's background, then the shapes among its first
    /// `prefix[panel]` items (their text, and the decorations, are not in the layer).
    Layer(&'a [usize]),
    /// What is drawn over the layer: no backgrounds; of the first `prefix[panel]` items only the
    /// text; then the other items and the decorations.
    Rest(&'a [usize]),
}

/// The pixel box `[x0, y0, x1, y1]` an SDF primitive's quad covers (as `sdf.wgsl`'s vertex
/// stage builds it).
fn sdf_bounds(i: &SdfInstance) -> [f32; 4] {
    let [x0, y0, x1, y1] = i.p0_p1;
    let [x2, y2, size, stroke_half] = i.p2_size_stroke;
    match i.kind {
        kind::SEGMENT | kind::EDGE | kind::ARROW_SHAFT => {
            let e = size.max(0.5) + 1.0;
            [x0.min(x1) - e, y0.min(y1) - e, x0.max(x1) + e, y0.max(y1) + e]
        }
        kind::TRIANGLE => {
            [x0.min(x1).min(x2) - 1.0, y0.min(y1).min(y2) - 1.0, x0.max(x1).max(x2) + 1.0, y0.max(y1).max(y2) + 1.0]
        }
        _ => {
            let e = size + stroke_half + 1.0;
            [x0 - e, y0 - e, x0 + e, y0 + e]
        }
    }
}

fn union_bounds(a: Option<[f32; 4]>, b: [f32; 4]) -> Option<[f32; 4]> {
    Some(match a {
        None => b,
        Some(a) => [a[0].min(b[0]), a[1].min(b[1]), a[2].max(b[2]), a[3].max(b[3])],
    })
}

impl Lowered {
    /// The amount of work in these batches (see [`SceneWork`]).
    pub(crate) fn work(&self) -> SceneWork {
        let triangle_px = |t: &[FillVertex]| {
            let (a, b, c) = (t[0].px, t[1].px, t[2].px);
            0.5 * f64::from(((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs())
        };
        let quad_px = |i: &SdfInstance| {
            let px = match i.kind {
                // Segments' quads run along the segment; every other quad is its bounding box.
                kind::SEGMENT | kind::EDGE | kind::ARROW_SHAFT => {
                    let [x0, y0, x1, y1] = i.p0_p1;
                    let extent = i.p2_size_stroke[2].max(0.5) + 1.0;
                    ((x1 - x0).hypot(y1 - y0) + 2.0 * extent) * 2.0 * extent
                }
                _ => {
                    let [x0, y0, x1, y1] = sdf_bounds(i);
                    (x1 - x0) * (y1 - y0)
                }
            };
            f64::from(px)
        };
        SceneWork {
            fill_triangles: self.fill.len() / 3,
            fill_px: self.fill.chunks_exact(3).map(triangle_px).sum(),
            sdf_primitives: self.sdf.len(),
            sdf_px: self.sdf.iter().map(quad_px).sum(),
            draws: self.runs.len(),
            texts: self.texts.len(),
        }
    }
}

/// Lowering state: output plus the current scissor.
struct Lowerer<'a> {
    out: Lowered,
    scissor: [u32; 4],
    clip: [i32; 4],
    tessellator: &'a mut FillTessellator,
    font: FontFamily,
}

/// The error of an item with a number that is not finite.
fn invalid_numbers(location: &str, what: &str) -> RenderError {
    RenderError::invalid(
        location,
        what.to_string(),
        "give finite coordinates and sizes (check for NaN or infinity upstream)",
    )
}

/// Every number of `item` is finite (and its stroke valid), before it is lowered.
pub(crate) fn check_item(item: &Item, location: &str) -> Result<(), RenderError> {
    let all = |points: &[[f64; 2]]| points.iter().all(|p| finite_point(*p));
    let (ok, what) = match item {
        Item::Line { points, width_px, .. } => {
            (all(points) && width_px.is_finite(), "a point or the width is not finite")
        }
        Item::Arrow { from, to, width_px, head_px, .. } => (
            finite_point(*from) && finite_point(*to) && width_px.is_finite() && head_px.is_finite(),
            "an end point or a size is not finite",
        ),
        Item::Disc { center, radius, stroke, .. } => {
            if let Some(s) = stroke {
                check_stroke(s, location)?;
            }
            (finite_point(*center) && radius.is_finite(), "the centre or radius is not finite")
        }
        Item::Polygon { points, stroke, .. } => {
            if let Some(s) = stroke {
                check_stroke(s, location)?;
            }
            (all(points), "a vertex is not finite")
        }
        Item::HalfPlane { normal, offset, .. } => {
            (finite_point(*normal) && offset.is_finite(), "the normal or offset is not finite")
        }
        Item::Band { normal, lo, hi, .. } => {
            (finite_point(*normal) && lo.is_finite() && hi.is_finite(), "the normal or a bound is not finite")
        }
        Item::Hatch { points, spacing_px, width_px, .. } => (
            all(points) && spacing_px.is_finite() && width_px.is_finite(),
            "a vertex, the spacing or the width is not finite",
        ),
        Item::Marker { pos, size_px, .. } => {
            (finite_point(*pos) && size_px.is_finite(), "the position or size is not finite")
        }
        Item::Text { pos, size_px, .. } => {
            let pos_ok = match pos {
                TextPos::World(p) => finite_point(*p),
                TextPos::Px(p) => p[0].is_finite() && p[1].is_finite(),
            };
            (pos_ok && size_px.is_finite(), "the position or size is not finite")
        }
    };
    if ok {
        Ok(())
    } else {
        Err(invalid_numbers(location, what))
    }
}

fn finite_point(p: [f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// A panel's scissor `[x0, y0, x1, y1]`: its rect rounded outwards, clamped to the image.
/// Panel `index`'s pixel rectangle and its world-to-pixel map (an invalid one located at
/// `panels[index]`).
pub(crate) fn panel_map(index: usize, panel: &Panel) -> Result<(PixelRect, WorldToPixel), RenderError> {
    let rect = PixelRect::from_tuple(panel.rect_px);
    let map = WorldToPixel::new(rect, panel.world, panel.equal_aspect).map_err(|e| match e {
        RenderError::InvalidScene { what, fix, .. } => {
            RenderError::InvalidScene { location: format!("panels[{index}]"), what, fix }
        }
        other => other,
    })?;
    Ok((rect, map))
}

pub(crate) fn scissor_px(rect: PixelRect, w: u32, h: u32) -> [u32; 4] {
    let x0 = rect.x.floor().clamp(0.0, w as f32) as u32;
    let y0 = rect.y.floor().clamp(0.0, h as f32) as u32;
    let x1 = (rect.x + rect.w).ceil().clamp(0.0, w as f32) as u32;
    let y1 = (rect.y + rect.h).ceil().clamp(0.0, h as f32) as u32;
    [x0, y0, x1, y1]
}

/// Lower `scene`, reusing `tessellator`'s allocations; errors name the panel and item.
pub(crate) fn lower_scene(
    scene: &Scene,
    max_dimension_px: u32,
    tessellator: &mut FillTessellator,
) -> Result<Lowered, RenderError> {
    lower_scene_part(scene, max_dimension_px, tessellator, Part::All)
}

/// Lower `part` of `scene` (see [`Part`]).
pub(crate) fn lower_scene_part(
    scene: &Scene,
    max_dimension_px: u32,
    tessellator: &mut FillTessellator,
    part: Part<'_>,
) -> Result<Lowered, RenderError> {
    let (w, h) = (scene.width_px, scene.height_px);
    if w == 0 || h == 0 || w > max_dimension_px || h > max_dimension_px {
        return Err(RenderError::invalid(
            "scene width_px/height_px",
            format!("image size {w}x{h} is outside 1..={max_dimension_px} pixels"),
            format!("give a width and height between 1 and {max_dimension_px}"),
        ));
    }
    let full = [0, 0, w, h];
    let mut lowerer = Lowerer {
        out: Lowered::default(),
        scissor: full,
        clip: [0, 0, w as i32, h as i32],
        tessellator,
        font: scene.font,
    };
    for (panel_index, panel) in scene.panels.iter().enumerate() {
        lowerer.panel(panel_index, panel, w, h, part)?;
    }
    Ok(lowerer.out)
}

impl Lowerer<'_> {
    fn panel(&mut self, index: usize, panel: &Panel, w: u32, h: u32, part: Part<'_>) -> Result<(), RenderError> {
        let (rect, map) = panel_map(index, panel)?;
        let [x0, y0, x1, y1] = scissor_px(rect, w, h);
        if x1 > x0 && y1 > y0 {
            self.scissor = [x0, y0, x1 - x0, y1 - y0];
            self.clip = [x0 as i32, y0 as i32, x1 as i32, y1 as i32];
            if let (Some(color), false) = (panel.background, matches!(part, Part::Rest(_))) {
                let corners = [
                    [rect.x, rect.y],
                    [rect.x + rect.w, rect.y],
                    [rect.x + rect.w, rect.y + rect.h],
                    [rect.x, rect.y + rect.h],
                ];
                self.push_fill(&fan_triangles_px(&corners), color, [NO_PLANE; 2]);
            }
            let prefix = match part {
                Part::All => 0,
                Part::Layer(p) | Part::Rest(p) => p.get(index).copied().unwrap_or(0),
            };
            for (item_index, item) in panel.items.iter().enumerate() {
                let in_layer = item_index < prefix && !matches!(item, Item::Text { .. });
                let skip = match part {
                    Part::All => false,
                    Part::Layer(_) => !in_layer,
                    Part::Rest(_) => in_layer,
                };
                if skip {
                    continue;
                }
                let location = format!("panels[{index}].items[{item_index}] ({})", item.kind_name());
                self.item(item, &map, &location)?;
            }
        }
        self.scissor = [0, 0, w, h];
        self.clip = [0, 0, w as i32, h as i32];
        let (sdf_start, fill_start) = (self.out.sdf.len(), self.out.fill.len());
        if !matches!(part, Part::Layer(_)) {
            for (item_index, item) in panel.decorations.iter().enumerate() {
                let location = format!("panels[{index}].decorations[{item_index}] ({})", item.kind_name());
                self.item(item, &map, &location)?;
            }
        }
        let mut bounds = self.out.sdf[sdf_start..].iter().map(sdf_bounds).fold(None, union_bounds);
        for v in &self.out.fill[fill_start..] {
            bounds = union_bounds(bounds, [v.px[0], v.px[1], v.px[0], v.px[1]]);
        }
        self.out.decoration_bounds.push(bounds);
        Ok(())
    }

    fn clip_px(&self) -> [f32; 4] {
        self.clip.map(|v| v as f32)
    }

    fn push_sdf(&mut self, mut instance: SdfInstance) {
        instance.clip_px = self.clip_px();
        let program = SdfProgram::of(&instance);
        let index = self.out.sdf.len() as u32;
        self.out.sdf.push(instance);
        if let Some(DrawRun { scissor, batch: Batch::Sdf(last, range) }) = self.out.runs.last_mut() {
            if *scissor == self.scissor && *last == program && range.end == index {
                range.end = index + 1;
                return;
            }
        }
        self.out.runs.push(DrawRun { scissor: self.scissor, batch: Batch::Sdf(program, index..index + 1) });
    }

    fn push_fill(&mut self, triangles_px: &[[f32; 2]], color: Rgba, planes: [[f32; 4]; 2]) {
        if triangles_px.is_empty() || color.0[3] == 0 {
            return;
        }
        let start = self.out.fill.len() as u32;
        let premultiplied = color.to_premultiplied_f32();
        let clip_px = self.clip_px();
        self.out.fill.extend(triangles_px.iter().map(|&px| FillVertex { px, color: premultiplied, clip_px, planes }));
        let end = self.out.fill.len() as u32;
        let program = FillProgram::of(&planes);
        if let Some(DrawRun { scissor, batch: Batch::Fill(last, range) }) = self.out.runs.last_mut() {
            if *scissor == self.scissor && *last == program && range.end == start {
                range.end = end;
                return;
            }
        }
        self.out.runs.push(DrawRun { scissor: self.scissor, batch: Batch::Fill(program, start..end) });
    }

    fn item(&mut self, item: &Item, map: &WorldToPixel, location: &str) -> Result<(), RenderError> {
        check_item(item, location)?;
        match item {
            Item::Line { points, width_px, color, dash, closed } => {
                let dash = check_dash(*dash, location)?;
                let px: Vec<[f32; 2]> = points.iter().map(|p| map.map_f32(*p)).collect();
                self.polyline(&px, *width_px, *color, dash, *closed);
            }
            Item::Arrow { from, to, width_px, head_px, color } => {
                self.arrow(map.map_f32(*from), map.map_f32(*to), *width_px, *head_px, *color);
            }
            Item::Disc { center, radius, fill, stroke } => self.disc(map, *center, *radius, *fill, *stroke),
            Item::Polygon { points, fill, stroke } => {
                let px: Vec<[f32; 2]> = points.iter().map(|p| map.map_f32(*p)).collect();
                self.polygon(&px, *fill, *stroke, location)?;
            }
            Item::HalfPlane { normal, offset, color } => self.half_planes(map, &[(*normal, *offset)], *color),
            Item::Band { normal, lo, hi, color } => {
                let minus = [-normal[0], -normal[1]];
                self.half_planes(map, &[(*normal, *hi), (minus, -*lo)], *color);
            }
            Item::Hatch { points, spacing_px, width_px, color } => {
                if *spacing_px <= 0.0 || *width_px <= 0.0 {
                    return Ok(());
                }
                let px: Vec<[f32; 2]> = points.iter().map(|p| map.map_f32(*p)).collect();
                let triangles = fill_triangles_px(self.tessellator, &px).map_err(|e| {
                    RenderError::invalid(
                        location,
                        format!("the polygon could not be triangulated ({e})"),
                        "give a simple polygon with finite, distinct vertices",
                    )
                })?;
                let mut planes = [NO_PLANE; 2];
                planes[0][3] = *spacing_px;
                planes[1][3] = 0.5 * width_px;
                self.push_fill(&triangles, *color, planes);
            }
            Item::Marker { pos, kind, size_px, color } => self.marker(map.map_f32(*pos), *kind, *size_px, *color),
            Item::Text { pos, text, size_px, color, anchor } => {
                let pos_px = match pos {
                    TextPos::World(p) => map.map_f32(*p),
                    TextPos::Px(p) => *p,
                };
                if !pos_px[0].is_finite() || !pos_px[1].is_finite() {
                    return Err(invalid_numbers(location, "the position is not finite"));
                }
                if *size_px > 0.0 && !text.is_empty() && color.0[3] > 0 {
                    self.out.texts.push(TextJob {
                        text: text.clone(),
                        pos_px,
                        size_px: *size_px,
                        color: *color,
                        anchor: *anchor,
                        clip: self.clip,
                        family: self.font,
                    });
                }
            }
        }
        Ok(())
    }

    fn segment(&mut self, a: [f32; 2], b: [f32; 2], width_px: f32, color: Rgba, dash: [f32; 2], s0: f32) {
        self.segment_of_kind(kind::SEGMENT, (a, b), width_px, color, (dash, s0));
    }

    /// A segment drawn as `kind` (a plain segment or an arrow's shaft), dashed by `(dash, s0)`.
    fn segment_of_kind(
        &mut self,
        kind: u32,
        (a, b): ([f32; 2], [f32; 2]),
        width_px: f32,
        color: Rgba,
        (dash, s0): ([f32; 2], f32),
    ) {
        self.push_sdf(SdfInstance {
            p0_p1: [a[0], a[1], b[0], b[1]],
            p2_size_stroke: [0.0, 0.0, 0.5 * width_px, 0.0],
            dash_s0: [dash[0], dash[1], s0],
            kind,
            fill: color.to_f32(),
            stroke: [0.0; 4],
            clip_px: [0.0; 4],
        });
    }

    fn polyline(&mut self, px: &[[f32; 2]], width_px: f32, color: Rgba, dash: [f32; 2], closed: bool) {
        if width_px <= 0.0 || color.0[3] == 0 || px.is_empty() {
            return;
        }
        if px.len() == 1 {
            self.segment(px[0], px[0], width_px, color, [0.0; 2], 0.0);
            return;
        }
        // Solid open polylines (trails, trajectories) are simplified first: vertices closer than
        // a quarter pixel to the chord add triangles, not pixels.
        let simplified;
        let px = if !closed && dash[0] <= 0.0 && px.len() > 2 {
            simplified = simplify_polyline_px(px, SIMPLIFY_TOLERANCE_PX);
            &simplified[..]
        } else {
            px
        };
        let mut arc_px = 0.0f32;
        let count = if closed && px.len() > 2 { px.len() } else { px.len() - 1 };
        for i in 0..count {
            let (a, b) = (px[i], px[(i + 1) % px.len()]);
            let length = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            if length <= 1e-6 {
                continue;
            }
            self.segment(a, b, width_px, color, dash, arc_px);
            arc_px += length;
        }
    }

    fn arrow(&mut self, from: [f32; 2], to: [f32; 2], width_px: f32, head_px: f32, color: Rgba) {
        let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
        let length = (dx * dx + dy * dy).sqrt();
        if length <= 1e-6 || color.0[3] == 0 {
            return;
        }
        let dir = [dx / length, dy / length];
        let normal = [-dir[1], dir[0]];
        let head = head_px.max(0.0).min(length);
        let base = [to[0] - dir[0] * head, to[1] - dir[1] * head];
        if length - head > 1e-3 && width_px > 0.0 {
            // The shaft ends inside the head so that no seam shows.
            let overlap = (ARROW_SHAFT_OVERLAP * head).min(1.0);
            let shaft_end = [base[0] + dir[0] * overlap, base[1] + dir[1] * overlap];
            // Drawn by the arrow program with the heads: a run of arrows is one draw.
            self.segment_of_kind(kind::ARROW_SHAFT, (from, shaft_end), width_px, color, ([0.0; 2], 0.0));
        }
        if head > 0.0 {
            let half = ARROW_HEAD_HALF_WIDTH * head;
            self.push_sdf(SdfInstance {
                p0_p1: [to[0], to[1], base[0] + normal[0] * half, base[1] + normal[1] * half],
                p2_size_stroke: [base[0] - normal[0] * half, base[1] - normal[1] * half, 0.0, 0.0],
                dash_s0: [0.0; 3],
                kind: kind::TRIANGLE,
                fill: color.to_f32(),
                stroke: [0.0; 4],
                clip_px: [0.0; 4],
            });
        }
    }

    fn disc(&mut self, map: &WorldToPixel, center: [f64; 2], radius: f64, fill: Option<Rgba>, stroke: Option<Stroke>) {
        if radius < 0.0 {
            return;
        }
        let radius_px = (radius * map.px_per_unit_x.max(map.px_per_unit_y)) as f32;
        if map.is_isotropic() && radius_px > LARGE_DISC_PX && fill.is_some() && stroke.is_some() {
            // A large circle: the fill as one SDF quad (two triangles; a triangulated polygon
            // costs llvmpipe far more in thin triangles than the quad's extra corners), the
            // outline as a polyline (a ring's SDF quad would shade its whole bounding square).
            self.disc(map, center, radius, fill, None);
            return self.disc(map, center, radius, None, stroke);
        }
        if !map.is_isotropic() || (radius_px > LARGE_DISC_PX && fill.is_none()) {
            // A circle in a stretched panel is an ellipse, and a large ring's SDF quad costs its
            // whole bounding square of fragments: draw either as a polygon (triangles and a
            // thin outline), with at most 0.1 px between the polygon and the true circle.
            let sagitta_px = 0.1f64;
            let vertices = (std::f64::consts::PI / crate::math::acos(1.0 - sagitta_px / f64::from(radius_px).max(1.0)))
                .ceil()
                .clamp(ELLIPSE_VERTICES as f64, 1024.0) as usize;
            let points: Vec<[f32; 2]> = (0..vertices)
                .map(|i| {
                    let angle = std::f64::consts::TAU * i as f64 / vertices as f64;
                    map.map_f32([
                        center[0] + radius * crate::math::cos(angle),
                        center[1] + radius * crate::math::sin(angle),
                    ])
                })
                .collect();
            if let Some(color) = fill {
                if let Ok(triangles) = fill_triangles_px(self.tessellator, &points) {
                    self.push_fill(&triangles, color, [NO_PLANE; 2]);
                    if stroke.is_none_or(|s| s.width_px < 1.0) {
                        self.fringe(&points, color);
                    }
                }
            }
            if let Some(s) = stroke {
                self.polyline(&points, s.width_px, s.color, s.dash.unwrap_or([0.0; 2]), true);
            }
            return;
        }
        let c = map.map_f32(center);
        let (stroke_color, stroke_half, dash) = match stroke {
            Some(s) if s.width_px > 0.0 && s.color.0[3] > 0 => {
                let dash = match s.dash {
                    Some([on, off]) => {
                        crate::render::draw::fit_dash_to_loop(std::f32::consts::TAU * radius_px, on, off)
                    }
                    None => [0.0; 2],
                };
                (s.color.to_f32(), 0.5 * s.width_px, dash)
            }
            _ => ([0.0; 4], 0.0, [0.0; 2]),
        };
        let fill = fill.map_or([0.0; 4], Rgba::to_f32);
        if fill[3] == 0.0 && stroke_half == 0.0 {
            return;
        }
        self.push_sdf(SdfInstance {
            p0_p1: [c[0], c[1], 0.0, 0.0],
            p2_size_stroke: [0.0, 0.0, radius_px, stroke_half],
            dash_s0: [dash[0], dash[1], 0.0],
            kind: kind::CIRCLE,
            fill,
            stroke: stroke_color,
            clip_px: [0.0; 4],
        });
    }

    fn polygon(
        &mut self,
        px: &[[f32; 2]],
        fill: Option<Rgba>,
        stroke: Option<Stroke>,
        location: &str,
    ) -> Result<(), RenderError> {
        if let Some(color) = fill {
            let triangles = fill_triangles_px(self.tessellator, px).map_err(|e| {
                RenderError::invalid(
                    location,
                    format!("the polygon could not be triangulated ({e})"),
                    "give a simple polygon with finite, distinct vertices",
                )
            })?;
            self.push_fill(&triangles, color, [NO_PLANE; 2]);
            if stroke.is_none_or(|s| s.width_px < 1.0) {
                self.fringe(px, color);
            }
        }
        if let Some(s) = stroke {
            self.polyline(px, s.width_px, s.color, s.dash.unwrap_or([0.0; 2]), true);
        }
        Ok(())
    }

    /// Anti-alias a fill's outline: exact-width-zero SDF edges in the fill colour, covering the
    /// partly covered pixels just outside (opaque fills come out exact; translucent ones gain a
    /// faint half-pixel rim inside).
    fn fringe(&mut self, px: &[[f32; 2]], color: Rgba) {
        for i in 0..px.len() {
            let (a, b) = (px[i], px[(i + 1) % px.len()]);
            self.push_sdf(SdfInstance {
                p0_p1: [a[0], a[1], b[0], b[1]],
                dash_s0: [0.0; 3],
                kind: kind::EDGE,
                fill: color.to_f32(),
                ..SdfInstance::default()
            });
        }
    }

    /// Fill the part of the panel where every `normal · p <= offset` (world units) holds, with
    /// analytically anti-aliased edges (at most two planes).
    fn half_planes(&mut self, map: &WorldToPixel, planes: &[([f64; 2], f64)], color: Rgba) {
        let r = map.rect;
        let (x0, y0) = (f64::from(r.x), f64::from(r.y));
        let (x1, y1) = (x0 + f64::from(r.w), y0 + f64::from(r.h));
        let mut polygon = vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
        let mut edge_planes = [NO_PLANE; 2];
        for (slot, &(normal, offset)) in planes.iter().take(2).enumerate() {
            // World n·p <= offset as a pixel-space plane a·q <= b with |a| = 1.
            let a = [normal[0] / map.px_per_unit_x, -normal[1] / map.px_per_unit_y];
            let b = offset
                - (normal[1] * map.origin_px_y / map.px_per_unit_y - normal[0] * map.origin_px_x / map.px_per_unit_x);
            let length = (a[0] * a[0] + a[1] * a[1]).sqrt();
            if length <= 1e-300 {
                // Zero normal: 0 <= offset holds everywhere or nowhere.
                if offset < 0.0 {
                    return;
                }
                continue;
            }
            let (a, b) = ([a[0] / length, a[1] / length], b / length);
            // Keep one extra pixel outside the edge for its anti-aliased ramp.
            polygon = clip_polygon_half_plane(&polygon, a, b + 1.0);
            edge_planes[slot] = [a[0] as f32, a[1] as f32, b as f32, 0.0];
        }
        let px: Vec<[f32; 2]> = polygon.iter().map(|p| [p[0] as f32, p[1] as f32]).collect();
        self.push_fill(&fan_triangles_px(&px), color, edge_planes);
    }

    fn marker(&mut self, c: [f32; 2], marker: MarkerKind, size_px: f32, color: Rgba) {
        if size_px <= 0.0 || color.0[3] == 0 {
            return;
        }
        let half = 0.5 * size_px;
        let filled = |kind: u32| SdfInstance {
            p0_p1: [c[0], c[1], 0.0, 0.0],
            p2_size_stroke: [0.0, 0.0, half, 0.0],
            dash_s0: [0.0; 3],
            kind,
            fill: color.to_f32(),
            stroke: [0.0; 4],
            clip_px: [0.0; 4],
        };
        let arm_width = (size_px / 6.0).max(1.5);
        match marker {
            MarkerKind::Dot => self.push_sdf(filled(kind::CIRCLE)),
            MarkerKind::Square => self.push_sdf(filled(kind::BOX)),
            MarkerKind::Star => self.push_sdf(filled(kind::STAR)),
            MarkerKind::Plus => {
                self.segment([c[0] - half, c[1]], [c[0] + half, c[1]], arm_width, color, [0.0; 2], 0.0);
                self.segment([c[0], c[1] - half], [c[0], c[1] + half], arm_width, color, [0.0; 2], 0.0);
            }
            MarkerKind::Cross => {
                let d = half * std::f32::consts::FRAC_1_SQRT_2;
                self.segment([c[0] - d, c[1] - d], [c[0] + d, c[1] + d], arm_width, color, [0.0; 2], 0.0);
                self.segment([c[0] - d, c[1] + d], [c[0] + d, c[1] - d], arm_width, color, [0.0; 2], 0.0);
            }
        }
    }
}

/// `px` without the vertices that lie within `tolerance_px` of the chord between the kept
/// vertices around them (greedy; ends kept).
fn simplify_polyline_px(px: &[[f32; 2]], tolerance_px: f32) -> Vec<[f32; 2]> {
    let mut out = vec![px[0]];
    let mut anchor = 0usize;
    let mut i = 1usize;
    while i + 1 < px.len() {
        let (a, b) = (px[anchor], px[i + 1]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let length = (dx * dx + dy * dy).sqrt();
        let fits = length > 1e-6
            && px[anchor + 1..=i]
                .iter()
                .all(|p| ((p[0] - a[0]) * dy - (p[1] - a[1]) * dx).abs() / length <= tolerance_px)
            && i + 1 - anchor < 512;
        if !fits {
            out.push(px[i]);
            anchor = i;
        }
        i += 1;
    }
    out.push(px[px.len() - 1]);
    out
}

fn check_dash(dash: Option<[f32; 2]>, location: &str) -> Result<[f32; 2], RenderError> {
    match dash {
        None => Ok([0.0; 2]),
        Some([on, off]) if on.is_finite() && off.is_finite() && on > 0.0 && off > 0.0 => Ok([on, off]),
        Some(pattern) => Err(RenderError::invalid(
            location,
            format!("dash pattern {pattern:?} is not two positive finite pixel lengths"),
            "give dash: Some([on_px, off_px]) with both > 0, or None for a solid line",
        )),
    }
}

fn check_stroke(stroke: &Stroke, location: &str) -> Result<(), RenderError> {
    if !stroke.width_px.is_finite() {
        return Err(RenderError::invalid(
            location,
            "stroke width is not finite",
            "give a finite stroke width in pixels",
        ));
    }
    check_dash(stroke.dash, location).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_with(items: Vec<Item>) -> Scene {
        let mut panel = Panel::new((0.0, 0.0, 100.0, 100.0), (0.0, 1.0, 0.0, 1.0));
        panel.items = items;
        Scene { width_px: 100, height_px: 100, background: Rgba::WHITE, panels: vec![panel], font: Default::default() }
    }

    #[test]
    fn dashed_polyline_carries_arc_length_across_segments() {
        let scene = scene_with(vec![Item::Line {
            points: vec![[0.0, 0.0], [0.5, 0.0], [0.5, 0.5]],
            width_px: 2.0,
            color: Rgba::BLACK,
            dash: Some([4.0, 2.0]),
            closed: false,
        }]);
        let lowered = lower_scene(&scene, 8192, &mut FillTessellator::new()).unwrap();
        assert_eq!(lowered.sdf.len(), 2, "two segments");
        assert_eq!(lowered.sdf[1].dash_s0, [4.0, 2.0, 50.0], "second starts at 50 px of arc");
        assert_eq!(lowered.runs.len(), 1, "one batch");
    }

    #[test]
    fn zero_size_and_nan_are_errors_not_panics() {
        let mut scene = scene_with(vec![]);
        scene.width_px = 0;
        assert!(lower_scene(&scene, 8192, &mut FillTessellator::new()).is_err());
        let scene = scene_with(vec![Item::Marker {
            pos: [f64::NAN, 0.0],
            kind: MarkerKind::Dot,
            size_px: 3.0,
            color: Rgba::BLACK,
        }]);
        let message = lower_scene(&scene, 8192, &mut FillTessellator::new()).unwrap_err().to_string();
        assert!(message.contains("panels[0].items[0] (Marker)"), "{message}");
    }

    #[test]
    fn straight_runs_of_a_polyline_collapse() {
        let line: Vec<[f32; 2]> = (0..100).map(|i| [i as f32, 0.01 * (i % 2) as f32]).collect();
        assert_eq!(simplify_polyline_px(&line, 0.25), vec![[0.0, 0.0], [99.0, 0.01]], "one segment");
        let corner = [[0.0, 0.0], [5.0, 0.0], [10.0, 0.0], [10.0, 5.0]];
        assert_eq!(simplify_polyline_px(&corner, 0.25), vec![[0.0, 0.0], [10.0, 0.0], [10.0, 5.0]], "corner kept");
    }

    #[test]
    fn batches_follow_painter_order() {
        let scene = scene_with(vec![
            Item::Marker { pos: [0.5, 0.5], kind: MarkerKind::Dot, size_px: 3.0, color: Rgba::BLACK },
            Item::HalfPlane { normal: [1.0, 0.0], offset: 0.5, color: Rgba::BLACK },
            Item::Marker { pos: [0.5, 0.5], kind: MarkerKind::Square, size_px: 3.0, color: Rgba::BLACK },
        ]);
        let lowered = lower_scene(&scene, 8192, &mut FillTessellator::new()).unwrap();
        let kinds: Vec<bool> = lowered.runs.iter().map(|r| matches!(r.batch, Batch::Sdf(..))).collect();
        assert_eq!(kinds, vec![true, false, true], "sdf, fill, sdf");
    }
}
