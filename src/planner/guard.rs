//! The passive-safety guard (`planner.guard = "passive"`, docs/METHOD.md section 6c): a
//! decision is admissible only if, after it, the robot can still brake to rest without touching
//! anything, while every other robot does the same.
//!
//! The paper's sets are local and first-order: the bands (28) and cones assume the other keeps
//! its velocity, and Ψ (35) is exact for one obstacle along one direction. In a crowd each robot
//! can be in `Ū_avoid` or `Ū_safe` of every band and still be squeezed into a state from which no
//! braking escapes. The guard adds what those sets lack, an invariant that holds for all robots
//! together.
//!
//! **The contingency.** A robot's contingency is to brake along its own velocity with the
//! planner's own decisions: full braking `-T1 amax e(v)` each period while the speed is at least
//! `T1 amax`, then the period that brings it to rest. Its centre then runs along the straight
//! *braking segment* `S = [R, R + d(|v|) e(v)]`, with [`braking_distance`] `d`.
//!
//! **The invariant.** Every two robots' braking segments are at least `r1 + r2 + gap` apart,
//! and every robot's braking segment is at least `r + gap` from every static obstacle (or, if it
//! is already closer, no closer than now).
//!
//! **The rule.** For another robot, the closest points `c1 ∈ S1`, `c2 ∈ S2` (unique in direction
//! and support, as for any two convex sets) give the line that splits the free gap between the
//! two segments in equal halves; each robot must keep its whole period path and its new braking
//! segment on its own side, `r + gap / 2` from the line. A decision is admissible if it keeps
//! every such line and every static clearance.
//!
//! **Why it is safe.** Braking (`-min(T1 amax, |v|) e(v)`) is always admissible: its new segment
//! is the tail of the old one, and the old one lies on its side of every line (`n · (x - c1) <=
//! 0` on S1) and is as far from every static obstacle as it was. Both robots of a pair compute
//! the same line from the same sensed states, so if each keeps its side, their bodies are at
//! least `gap` apart all period and their new segments are too: the invariant holds again after
//! the period, whatever the others chose. Robots at rest start with a point for a segment, so a
//! scene whose robots start apart and at rest starts within the invariant. What the guard
//! assumes, and where it does not hold: the other robot brakes with the same `amax` (its own
//! is not sensed), plans with the same guard (a BDMP robot; ORCA, DWA or APF robots in a mixed
//! team do not), is seen (within range and not occluded), and its velocity is measured exactly;
//! moving obstacles on fixed paths do not brake, so they are left to the paper's sets.

use super::decision_line::DecisionLine;
use crate::geometry::closest_point_on_segment;
use crate::model::{PerceivedObstacle, Perception, SensedElement};
use crate::scratch::ScratchVec;
use crate::Vec2;

/// Rounding allowance on the guard's tests, m.
const GUARD_EPS_M: f64 = 1e-9;

/// The distance the planner's braking covers from speed `speed`: `k` full periods at `amax`
/// while the speed is at least `T1 amax`, then one period from the rest `r` of the speed to
/// zero (decision `-r`): `d = k T1 u - k² amax T1² / 2 + r T1 / 2`. It equals `u² / 2 amax` when
/// `u` is a whole number of `T1 amax`, and exceeds it by at most `amax T1² / 8` in between.
pub fn braking_distance(speed: f64, max_accel_mps2: f64, period_s: f64) -> f64 {
    if speed <= 0.0 {
        return 0.0;
    }
    let step = max_accel_mps2 * period_s;
    let k = crate::geometry::floor_non_negative(speed / step);
    let rest = speed - k * step;
    k * period_s * speed - 0.5 * step * period_s * k * k + 0.5 * rest * period_s
}

/// The braking segment's far end, relative to the start: `d(|v|) e(v)`.
fn braking_reach(velocity: Vec2, max_accel_mps2: f64, period_s: f64) -> Vec2 {
    let speed = velocity.length();
    if speed <= 0.0 {
        return Vec2::ZERO;
    }
    velocity * (braking_distance(speed, max_accel_mps2, period_s) / speed)
}

