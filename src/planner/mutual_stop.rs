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

/// Position after braking from velocity `v` at `a` for `t` seconds (to rest, then still).
fn braked(v: Vec2, a: f64, t: f64) -> Vec2 {
    let speed = v.length();
    if speed <= 0.0 {
        return Vec2::ZERO;
    }
    let t = t.min(speed / a);
    v * t - v / speed * (0.5 * a * t * t)
}

impl MutualStop {
    /// The least distance between the centres along the manoeuvre: decision `p` for one period,
    /// then both robots brake to rest.
    pub fn least_distance(&self, p: Vec2) -> f64 {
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
            last = point;
        }
        let start = last;
        let duration = (after.length().max(self.other_velocity.length())) / a;
        for k in 1..=BRAKING_SAMPLES {
            let t = duration * k as f64 / BRAKING_SAMPLES as f64;
            let point = start + braked(after, a, t) - braked(self.other_velocity, a, t);
            least = least.min(segment_distance(self.center, last, point));
            last = point;
        }
        least
    }

    /// Whether decision `p` is passively safe against this robot.
    pub fn allows(&self, p: Vec2) -> bool {
        self.least_distance(p) >= self.keep_m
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
    fn braking_now_shortens_the_path() {
        let m = converging(0.11);
        assert!(!m.allows(Vec2::ZERO), "coasting one more period is too far");
        assert!(m.least_distance(Vec2::new(-0.05, 0.0)) > m.least_distance(Vec2::ZERO), "braking helps");
    }
}
