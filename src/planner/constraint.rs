//! Dynamic constraints (29)-(30): the constraint circle, the speed limit and Ωfea.
//!
//! The speed limit is either the paper's linear cap (29b) `x <= Vmax - Vr`, which a lateral
//! change exceeds (a decision `(Vmax - Vr, ±T1 amax)` gives `|v| = sqrt(Vmax² + (T1 amax)²)`),
//! or, by default, the exact disc of admissible velocities `(Vr + x)² + y² <= Vmax²` in the
//! decision frame (x along v, y to its left; Vr the planning speed): its centre is `(-Vr, 0)`,
//! its radius Vmax (`planner.speed_limit`, README "What the project chose").

use crate::model::SpeedLimit;
use crate::scratch::ScratchVec;
use crate::Vec2;

/// Radius of the constraint circle (29a): `x² + y² <= (T1 amax)²`.
pub fn constraint_circle_radius(period_s: f64, max_accel_mps2: f64) -> f64 {
    period_s * max_accel_mps2
}

/// The speed cap (29b): `x <= Vmax - Vr`.
pub fn speed_cap_x(max_speed_mps: f64, speed_mps: f64) -> f64 {
    max_speed_mps - speed_mps
}

/// The speed constraint of Ωfea.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedConstraint {
    /// The paper's linear cap (29b): `x <= cap_x` with `cap_x = Vmax - Vr`.
    Cap {
        /// `Vmax - Vr`.
        cap_x: f64,
    },
    /// The exact speed disc `(Vr + x)² + y² <= radius²`: centre `(-Vr, 0)`.
    Disc {
        /// Vr, the planning speed (the disc's centre is `(-Vr, 0)`).
        speed: f64,
        /// The disc's radius: Vmax, or `Vr - T1 amax` where that is larger (the robot is more
        /// than one period of braking above Vmax: no point of the constraint circle is within
        /// Vmax, and the disc is widened until it touches the circle at full braking
        /// `(-T1 amax, 0)`, the circle's point nearest the speed disc).
        radius: f64,
    },
}

/// Ωfea (30): the intersection of the constraint circle and the speed limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeasibleSet {
    /// `T1 amax`.
    pub radius: f64,
    /// The speed limit: the cap (29b) or the exact disc.
    pub speed: SpeedConstraint,
}

impl FeasibleSet {
    /// Ωfea with the paper's cap (29b) `x <= cap_x`.
    pub fn with_cap(radius: f64, cap_x: f64) -> Self {
        FeasibleSet { radius, speed: SpeedConstraint::Cap { cap_x } }
    }

    /// Ωfea with the exact speed disc for planning speed `speed_mps` and `Vmax`. The disc is
    /// widened to `Vr - T1 amax` when Vmax is smaller, so that Ωfea is never empty (it is then
    /// the one point `(-T1 amax, 0)`, full braking).
    pub fn with_disc(radius: f64, max_speed_mps: f64, speed_mps: f64) -> Self {
        let disc = max_speed_mps.max(speed_mps - radius);
        FeasibleSet { radius, speed: SpeedConstraint::Disc { speed: speed_mps, radius: disc } }
    }

    /// Ωfea for the scenario's choice of speed limit.
    pub fn new(limit: SpeedLimit, radius: f64, max_speed_mps: f64, speed_mps: f64) -> Self {
        match limit {
            SpeedLimit::Paper => Self::with_cap(radius, speed_cap_x(max_speed_mps, speed_mps)),
            SpeedLimit::Exact => Self::with_disc(radius, max_speed_mps, speed_mps),
        }
    }

    /// The cap `Vmax - Vr` of (29b), when Ωfea uses it.
    pub fn speed_cap_x(&self) -> Option<f64> {
        match self.speed {
            SpeedConstraint::Cap { cap_x } => Some(cap_x),
            SpeedConstraint::Disc { .. } => None,
        }
    }

    /// The speed disc as (centre, radius), when Ωfea uses it.
    pub fn speed_disc(&self) -> Option<(Vec2, f64)> {
        match self.speed {
            SpeedConstraint::Cap { .. } => None,
            SpeedConstraint::Disc { speed, radius } => Some((Vec2::new(-speed, 0.0), radius)),
        }
    }

