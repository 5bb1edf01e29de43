//! The paper-style figure of a crowd (from [`CROWD_MIN_ROBOTS`] robots on): each robot's
//! trajectory in its own colour with a start and a goal marker, its positions at the figure's
//! snapshot times thinned so that successive ones are [`SNAPSHOT_SPACING`] body diameters apart
//! or more (a visible gap between their discs; at most
//! [`MAX_SNAPSHOTS`] per robot), a filled disc where it ended, and a legend panel right of the
//! plot (a key of the marks, then the robots' names in as many columns as the height needs).
//! Below [`CROWD_MIN_ROBOTS`] robots the figure is drawn as before (`figure.rs`).
use crate::frame::{FigureData, FigureRobot, Snapshot};
use crate::render::compose::figure::obstacle_items;
use crate::render::compose::world_panel::CONTACT;
use crate::render::compose::{FigureStyle, Layout};
use crate::render::draw::{
    axes, Anchor, AxesSpec, HAlign, Item, MarkerKind, Panel, PixelRect, Rgba, Scene, Stroke, TextPos, VAlign,
    WorldToPixel,
};
use crate::render::RenderError;

/// From this many robots on, a figure is drawn as a crowd figure.
pub const CROWD_MIN_ROBOTS: usize = 6;
/// Successive snapshot discs of a robot are at least this many body diameters apart (centre to
/// centre), and as far from its start and from where it ended.
pub const SNAPSHOT_SPACING: f64 = 1.5;
/// At most this many snapshot discs per robot (besides its disc at the end).
pub const MAX_SNAPSHOTS: usize = 6;
/// The legend panel takes at most this share of the image width (its font shrinks, then the
/// names that do not fit are summed up as "+N more").
const LEGEND_MAX_SHARE: f32 = 0.4;
/// The smallest legend font, px.
const LEGEND_MIN_FONT_PX: f32 = 6.0;
/// A conservative width of one character of DejaVu Sans (the widest capitals and digits are
/// about 0.7 em), used to size the legend columns without shaping the text.
const CHAR_EM: f32 = 0.7;
const INK: Rgba = Rgba::BLACK;

/// Qualitative colours for the first robots (matplotlib's tab10 without its grey).
const FIRST_COLORS: [Rgba; 9] = [
    Rgba::rgb(31, 119, 180),
    Rgba::rgb(255, 127, 14),
    Rgba::rgb(44, 160, 44),
    Rgba::rgb(214, 39, 40),
    Rgba::rgb(148, 103, 189),
    Rgba::rgb(140, 86, 75),
    Rgba::rgb(227, 119, 194),
    Rgba::rgb(188, 189, 34),
    Rgba::rgb(23, 190, 207),
];

/// The colour of the robot at `index` in scene order: tab10's colours first, then hues a golden
/// angle apart at three lightness levels (so that neighbours in the order differ most). Every
/// colour is dark enough for a thin line on white.
pub fn crowd_color(index: usize) -> Rgba {
    if let Some(c) = FIRST_COLORS.get(index) {
        return *c;
    }
    let k = index - FIRST_COLORS.len();
    let hue = (20.0 + k as f64 * 137.507_764) % 360.0;
    let lightness = [0.42, 0.30, 0.52][k % 3];
    hsl(hue, 0.75, lightness)
}

