//! The pictures of `bdmp bench`: success rates as bars with their Wilson 95 % intervals, and
//! times to goal of the successful runs as box plots, per family and planner.

use crate::bench::{wilson, Row, FAMILIES};
use crate::render::compose::Layout;
use crate::render::draw::{axes, Anchor, AxesSpec, HAlign, Item, Panel, Rgba, Scene, TextPos, VAlign};
use crate::render::RenderError;

/// The planners' colours, in report order.
const PLANNERS: [(&str, Rgba); 4] = [
    ("bdmp", Rgba::rgb(200, 0, 0)),
    ("orca", Rgba::rgb(0, 90, 200)),
    ("dwa", Rgba::rgb(0, 140, 60)),
    ("apf", Rgba::rgb(150, 90, 0)),
];

/// The families and planners present in `rows`, in report order.
fn present(rows: &[Row]) -> (Vec<&'static str>, Vec<(&'static str, Rgba)>) {
    let families = FAMILIES.iter().copied().filter(|f| rows.iter().any(|r| r.family == *f)).collect();
    let planners = PLANNERS.iter().copied().filter(|(p, _)| rows.iter().any(|r| r.planner == *p)).collect();
    (families, planners)
}

/// A bar from `x0` to `x1` and `0` to `y`.
fn bar(x0: f64, x1: f64, y: f64, color: Rgba) -> Item {
    Item::Polygon { points: vec![[x0, 0.0], [x1, 0.0], [x1, y], [x0, y]], fill: Some(color), stroke: None }
}

fn line(points: Vec<[f64; 2]>, width_px: f32, color: Rgba) -> Item {
    Item::Line { points, width_px, color, dash: None, closed: false }
}

/// Family names under the groups and the planners' legend at the top.
fn labels(panel: &mut Panel, families: &[&str], planners: &[(&str, Rgba)], layout: &Layout, top: f64) {
    for (k, f) in families.iter().enumerate() {
        panel.decorations.push(Item::Text {
            pos: TextPos::World([k as f64 + 0.5, 0.0]),
            text: (*f).to_string(),
            size_px: layout.font_px,
            color: Rgba::BLACK,
            anchor: Anchor { h: HAlign::Center, v: VAlign::Top },
        });
    }
    let n = families.len().max(1) as f64;
    for (k, (p, color)) in planners.iter().enumerate() {
        let x = n * (0.05 + 0.16 * k as f64);
        let swatch = [[x, 0.97 * top], [x + 0.03 * n, 0.97 * top], [x + 0.03 * n, top], [x, top]];
        panel.decorations.push(Item::Polygon { points: swatch.to_vec(), fill: Some(*color), stroke: None });
        panel.decorations.push(Item::Text {
            pos: TextPos::World([x + 0.04 * n, top]),
            text: (*p).to_string(),
            size_px: layout.font_px,
            color: Rgba::BLACK,
            anchor: Anchor { h: HAlign::Left, v: VAlign::Top },
        });
    }
}

/// Axes (no x ticks: the x axis holds categories) with `y_label`, and the scene of `panel`.
fn finish(
    mut panel: Panel,
    y_label: &str,
    layout: &Layout,
    (width_px, height_px): (u32, u32),
) -> Result<Scene, RenderError> {
    let spec = AxesSpec {
        x_label: String::new(),
        y_label: y_label.to_string(),
        font_px: layout.font_px,
        max_ticks_x: 0,
        grid: Some(Rgba::rgb(225, 225, 225)),
        ..AxesSpec::default()
    };
    axes(&panel, &spec)?.apply_to(&mut panel);
    Ok(Scene { width_px, height_px, background: Rgba::WHITE, panels: vec![panel], font: Default::default() })
}