    /// Whether `p` is feasible, up to a relative tolerance for points on the boundary.
    pub fn contains(&self, p: Vec2) -> bool {
        let tol = 1e-12 * self.radius.max(1e-12);
        if p.length() > self.radius + tol {
            return false;
        }
        match self.speed {
            SpeedConstraint::Cap { cap_x } => p.x <= cap_x + tol,
            SpeedConstraint::Disc { speed, radius } => Vec2::new(speed + p.x, p.y).length() <= radius + tol,
        }
    }

    /// The point of Ωfea nearest `p` (Euclidean). With the cap this is the paper-mode clamp of
    /// the emergency point, `x` cut to the cap (kept at or above `-T1 amax`), `y` kept, as before
    /// the speed disc existed. With the disc it is the exact projection on the intersection of
    /// two discs: `p` itself, else its projection on the one disc if that lies in the other,
    /// else the nearer crossing point of the two circles.
    pub fn nearest_point(&self, p: Vec2) -> Vec2 {
        match self.speed {
            SpeedConstraint::Cap { cap_x } => Vec2::new(p.x.min(cap_x.max(-self.radius)), p.y),
            SpeedConstraint::Disc { speed, radius } => {
                if self.contains(p) {
                    return p;
                }
                let r = self.radius;
                let on_circle = if p.length() > r { p * (r / p.length()) } else { p };
                if self.contains(on_circle) {
                    return on_circle;
                }
                let centre = Vec2::new(-speed, 0.0);
                let d = p - centre;
                if d.length() > 0.0 {
                    let on_disc = centre + d * (radius / d.length());
                    if self.contains(on_disc) {
                        return on_disc;
                    }
                }
                circle_crossings(r, speed, radius)
                    .iter()
                    .copied()
                    .min_by(|a, b| (*a - p).length().total_cmp(&(*b - p).length()))
                    .unwrap_or(Vec2::new(-r, 0.0))
            }
        }
    }
}

