//! Small planar geometry helpers shared by the world, sensing and planner modules.

use crate::Vec2;
use std::f64::consts::PI;

/// Wraps an angle to (-π, π].
pub fn wrap_angle(angle_rad: f64) -> f64 {
    // `x % 2π` is `x` itself for |x| < 2π (fmod is exact), the common case: no call.
    let mut a = if angle_rad.abs() < 2.0 * PI { angle_rad } else { angle_rad % (2.0 * PI) };
    if a <= -PI {
        a += 2.0 * PI;
    } else if a > PI {
        a -= 2.0 * PI;
    }
    a
}

/// `x.rem_euclid(2π)` (in [0, 2π)), without a call for |x| < 2π, where `x % 2π` is `x`.
pub fn rem_euclid_tau(x: f64) -> f64 {
    if x.abs() < 2.0 * PI {
        if x < 0.0 {
            x + 2.0 * PI
        } else {
            x
        }
    } else {
        x.rem_euclid(2.0 * PI)
    }
}

/// `x.floor()`, without a call for 0 < x < 2^52 (truncation is the floor there).
pub fn floor_non_negative(x: f64) -> f64 {
    if x > 0.0 && x < 4.5e15 {
        (x as u64) as f64
    } else {
        x.floor()
    }
}

/// `x.floor()` as an integer clamped to ±1e9 (`NaN`: 0), without a call for |x| < 1e9.
pub fn floor_clamped(x: f64) -> i64 {
    if x.abs() < 1e9 {
        let t = x as i64;
        if (t as f64) > x {
            t - 1
        } else {
            t
        }
    } else {
        x.floor().clamp(-1e9, 1e9) as i64
    }
}

/// The angle of a vector from the x axis, in (-π, π].
pub fn angle_of(v: Vec2) -> f64 {
    crate::math::atan2(v.y, v.x)
}

/// The unit vector at an angle from the x axis.
pub fn unit(angle_rad: f64) -> Vec2 {
    let (s, c) = crate::math::sin_cos(angle_rad);
    Vec2::new(c, s)
}

/// `v` turned by +90°.
pub fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// The point of segment `[a, b]` nearest to `p`.
pub fn closest_point_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 <= 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    a + ab * t
}

/// Distance from `p` to segment `[a, b]`.
pub fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    (p - closest_point_on_segment(p, a, b)).length()
}

/// Whether the closed segments `[a, b]` and `[c, d]` share a point.
pub fn segments_intersect(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let orient = |p: Vec2, q: Vec2, r: Vec2| (q - p).perp_dot(r - p);
    let on_segment = |p: Vec2, q: Vec2, r: Vec2| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    (d1 == 0.0 && on_segment(c, d, a))
        || (d2 == 0.0 && on_segment(c, d, b))
        || (d3 == 0.0 && on_segment(a, b, c))
        || (d4 == 0.0 && on_segment(a, b, d))
}

/// The parameters `t` in [0, 1] where segment `a + t (b - a)` crosses the circle of `radius`
/// about `center`, in increasing order.
pub fn segment_circle_crossings(a: Vec2, b: Vec2, center: Vec2, radius: f64) -> Vec<f64> {
    let d = b - a;
    let f = a - center;
    let qa = d.length_squared();
    if qa <= 0.0 {
        return Vec::new();
    }
    let qb = 2.0 * f.dot(d);
    let qc = f.length_squared() - radius * radius;
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return Vec::new();
    }
    let sq = disc.sqrt();
    let mut out = Vec::with_capacity(2);
    for t in [(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)] {
        if (0.0..=1.0).contains(&t) {
            out.push(t);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_paths_equal_the_library_functions() {
        let tau = 2.0 * PI;
        let mut xs = vec![0.0, -0.0, 1e-300, -1e-300, PI, -PI, tau, -tau, 0.5, -0.5, 1e9, -1e9, 4.5e15, f64::NAN];
        xs.extend([f64::INFINITY, f64::NEG_INFINITY, 999_999_999.5, -999_999_999.5, 2.0f64.powi(52) + 0.5]);
        xs.extend((-2000..2000).map(|i| f64::from(i) * 0.0137));
        xs.extend([tau - f64::EPSILON * 4.0, -(tau - f64::EPSILON * 4.0), tau.next_down(), -tau.next_down()]);
        for &x in &xs {
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
            let wrapped = {
                let mut a = x % tau;
                if a <= -PI {
                    a += tau;
                } else if a > PI {
                    a -= tau;
                }
                a
            };
            assert!(same(wrap_angle(x), wrapped), "wrap_angle({x})");
            assert!(same(rem_euclid_tau(x), x.rem_euclid(tau)), "rem_euclid_tau({x})");
            if x >= 0.0 || x.is_nan() {
                assert!(same(floor_non_negative(x), x.floor()), "floor_non_negative({x})");
            }
            assert_eq!(floor_clamped(x), x.floor().clamp(-1e9, 1e9) as i64, "floor_clamped({x})");
        }
    }

    #[test]
    fn wrap_angle_maps_into_half_open_interval() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12, "3π wraps to π");
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12, "-π wraps to π");
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-15, "small angles unchanged");
        assert!((wrap_angle(2.0 * PI + 0.25) - 0.25).abs() < 1e-12, "2π + 0.25");
    }

    #[test]
    fn crossing_segments_are_detected() {
        let o = Vec2::ZERO;
        assert!(segments_intersect(o, Vec2::new(2.0, 2.0), Vec2::new(0.0, 2.0), Vec2::new(2.0, 0.0)), "X crosses");
        assert!(
            !segments_intersect(o, Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0)),
            "parallel apart"
        );
        assert!(segments_intersect(o, Vec2::new(1.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0)), "touching ends");
    }

    #[test]
    fn segment_circle_crossings_of_a_chord() {
        let t = segment_circle_crossings(Vec2::new(-2.0, 0.0), Vec2::new(2.0, 0.0), Vec2::ZERO, 1.0);
        assert_eq!(t.len(), 2, "a diameter crosses twice");
        assert!((t[0] - 0.25).abs() < 1e-12 && (t[1] - 0.75).abs() < 1e-12, "at x = ±1");
    }
}
