//! The extra pictures of `bdmp figures`: two decision panels side by side (as the paper's
//! Fig. 8b), the speed of each robot against time with the Vmax line (Fig. 12a), and the
//! image size that fits a figure's world window.
use crate::frame::ViewBounds;
use crate::planner::DecisionRecord;
use crate::render::compose::{decision_panel, Layout, Palette};
use crate::render::draw::{
    axes, Anchor, AxesSpec, HAlign, Item, Panel, PixelRect, Rgba, Scene, TextPos, VAlign, WorldToPixel,
};
use crate::render::RenderError;

/// One robot's speed against time, as plain data.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedSeries {
    /// Robot name (the legend; its colour comes from the palette).
    pub name: String,
    /// `(time_s, speed_mps)`, in time order.
    pub samples: Vec<(f64, f64)>,
    /// Vmax, m/s (a dashed line).
    pub max_speed_mps: f64,
}

/// The two decision panels of `records` side by side, `width_px` x `height_px`.
pub fn decision_pair_scene(
    records: [&DecisionRecord; 2],
    palette: &Palette,
    width_px: u32,
    height_px: u32,
) -> Result<Scene, RenderError> {
    let layout = Layout::for_height(height_px);
    let half = (width_px / 2) as f32;
    let h = height_px as f32;
    let cells = [(0.0, 0.0, half, h), (half, 0.0, width_px as f32 - half, h)];
    let panels = records
        .iter()
        .zip(cells)
        .map(|(record, cell)| decision_panel(record, palette, &layout, layout.plot_rect(cell)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Scene { width_px, height_px, background: Rgba::WHITE, panels, font: Default::default() })
}

/// Speed against time of every series (one colour per robot from `palette`, with a legend)
/// and a dashed line at each Vmax; axes in s and m/s. `title` goes above the plot.
pub fn speed_scene(
    series: &[SpeedSeries],
    palette: &Palette,
    title: &str,
    width_px: u32,
    height_px: u32,
) -> Result<Scene, RenderError> {
    let layout = Layout::for_height(height_px);
    let rect = layout.plot_rect((0.0, 0.0, width_px as f32, height_px as f32));
    let t_end = series.iter().flat_map(|s| s.samples.iter().map(|p| p.0)).fold(0.0_f64, f64::max).max(1e-3);
    let top = series
        .iter()
        .flat_map(|s| s.samples.iter().map(|p| p.1).chain([s.max_speed_mps]))
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max)
        .max(1e-3)
        * 1.15;
    let mut panel = Panel::new(rect, (0.0, t_end, 0.0, top));
    let mut vmax_drawn: Vec<f64> = Vec::new();
    for s in series {
        let v = s.max_speed_mps;
        if v.is_finite() && !vmax_drawn.iter().any(|d| (d - v).abs() < 1e-9) {
            vmax_drawn.push(v);
            panel.items.push(Item::Line {
                points: vec![[0.0, v], [t_end, v]],
                width_px: layout.thin_px,
                color: Rgba::BLACK,
                dash: Some([7.0, 4.0]),
                closed: false,
            });
            panel.decorations.push(Item::Text {
                pos: TextPos::World([t_end, v]),
                text: format!("Vmax = {v} m/s "),
                size_px: layout.font_px * 0.85,
                color: Rgba::BLACK,
                anchor: Anchor { h: HAlign::Right, v: VAlign::Bottom },
            });
        }
    }
    for s in series {
        panel.items.push(Item::Line {
            points: s.samples.iter().map(|&(t, v)| [t, v]).collect(),
            width_px: layout.thick_px,
            color: palette.color(&s.name),
            dash: None,
            closed: false,
        });
    }
    // Legend: top left inside the plot, one short line and name per robot.
    let map = WorldToPixel::new(PixelRect::from_tuple(rect), panel.world, false)?;
    let (x, y, _, _) = rect;
    let row = 1.4 * f64::from(layout.font_px);
    for (k, s) in series.iter().enumerate() {
        let py = f64::from(y) + 0.5 * row + 4.0 + k as f64 * row;
        let px = f64::from(x) + 10.0;
        panel.decorations.push(Item::Line {
            points: vec![map.unmap([px, py]), map.unmap([px + 24.0, py])],
            width_px: layout.thick_px,
            color: palette.color(&s.name),
            dash: None,
            closed: false,
        });
        panel.decorations.push(Item::Text {
            pos: TextPos::Px([(px + 30.0) as f32, py as f32]),
            text: s.name.clone(),
            size_px: layout.font_px,
            color: Rgba::BLACK,
            anchor: Anchor { h: HAlign::Left, v: VAlign::Middle },
        });
    }
    panel.decorations.push(Item::Text {
        pos: TextPos::Px([x + rect.2, y - 4.0 - 1.25 * layout.font_px]),
        text: title.to_string(),
        size_px: layout.font_px,
        color: Rgba::BLACK,
        anchor: Anchor { h: HAlign::Right, v: VAlign::Bottom },
    });
    let spec = AxesSpec {
        x_label: "t [s]".to_string(),
        y_label: "|v| [m/s]".to_string(),
        font_px: layout.font_px,
        color: Rgba::BLACK,
        grid: Some(Rgba::rgb(225, 225, 225)),
        ..AxesSpec::default()
    };
    axes(&panel, &spec)?.apply_to(&mut panel);
    Ok(Scene { width_px, height_px, background: Rgba::WHITE, panels: vec![panel], font: Default::default() })
}

/// An image size `width_px` wide whose plot fits `view` at equal aspect, the height kept
/// within `[min_h, max_h]` (and even, for video encoders).
pub fn figure_size(view: ViewBounds, width_px: u32, min_h: u32, max_h: u32) -> (u32, u32) {
    let (x0, x1, y0, y1) = view;
    let aspect = if x1 > x0 && y1 > y0 { (y1 - y0) / (x1 - x0) } else { 0.5 };
    let mut h = min_h.max(1);
    // The margins depend on the height (the font scales with it): settle in a few steps.
    for _ in 0..4 {
        let layout = Layout::for_height(h);
        let plot_w = width_px as f32 - layout.margin_left_px - layout.margin_right_px;
        let want = plot_w as f64 * aspect + f64::from(layout.margin_top_px + layout.margin_bottom_px);
        h = (want.round() as u32).clamp(min_h, max_h);
    }
    (width_px, h + h % 2)
}
