//! Plain-data draw lists (scenes, panels, items) and the pure geometry helpers behind them.
mod axes;
mod clip;
mod color;
mod dash;
mod font;
mod item;
mod mapping;
mod scene;
mod ticks;

pub use axes::{axes, AxesItems, AxesSpec};
pub use clip::{band_polygon, clip_polygon_half_plane, half_plane_polygon};
pub use color::Rgba;
pub(crate) use dash::fit_dash_to_loop;
pub use dash::{dash_coverage, dash_signed_distance_px};
pub use font::FontFamily;
pub use item::{Anchor, HAlign, Item, MarkerKind, Stroke, TextPos, VAlign};
pub use mapping::{PixelRect, WorldToPixel};
pub use scene::{Panel, Scene};
pub use ticks::nice_ticks;
