//! True obstacle shapes in local coordinates: disc, simple polygon (convex or not), polyline.

use crate::geometry::{closest_point_on_segment, distance_to_segment};
use crate::Vec2;

/// A shape relative to its origin.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A disc about the origin.
    Circle {
        /// Radius, m.
        radius_m: f64,
    },
    /// A closed simple polygon, solid.
    Polygon(Vec<Vec2>),
    /// An open chain of segments.
    Polyline(Vec<Vec2>),
}

impl Shape {
    /// The boundary segments, placed at `origin` (empty for a disc).
    pub fn segments(&self, origin: Vec2) -> Vec<(Vec2, Vec2)> {
        self.each_segment(origin).collect()
    }

    /// The boundary segments, placed at `origin`, one by one (none for a disc).
    pub fn each_segment(&self, origin: Vec2) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        let (points, closed): (&[Vec2], bool) = match self {
            Shape::Circle { .. } => (&[], false),
            Shape::Polygon(p) => (p, true),
            Shape::Polyline(p) => (p, false),
        };
        let n = points.len();
        let count = if closed { n } else { n.saturating_sub(1) };
        (0..count).map(move |i| (origin + points[i], origin + points[(i + 1) % n]))
    }

    /// Whether `point` is inside the solid shape placed at `origin` (never for a polyline).
    pub fn contains(&self, origin: Vec2, point: Vec2) -> bool {
        let q = point - origin;
        match self {
            Shape::Circle { radius_m } => q.length() < *radius_m,
            Shape::Polygon(p) => winding_contains(p, q),
            Shape::Polyline(_) => false,
        }
    }

    /// Signed distance from `point` to the shape placed at `origin`: negative inside a solid.
    pub fn signed_distance(&self, origin: Vec2, point: Vec2) -> f64 {
        match self {
            Shape::Circle { radius_m } => (point - origin).length() - radius_m,
            _ => {
                let d = self.boundary_distance(origin, point);
                if self.contains(origin, point) {
                    -d
                } else {
                    d
                }
            }
        }
    }

    /// Distance from `point` to the boundary of the shape placed at `origin`.
    pub fn boundary_distance(&self, origin: Vec2, point: Vec2) -> f64 {
        match self {
            Shape::Circle { radius_m } => ((point - origin).length() - radius_m).abs(),
            _ => self
                .segments(origin)
                .iter()
                .map(|(a, b)| distance_to_segment(point, *a, *b))
                .fold(f64::INFINITY, f64::min),
        }
    }

    /// The boundary point nearest to `point`.
    pub fn nearest_boundary_point(&self, origin: Vec2, point: Vec2) -> Vec2 {
        match self {
            Shape::Circle { radius_m } => origin + (point - origin).normalize_or(Vec2::X) * *radius_m,
            _ => {
                let mut best = (f64::INFINITY, origin);
                for (a, b) in self.segments(origin) {
                    let c = closest_point_on_segment(point, a, b);
                    let d = (c - point).length_squared();
                    if d < best.0 {
                        best = (d, c);
                    }
                }
                best.1
            }
        }
    }

    /// Axis-aligned bounds `(min, max)` of the shape placed at `origin`.
    pub fn bounds(&self, origin: Vec2) -> (Vec2, Vec2) {
        match self {
            Shape::Circle { radius_m } => (origin - Vec2::splat(*radius_m), origin + Vec2::splat(*radius_m)),
            Shape::Polygon(p) | Shape::Polyline(p) => {
                let mut lo = Vec2::splat(f64::INFINITY);
                let mut hi = Vec2::splat(f64::NEG_INFINITY);
                for v in p {
                    lo = lo.min(origin + *v);
                    hi = hi.max(origin + *v);
                }
                (lo, hi)
            }
        }
    }
}

/// Point in polygon by the winding number (exact for non-convex simple polygons).
fn winding_contains(poly: &[Vec2], q: Vec2) -> bool {
    let mut winding = 0i32;
    for i in 0..poly.len() {
        let a = poly[i];
        let b = poly[(i + 1) % poly.len()];
        let side = (b - a).perp_dot(q - a);
        if a.y <= q.y {
            if b.y > q.y && side > 0.0 {
                winding += 1;
            }
        } else if b.y <= q.y && side < 0.0 {
            winding -= 1;
        }
    }
    winding != 0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_shape() -> Shape {
        Shape::Polygon(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ])
    }

    #[test]
    fn non_convex_polygon_containment() {
        let s = l_shape();
        assert!(s.contains(Vec2::ZERO, Vec2::new(0.5, 1.5)), "inside the upper arm");
        assert!(!s.contains(Vec2::ZERO, Vec2::new(1.5, 1.5)), "in the notch");
        assert!((s.signed_distance(Vec2::ZERO, Vec2::new(1.5, 1.5)) - 0.5).abs() < 1e-12, "notch distance");
        assert!((s.signed_distance(Vec2::ZERO, Vec2::new(0.5, 0.25)) + 0.25).abs() < 1e-12, "inside is negative");
    }

    #[test]
    fn circle_signed_distance() {
        let s = Shape::Circle { radius_m: 1.0 };
        assert!((s.signed_distance(Vec2::new(1.0, 1.0), Vec2::new(4.0, 5.0)) - 4.0).abs() < 1e-12, "3-4-5");
    }
}
