//! A piece of sensed boundary in robot-local coordinates, its distance, its enlarged angular
//! extent and ray casts against its enlargement.

use crate::geometry::{angle_of, closest_point_on_segment, rem_euclid_tau, unit, wrap_angle};
use crate::Vec2;
use parry2d_f64::query::{Ray, RayCast};
use parry2d_f64::shape::{Ball, Capsule};
use std::f64::consts::TAU;

/// One sensed piece of an obstacle's boundary, relative to the robot's centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensedElement {
    /// A straight piece.
    Segment {
        /// First end.
        a: Vec2,
        /// Second end.
        b: Vec2,
    },
    /// A piece of a circle: angles about `center`, from `start_rad` anticlockwise over
    /// `span_rad` (2π: the whole circle). Build one with [`SensedElement::arc`] or
    /// [`SensedElement::circle`], which also fill in the unit vectors of its ends.
    Arc {
        /// Circle centre.
        center: Vec2,
        /// Circle radius.
        radius_m: f64,
        /// Start angle about the centre.
        start_rad: f64,
        /// Angular length, in (0, 2π].
        span_rad: f64,
        /// The directions of its ends from the centre, `e(start_rad)` and
        /// `e(start_rad + span_rad)`, computed once: the nearest point, the extent, the ray
        /// casts and the fallback's bounds each need them (a whole circle has no ends, and
        /// none of them reads these).
        ends: [Vec2; 2],
    },
}

/// An element's point nearest to the robot's centre ([`SensedElement::nearest`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// The point (robot-local).
    pub point: Vec2,
    /// For an arc that is not a whole circle, the bearing from its centre to the robot's centre,
    /// `angle_of(-center)` (a whole circle's nearest point needs no angle: `None`).
    pub bearing_rad: Option<f64>,
}

/// The angular extent, seen from the robot's centre, of an element enlarged by `rho`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Extent {
    /// Directions `[start, start + width]`.
    Cone {
        /// First direction (world angle).
        start_rad: f64,
        /// Angular width.
        width_rad: f64,
    },
    /// The robot's centre is inside the enlargement; the nearest boundary point is in this
    /// direction.
    Inside {
        /// Direction of the nearest boundary point.
        toward_rad: f64,
    },
}

impl SensedElement {
    fn arc_contains_angle(start_rad: f64, span_rad: f64, angle_rad: f64) -> bool {
        span_rad >= TAU || rem_euclid_tau(angle_rad - start_rad) <= span_rad
    }

    /// The arc of the circle of `radius_m` about `center` from `start_rad` anticlockwise over
    /// `span_rad` (2π: the whole circle).
    pub fn arc(center: Vec2, radius_m: f64, start_rad: f64, span_rad: f64) -> Self {
        let ends = [unit(start_rad), unit(start_rad + span_rad)];
        SensedElement::Arc { center, radius_m, start_rad, span_rad, ends }
    }

    /// The whole circle of `radius_m` about `center` (no ends: `e(0)` twice, never read).
    pub fn circle(center: Vec2, radius_m: f64) -> Self {
        SensedElement::Arc { center, radius_m, start_rad: 0.0, span_rad: TAU, ends: [Vec2::X; 2] }
    }

    /// An arc's end points, from its end directions `ends`.
    fn arc_ends(center: Vec2, radius_m: f64, ends: [Vec2; 2]) -> [Vec2; 2] {
        [center + ends[0] * radius_m, center + ends[1] * radius_m]
    }

    /// The element's point nearest to the robot's centre (the origin).
    #[inline]
    pub fn nearest_point(&self) -> Vec2 {
        self.nearest().point
    }