/// Success rate per family and planner: a bar each, with its Wilson 95 % interval.
pub fn success_scene(rows: &[Row], width_px: u32, height_px: u32) -> Result<Scene, RenderError> {
    let layout = Layout::for_height(height_px);
    let rect = layout.plot_rect((0.0, 0.0, width_px as f32, height_px as f32));
    let (families, planners) = present(rows);
    let mut panel = Panel::new(rect, (0.0, families.len().max(1) as f64, 0.0, 1.15));
    let width = 0.8 / planners.len().max(1) as f64;
    for (k, f) in families.iter().enumerate() {
        for (j, (p, color)) in planners.iter().enumerate() {
            let group: Vec<&Row> = rows.iter().filter(|r| r.family == *f && r.planner == *p).collect();
            let n = group.len() as u64;
            let s = group.iter().filter(|r| r.success).count() as u64;
            let rate = if n > 0 { s as f64 / n as f64 } else { 0.0 };
            let x0 = k as f64 + 0.1 + j as f64 * width;
            panel.items.push(bar(x0, x0 + 0.9 * width, rate, *color));
            let (lo, hi) = wilson(s, n);
            let mid = x0 + 0.45 * width;
            panel.items.push(line(vec![[mid, lo], [mid, hi]], layout.thin_px, Rgba::BLACK));
        }
    }
    labels(&mut panel, &families, &planners, &layout, 1.13);
    finish(panel, "success rate (bars: Wilson 95 %)", &layout, (width_px, height_px))
}

/// The quartiles of sorted `v` (`v` not empty).
fn quartiles(v: &[f64]) -> [f64; 5] {
    let at = |q: f64| {
        let x = q * (v.len() - 1) as f64;
        let (i, t) = (x.floor() as usize, x.fract());
        v[i] + (v[(i + 1).min(v.len() - 1)] - v[i]) * t
    };
    [v[0], at(0.25), at(0.5), at(0.75), v[v.len() - 1]]
}

/// Time to goal of the successful runs per family and planner: box (quartiles), median line,
/// whiskers to the extremes.
pub fn times_scene(rows: &[Row], width_px: u32, height_px: u32) -> Result<Scene, RenderError> {
    let layout = Layout::for_height(height_px);
    let rect = layout.plot_rect((0.0, 0.0, width_px as f32, height_px as f32));
    let (families, planners) = present(rows);
    let top = rows.iter().filter_map(|r| r.time_to_goal_s).fold(1.0_f64, f64::max) * 1.2;
    let mut panel = Panel::new(rect, (0.0, families.len().max(1) as f64, 0.0, top));
    let width = 0.8 / planners.len().max(1) as f64;
    for (k, f) in families.iter().enumerate() {
        for (j, (p, color)) in planners.iter().enumerate() {
            let mut times: Vec<f64> =
                rows.iter().filter(|r| r.family == *f && r.planner == *p).filter_map(|r| r.time_to_goal_s).collect();
            if times.is_empty() {
                continue;
            }
            times.sort_by(f64::total_cmp);
            let [min, q1, med, q3, max] = quartiles(&times);
            let x0 = k as f64 + 0.1 + j as f64 * width;
            let (x1, mid) = (x0 + 0.9 * width, x0 + 0.45 * width);
            panel.items.push(line(vec![[mid, min], [mid, q1]], layout.thin_px, *color));
            panel.items.push(line(vec![[mid, q3], [mid, max]], layout.thin_px, *color));
            panel.items.push(line(
                vec![[x0, q1], [x1, q1], [x1, q3], [x0, q3], [x0, q1]],
                layout.thin_px * 1.5,
                *color,
            ));
            panel.items.push(line(vec![[x0, med], [x1, med]], layout.thick_px, *color));
        }
    }
    labels(&mut panel, &families, &planners, &layout, 0.98 * top);
    finish(panel, "time to goal of the successful runs [s]", &layout, (width_px, height_px))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartiles_of_known_samples() {
        assert_eq!(quartiles(&[1.0, 2.0, 3.0, 4.0, 5.0]), [1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(quartiles(&[7.0]), [7.0; 5]);
        assert_eq!(quartiles(&[0.0, 10.0]), [0.0, 2.5, 5.0, 7.5, 10.0]);
    }
}
