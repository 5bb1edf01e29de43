//! Clipping a true boundary to the sensor disc (docs/METHOD.md section 2: only the part of the
//! boundary within range is sensed).

use crate::geometry::{angle_of, segment_circle_crossings};
use crate::model::SensedElement;
use crate::world::Shape;
use crate::Vec2;

/// The sensed elements of `shape` placed at `origin`, as seen by a sensor at `sensor` with
/// range `range_m`, in coordinates relative to `sensor`.
pub fn clip_to_range(shape: &Shape, origin: Vec2, sensor: Vec2, range_m: f64) -> Vec<SensedElement> {
    let mut out = Vec::new();
    clip_into(shape, origin, sensor, range_m, &mut out);
    out
}

/// As [`clip_to_range`], into `out` (cleared first), so that a caller can reuse one buffer.
pub fn clip_into(shape: &Shape, origin: Vec2, sensor: Vec2, range_m: f64, out: &mut Vec<SensedElement>) {
    let rel = origin - sensor;
    out.clear();
    match shape {
        Shape::Circle { radius_m } => out.extend(clip_circle(rel, *radius_m, range_m)),
        _ => out.extend(shape.each_segment(rel).filter_map(|(a, b)| clip_segment(a, b, range_m))),
    }
}

fn clip_segment(a: Vec2, b: Vec2, range_m: f64) -> Option<SensedElement> {
    let r2 = range_m * range_m;
    let a_in = a.length_squared() <= r2;
    let b_in = b.length_squared() <= r2;
    if a_in && b_in {
        return Some(SensedElement::Segment { a, b });
    }
    let t = segment_circle_crossings(a, b, Vec2::ZERO, range_m);
    let at = |s: f64| a + (b - a) * s;
    match (a_in, b_in) {
        (true, false) => t.last().map(|&s| SensedElement::Segment { a, b: at(s) }),
        (false, true) => t.first().map(|&s| SensedElement::Segment { a: at(s), b }),
        _ => (t.len() == 2 && t[1] > t[0]).then(|| SensedElement::Segment { a: at(t[0]), b: at(t[1]) }),
    }
}

fn clip_circle(center: Vec2, radius_m: f64, range_m: f64) -> Option<SensedElement> {
    let d = center.length();
    if d + radius_m <= range_m {
        return Some(SensedElement::circle(center, radius_m));
    }
    if d - radius_m >= range_m || d + range_m <= radius_m {
        return None;
    }
    // Law of cosines: the boundary points at distance `range_m` from the sensor.
    let cos_beta = ((d * d + radius_m * radius_m - range_m * range_m) / (2.0 * d * radius_m)).clamp(-1.0, 1.0);
    let beta = crate::math::acos(cos_beta);
    let toward = angle_of(-center);
    Some(SensedElement::arc(center, radius_m, toward - beta, 2.0 * beta))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_wall_is_seen_only_within_range() {
        let wall = Shape::Polyline(vec![Vec2::new(-10.0, 1.0), Vec2::new(10.0, 1.0)]);
        let els = clip_to_range(&wall, Vec2::ZERO, Vec2::ZERO, 1.5);
        let half = (1.5f64 * 1.5 - 1.0).sqrt();
        match els.as_slice() {
            [SensedElement::Segment { a, b }] => {
                assert!((a.x + half).abs() < 1e-12 && (b.x - half).abs() < 1e-12, "chord ends at ±{half}: {a} {b}");
            }
            other => panic!("one clipped segment expected, got {other:?}"),
        }
    }

    #[test]
    fn big_disc_gives_an_arc_facing_the_robot() {
        let els = clip_to_range(&Shape::Circle { radius_m: 2.0 }, Vec2::new(3.0, 0.0), Vec2::ZERO, 1.5);
        let [SensedElement::Arc { start_rad, span_rad, .. }] = els.as_slice() else { panic!("one arc") };
        let mid = start_rad + span_rad / 2.0;
        let off = crate::geometry::wrap_angle(mid - std::f64::consts::PI);
        assert!(off.abs() < 1e-12, "centred on the side facing the robot: {mid}");
    }
}