/// The crossing points (none, one or two) of the constraint circle `|p| = r` and the speed
/// circle `|p + (Vr, 0)| = vmax`. Subtracting the two equations gives the common chord
/// `x = ((vmax - Vr)(vmax + Vr) - r²) / (2 Vr)` (factored against cancellation), then
/// `y = ±sqrt(r² - x²)`; a tangency up to rounding counts as one point.
pub fn circle_crossings(r: f64, speed: f64, vmax: f64) -> ScratchVec<Vec2> {
    let mut out = ScratchVec::new();
    if speed.is_nan() || speed <= 0.0 {
        return out;
    }
    let x = ((vmax - speed) * (vmax + speed) - r * r) / (2.0 * speed);
    let mut h2 = r * r - x * x;
    if !h2.is_finite() {
        return out;
    }
    if h2 < 0.0 {
        if h2 < -1e-12 * r * r {
            return out;
        }
        h2 = 0.0;
    }
    let h = h2.sqrt();
    if h == 0.0 {
        out.push(Vec2::new(x.clamp(-r, r), 0.0));
    } else {
        out.extend([Vec2::new(x, h), Vec2::new(x, -h)]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_values() {
        let f = FeasibleSet::with_cap(constraint_circle_radius(0.1, 0.5), speed_cap_x(0.5, 0.48));
        assert!((f.radius - 0.05).abs() < 1e-15, "T1 amax = 0.05");
        assert!(f.contains(Vec2::new(0.02, 0.0)), "below the cap");
        assert!(!f.contains(Vec2::new(0.03, 0.0)), "above the cap");
        assert!(!f.contains(Vec2::new(0.0, 0.051)), "outside the circle");
        // The paper's cap admits a lateral change at Vmax that exceeds Vmax.
        let at_vmax = FeasibleSet::with_cap(0.05, speed_cap_x(0.5, 0.5));
        assert!(at_vmax.contains(Vec2::new(0.0, 0.05)), "cap: turning at Vmax is allowed");
        assert!(Vec2::new(0.5, 0.05).length() > 0.5024, "and gives |v| = 0.5025 m/s");
    }

    #[test]
    fn the_exact_disc_forbids_a_turn_at_vmax_that_speeds_up() {
        let f = FeasibleSet::with_disc(0.05, 0.5, 0.5);
        assert!(!f.contains(Vec2::new(0.0, 0.05)), "a pure turn at Vmax speeds up");
        // On the speed circle: (0.5 + x)² + 0.03² = 0.25.
        let x = (0.25f64 - 0.03 * 0.03).sqrt() - 0.5;
        assert!(f.contains(Vec2::new(x, 0.03)) && f.contains(Vec2::new(x, -0.03)), "on the circle");
        assert!(!f.contains(Vec2::new(x + 1e-9, 0.03)), "just outside");
        assert!(f.contains(Vec2::new(-0.05, 0.0)) && f.contains(Vec2::ZERO), "braking and coasting");
        let below = FeasibleSet::with_disc(0.05, 0.5, 0.3);
        assert!(below.contains(Vec2::new(0.05, 0.0)) && below.contains(Vec2::new(0.0, 0.05)), "far below Vmax");
    }

    #[test]
    fn circles_cross_on_the_common_chord() {
        for &(speed, vmax) in &[(0.5, 0.5), (0.48, 0.5), (0.52, 0.5), (0.45, 0.5), (0.05, 0.08)] {
            let pts = circle_crossings(0.05, speed, vmax);
            assert_eq!(pts.len(), 2, "two crossings for Vr = {speed}");
            for &p in pts.iter() {
                assert!((p.length() - 0.05).abs() < 1e-15, "on the constraint circle: {p}");
                assert!(((Vec2::new(speed + p.x, p.y)).length() - vmax).abs() < 1e-15, "on the speed circle: {p}");
            }
        }
        assert!(circle_crossings(0.05, 0.3, 0.5).is_empty(), "disc holds the whole circle");
        assert!(circle_crossings(0.05, 0.6, 0.5).is_empty(), "more than a period above Vmax");
    }

    #[test]
    fn above_vmax_by_more_than_a_period_only_full_braking_is_left() {
        let f = FeasibleSet::with_disc(0.05, 0.5, 0.6);
        let (centre, disc) = f.speed_disc().expect("a disc");
        assert!(centre == Vec2::new(-0.6, 0.0) && (disc - 0.55).abs() < 1e-15, "disc widened to Vr - T1 amax");
        assert!(f.contains(Vec2::new(-0.05, 0.0)), "full braking");
        assert!(!f.contains(Vec2::new(-0.05 * 0.999, 0.05 * 0.0447)), "nothing else on the circle");
        assert!(!f.contains(Vec2::new(-0.049, 0.0)), "nor inside it");
        let touch = circle_crossings(0.05, 0.6, 0.55);
        assert!(!touch.is_empty(), "the circles touch");
        for &p in touch.iter() {
            // Tangency up to rounding: y = ±sqrt(h²) with h² of a few ulps of r² is ~1e-9.
            assert!((p - Vec2::new(-0.05, 0.0)).length() < 1e-8, "tangent at full braking: {p}");
            assert!(f.contains(p), "and in Ωfea: {p}");
        }
        // Just above Vmax (tracking error, initial velocity): the disc misses the origin, but
        // Ωfea is a lens around full braking.
        let g = FeasibleSet::with_disc(0.05, 0.5, 0.52);
        assert!(!g.contains(Vec2::ZERO) && g.contains(Vec2::new(-0.03, 0.0)), "must slow down");
    }

    #[test]
    fn nearest_point_projects_on_the_lens() {
        let f = FeasibleSet::with_disc(0.05, 0.5, 0.5);
        for k in 0..360 {
            let t = (k as f64).to_radians();
            for s in [0.02, 0.05, 0.2] {
                let p = Vec2::new(t.cos(), t.sin()) * s;
                let q = f.nearest_point(p);
                assert!(f.contains(q), "projection of {p} feasible: {q}");
                // No feasible point on a fine polar grid is nearer.
                let d = (q - p).length();
                for i in 0..=50 {
                    for j in 0..72 {
                        let u = (j as f64 * 5.0).to_radians();
                        let c = Vec2::new(u.cos(), u.sin()) * (0.05 * i as f64 / 50.0);
                        if f.contains(c) {
                            assert!((c - p).length() >= d - 1e-12, "{c} nearer to {p} than {q}");
                        }
                    }
                }
            }
        }
        let paper = FeasibleSet::with_cap(0.05, 0.01);
        assert_eq!(paper.nearest_point(Vec2::new(0.04, 0.02)), Vec2::new(0.01, 0.02), "cap clamps x");
    }
}
