//! Ψ between two robots: the safe part of another robot's dangerous region, by mutual braking.
//!
//! (35) lets a robot keep heading at an obstacle while it can still cancel their relative
//! velocity by braking at amax along `e(Vi)`. That is exact for one obstacle. With two robots
//! closing from either side (neighbours on a ring converging on its centre) each Ψ assumes a
//! braking direction of its own, and no single braking serves both: the robot brakes along its
//! own velocity, the relative velocities shrink only as fast as the headings differ, and the
//! robots met while braking (ring of 16, 3 diameters apart: every robot in contact at 8 s
//! although each step was in Ū_safe). A robot that avoids reciprocally assumes that the other
//! does the same; so for another robot the safe part is required to be *passively safe*: after
//! this period both robots brake along their own velocities at amax to rest, and the relative
//! path of that manoeuvre must keep the centres `keep_m` apart. For a static obstacle braking
//! along the own velocity is braking along `e(Vi)`, and (35) is already that test.

use crate::Vec2;

/// Samples of the braking phase (the relative path between samples is taken as straight: its
/// curvature error is below 0.1 mm at the paper's speeds).
const BRAKING_SAMPLES: usize = 12;

/// The mutual-braking test for one other robot, in the decision frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MutualStop {
    /// The other robot's centre relative to this robot's centre.
    pub center: Vec2,
    /// The distance the centres must keep: this robot's radius plus margin plus the other's radius.
    pub keep_m: f64,
    /// This robot's actual velocity now.
    pub velocity_now: Vec2,
    /// The velocity the decision point is added to (the planning velocity: at rest the virtual one).
    pub planning_velocity: Vec2,
    /// The other robot's velocity.
    pub other_velocity: Vec2,
    /// Braking deceleration of both robots (this robot's amax: the other's is not sensed).
    pub max_accel_mps2: f64,
    /// T1.
    pub period_s: f64,
}

