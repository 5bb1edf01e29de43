//! Clipping convex polygons by half-planes: the fill polygons of `HalfPlane` and `Band` items.

/// The part of `polygon` where `normal · p <= offset` (Sutherland-Hodgman with one plane).
/// Convex in, convex out; vertices keep their order.
pub fn clip_polygon_half_plane(polygon: &[[f64; 2]], normal: [f64; 2], offset: f64) -> Vec<[f64; 2]> {
    let side = |p: [f64; 2]| normal[0] * p[0] + normal[1] * p[1] - offset;
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for (i, &current) in polygon.iter().enumerate() {
        let previous = polygon[(i + polygon.len() - 1) % polygon.len()];
        let (d_prev, d_cur) = (side(previous), side(current));
        if (d_prev <= 0.0) != (d_cur <= 0.0) {
            let t = d_prev / (d_prev - d_cur);
            out.push([previous[0] + t * (current[0] - previous[0]), previous[1] + t * (current[1] - previous[1])]);
        }
        if d_cur <= 0.0 {
            out.push(current);
        }
    }
    // A vertex exactly on the plane is pushed twice (kept, then as an intersection).
    out.dedup_by(|a, b| (a[0] - b[0]).abs() <= 1e-12 && (a[1] - b[1]).abs() <= 1e-12);
    if out.len() > 1 {
        let (first, last) = (out[0], out[out.len() - 1]);
        if (first[0] - last[0]).abs() <= 1e-12 && (first[1] - last[1]).abs() <= 1e-12 {
            out.pop();
        }
    }
    if out.len() < 3 {
        out.clear();
    }
    out
}

/// The part of the convex `window` (e.g. a panel's visible world rectangle) where
/// `normal · p <= offset`.
pub fn half_plane_polygon(window: &[[f64; 2]], normal: [f64; 2], offset: f64) -> Vec<[f64; 2]> {
    clip_polygon_half_plane(window, normal, offset)
}

/// The part of the convex `window` where `lo <= normal · p <= hi`.
pub fn band_polygon(window: &[[f64; 2]], normal: [f64; 2], lo: f64, hi: f64) -> Vec<[f64; 2]> {
    let below_hi = clip_polygon_half_plane(window, normal, hi);
    clip_polygon_half_plane(&below_hi, [-normal[0], -normal[1]], -lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

    fn area(poly: &[[f64; 2]]) -> f64 {
        let mut twice = 0.0;
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            twice += a[0] * b[1] - b[0] * a[1];
        }
        0.5 * twice
    }

    #[test]
    fn half_plane_cuts_square_in_half() {
        let left = half_plane_polygon(&SQUARE, [1.0, 0.0], 0.5);
        assert!((area(&left) - 0.5).abs() < 1e-12, "x <= 0.5 is half the square");
        assert!(left.iter().all(|p| p[0] <= 0.5 + 1e-12), "all on the kept side");
        let diag = half_plane_polygon(&SQUARE, [1.0, 1.0], 1.0);
        assert!((area(&diag) - 0.5).abs() < 1e-12, "diagonal triangle");
        assert_eq!(diag.len(), 3, "triangle");
    }

    #[test]
    fn half_plane_all_or_nothing() {
        assert_eq!(half_plane_polygon(&SQUARE, [1.0, 0.0], 5.0).len(), 4, "everything");
        assert!(half_plane_polygon(&SQUARE, [1.0, 0.0], -5.0).is_empty(), "nothing");
        assert_eq!(half_plane_polygon(&SQUARE, [0.0, 0.0], 0.0).len(), 4, "zero normal, 0<=0");
        assert!(half_plane_polygon(&SQUARE, [0.0, 0.0], -1.0).is_empty(), "zero normal, 0<=-1");
    }

    #[test]
    fn band_is_a_strip() {
        let band = band_polygon(&SQUARE, [0.0, 2.0], 0.5, 1.5);
        assert!((area(&band) - 0.5).abs() < 1e-12, "0.25 <= y <= 0.75");
        assert!(band.iter().all(|p| p[1] >= 0.25 - 1e-12 && p[1] <= 0.75 + 1e-12), "strip");
        assert!(band_polygon(&SQUARE, [0.0, 1.0], 0.6, 0.4).is_empty(), "lo > hi is empty");
    }
}
