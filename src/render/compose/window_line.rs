//! The visible piece of an infinite line `normal · p = offset` inside a rectangle.

/// The segment of the line `normal · p = offset` inside `(xmin, xmax, ymin, ymax)`, running
/// along the direction `(-n_y, n_x)` (for a horizontal line with `n = (0, 1)`: right to left).
/// `None` when the line misses the rectangle or the normal is zero.
pub fn line_in_window(normal: [f64; 2], offset: f64, window: (f64, f64, f64, f64)) -> Option<([f64; 2], [f64; 2])> {
    let n2 = normal[0] * normal[0] + normal[1] * normal[1];
    if n2.is_nan() || n2 <= 0.0 || !offset.is_finite() {
        return None;
    }
    let base = [normal[0] * offset / n2, normal[1] * offset / n2];
    let dir = [-normal[1], normal[0]];
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    let (x0, x1, y0, y1) = window;
    for (b, d, lo, hi) in [(base[0], dir[0], x0, x1), (base[1], dir[1], y0, y1)] {
        if d.abs() < 1e-15 {
            if b < lo || b > hi {
                return None;
            }
        } else {
            let (a, c) = ((lo - b) / d, (hi - b) / d);
            t0 = t0.max(a.min(c));
            t1 = t1.min(a.max(c));
        }
    }
    if t1.is_nan() || t0.is_nan() || t1 <= t0 {
        return None;
    }
    let at = |t: f64| [base[0] + dir[0] * t, base[1] + dir[1] * t];
    Some((at(t0), at(t1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horizontal_line_spans_the_window() {
        let (a, b) = line_in_window([0.0, 1.0], 0.5, (-1.0, 1.0, -1.0, 1.0)).expect("crosses");
        assert!((a[1] - 0.5).abs() < 1e-12 && (b[1] - 0.5).abs() < 1e-12, "y = 0.5: {a:?} {b:?}");
        assert!((a[0] - b[0]).abs() > 1.99, "full width");
        assert!(line_in_window([0.0, 1.0], 2.0, (-1.0, 1.0, -1.0, 1.0)).is_none(), "outside");
    }
}
