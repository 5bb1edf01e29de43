//! Axis decorations for a panel: frame, nice ticks, tick labels and axis labels.
use crate::render::draw::ticks::{nice_step, tick_label};
use crate::render::draw::{nice_ticks, Anchor, HAlign, Item, Panel, PixelRect, Rgba, TextPos, VAlign, WorldToPixel};
use crate::render::RenderError;

/// How [`axes`] decorates a panel. Works for any unit (metres, m/s): labels carry the unit.
#[derive(Clone, Debug, PartialEq)]
pub struct AxesSpec {
    /// Label under the x axis, e.g. `x [m]`.
    pub x_label: String,
    /// Label above the y axis (top-left, horizontal), e.g. `v [m/s]`.
    pub y_label: String,
    /// At most this many ticks along x (0: none, for an axis of categories).
    pub max_ticks_x: usize,
    /// At most this many ticks along y.
    pub max_ticks_y: usize,
    /// Colour of the frame, ticks and labels.
    pub color: Rgba,
    /// Font size of tick labels in pixels (axis labels are 1.1 times this).
    pub font_px: f32,
    /// Tick length outside the frame in pixels.
    pub tick_len_px: f32,
    /// Width of frame and tick lines in pixels.
    pub line_width_px: f32,
    /// Colour of grid lines at the ticks, if any.
    pub grid: Option<Rgba>,
}

impl Default for AxesSpec {
    fn default() -> Self {
        AxesSpec {
            x_label: String::new(),
            y_label: String::new(),
            max_ticks_x: 7,
            max_ticks_y: 6,
            color: Rgba::rgb(40, 40, 40),
            font_px: 12.0,
            tick_len_px: 5.0,
            line_width_px: 1.0,
            grid: None,
        }
    }
}

/// What [`axes`] makes: grid lines to draw under the items, decorations to draw over them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AxesItems {
    /// Grid lines (inside the panel), to go first in `panel.items`.
    pub grid: Vec<Item>,
    /// Frame, ticks and labels, to go into `panel.decorations`.
    pub decorations: Vec<Item>,
}

impl AxesItems {
    /// Put the grid under the panel's items and the decorations after its decorations.
    pub fn apply_to(self, panel: &mut Panel) {
        let mut items = self.grid;
        items.append(&mut panel.items);
        panel.items = items;
        panel.decorations.extend(self.decorations);
    }
}

/// Snap a pixel coordinate to a pixel centre so that 1-pixel lines stay crisp.
fn snap_px(v: f64) -> f64 {
    (v - 0.5).round() + 0.5
}

/// Axis items for `panel`: a frame around `rect_px`, ticks at nice (1-2-5) values of the visible
/// world window, their labels, the axis labels, and optional grid lines (see [`AxesItems`]).
pub fn axes(panel: &Panel, spec: &AxesSpec) -> Result<AxesItems, RenderError> {
    let map = WorldToPixel::new(PixelRect::from_tuple(panel.rect_px), panel.world, panel.equal_aspect)?;
    let (x0, x1, y0, y1) = map.visible_world();
    let r = map.rect;
    let (left, top) = (snap_px(f64::from(r.x)), snap_px(f64::from(r.y)));
    let (right, bottom) = (snap_px(f64::from(r.x + r.w)), snap_px(f64::from(r.y + r.h)));
    let tick = f64::from(spec.tick_len_px);
    let line = |a: [f64; 2], b: [f64; 2], color: Rgba| Item::Line {
        points: vec![map.unmap(a), map.unmap(b)],
        width_px: spec.line_width_px,
        color,
        dash: None,
        closed: false,
    };
    let text = |px: [f64; 2], text: String, size_px: f32, anchor: Anchor| Item::Text {
        pos: TextPos::Px([px[0] as f32, px[1] as f32]),
        text,
        size_px,
        color: spec.color,
        anchor,
    };
    let mut items = Vec::new();
    let mut grid_items = Vec::new();
    let x_step = nice_step(x0, x1, spec.max_ticks_x).unwrap_or(1.0);
    let x_ticks = if spec.max_ticks_x == 0 { Vec::new() } else { nice_ticks(x0, x1, spec.max_ticks_x) };
    for x in x_ticks {
        let px = snap_px(map.map([x, y0])[0]);
        if let Some(grid) = spec.grid {
            grid_items.push(line([px, bottom], [px, top], grid));
        }
        items.push(line([px, bottom], [px, bottom + tick], spec.color));
        items.push(text(
            [px, bottom + tick + 2.0],
            tick_label(x, x_step),
            spec.font_px,
            Anchor { h: HAlign::Center, v: VAlign::Top },
        ));
    }
    let y_step = nice_step(y0, y1, spec.max_ticks_y).unwrap_or(1.0);
    for y in nice_ticks(y0, y1, spec.max_ticks_y) {
        let py = snap_px(map.map([x0, y])[1]);
        if let Some(grid) = spec.grid {
            grid_items.push(line([left, py], [right, py], grid));
        }
        items.push(line([left - tick, py], [left, py], spec.color));
        items.push(text(
            [left - tick - 3.0, py],
            tick_label(y, y_step),
            spec.font_px,
            Anchor { h: HAlign::Right, v: VAlign::Middle },
        ));
    }
    items.push(Item::Line {
        points: vec![
            map.unmap([left, bottom]),
            map.unmap([right, bottom]),
            map.unmap([right, top]),
            map.unmap([left, top]),
        ],
        width_px: spec.line_width_px,
        color: spec.color,
        dash: None,
        closed: true,
    });
    let label_px = spec.font_px * 1.1;
    if !spec.x_label.is_empty() {
        items.push(text(
            [0.5 * (left + right), bottom + tick + 4.0 + f64::from(spec.font_px) * 1.3],
            spec.x_label.clone(),
            label_px,
            Anchor { h: HAlign::Center, v: VAlign::Top },
        ));
    }
    if !spec.y_label.is_empty() {
        items.push(text(
            [left, top - 4.0],
            spec.y_label.clone(),
            label_px,
            Anchor { h: HAlign::Left, v: VAlign::Bottom },
        ));
    }
    Ok(AxesItems { grid: grid_items, decorations: items })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_label_every_tick() {
        let panel = Panel::new((50.0, 20.0, 200.0, 100.0), (0.0, 10.0, -1.0, 1.0));
        let items = axes(&panel, &AxesSpec::default()).unwrap();
        assert!(items.grid.is_empty(), "no grid asked for");
        let labels: Vec<&str> = items
            .decorations
            .iter()
            .filter_map(|i| match i {
                Item::Text { text, .. } => Some(text.as_str()),
                _ => None,
            })
            .collect();
        assert!(labels.contains(&"0") && labels.contains(&"10"), "x ends: {labels:?}");
        assert!(labels.contains(&"-1.0") && labels.contains(&"0.5"), "y ticks: {labels:?}");
    }
}