fn segment_distance(c: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 { ((c - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (a + ab * t - c).length()
}

/// Braking from velocity `v` at `a`: its speed, direction and stopping time, computed once
/// for all the samples (the same operations, in the same order, as per sample).
#[derive(Clone, Copy)]
struct Braking {
    v: Vec2,
    speed: f64,
    direction: Vec2,
    stop_s: f64,
    a: f64,
}

impl Braking {
    fn new(v: Vec2, a: f64) -> Self {
        let speed = v.length();
        Braking { v, speed, direction: v / speed, stop_s: speed / a, a }
    }

    /// Position after braking for `t` seconds (to rest, then still).
    fn at(&self, t: f64) -> Vec2 {
        if self.speed <= 0.0 {
            return Vec2::ZERO;
        }
        let t = t.min(self.stop_s);
        self.v * t - self.direction * (0.5 * self.a * t * t)
    }
}

/// The other robot's braking and speed ([`MutualStop::other_braking`]).
#[derive(Clone, Copy)]
pub(super) struct OtherBraking {
    braking: Braking,
    speed: f64,
}

/// The relative path of one decision ([`MutualStop::relative_path`]).
#[derive(Clone, Copy)]
pub(super) struct RelativePath {
    mid: Vec2,
    start: Vec2,
    own: Braking,
    other: Braking,
    duration: f64,
}

impl RelativePath {
    /// Points on the path.
    pub(super) const POINTS: usize = BRAKING_SAMPLES + 3;

    /// A bound on how far a braking sample lies from the period's end: each robot's braking
    /// displacement is at most its stopping distance `|v|² / 2a` (in exact arithmetic).
    pub(super) fn braking_reach(&self) -> f64 {
        let stop = |b: &Braking| if b.speed > 0.0 { 0.5 * b.speed * b.stop_s } else { 0.0 };
        stop(&self.own) + stop(&self.other)
    }

    /// This robot's speed after the period, `|after|`.
    pub(super) fn own_speed(&self) -> f64 {
        self.own.speed
    }

    /// The distance from `c` to a parallelogram that holds every braking sample and the
    /// segments between them (in exact arithmetic): each robot brakes along a fixed direction
    /// over at most its stopping distance `|v|² / 2a`, so the relative displacement from the
    /// period's end is `α A - β B` with `α, β` in `[0, 1]`, `A` and `B` the two robots'
    /// stopping displacements. 0 where `c` is inside.
    pub(super) fn braking_distance_from(&self, c: Vec2) -> f64 {
        let stop = |b: &Braking| if b.speed > 0.0 { b.direction * (0.5 * b.speed * b.stop_s) } else { Vec2::ZERO };
        let (a, b) = (stop(&self.own), stop(&self.other));
        let corners = [self.start, self.start + a, self.start + a - b, self.start - b];
        let mut least = f64::INFINITY;
        let (mut left, mut right) = (false, false);
        for k in 0..4 {
            let (u, v) = (corners[k], corners[(k + 1) % 4]);
            least = least.min(crate::geometry::distance_to_segment(c, u, v));
            let side = (v - u).perp_dot(c - u);
            left |= side > 0.0;
            right |= side < 0.0;
        }
        if left && right {
            least
        } else {
            0.0
        }
    }

    /// Point `k` (`k < POINTS`): the origin, the period's middle and end, braking sample `k - 2`.
    pub(super) fn point(&self, k: usize) -> Vec2 {
        match k {
            0 => Vec2::ZERO,
            1 => self.mid,
            2 => self.start,
            _ => {
                let t = self.duration * (k - 2) as f64 / BRAKING_SAMPLES as f64;
                self.start + self.own.at(t) - self.other.at(t)
            }
        }
    }
}

/// Margin (m) by which the quick bound of [`MutualStop::allows`] must clear `keep_m` before it
/// decides alone: far above the rounding of the sampled path (about 1e-15 m at these sizes).
pub(super) const BOUND_MARGIN_M: f64 = 1e-9;

impl MutualStop {
    /// The least distance between the centres along the manoeuvre: decision `p` for one period,
    /// then both robots brake to rest.
    pub fn least_distance(&self, p: Vec2) -> f64 {
        self.least_distance_above(p, f64::NEG_INFINITY)
    }

    /// [`MutualStop::least_distance`], except that once it is certain to be below `floor` (a
    /// segment of the path comes closer) it returns that segment's distance at once.
    fn least_distance_above(&self, p: Vec2, floor: f64) -> f64 {
        let t1 = self.period_s;
        let a = self.max_accel_mps2;
        let after = self.planning_velocity + p;
        // During the period the velocity changes linearly from now to `after`.
        let own_period = (self.velocity_now + after) * (0.5 * t1);
        let other_period = self.other_velocity * t1;
        let mut least = f64::INFINITY;
        let mut last = Vec2::ZERO;
        let mid = (self.velocity_now * 0.75 + after * 0.25) * (0.5 * t1) - self.other_velocity * (0.5 * t1);
        for point in [mid, own_period - other_period] {
            least = least.min(segment_distance(self.center, last, point));
            if least < floor {
                return least;
            }
            last = point;
        }
        let start = last;
        let (own, other) = (Braking::new(after, a), Braking::new(self.other_velocity, a));
        let duration = (after.length().max(self.other_velocity.length())) / a;
        for k in 1..=BRAKING_SAMPLES {
            let t = duration * k as f64 / BRAKING_SAMPLES as f64;
            let point = start + own.at(t) - other.at(t);
            least = least.min(segment_distance(self.center, last, point));
            if least < floor {
                return least;
            }
            last = point;
        }
        least
    }

    /// The relative path of decision `p` whose points [`MutualStop::least_distance`] joins by
    /// segments (the start, the period's middle and end, then the braking samples), each point
    /// computed on demand by the same operations, so that the least
    /// [`MutualStop::segment_distance`] of consecutive points is `least_distance(p)` bit for
    /// bit, in any order of the segments.
    pub(super) fn relative_path(&self, p: Vec2) -> RelativePath {
        self.relative_path_with(p, &self.other_braking())
    }

    /// The other robot's braking, the same for every decision.
    pub(super) fn other_braking(&self) -> OtherBraking {
        OtherBraking {
            braking: Braking::new(self.other_velocity, self.max_accel_mps2),
            speed: self.other_velocity.length(),
        }
    }

    /// [`MutualStop::relative_path`] with the other's braking computed once.
    pub(super) fn relative_path_with(&self, p: Vec2, other: &OtherBraking) -> RelativePath {
        let t1 = self.period_s;
        let a = self.max_accel_mps2;
        let after = self.planning_velocity + p;
        let own_period = (self.velocity_now + after) * (0.5 * t1);
        let other_period = self.other_velocity * t1;
        let mid = (self.velocity_now * 0.75 + after * 0.25) * (0.5 * t1) - self.other_velocity * (0.5 * t1);
        let start = own_period - other_period;
        let own = Braking::new(after, a);
        // `own.speed` is `after.length()`, by the same operations.
        let duration = (own.speed.max(other.speed)) / a;
        RelativePath { mid, start, own, other: other.braking, duration }
    }

    /// The distance from the other's centre to the segment `[a, b]` of the relative path.
    pub(super) fn segment_distance(&self, a: Vec2, b: Vec2) -> f64 {
        segment_distance(self.center, a, b)
    }

    /// Whether decision `p` is passively safe against this robot: `least_distance(p) >= keep_m`.
    ///
    /// Quick acceptance first: every sampled point of the braking phase lies within
    /// `|start| + (|after|² + |v_other|²) / 2a` of the origin (each robot's braking displacement
    /// is at most its stopping distance), and the period's two points are known, so no segment
    /// comes closer to the other's centre than `|c|` less the largest of those radii. Where that
    /// clears `keep_m` by [`BOUND_MARGIN_M`], the sampled test cannot fail; otherwise it runs,
    /// and stops at the first segment closer than `keep_m`. The answer is the full test's.
    pub fn allows(&self, p: Vec2) -> bool {
        if self.center.length() - self.reach(p) >= self.keep_m + BOUND_MARGIN_M {
            return true;
        }
        self.least_distance_above(p, self.keep_m) >= self.keep_m
    }

    /// A bound on how far from the start the relative path of decision `p` goes: no sampled
    /// point of [`MutualStop::least_distance`] is farther from the origin (see
    /// [`MutualStop::allows`]), so `least_distance(p) >= |center| - reach(p)`, up to rounding.
    pub fn reach(&self, p: Vec2) -> f64 {
        let t1 = self.period_s;
        let a = self.max_accel_mps2;
        let after = self.planning_velocity + p;
        let mid = (self.velocity_now * 0.75 + after * 0.25) * (0.5 * t1) - self.other_velocity * (0.5 * t1);
        let start = (self.velocity_now + after) * (0.5 * t1) - self.other_velocity * t1;
        let braking = (after.length_squared() + self.other_velocity.length_squared()) / (2.0 * a);
        mid.length().max(start.length() + braking)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn converging(gap: f64) -> MutualStop {
        // Two robots 22.5° apart heading for the same point at 0.5 m/s, the other to the left.
        let heading = 22.5f64.to_radians();
        let other_velocity = Vec2::new(heading.cos(), heading.sin()) * 0.5;
        let v = Vec2::new(0.5, 0.0);
        let rel = v - other_velocity;
        // The other's centre straight along the relative velocity.
        MutualStop {
            center: rel.normalize() * (0.65 + gap),
            keep_m: 0.65,
            velocity_now: v,
            planning_velocity: v,
            other_velocity,
            max_accel_mps2: 0.5,
            period_s: 0.1,
        }
    }

    #[test]
    fn braking_together_covers_half_the_relative_stopping_path() {
        // Both at 0.5 m/s: each stops within 0.25 m along its own heading, so the relative
        // path is 0.25 |e1 - e2| = 0.098 m long, plus the period's 0.0195 m at full speed.
        let m = converging(0.0);
        let rel_speed = (m.velocity_now - m.other_velocity).length();
        let path = rel_speed * 0.1 + 0.5 / (2.0 * 0.5) * rel_speed;
        let end = m.least_distance(Vec2::ZERO);
        assert!(!m.allows(Vec2::ZERO), "touching already: {end}");
        assert!(converging(path + 0.002).allows(Vec2::ZERO), "room for the whole manoeuvre");
        assert!(!converging(path - 0.002).allows(Vec2::ZERO), "2 mm short");
        // The paper's stopping distance Vi² / 2 amax would claim 0.038 m enough.
        assert!(rel_speed * rel_speed / (2.0 * 0.5) < 0.04 && path > 0.11);
    }

    #[test]
    fn the_relative_path_gives_the_least_distance_bit_for_bit() {
        for gap in [-0.05, 0.0, 0.03, 0.11, 0.4] {
            let m = converging(gap);
            for p in [Vec2::ZERO, Vec2::new(-0.05, 0.0), Vec2::new(0.01, 0.03), Vec2::new(-0.4, -0.02)] {
                let path = m.relative_path(p);
                let least = (1..RelativePath::POINTS)
                    .map(|k| m.segment_distance(path.point(k - 1), path.point(k)))
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(least.to_bits(), m.least_distance(p).to_bits(), "gap {gap}, p {p}");
            }
        }
    }

    #[test]
    fn braking_now_shortens_the_path() {
        let m = converging(0.11);
        assert!(!m.allows(Vec2::ZERO), "coasting one more period is too far");
        assert!(m.least_distance(Vec2::new(-0.05, 0.0)) > m.least_distance(Vec2::ZERO), "braking helps");
    }
}
