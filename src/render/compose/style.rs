//! The paper style of a scenario's `[render]` table (font family, font size in pt, line
//! widths, colour or grey, figure size in cm at a DPI), applied to the scenes of the figures.
//! The default style changes nothing: the figures stay exactly as without it.
use crate::render::compose::Layout;
use crate::render::draw::{FontFamily, Item, Rgba, Scene, Stroke};
use crate::scenario::RenderSpec;

/// Colour or grey-scale figures.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PaletteKind {
    /// The colours as composed.
    #[default]
    Colour,
    /// Every colour as its grey level (luma of the sRGB bytes, ITU-R BT.601), alpha kept.
    Grey,
}

/// How the figures are drawn for a paper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureStyle {
    /// The font of every text.
    pub font: FontFamily,
    /// Label font size, pt at [`Self::dpi`]; `None`: from the image height (as by default).
    pub font_size_pt: Option<f64>,
    /// Every line width times this.
    pub line_width_scale: f64,
    /// Colour or grey.
    pub palette: PaletteKind,
    /// Figure size `[width, height]` in cm; `None`: the program's pixel sizes.
    pub size_cm: Option<[f64; 2]>,
    /// Pixels per inch for `size_cm` and `font_size_pt`.
    pub dpi: f64,
}

impl Default for FigureStyle {
    fn default() -> Self {
        FigureStyle {
            font: FontFamily::Sans,
            font_size_pt: None,
            line_width_scale: 1.0,
            palette: PaletteKind::Colour,
            size_cm: None,
            dpi: 96.0,
        }
    }
}

/// The grey level of `c` (alpha kept).
fn grey(c: Rgba) -> Rgba {
    let [r, g, b, a] = c.0.map(f64::from);
    let y = (0.299 * r + 0.587 * g + 0.114 * b).round().clamp(0.0, 255.0) as u8;
    Rgba::new(y, y, y, a as u8)
}

impl FigureStyle {
    /// The style of a scenario's `[render]` table (validated when the scenario was loaded; an
    /// unknown font or palette falls back to the default).
    pub fn from_render(spec: &RenderSpec) -> FigureStyle {
        FigureStyle {
            font: FontFamily::parse(&spec.font).unwrap_or_default(),
            font_size_pt: spec.font_size_pt,
            line_width_scale: spec.line_width_scale,
            palette: if spec.palette == "grey" { PaletteKind::Grey } else { PaletteKind::Colour },
            size_cm: spec.figure_size_cm,
            dpi: spec.dpi,
        }
    }

    /// The pixel size of a figure: `size_cm` at `dpi`, else `default_px`.
    pub fn size_px(&self, default_px: (u32, u32)) -> (u32, u32) {
        match self.size_cm {
            Some([w, h]) => {
                let px = |cm: f64| (cm / 2.54 * self.dpi).round().clamp(1.0, 8192.0) as u32;
                (px(w), px(h))
            }
            None => default_px,
        }
    }

    /// The label font size in pixels `font_size_pt` asks for, if it does.
    pub fn font_px(&self) -> Option<f32> {
        self.font_size_pt.map(|pt| (pt / 72.0 * self.dpi) as f32)
    }

    /// The layout of an image `height_px` tall: [`Layout::for_height`], with the margins made
    /// for `font_size_pt` when it is given.
    pub fn layout(&self, height_px: u32) -> Layout {
        let layout = Layout::for_height(height_px);
        match self.font_px() {
            Some(font_px) => layout.with_font_px(font_px),
            None => layout,
        }
    }

    /// Applies the font family, the line width scale and the palette to `scene`, and scales
    /// its text to `font_size_pt` (relative to [`Layout::for_height`]'s label size) unless the
    /// scene was composed with [`Self::layout`] (`text_sized`).
    pub fn apply(&self, scene: &mut Scene, text_sized: bool) {
        scene.font = self.font;
        let text_scale = match (self.font_px(), text_sized) {
            (Some(px), false) => px / Layout::for_height(scene.height_px).font_px,
            _ => 1.0,
        };
        let (lines, palette) = (self.line_width_scale as f32, self.palette);
        if text_scale == 1.0 && lines == 1.0 && palette == PaletteKind::Colour {
            return;
        }
        let color = |c: &mut Rgba| {
            if palette == PaletteKind::Grey {
                *c = grey(*c);
            }
        };
        let stroke = |s: &mut Option<Stroke>| {
            if let Some(s) = s {
                s.width_px *= lines;
                color(&mut s.color);
            }
        };
        color(&mut scene.background);
        for panel in &mut scene.panels {
            if let Some(c) = panel.background.as_mut() {
                color(c);
            }
            for item in panel.items.iter_mut().chain(panel.decorations.iter_mut()) {
                match item {
                    Item::Line { width_px, color: c, .. } | Item::Arrow { width_px, color: c, .. } => {
                        *width_px *= lines;
                        color(c);
                    }
                    Item::Hatch { width_px, color: c, .. } => {
                        *width_px *= lines;
                        color(c);
                    }
                    Item::Disc { fill, stroke: s, .. } | Item::Polygon { fill, stroke: s, .. } => {
                        if let Some(c) = fill.as_mut() {
                            color(c);
                        }
                        stroke(s);
                    }
                    Item::HalfPlane { color: c, .. } | Item::Band { color: c, .. } | Item::Marker { color: c, .. } => {
                        color(c)
                    }
                    Item::Text { size_px, color: c, .. } => {
                        *size_px *= text_scale;
                        color(c);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::draw::Panel;

    fn scene() -> Scene {
        let mut panel = Panel::new((0.0, 0.0, 100.0, 100.0), (0.0, 1.0, 0.0, 1.0));
        panel.items.push(Item::Line {
            points: vec![[0.0, 0.0], [1.0, 1.0]],
            width_px: 1.5,
            color: Rgba::rgb(255, 0, 0),
            dash: None,
            closed: false,
        });
        Scene { width_px: 100, height_px: 100, background: Rgba::WHITE, panels: vec![panel], font: FontFamily::Sans }
    }

    #[test]
    fn the_default_style_changes_nothing() {
        let mut s = scene();
        FigureStyle::default().apply(&mut s, false);
        assert_eq!(s, scene());
        assert_eq!(FigureStyle::from_render(&RenderSpec::default()), FigureStyle::default());
        assert_eq!(FigureStyle::default().size_px((1200, 600)), (1200, 600));
    }

    #[test]
    fn grey_and_wider_lines_and_cm_sizes() {
        let style = FigureStyle {
            palette: PaletteKind::Grey,
            line_width_scale: 2.0,
            size_cm: Some([8.5, 6.0]),
            dpi: 300.0,
            font: FontFamily::Serif,
            ..FigureStyle::default()
        };
        let mut s = scene();
        style.apply(&mut s, false);
        assert_eq!(s.font, FontFamily::Serif);
        let Item::Line { width_px, color, .. } = &s.panels[0].items[0] else { panic!("a line") };
        assert_eq!((*width_px, *color), (3.0, Rgba::rgb(76, 76, 76)));
        assert_eq!(style.size_px((1, 1)), (1004, 709));
    }
}
