//! A whole picture: image size, background and panels of items.
use crate::render::draw::{FontFamily, Item, Rgba};

/// One picture to render: its size in pixels, a background colour and panels drawn in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Image width in pixels (1..=8192).
    pub width_px: u32,
    /// Image height in pixels (1..=8192).
    pub height_px: u32,
    /// Colour the whole image is cleared to.
    pub background: Rgba,
    /// Panels, drawn in order (later panels on top).
    pub panels: Vec<Panel>,
    /// The font of every text item (a bundled family).
    pub font: FontFamily,
}

/// A rectangle of the image showing a world window, with y pointing up.
///
/// `items` are clipped to `rect_px`; `decorations` (axes, tick labels, titles) are clipped only
/// to the image, so they may lie outside `rect_px`. Both use the same world-to-pixel mapping.
/// Shapes are drawn in list order; all text of the scene is drawn last, on top of every shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Pixel rectangle `(x, y, w, h)` of the plotting area; `(x, y)` is its top-left corner.
    pub rect_px: (f32, f32, f32, f32),
    /// World window `(xmin, xmax, ymin, ymax)` mapped onto `rect_px`, y up.
    pub world: (f64, f64, f64, f64),
    /// Keep one world unit the same number of pixels along x and y, letterboxing (centring the
    /// world window and showing more world along one axis) instead of stretching.
    pub equal_aspect: bool,
    /// Fill colour of `rect_px` drawn before the items, if any.
    pub background: Option<Rgba>,
    /// Items clipped to `rect_px`.
    pub items: Vec<Item>,
    /// Items clipped only to the image (axes and their labels).
    pub decorations: Vec<Item>,
}

impl Panel {
    /// An empty panel showing `world` in `rect_px`, stretched (no equal aspect), no background.
    pub fn new(rect_px: (f32, f32, f32, f32), world: (f64, f64, f64, f64)) -> Panel {
        Panel { rect_px, world, equal_aspect: false, background: None, items: Vec::new(), decorations: Vec::new() }
    }
}
