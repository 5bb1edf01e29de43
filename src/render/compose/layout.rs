//! Sizes that scale with the image: font, margins, line widths.

/// Font and margin sizes for an image of a given height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// Tick-label font size, px.
    pub font_px: f32,
    /// Space left of a panel (tick labels), px.
    pub margin_left_px: f32,
    /// Space right of a panel, px.
    pub margin_right_px: f32,
    /// Space above a panel (title, y label), px.
    pub margin_top_px: f32,
    /// Space below a panel (tick labels, x label), px.
    pub margin_bottom_px: f32,
    /// Width of thin lines, px.
    pub thin_px: f32,
    /// Width of emphasised lines, px.
    pub thick_px: f32,
}

impl Layout {
    /// The layout for an image `height_px` tall (fonts 9 to 18 px: 14 px at 800 px).
    pub fn for_height(height_px: u32) -> Layout {
        let font_px = (height_px as f32 / 800.0 * 14.0).clamp(9.0, 18.0);
        let thick_px = if height_px >= 600 { 2.0 } else { 1.5 };
        Layout { thick_px, ..Layout::with_font(font_px) }
    }

    /// This layout with labels `font_px` tall and the margins made for them.
    pub fn with_font_px(self, font_px: f32) -> Layout {
        Layout { thin_px: self.thin_px, thick_px: self.thick_px, ..Layout::with_font(font_px) }
    }

    fn with_font(font_px: f32) -> Layout {
        Layout {
            font_px,
            margin_left_px: (4.2 * font_px).round(),
            margin_right_px: (1.2 * font_px).round(),
            margin_top_px: (3.2 * font_px).round(),
            margin_bottom_px: (3.4 * font_px).round(),
            thin_px: 1.0,
            thick_px: 2.0,
        }
    }

    /// The plotting rectangle `(x, y, w, h)` inside the cell `(x, y, w, h)` after the margins.
    pub fn plot_rect(&self, cell: (f32, f32, f32, f32)) -> (f32, f32, f32, f32) {
        let (x, y, w, h) = cell;
        (
            (x + self.margin_left_px).round(),
            (y + self.margin_top_px).round(),
            (w - self.margin_left_px - self.margin_right_px).max(1.0).round(),
            (h - self.margin_top_px - self.margin_bottom_px).max(1.0).round(),
        )
    }
}