/// The closest points of the segments `[a0, a1]` and `[b0, b1]`.
fn closest_points(a0: Vec2, a1: Vec2, b0: Vec2, b1: Vec2) -> (Vec2, Vec2) {
    if crate::geometry::segments_intersect(a0, a1, b0, b1) {
        // Crossing segments: any common point (the crossing of their lines, or an end).
        let d = a1 - a0;
        let e = b1 - b0;
        let den = d.perp_dot(e);
        let p = if den.abs() > 1e-300 { a0 + d * ((b0 - a0).perp_dot(e) / den) } else { a0 };
        return (p, p);
    }
    let candidates = [
        (a0, closest_point_on_segment(a0, b0, b1)),
        (a1, closest_point_on_segment(a1, b0, b1)),
        (closest_point_on_segment(b0, a0, a1), b0),
        (closest_point_on_segment(b1, a0, a1), b1),
    ];
    candidates
        .into_iter()
        .min_by(|x, y| (x.1 - x.0).length_squared().total_cmp(&(y.1 - y.0).length_squared()))
        .unwrap_or((a0, b0))
}

/// Distance from segment `[a, b]` to a sensed element (an arc counts as its whole disc).
fn segment_element_distance(a: Vec2, b: Vec2, element: &SensedElement) -> f64 {
    match *element {
        SensedElement::Segment { a: c, b: d } => {
            let (p, q) = closest_points(a, b, c, d);
            (q - p).length()
        }
        SensedElement::Arc { center, radius_m, .. } => {
            (closest_point_on_segment(center, a, b) - center).length() - radius_m
        }
    }
}

/// Another robot's line: this robot's centre must keep `normal · x <= bound` (robot-local).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuardLine {
    /// Unit normal, from this robot's braking segment towards the other's.
    pub normal: Vec2,
    /// The bound on `normal · x`.
    pub bound: f64,
}

impl GuardLine {
    /// As a decision line (in robot-local world axes).
    pub fn as_line(&self) -> DecisionLine {
        DecisionLine { normal: self.normal, offset: self.bound }
    }
}

/// A static element the robot's motion must keep `required_m` from.
#[derive(Debug, Clone, PartialEq)]
struct GuardStatic {
    element: SensedElement,
    required_m: f64,
    /// Farther from the robot than any admissible decision can take it (see
    /// [`Guard::allows`]): it cannot be violated and is not tested.
    out_of_reach: bool,
}

/// The guard of one robot at one planning step.
#[derive(Debug, Clone, PartialEq)]
pub struct Guard {
    velocity: Vec2,
    max_accel_mps2: f64,
    period_s: f64,
    /// The largest change of velocity the reach bound holds for: `2 T1 amax` (every decision
    /// lies in the constraint circle of radius `T1 amax`; twice that leaves room for the paper
    /// cap's emergency point above Vmax).
    reach_change: f64,
    /// One line per other robot in sight.
    pub lines: ScratchVec<GuardLine>,
    statics: ScratchVec<GuardStatic>,
}

crate::scratch::pooled!(GuardLine, GuardStatic);

/// Whether a perceived piece never moves for the guard: static obstacles, and halted robots
/// (perceived as discs that are neither static obstacles nor robots, at rest).
fn is_fixed(o: &PerceivedObstacle) -> bool {
    o.is_static || (!o.is_robot && o.velocity == Vec2::ZERO)
}

impl Guard {
    /// The guard for `perception` with body radius `radius_m` and the gap `gap_m` to keep.
    pub fn new(perception: &Perception, radius_m: f64, gap_m: f64, period_s: f64) -> Self {
        let velocity = perception.velocity;
        let amax = perception.max_accel_mps2;
        let own_end = braking_reach(velocity, amax, period_s);
        // How far from its centre the robot's period path and new braking segment can reach
        // for any change of velocity up to `reach_change`.
        let reach_change = 2.0 * amax * period_s;
        let speed = velocity.length();
        let reach = period_s * (speed + 0.5 * reach_change) + braking_distance(speed + reach_change, amax, period_s);
        let mut lines = ScratchVec::new();
        let mut statics = ScratchVec::new();
        let disc_of = |o: &PerceivedObstacle| {
            o.elements.iter().find_map(|e| match *e {
                SensedElement::Arc { center, radius_m, .. } => Some((center, radius_m)),
                SensedElement::Segment { .. } => None,
            })
        };
        for (k, o) in perception.obstacles.iter().enumerate() {
            // Another robot that plans (and brakes) as this one does: one line per robot, from
            // its first piece with a disc.
            if o.is_robot {
                let Some((center, other_radius)) = disc_of(o) else { continue };
                let seen =
                    perception.obstacles[..k].iter().any(|p| p.is_robot && p.name == o.name && disc_of(p).is_some());
                if seen {
                    continue;
                }
                let other_end = center + braking_reach(o.velocity, amax, period_s);
                let (c1, c2) = closest_points(Vec2::ZERO, own_end, center, other_end);
                let gap = c2 - c1;
                let d = gap.length();
                let normal = if d > 1e-12 { gap / d } else { center.normalize_or(Vec2::X) };
                let half = (0.5 * (d - radius_m - other_radius - gap_m)).max(0.0);
                lines.push(GuardLine { normal, bound: normal.dot(c1) + half });
            } else if is_fixed(o) {
                for e in &o.elements {
                    let now = segment_element_distance(Vec2::ZERO, own_end, e);
                    let required_m = (radius_m + gap_m).min(now);
                    let out_of_reach = e.distance() > reach + required_m + 1e-6;
                    statics.push(GuardStatic { element: *e, required_m, out_of_reach });
                }
            }
        }
        Guard { velocity, max_accel_mps2: amax, period_s, reach_change, lines, statics }
    }