/// sRGB bytes of a colour given as hue (degrees), saturation and lightness in `0..=1`.
fn hsl(hue: f64, s: f64, l: f64) -> Rgba {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let h = hue / 60.0;
    let x = c * (1.0 - (h % 2.0 - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    Rgba::rgb(byte(r), byte(g), byte(b))
}

/// The snapshots of `robot` the crowd figure draws: in time order, each at least
/// [`SNAPSHOT_SPACING`] body diameters from the one before (the first from the start) and from
/// where the robot ended, at most [`MAX_SNAPSHOTS`] (evenly picked from those).
pub fn spaced_snapshots(robot: &FigureRobot) -> Vec<&Snapshot> {
    let spacing = SNAPSHOT_SPACING * 2.0 * robot.radius_m;
    let far = |a: [f64; 2], b: [f64; 2]| crate::math::hypot(a[0] - b[0], a[1] - b[1]) >= spacing;
    let end = robot.trajectory.last().copied().unwrap_or(robot.start);
    let mut kept: Vec<&Snapshot> = Vec::new();
    let mut last = robot.start;
    for s in &robot.snapshots {
        if far(s.position, last) && far(s.position, end) {
            kept.push(s);
            last = s.position;
        }
    }
    if kept.len() > MAX_SNAPSHOTS {
        let n = kept.len() - 1;
        kept = (0..MAX_SNAPSHOTS).map(|k| kept[(k * n + (MAX_SNAPSHOTS - 1) / 2) / (MAX_SNAPSHOTS - 1)]).collect();
    }
    kept
}

/// The legend's layout: font, rows, columns and which robots it names.
#[derive(Debug, Clone, PartialEq)]
struct LegendLayout {
    font_px: f32,
    row_px: f32,
    /// Rows of names per column.
    rows: usize,
    /// Columns of names.
    columns: usize,
    column_px: f32,
    /// Width of the whole legend, px.
    width_px: f32,
    /// How many robots are named (the rest are "+N more").
    named: usize,
}

/// The key's lines (mark, text).
const KEY: [(&str, &str); 4] = [("start", "start"), ("goal", "goal"), ("snap", "on the way"), ("end", "at the end")];

impl LegendLayout {
    /// The legend of `names` in a column `height_px` tall, in an image `width_px` wide, its
    /// font at most `font_px`.
    fn new(names: &[&str], font_px: f32, width_px: f32, height_px: f32) -> LegendLayout {
        let max_w = LEGEND_MAX_SHARE * width_px;
        let mut font = font_px;
        loop {
            let layout = Self::with_font(names, font, height_px, names.len());
            if layout.width_px <= max_w {
                return layout;
            }
            if font > LEGEND_MIN_FONT_PX {
                font = (font * 0.9).max(LEGEND_MIN_FONT_PX);
                continue;
            }
            // The smallest font and still too wide: as many columns as fit, the last row "+N".
            let columns = (max_w / layout.column_px).floor().max(1.0) as usize;
            let named = (columns * layout.rows).saturating_sub(1).min(names.len());
            return Self::with_font(names, font, height_px, named);
        }
    }

    fn with_font(names: &[&str], font_px: f32, height_px: f32, named: usize) -> LegendLayout {
        let row_px = (1.4 * font_px).round().max(1.0);
        let key_rows = KEY.len() + 1;
        let rows = ((height_px / row_px).floor() as usize).saturating_sub(key_rows).max(1);
        let shown = if named < names.len() { named + 1 } else { named };
        let columns = shown.div_ceil(rows).max(1);
        let longest = names.iter().map(|n| n.chars().count()).max().unwrap_or(1).max(6);
        let column_px = (swatch_px(font_px) + 0.5 * font_px + longest as f32 * CHAR_EM * font_px + font_px).ceil();
        let mut layout =
            LegendLayout { font_px, row_px, rows, columns, column_px, width_px: columns as f32 * column_px, named };
        layout.width_px = layout.width_px.max(layout.key_px());
        layout
    }

    /// The width of the key's lines.
    fn key_px(&self) -> f32 {
        let longest = KEY.iter().map(|(_, t)| t.chars().count()).max().unwrap_or(0);
        (swatch_px(self.font_px) + 0.5 * self.font_px + longest as f32 * CHAR_EM * self.font_px).ceil()
    }
}

/// Length of a legend swatch, px.
fn swatch_px(font_px: f32) -> f32 {
    2.2 * font_px
}

/// The crowd figure of `figure` as a `width_px` x `height_px` scene (see the module).
pub(super) fn crowd_figure_scene(
    figure: &FigureData,
    width_px: u32,
    height_px: u32,
    style: &FigureStyle,
) -> Result<Scene, RenderError> {
    let layout = style.layout(height_px);
    let font = layout.font_px * 0.85;
    let names: Vec<&str> = figure.robots.iter().map(|r| r.name.as_str()).collect();
    let full = layout.plot_rect((0.0, 0.0, width_px as f32, height_px as f32));
    let legend = LegendLayout::new(&names, font, width_px as f32, full.3);
    // The plot leaves the legend's width and a gap on its right.
    let gap = layout.margin_right_px.max(font);
    let rect = (full.0, full.1, (full.2 - legend.width_px - gap).max(1.0).round(), full.3);
    let mut panel = Panel::new(rect, figure.view);
    panel.equal_aspect = true;
    let mut items = obstacle_items(figure, font);
    let line_px = 1.5 * layout.thin_px;
    for (i, r) in figure.robots.iter().enumerate() {
        items.push(Item::Line {
            points: r.trajectory.clone(),
            width_px: line_px,
            color: crowd_color(i).with_alpha(200),
            dash: None,
            closed: false,
        });
    }
    // Snapshot discs: outlined, fainter the earlier; then the discs at the end, filled.
    for (i, r) in figure.robots.iter().enumerate() {
        let color = crowd_color(i);
        let spaced = spaced_snapshots(r);
        for (k, s) in spaced.iter().enumerate() {
            let alpha = 25 + (70 * (k + 1) / spaced.len()) as u8;
            items.push(Item::Disc {
                center: s.position,
                radius: r.radius_m,
                fill: Some(color.with_alpha(alpha)),
                stroke: Some(Stroke::solid(color, layout.thin_px)),
            });
        }
    }
    for (i, r) in figure.robots.iter().enumerate() {
        let end = r.trajectory.last().copied().unwrap_or(r.start);
        let color = crowd_color(i);
        items.push(Item::Disc {
            center: end,
            radius: r.radius_m,
            fill: Some(color.with_alpha(190)),
            stroke: Some(Stroke::solid(INK, layout.thin_px)),
        });
    }
    for (i, r) in figure.robots.iter().enumerate() {
        let color = crowd_color(i);
        items.push(Item::Marker { pos: r.start, kind: MarkerKind::Square, size_px: 6.0, color });
        items.push(Item::Marker { pos: r.goal, kind: MarkerKind::Cross, size_px: 9.0, color });
    }
    for r in &figure.robots {
        if let Some(c) = r.contact_point {
            items.push(Item::Marker { pos: c, kind: MarkerKind::Cross, size_px: 14.0, color: CONTACT });
        }
    }
    panel.items = items;
    let map = WorldToPixel::new(PixelRect::from_tuple(rect), panel.world, panel.equal_aspect)?;
    let legend_x = rect.0 + rect.2 + gap;
    legend_items(figure, &legend, &map, (legend_x, rect.1), &layout, &mut panel.decorations);
    // The title, left-aligned over the plot, its font shrunk to stay within the image.
    let title =
        format!("{}: {} robots, snapshots every {} s", figure.title, figure.robots.len(), figure.snapshot_every_s);
    let room = width_px as f32 - rect.0 - 2.0;
    let title_px = layout.font_px.min(room / (CHAR_EM * title.chars().count().max(1) as f32)).max(LEGEND_MIN_FONT_PX);
    panel.decorations.push(Item::Text {
        pos: TextPos::Px([rect.0, rect.1 - 4.0 - 1.25 * layout.font_px]),
        text: title,
        size_px: title_px,
        color: INK,
        anchor: Anchor { h: HAlign::Left, v: VAlign::Bottom },
    });
    let spec = AxesSpec {
        x_label: "x [m]".to_string(),
        y_label: "y [m]".to_string(),
        font_px: layout.font_px,
        color: INK,
        ..AxesSpec::default()
    };
    axes(&panel, &spec)?.apply_to(&mut panel);
    let mut scene = Scene { width_px, height_px, background: Rgba::WHITE, panels: vec![panel], font: style.font };
    style.apply(&mut scene, true);
    Ok(scene)
}

/// The legend's items, its top-left corner at `origin` (px): the key, a blank row, then one
/// swatch (a line with the start square) and name per robot, column by column.
fn legend_items(
    figure: &FigureData,
    legend: &LegendLayout,
    map: &WorldToPixel,
    origin: (f32, f32),
    layout: &Layout,
    out: &mut Vec<Item>,
) {
    let font = legend.font_px;
    let swatch = swatch_px(font);
    let at = |x: f32, y: f32| map.unmap([f64::from(x), f64::from(y)]);
    let text = |x: f32, y: f32, text: String| Item::Text {
        pos: TextPos::Px([x, y]),
        text,
        size_px: font,
        color: INK,
        anchor: Anchor { h: HAlign::Left, v: VAlign::Middle },
    };
    let (x0, y0) = origin;
    let grey = Rgba::rgb(110, 110, 110);
    let radius_px = (0.45 * font).max(2.0);
    for (k, (mark, label)) in KEY.iter().enumerate() {
        let y = y0 + (k as f32 + 0.5) * legend.row_px;
        let c = x0 + 0.5 * swatch;
        let disc = |fill: u8, stroke: Rgba| Item::Disc {
            center: at(c, y),
            radius: at(c + radius_px, y)[0] - at(c, y)[0],
            fill: Some(grey.with_alpha(fill)),
            stroke: Some(Stroke::solid(stroke, layout.thin_px)),
        };
        out.push(match *mark {
            "start" => Item::Marker { pos: at(c, y), kind: MarkerKind::Square, size_px: 6.0, color: grey },
            "goal" => Item::Marker { pos: at(c, y), kind: MarkerKind::Cross, size_px: 9.0, color: grey },
            "snap" => disc(60, grey),
            _ => disc(190, INK),
        });
        out.push(text(x0 + swatch + 0.5 * font, y, label.to_string()));
    }
    let top = y0 + (KEY.len() as f32 + 1.0) * legend.row_px;
    let shown = figure.robots.iter().enumerate().take(legend.named);
    for (i, r) in shown {
        let (col, row) = (i / legend.rows, i % legend.rows);
        let x = x0 + col as f32 * legend.column_px;
        let y = top + (row as f32 + 0.5) * legend.row_px;
        let color = crowd_color(i);
        out.push(Item::Line {
            points: vec![at(x, y), at(x + swatch, y)],
            width_px: 2.0 * layout.thin_px,
            color,
            dash: None,
            closed: false,
        });
        out.push(Item::Marker { pos: at(x, y), kind: MarkerKind::Square, size_px: 5.0, color });
        out.push(text(x + swatch + 0.5 * font, y, r.name.clone()));
    }
    let rest = figure.robots.len() - legend.named;
    if rest > 0 {
        let i = legend.named;
        let (col, row) = (i / legend.rows, i % legend.rows);
        let y = top + (row as f32 + 0.5) * legend.row_px;
        out.push(text(x0 + col as f32 * legend.column_px, y, format!("+{rest} more")));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot(points: &[[f64; 2]]) -> FigureRobot {
        FigureRobot {
            name: "R1".into(),
            radius_m: 0.3,
            start: points[0],
            goal: [10.0, 0.0],
            trajectory: points.to_vec(),
            snapshots: points
                .iter()
                .enumerate()
                .map(|(k, p)| Snapshot { number: k, time_s: k as f64, position: *p, velocity: [0.0, 0.0] })
                .collect(),
            contact_point: None,
        }
    }

    #[test]
    fn snapshots_are_spaced_and_capped() {
        let points: Vec<[f64; 2]> = (0..40).map(|k| [0.25 * k as f64, 0.0]).collect();
        let r = robot(&points);
        let kept = spaced_snapshots(&r);
        assert_eq!(kept.len(), MAX_SNAPSHOTS);
        let end = *r.trajectory.last().unwrap();
        let mut last = r.start;
        for s in &kept {
            assert!((s.position[0] - last[0]).abs() >= 0.9 - 1e-12, "{:?} after {last:?}", s.position);
            assert!((end[0] - s.position[0]).abs() >= 0.9 - 1e-12);
            last = s.position;
        }
        // A robot that never moves that far shows no snapshot, only its disc at the end.
        assert!(spaced_snapshots(&robot(&[[0.0, 0.0], [0.1, 0.0], [0.2, 0.0]])).is_empty());
    }

    #[test]
    fn colours_are_distinct_and_fixed_by_order() {
        let colors: Vec<Rgba> = (0..64).map(crowd_color).collect();
        for (i, a) in colors.iter().enumerate() {
            for b in &colors[..i] {
                assert_ne!(a, b, "robot {i}'s colour repeats");
            }
            let [r, g, b, _] = a.0.map(u32::from);
            assert!(r * 299 + g * 587 + b * 114 < 200_000, "robot {i}'s colour {a:?} is too light on white");
        }
        assert_eq!(crowd_color(12), crowd_color(12));
    }

    #[test]
    fn the_legend_stays_within_its_share() {
        let many: Vec<String> = (1..=500).map(|k| format!("robot_{k}")).collect();
        let names: Vec<&str> = many.iter().map(String::as_str).collect();
        for (n, w, h) in [(6, 640.0, 400.0), (36, 640.0, 400.0), (36, 1600.0, 800.0), (500, 640.0, 300.0)] {
            let l = LegendLayout::new(&names[..n], 9.0, w, h);
            assert!(l.width_px <= LEGEND_MAX_SHARE * w + 1e-3, "{n} names: {l:?}");
            let shown = l.named + usize::from(l.named < n);
            assert!(shown <= l.rows * l.columns, "{n} names: {l:?}");
            assert!((KEY.len() + 1 + l.rows) as f32 * l.row_px <= h, "{n} names: {l:?}");
        }
        let l = LegendLayout::new(&names[..36], 9.0, 1600.0, 700.0);
        assert_eq!((l.named, l.columns), (36, 1));
    }
}