    /// The element's point nearest to the robot's centre, with the bearing of an arc's centre
    /// that finding it took ([`Nearest`]): what [`SensedElement::extent_from`] reuses. (Inline:
    /// DWA's roll-outs call it for every element at every step, and a call from another codegen
    /// unit made them a third slower.)
    #[inline]
    pub fn nearest(&self) -> Nearest {
        match *self {
            SensedElement::Segment { a, b } => {
                Nearest { point: closest_point_on_segment(Vec2::ZERO, a, b), bearing_rad: None }
            }
            SensedElement::Arc { center, radius_m, start_rad, span_rad, ends } => {
                let d = center.length();
                if span_rad >= TAU && d > 0.0 {
                    // A whole circle: its nearest point lies on the line through its centre,
                    // `center - R center / d` (from inside as from outside), no angle needed.
                    return Nearest { point: center * (1.0 - radius_m / d), bearing_rad: None };
                }
                let toward = angle_of(-center);
                let point = if Self::arc_contains_angle(start_rad, span_rad, toward) {
                    center + unit(toward) * radius_m
                } else {
                    let [e0, e1] = Self::arc_ends(center, radius_m, ends);
                    if e0.length_squared() <= e1.length_squared() {
                        e0
                    } else {
                        e1
                    }
                };
                Nearest { point, bearing_rad: Some(toward) }
            }
        }
    }

    /// Distance from the robot's centre to the (true, not enlarged) element.
    #[inline]
    pub fn distance(&self) -> f64 {
        self.nearest_point().length()
    }

    /// The element moved by `offset` (robot-local coordinates stay robot-local).
    #[inline]
    pub fn shifted(&self, offset: Vec2) -> SensedElement {
        match *self {
            SensedElement::Segment { a, b } => SensedElement::Segment { a: a + offset, b: b + offset },
            SensedElement::Arc { center, radius_m, start_rad, span_rad, ends } => {
                SensedElement::Arc { center: center + offset, radius_m, start_rad, span_rad, ends }
            }
        }
    }

    /// Distance from the point `q` (robot-local) to the (true) element.
    #[inline]
    pub fn distance_from(&self, q: Vec2) -> f64 {
        self.shifted(-q).distance()
    }

    /// The angular extent of the element enlarged by `rho`: the angular hull of the discs of
    /// radius `rho` about its points (docs/METHOD.md section 2).
    pub fn extent(&self, rho: f64) -> Extent {
        self.extent_from(rho, self.nearest())
    }

    /// [`SensedElement::extent`] from the element's [`SensedElement::nearest`] (the same value,
    /// for a caller that has it already).
    pub(crate) fn extent_from(&self, rho: f64, nearest: Nearest) -> Extent {
        let near = nearest.point;
        if near.length() < rho {
            return Extent::Inside { toward_rad: angle_of(near) };
        }
        let reference = angle_of(near);
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let mut cap = |p: Vec2| {
            let o = wrap_angle(angle_of(p) - reference);
            let w = crate::math::asin((rho / p.length()).min(1.0));
            lo = lo.min(o - w);
            hi = hi.max(o + w);
        };
        match *self {
            SensedElement::Segment { a, b } => {
                // A capsule's extreme tangents touch its end discs.
                cap(a);
                cap(b);
            }
            SensedElement::Arc { center, radius_m, start_rad, span_rad, ends } => {
                if span_rad < TAU {
                    let [e0, e1] = Self::arc_ends(center, radius_m, ends);
                    cap(e0);
                    cap(e1);
                }
                let d = center.length();
                let big = radius_m + rho;
                if d > big {
                    // The tangents from the robot's centre to the enlarged circle leave at
                    // `φ ± w` (φ the centre's direction, `w = asin((R + ρ) / d)`), touching it
                    // at the circle's angles `ψ ∓ β` about the centre (ψ = φ + π the bearing of
                    // the robot, `β = acos((R + ρ) / d) = π/2 - w`). A whole circle is just
                    // that cone; an arc keeps a tangent only where it touches the arc.
                    let w = crate::math::asin(big / d);
                    if span_rad >= TAU {
                        lo = lo.min(-w);
                        hi = hi.max(w);
                    } else {
                        // The bearing `nearest` found, `angle_of(-center)`.
                        let psi = nearest.bearing_rad.unwrap_or_else(|| angle_of(-center));
                        let phi = angle_of(center);
                        let beta = crate::math::acos(big / d);
                        for side in [-1.0, 1.0] {
                            if Self::arc_contains_angle(start_rad, span_rad, psi + side * beta) {
                                let o = wrap_angle(phi - side * w - reference);
                                lo = lo.min(o);
                                hi = hi.max(o);
                            }
                        }
                    }
                } else {
                    return Extent::Inside { toward_rad: reference };
                }
            }
        }
        Extent::Cone { start_rad: reference + lo, width_rad: (hi - lo).min(TAU) }
    }

