//! Dynamic constraints (29)-(30): the constraint circle, the speed cap and Ωfea.

use crate::Vec2;

/// Radius of the constraint circle (29a): `x² + y² <= (T1 amax)²`.
pub fn constraint_circle_radius(period_s: f64, max_accel_mps2: f64) -> f64 {
    period_s * max_accel_mps2
}

/// The speed cap (29b): `x <= Vmax - Vr`.
pub fn speed_cap_x(max_speed_mps: f64, speed_mps: f64) -> f64 {
    max_speed_mps - speed_mps
}

/// Ωfea (30): the intersection of the constraint circle and the speed cap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeasibleSet {
    /// `T1 amax`.
    pub radius: f64,
    /// `Vmax - Vr`.
    pub speed_cap_x: f64,
}

impl FeasibleSet {
    /// Whether `p` is feasible, up to a relative tolerance for points on the boundary.
    pub fn contains(&self, p: Vec2) -> bool {
        let tol = 1e-12 * self.radius.max(1e-12);
        p.length() <= self.radius + tol && p.x <= self.speed_cap_x + tol
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_values() {
        let f = FeasibleSet { radius: constraint_circle_radius(0.1, 0.5), speed_cap_x: speed_cap_x(0.5, 0.48) };
        assert!((f.radius - 0.05).abs() < 1e-15, "T1 amax = 0.05");
        assert!(f.contains(Vec2::new(0.02, 0.0)), "below the cap");
        assert!(!f.contains(Vec2::new(0.03, 0.0)), "above the cap");
        assert!(!f.contains(Vec2::new(0.0, 0.051)), "outside the circle");
    }
}
