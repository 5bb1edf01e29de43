//! The kinds of things a panel can draw, in world coordinates unless a name says `_px`.
use crate::render::draw::Rgba;

/// An outline: colour, width in pixels and an optional dash pattern.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    /// Outline colour.
    pub color: Rgba,
    /// Outline width in pixels.
    pub width_px: f32,
    /// Dash pattern `[on_px, off_px]`, continuous along the outline's arc length.
    pub dash: Option<[f32; 2]>,
}

impl Stroke {
    /// A solid outline.
    pub fn solid(color: Rgba, width_px: f32) -> Stroke {
        Stroke { color, width_px, dash: None }
    }

    /// A dashed outline with `on_px` drawn, `off_px` skipped.
    pub fn dashed(color: Rgba, width_px: f32, on_px: f32, off_px: f32) -> Stroke {
        Stroke { color, width_px, dash: Some([on_px, off_px]) }
    }
}

/// Marker shapes, drawn centred on a world point at a fixed pixel size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkerKind {
    /// Filled circle of diameter `size_px`.
    Dot,
    /// Filled five-pointed star of outer diameter `size_px`.
    Star,
    /// Diagonal cross `x`.
    Cross,
    /// Upright cross `+`.
    Plus,
    /// Filled square of side `size_px`.
    Square,
}

/// Horizontal placement of text relative to its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HAlign {
    /// The point is at the left edge of the text.
    Left,
    /// The point is at the horizontal centre.
    Center,
    /// The point is at the right edge.
    Right,
}

/// Vertical placement of text relative to its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VAlign {
    /// The point is at the top of the text box.
    Top,
    /// The point is at the vertical middle.
    Middle,
    /// The point is at the bottom of the text box.
    Bottom,
}

/// Which point of the text box sits on the text position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Anchor {
    /// Horizontal placement.
    pub h: HAlign,
    /// Vertical placement.
    pub v: VAlign,
}

impl Anchor {
    /// Top-left corner at the position.
    pub const TOP_LEFT: Anchor = Anchor { h: HAlign::Left, v: VAlign::Top };
    /// Centre at the position.
    pub const CENTER: Anchor = Anchor { h: HAlign::Center, v: VAlign::Middle };
}

/// Where text is placed: a world point of the panel or an image pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TextPos {
    /// A world point, mapped by the panel.
    World([f64; 2]),
    /// An image pixel `(x, y)`, y down from the top-left corner.
    Px([f32; 2]),
}

/// One thing to draw. Coordinates are world units of the panel unless the name ends in `_px`.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A polyline (closed: back to its first point), optionally dashed along its arc length.
    Line {
        /// Vertices in world units.
        points: Vec<[f64; 2]>,
        /// Line width in pixels.
        width_px: f32,
        /// Line colour.
        color: Rgba,
        /// Dash pattern `[on_px, off_px]`.
        dash: Option<[f32; 2]>,
        /// Join the last point back to the first.
        closed: bool,
    },
    /// A straight arrow with a triangular head at `to`.
    Arrow {
        /// Tail, world units.
        from: [f64; 2],
        /// Tip, world units.
        to: [f64; 2],
        /// Shaft width in pixels.
        width_px: f32,
        /// Head length in pixels (its width is 0.7 of this).
        head_px: f32,
        /// Colour.
        color: Rgba,
    },
    /// A circle of world radius: filled, outlined (a ring), or both; the outline may be dashed.
    Disc {
        /// Centre, world units.
        center: [f64; 2],
        /// Radius, world units.
        radius: f64,
        /// Fill colour.
        fill: Option<Rgba>,
        /// Outline, centred on the radius.
        stroke: Option<Stroke>,
    },
    /// A simple polygon (convex or not), filled and/or outlined.
    Polygon {
        /// Vertices in world units, not repeating the first.
        points: Vec<[f64; 2]>,
        /// Fill colour (non-zero winding).
        fill: Option<Rgba>,
        /// Outline.
        stroke: Option<Stroke>,
    },
    /// All points `p` with `normal · p <= offset`, clipped to the panel.
    HalfPlane {
        /// Outward normal (any length).
        normal: [f64; 2],
        /// Offset in the units of `normal · p`.
        offset: f64,
        /// Fill colour.
        color: Rgba,
    },
    /// All points `p` with `lo < normal · p < hi`, clipped to the panel.
    Band {
        /// Normal (any length).
        normal: [f64; 2],
        /// Lower bound of `normal · p`.
        lo: f64,
        /// Upper bound of `normal · p`.
        hi: f64,
        /// Fill colour.
        color: Rgba,
    },
    /// A simple polygon (convex or not) filled with diagonal stripes (hatching), drawn in one
    /// pass of the fill pipeline: the stripes are anti-aliased, the polygon's edges are not.
    Hatch {
        /// Vertices in world units, not repeating the first.
        points: Vec<[f64; 2]>,
        /// Distance between stripes, pixels (perpendicular to them).
        spacing_px: f32,
        /// Stripe width, pixels.
        width_px: f32,
        /// Stripe colour.
        color: Rgba,
    },
    /// A marker of fixed pixel size at a world point.
    Marker {
        /// Centre, world units.
        pos: [f64; 2],
        /// Shape.
        kind: MarkerKind,
        /// Size in pixels (diameter, side or arm length).
        size_px: f32,
        /// Colour.
        color: Rgba,
    },
    /// A line of text (DejaVu Sans) at a point; `\n` starts a new line.
    Text {
        /// Where.
        pos: TextPos,
        /// What.
        text: String,
        /// Font size in pixels.
        size_px: f32,
        /// Colour.
        color: Rgba,
        /// Which point of the text box sits at `pos`.
        anchor: Anchor,
    },
}

impl Item {
    /// A short name of the item's kind, used in error messages.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Item::Line { .. } => "Line",
            Item::Arrow { .. } => "Arrow",
            Item::Disc { .. } => "Disc",
            Item::Polygon { .. } => "Polygon",
            Item::HalfPlane { .. } => "HalfPlane",
            Item::Band { .. } => "Band",
            Item::Hatch { .. } => "Hatch",
            Item::Marker { .. } => "Marker",
            Item::Text { .. } => "Text",
        }
    }
}