    /// Distance along the unit direction `dir` from the robot's centre to the element
    /// enlarged by `rho` (`None`: the ray misses).
    pub fn ray_cast(&self, dir: Vec2, rho: f64) -> Option<f64> {
        let ray = Ray::new(Vec2::ZERO, dir);
        match *self {
            SensedElement::Segment { a, b } => Capsule::new(a, b, rho).cast_local_ray(&ray, f64::MAX, true),
            SensedElement::Arc { center, radius_m, start_rad, span_rad, ends } => {
                let mut best: Option<f64> = None;
                let mut take = |t: f64| {
                    if t >= 0.0 && best.is_none_or(|b| t < b) {
                        best = Some(t);
                    }
                };
                // Outer boundary of the enlarged arc: the circle of radius R + rho, within the span.
                let big = radius_m + rho;
                let f = -center;
                let bq = f.dot(dir);
                let cq = f.length_squared() - big * big;
                let disc = bq * bq - cq;
                if disc >= 0.0 {
                    let t = -bq - disc.sqrt();
                    let hit = dir * t;
                    // (A whole circle holds every angle: no arctangent.)
                    if t >= 0.0
                        && (span_rad >= TAU || Self::arc_contains_angle(start_rad, span_rad, angle_of(hit - center)))
                    {
                        take(t);
                    }
                }
                if span_rad < TAU {
                    for e in Self::arc_ends(center, radius_m, ends) {
                        let ball = Ball::new(rho);
                        let local = Ray::new(-e, dir);
                        if let Some(t) = ball.cast_local_ray(&local, f64::MAX, true) {
                            take(t);
                        }
                    }
                }
                best
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::uniform;

    #[test]
    fn full_circle_extent_is_the_closed_form_cone() {
        // A disc of radius 0.4 at distance 2, enlarged by 0.35: half-width asin(0.75 / 2).
        let el = SensedElement::circle(Vec2::new(2.0, 0.0), 0.4);
        let Extent::Cone { start_rad, width_rad } = el.extent(0.35) else { panic!("outside") };
        let w = (0.75f64 / 2.0).asin();
        assert!((start_rad + w).abs() < 1e-12, "symmetric about the x axis: {start_rad}");
        assert!((width_rad - 2.0 * w).abs() < 1e-12, "width 2 asin(0.375): {width_rad}");
    }

    /// The extent of an arc as the definition builds it: the angular hull of the end discs and
    /// of the tangent points `center + (R + ρ) e(ψ ± β)` that lie on the arc, each by its own
    /// angle (no closed form), about the direction of the nearest point
    /// `center + R e(ψ)` (`ψ = angle_of(-center)` on the arc).
    fn extent_by_tangent_points(center: Vec2, radius_m: f64, start_rad: f64, span_rad: f64, rho: f64) -> (f64, f64) {
        let psi = angle_of(-center);
        let on_arc = |a: f64| span_rad >= TAU || (a - start_rad).rem_euclid(TAU) <= span_rad;
        let ends = [center + unit(start_rad) * radius_m, center + unit(start_rad + span_rad) * radius_m];
        let near = if on_arc(psi) {
            center + unit(psi) * radius_m
        } else if ends[0].length() <= ends[1].length() {
            ends[0]
        } else {
            ends[1]
        };
        let reference = angle_of(near);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        if span_rad < TAU {
            for e in ends {
                let o = wrap_angle(angle_of(e) - reference);
                let w = (rho / e.length()).min(1.0).asin();
                (lo, hi) = (lo.min(o - w), hi.max(o + w));
            }
        }
        let big = radius_m + rho;
        let beta = (big / center.length()).acos();
        for side in [-1.0, 1.0] {
            if on_arc(psi + side * beta) {
                let o = wrap_angle(angle_of(center + unit(psi + side * beta) * big) - reference);
                (lo, hi) = (lo.min(o), hi.max(o));
            }
        }
        (reference + lo, (hi - lo).min(TAU))
    }

    #[test]
    fn the_closed_forms_of_a_circles_nearest_point_and_tangents_are_the_construction() {
        // Whole circles and arcs (clipped to a sensor range, so centred on the robot's side, and
        // arbitrary ones), at every bearing, outside their enlargement: the nearest point
        // `center (1 - R / d)` and the tangents at `φ ∓ w` give what the construction by tangent
        // points gives, to rounding.
        let mut next = uniform(11);
        let mut tangents_on_arcs = 0;
        for case in 0..4000 {
            let radius_m = 0.05 + 0.6 * next();
            let rho = 0.4 * next();
            let d = (radius_m + rho) * (1.0 + 1e-6 + 4.0 * next());
            let center = unit(TAU * next() - std::f64::consts::PI) * d;
            let (start_rad, span_rad) = match case % 3 {
                0 => (0.0, TAU),
                1 => {
                    let beta = 0.05 + 3.0 * next();
                    (angle_of(-center) - beta, 2.0 * beta)
                }
                _ => (TAU * next(), 0.05 + 6.2 * next()),
            };
            let el = SensedElement::arc(center, radius_m, start_rad, span_rad);
            let Extent::Cone { start_rad: start, width_rad: width } = el.extent(rho) else {
                panic!("case {case}: outside the enlargement, {el:?} by {rho}")
            };
            let (start_ref, width_ref) = extent_by_tangent_points(center, radius_m, start_rad, span_rad, rho);
            assert!(
                wrap_angle(start - start_ref).abs() < 1e-11,
                "case {case}: start {start} against {start_ref}, {el:?}"
            );
            assert!((width - width_ref).abs() < 1e-11, "case {case}: width {width} against {width_ref}, {el:?}");
            let psi = angle_of(-center);
            let beta = ((radius_m + rho) / d).acos();
            let on_arc = |a: f64| (a - start_rad).rem_euclid(TAU) <= span_rad;
            tangents_on_arcs += usize::from(span_rad < TAU && (on_arc(psi - beta) || on_arc(psi + beta)));
            if span_rad >= TAU || on_arc(psi) {
                let near = el.nearest_point();
                assert!((near - (center + unit(psi) * radius_m)).length() < 1e-12 * d, "case {case}: nearest {near}");
            }
        }
        assert!(tangents_on_arcs > 1000, "arcs that keep a tangent: {tangents_on_arcs}");
    }

    #[test]
    fn an_arcs_ends_are_the_directions_of_its_angles_bit_for_bit() {
        // What the nearest point, the extent, the ray casts and the fallback read instead of
        // computing `e(start)` and `e(start + span)` each time: the same bits, moved or not.
        let mut next = uniform(3);
        for _ in 0..500 {
            let (start, span) = (TAU * next() - std::f64::consts::PI, 0.01 + 6.2 * next());
            let el = SensedElement::arc(Vec2::new(next(), next()), 0.3, start, span);
            for e in [el, el.shifted(Vec2::new(next(), -next()))] {
                let SensedElement::Arc { ends, .. } = e else { panic!("an arc") };
                let same = |a: Vec2, b: Vec2| a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits();
                assert!(same(ends[0], unit(start)) && same(ends[1], unit(start + span)), "{e:?}");
            }
        }
    }

    #[test]
    fn segment_extent_touches_end_discs() {
        let el = SensedElement::Segment { a: Vec2::new(1.0, -1.0), b: Vec2::new(1.0, 1.0) };
        let Extent::Cone { start_rad, width_rad } = el.extent(0.3) else { panic!("outside") };
        let half = std::f64::consts::FRAC_PI_4 + (0.3 / 2f64.sqrt()).asin();
        assert!((start_rad + half).abs() < 1e-12 && (width_rad - 2.0 * half).abs() < 1e-12, "{start_rad} {width_rad}");
    }

    #[test]
    fn ray_cast_hits_enlarged_disc_front() {
        let el = SensedElement::circle(Vec2::new(2.0, 0.0), 0.4);
        let t = el.ray_cast(Vec2::X, 0.35).expect("hits");
        assert!((t - 1.25).abs() < 1e-12, "2 - 0.75 = 1.25, got {t}");
        assert!(el.ray_cast(Vec2::Y, 0.35).is_none(), "perpendicular ray misses");
    }

    #[test]
    fn ray_cast_hits_capsule() {
        let el = SensedElement::Segment { a: Vec2::new(1.0, -1.0), b: Vec2::new(1.0, 1.0) };
        let t = el.ray_cast(Vec2::X, 0.3).expect("hits");
        assert!((t - 0.7).abs() < 1e-9, "wall at 1 less 0.3: {t}");
    }
}