    /// The planner's braking decision, world frame: `-min(T1 amax, |v|) e(v)`. Always admissible.
    pub fn braking_change(&self) -> Vec2 {
        let speed = self.velocity.length();
        if speed <= 0.0 {
            return Vec2::ZERO;
        }
        -self.velocity * ((self.max_accel_mps2 * self.period_s).min(speed) / speed)
    }

    /// Whether the change of velocity `change` (world frame, reached at the end of the period
    /// by the constant acceleration `change / T1`) keeps every line and every static clearance,
    /// over the period's path and the new braking segment.
    pub fn allows(&self, change: Vec2) -> bool {
        let t = self.period_s;
        let v = self.velocity;
        let after = v + change;
        let mid = v * (0.5 * t) + change * (0.125 * t);
        let end = v * t + change * (0.5 * t);
        let stop = end + braking_reach(after, self.max_accel_mps2, t);
        for l in &self.lines {
            let limit = l.bound + GUARD_EPS_M;
            if l.normal.dot(end) > limit || l.normal.dot(stop) > limit {
                return false;
            }
            // The period path `v s + change s² / 2T1`: its largest extent along the normal,
            // inside the period when it turns back.
            let nv = l.normal.dot(v);
            let na = l.normal.dot(change) / t;
            if na < 0.0 && nv > 0.0 {
                let s = -nv / na;
                if s < t && nv * s + 0.5 * na * s * s > limit {
                    return false;
                }
            }
        }
        // The period path as two chords (0.2 mm off the parabola at most at the paper's
        // settings: |change| T1 / 32) and the new braking segment.
        let within_reach = change.length() <= self.reach_change;
        self.statics.iter().all(|s| {
            if within_reach && s.out_of_reach {
                return true;
            }
            let need = s.required_m - GUARD_EPS_M;
            segment_element_distance(Vec2::ZERO, mid, &s.element) >= need
                && segment_element_distance(mid, end, &s.element) >= need
                && segment_element_distance(end, stop, &s.element) >= need
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_support::perception;
    use crate::sensing::{clip_to_range, tangent_cones};
    use crate::world::Shape;

    #[test]
    fn braking_distance_matches_the_planners_braking() {
        // Simulate the planner's braking decisions period by period.
        for &u in &[0.0, 0.01, 0.05, 0.07, 0.25, 0.5, 0.4999] {
            let (mut speed, mut travelled) = (u, 0.0);
            while speed > 0.0 {
                let dv = (0.5f64 * 0.1).min(speed);
                travelled += 0.1 * (speed - 0.5 * dv);
                speed -= dv;
            }
            let d = braking_distance(u, 0.5, 0.1);
            assert!((d - travelled).abs() < 1e-12, "u {u}: {d} vs {travelled}");
            assert!(d >= u * u / (2.0 * 0.5) - 1e-15 && d <= u * u + 0.5 * 0.01 / 8.0 + 1e-15);
        }
        assert!((braking_distance(0.5, 0.5, 0.1) - 0.25).abs() < 1e-12, "whole periods: v²/2a");
    }

    fn robot(name: &str, at: Vec2, v: Vec2) -> PerceivedObstacle {
        let elements = clip_to_range(&Shape::Circle { radius_m: 0.3 }, at, Vec2::ZERO, 1.5);
        let g = tangent_cones(&elements, 0.35).into_iter().next().expect("in range");
        let mut o = PerceivedObstacle::from_cone(name, 0, false, v, 0.35, g);
        o.is_robot = true;
        o
    }

    #[test]
    fn two_robots_head_on_split_the_gap() {
        // 1.2 m apart, closing at 0.25 m/s each: braking segments 0.0625 + a little long.
        let me = perception(
            Vec2::new(0.25, 0.0),
            Vec2::new(5.0, 0.0),
            vec![robot("B", Vec2::new(1.2, 0.0), Vec2::new(-0.25, 0.0))],
        );
        let g = Guard::new(&me, 0.3, 0.01, 0.1);
        let d = braking_distance(0.25, 0.5, 0.1);
        let l = g.lines[0];
        assert!((l.normal - Vec2::X).length() < 1e-12);
        // Half of the free gap between the segments' closest points.
        let free = 1.2 - 2.0 * d - 0.6 - 0.01;
        assert!((l.bound - (d + 0.5 * free)).abs() < 1e-12, "{}", l.bound);
        assert!(g.allows(g.braking_change()), "braking is always allowed");
        // 0.8 m apart: half the free gap is 0.0325 m, the line 0.095 m ahead. Coasting reaches
        // 0.025 + 0.0625; speeding up to 0.3 m/s reaches 0.0275 + 0.09.
        let near = perception(
            Vec2::new(0.25, 0.0),
            Vec2::new(5.0, 0.0),
            vec![robot("B", Vec2::new(0.8, 0.0), Vec2::new(-0.25, 0.0))],
        );
        let g = Guard::new(&near, 0.3, 0.01, 0.1);
        assert!((g.lines[0].bound - 0.095).abs() < 1e-12, "{}", g.lines[0].bound);
        assert!(g.allows(Vec2::ZERO), "coasting keeps its side");
        assert!(!g.allows(Vec2::new(0.05, 0.0)), "speeding up crosses the line");
        assert!(g.allows(g.braking_change()));
    }

    #[test]
    fn both_sides_of_a_line_keep_the_gap() {
        // Each robot keeps its side: the two centres after any admissible decisions are at least
        // the radii plus the gap apart. Checked on a grid of decisions for both robots.
        let a_at = Vec2::ZERO;
        let b_at = Vec2::new(0.9, 0.3);
        let (va, vb) = (Vec2::new(0.4, 0.1), Vec2::new(-0.3, -0.2));
        let a = Guard::new(&perception(va, Vec2::new(5.0, 0.0), vec![robot("B", b_at - a_at, vb)]), 0.3, 0.01, 0.1);
        let b = Guard::new(&perception(vb, Vec2::new(-5.0, 0.0), vec![robot("A", a_at - b_at, va)]), 0.3, 0.01, 0.1);
        let grid: Vec<Vec2> = (-5..=5)
            .flat_map(|i| (-5..=5).map(move |j| Vec2::new(i as f64, j as f64) * 0.01))
            .filter(|q| q.length() <= 0.05)
            .collect();
        let mut pairs = 0;
        for &qa in grid.iter().filter(|&&q| a.allows(q)) {
            for &qb in grid.iter().filter(|&&q| b.allows(q)) {
                pairs += 1;
                let pa = a_at + va * 0.1 + qa * 0.05;
                let pb = b_at + vb * 0.1 + qb * 0.05;
                assert!((pb - pa).length() >= 0.61 - 1e-9, "{qa} {qb}");
                let sa = pa + braking_reach(va + qa, 0.5, 0.1);
                let sb = pb + braking_reach(vb + qb, 0.5, 0.1);
                let (c1, c2) = closest_points(pa, sa, pb, sb);
                assert!((c2 - c1).length() >= 0.61 - 1e-9, "the invariant after the period: {qa} {qb}");
            }
        }
        assert!(pairs > 10, "some decisions are allowed: {pairs}");
    }

    #[test]
    fn a_wall_within_reach_forbids_driving_at_it() {
        let wall = clip_to_range(
            &Shape::Polyline(vec![Vec2::new(0.45, -2.0), Vec2::new(0.45, 2.0)]),
            Vec2::ZERO,
            Vec2::ZERO,
            1.5,
        );
        let obstacles = tangent_cones(&wall, 0.35)
            .into_iter()
            .map(|g| PerceivedObstacle::from_cone("W", 0, true, Vec2::ZERO, 0.35, g))
            .collect();
        // 0.15 m of true clearance, at 0.3 m/s towards the wall: the braking segment (0.09 m +)
        // keeps 0.06 m, speeding up to 0.35 m/s would not keep 0.01 m... braking stays allowed.
        let g = Guard::new(&perception(Vec2::new(0.3, 0.0), Vec2::new(5.0, 0.0), obstacles), 0.3, 0.01, 0.1);
        assert!(g.allows(g.braking_change()));
        assert!(g.allows(Vec2::new(0.0, 0.05)), "turning along it");
        assert!(!g.allows(Vec2::new(0.05, 0.0)), "faster at it: braking segment 0.03 + 0.1225 m reaches it");
    }
}
