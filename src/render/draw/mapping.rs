//! The affine map from a panel's world window (y up) to image pixels (y down).
use crate::render::RenderError;

/// A pixel rectangle: top-left corner `(x, y)`, width and height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelRect {
    /// Left edge, pixels.
    pub x: f32,
    /// Top edge, pixels.
    pub y: f32,
    /// Width, pixels.
    pub w: f32,
    /// Height, pixels.
    pub h: f32,
}

impl PixelRect {
    /// The rectangle from a `(x, y, w, h)` tuple.
    pub fn from_tuple(rect_px: (f32, f32, f32, f32)) -> PixelRect {
        PixelRect { x: rect_px.0, y: rect_px.1, w: rect_px.2, h: rect_px.3 }
    }
}

/// `px = offset + scale * world`, with the y scale negative so that world y points up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldToPixel {
    /// Pixels per world unit along x.
    pub px_per_unit_x: f64,
    /// Pixels per world unit along y (positive; the sign flip is applied in [`Self::map`]).
    pub px_per_unit_y: f64,
    /// Pixel x of world x = 0.
    pub origin_px_x: f64,
    /// Pixel y of world y = 0.
    pub origin_px_y: f64,
    /// The pixel rectangle the window maps onto.
    pub rect: PixelRect,
}

impl WorldToPixel {
    /// The map of `world = (xmin, xmax, ymin, ymax)` onto `rect`; with `equal_aspect` the smaller
    /// scale is used on both axes and the window is centred (letterboxed).
    pub fn new(rect: PixelRect, world: (f64, f64, f64, f64), equal_aspect: bool) -> Result<WorldToPixel, RenderError> {
        let (xmin, xmax, ymin, ymax) = world;
        let finite = [xmin, xmax, ymin, ymax].iter().all(|v| v.is_finite())
            && [rect.x, rect.y, rect.w, rect.h].iter().all(|v| v.is_finite());
        if !finite || xmax <= xmin || ymax <= ymin {
            return Err(RenderError::invalid(
                "panel world window",
                format!("world window ({xmin}, {xmax}, {ymin}, {ymax}) is empty or not finite"),
                "give (xmin, xmax, ymin, ymax) with xmin < xmax and ymin < ymax, all finite",
            ));
        }
        if rect.w <= 0.0 || rect.h <= 0.0 {
            return Err(RenderError::invalid(
                "panel rect_px",
                format!("pixel rectangle {rect:?} has zero or negative size"),
                "give a rect_px with positive width and height",
            ));
        }
        let (w, h) = (f64::from(rect.w), f64::from(rect.h));
        let mut sx = w / (xmax - xmin);
        let mut sy = h / (ymax - ymin);
        if equal_aspect {
            let s = sx.min(sy);
            sx = s;
            sy = s;
        }
        // Centre the window in the rectangle (a no-op without equal aspect).
        let cx = 0.5 * (xmin + xmax);
        let cy = 0.5 * (ymin + ymax);
        let rect_cx = f64::from(rect.x) + 0.5 * w;
        let rect_cy = f64::from(rect.y) + 0.5 * h;
        Ok(WorldToPixel {
            px_per_unit_x: sx,
            px_per_unit_y: sy,
            origin_px_x: rect_cx - sx * cx,
            origin_px_y: rect_cy + sy * cy,
            rect,
        })
    }

    /// Pixel position of a world point.
    pub fn map(&self, p: [f64; 2]) -> [f64; 2] {
        [self.origin_px_x + self.px_per_unit_x * p[0], self.origin_px_y - self.px_per_unit_y * p[1]]
    }

    /// Pixel position of a world point, as `f32` for the GPU.
    pub fn map_f32(&self, p: [f64; 2]) -> [f32; 2] {
        let q = self.map(p);
        [q[0] as f32, q[1] as f32]
    }

    /// World point of a pixel position.
    pub fn unmap(&self, px: [f64; 2]) -> [f64; 2] {
        [(px[0] - self.origin_px_x) / self.px_per_unit_x, (self.origin_px_y - px[1]) / self.px_per_unit_y]
    }

    /// Whether both axes have the same scale (circles stay circles).
    pub fn is_isotropic(&self) -> bool {
        (self.px_per_unit_x - self.px_per_unit_y).abs() <= 1e-9 * self.px_per_unit_x.abs()
    }

    /// The world rectangle visible in the pixel rectangle, `(xmin, xmax, ymin, ymax)` (larger
    /// than the requested window along one axis when letterboxed).
    pub fn visible_world(&self) -> (f64, f64, f64, f64) {
        let r = self.rect;
        let top_left = self.unmap([f64::from(r.x), f64::from(r.y)]);
        let bottom_right = self.unmap([f64::from(r.x + r.w), f64::from(r.y + r.h)]);
        (top_left[0], bottom_right[0], bottom_right[1], top_left[1])
    }

    /// The four corners of [`Self::visible_world`], counter-clockwise from bottom-left.
    pub fn visible_world_corners(&self) -> [[f64; 2]; 4] {
        let (x0, x1, y0, y1) = self.visible_world();
        [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x: f32, y: f32, w: f32, h: f32) -> PixelRect {
        PixelRect { x, y, w, h }
    }

    #[test]
    fn corners_map_to_rect_corners_with_y_up() {
        let m = WorldToPixel::new(rect(10.0, 20.0, 200.0, 100.0), (0.0, 4.0, -1.0, 1.0), false).unwrap();
        assert_eq!(m.map([0.0, -1.0]), [10.0, 120.0], "bottom-left world is bottom-left px");
        assert_eq!(m.map([4.0, 1.0]), [210.0, 20.0], "top-right world is top-right px");
        let back = m.unmap(m.map([1.5, 0.25]));
        assert!((back[0] - 1.5).abs() < 1e-12 && (back[1] - 0.25).abs() < 1e-12, "round trip");
    }

    #[test]
    fn equal_aspect_letterboxes_and_centres() {
        // 2x1 world window into a square rect: x fills, y is centred with extra world shown.
        let m = WorldToPixel::new(rect(0.0, 0.0, 100.0, 100.0), (0.0, 2.0, 0.0, 1.0), true).unwrap();
        assert!(m.is_isotropic(), "equal aspect gives one scale");
        assert_eq!(m.px_per_unit_x, 50.0, "limited by x");
        assert_eq!(m.map([1.0, 0.5]), [50.0, 50.0], "window centre at rect centre");
        let (x0, x1, y0, y1) = m.visible_world();
        assert!((x0 - 0.0).abs() < 1e-12 && (x1 - 2.0).abs() < 1e-12, "x fully visible");
        assert!((y0 + 0.5).abs() < 1e-12 && (y1 - 1.5).abs() < 1e-12, "y letterboxed");
    }

    #[test]
    fn empty_window_or_rect_is_an_error() {
        assert!(WorldToPixel::new(rect(0.0, 0.0, 10.0, 10.0), (1.0, 1.0, 0.0, 1.0), false).is_err());
        assert!(WorldToPixel::new(rect(0.0, 0.0, 0.0, 10.0), (0.0, 1.0, 0.0, 1.0), false).is_err());
        assert!(WorldToPixel::new(rect(0.0, 0.0, 10.0, 10.0), (0.0, f64::NAN, 0.0, 1.0), false).is_err());
    }
}
