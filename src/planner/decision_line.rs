//! Decision-making lines (25), (27), their normal points (Prop. 3) and the dangerous band (28).

use crate::geometry::{perp, unit};
use crate::Vec2;

/// A line `normal · p = offset` in the decision-making space (`p = (x, y)`, robot velocity
/// frame, m/s); `normal` is a unit vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecisionLine {
    /// Unit normal.
    pub normal: Vec2,
    /// Offset along the normal.
    pub offset: f64,
}

impl DecisionLine {
    /// Signed value `normal · p - offset`.
    pub fn side(&self, p: Vec2) -> f64 {
        self.normal.dot(p) - self.offset
    }
}

/// Decision-making line (25) / (27): `-x sin α + y cos α = V γ`: to first order, the velocity
/// changes that turn the relative velocity (speed `V`, angle `α` from the robot's velocity) by
/// `γ`.
pub fn decision_line(alpha_rad: f64, relative_speed_mps: f64, gamma_rad: f64) -> DecisionLine {
    decision_line_along(unit(alpha_rad), relative_speed_mps, gamma_rad)
}

/// [`decision_line`] from the direction `e(α) = (cos α, sin α)` instead of `α` (its normal is
/// `e(α)` turned by +90°), for a caller that has the direction as a vector.
pub fn decision_line_along(e_alpha: Vec2, relative_speed_mps: f64, gamma_rad: f64) -> DecisionLine {
    DecisionLine { normal: perp(e_alpha), offset: relative_speed_mps * gamma_rad }
}

/// Normal point of a DL (Prop. 3): its point nearest the origin, `V γ (-sin α, cos α)`; for the
/// goal's DL this is the optimal law (21).
pub fn normal_point(line: &DecisionLine) -> Vec2 {
    line.normal * line.offset
}

/// Dangerous region (28): the open band `lo < normal · p < hi` between DLi- and DLi+.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DangerousBand {
    /// Unit normal `(-sin αi, cos αi)`.
    pub normal: Vec2,
    /// `Vi γ̄i-`.
    pub lo: f64,
    /// `Vi γ̄i+`.
    pub hi: f64,
}

impl DangerousBand {
    /// The band of obstacle i from its relative motion and (redesigned) tangent angles.
    pub fn new(alpha_rad: f64, relative_speed_mps: f64, gamma_plus_rad: f64, gamma_minus_rad: f64) -> Self {
        Self::along(unit(alpha_rad), relative_speed_mps, gamma_plus_rad, gamma_minus_rad)
    }

    /// [`DangerousBand::new`] from the direction `e(αi)` instead of `αi`.
    pub fn along(e_alpha: Vec2, relative_speed_mps: f64, gamma_plus_rad: f64, gamma_minus_rad: f64) -> Self {
        let plus = decision_line_along(e_alpha, relative_speed_mps, gamma_plus_rad);
        let minus = decision_line_along(e_alpha, relative_speed_mps, gamma_minus_rad);
        DangerousBand { normal: plus.normal, lo: minus.offset, hi: plus.offset }
    }

    /// Whether `p` lies strictly inside the band, with a tolerance `eps` that counts points on
    /// (or within `eps` of) a DL as outside.
    pub fn contains(&self, p: Vec2, eps: f64) -> bool {
        let v = self.normal.dot(p);
        v > self.lo + eps && v < self.hi - eps
    }

    /// DLi+ and DLi-.
    pub fn lines(&self) -> [DecisionLine; 2] {
        [DecisionLine { normal: self.normal, offset: self.hi }, DecisionLine { normal: self.normal, offset: self.lo }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_obstacle_lines_are_parallel_to_x() {
        let l = decision_line(0.0, 0.4, 0.25);
        assert!((l.normal - Vec2::Y).length() < 1e-15 && (l.offset - 0.1).abs() < 1e-15, "y = 0.1");
    }

    #[test]
    fn normal_point_is_nearest_and_on_the_line() {
        // Prop. 3 with α = 0.7, V = 0.5, γd = 0.3.
        let l = decision_line(0.7, 0.5, 0.3);
        let n = normal_point(&l);
        assert!(l.side(n).abs() < 1e-15, "on the line");
        let expect = Vec2::new(-(0.7f64).sin(), (0.7f64).cos()) * 0.15;
        assert!((n - expect).length() < 1e-15, "V γ (-sin α, cos α)");
        for k in 0..50 {
            let along = Vec2::new(l.normal.y, -l.normal.x) * (k as f64 * 0.01 - 0.25);
            assert!((n + along).length() >= n.length() - 1e-15, "no point of the line is nearer");
        }
    }

    #[test]
    fn band_is_open() {
        let b = DangerousBand::new(0.0, 0.5, 0.2, -0.1);
        assert!(b.contains(Vec2::new(0.0, 0.0), 1e-12), "origin inside");
        assert!(!b.contains(Vec2::new(0.0, 0.1), 1e-12), "on DL+ is outside");
        assert!(!b.contains(Vec2::new(0.3, -0.06), 1e-12), "below DL-");
    }
}
