//! One obstacle's constraint in the decision-making space: its dangerous region (the band (28),
//! or the exact cone of docs/METHOD.md section 6b at low relative speed) and its safe part Ψi.

use super::decision_line::{DangerousBand, DecisionLine};
use super::mutual_stop::MutualStop;
use crate::geometry::{perp, unit};
use crate::Vec2;
use std::f64::consts::PI;

/// Tolerance (m/s) within which a point on a boundary line counts as on its allowed side.
pub(crate) const LINE_EPS: f64 = 1e-12;
/// Angular tolerance for the exact cone's boundary rays.
const ANGLE_EPS: f64 = 1e-9;

/// The exact cone (docs/METHOD.md section 6b): `Vi + Δv` must point outside the directions
/// `(αi + γ̄i-, αi + γ̄i+)`, in the decision frame. Its boundary: two rays from the apex
/// `-Vi (cos αi, sin αi)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactCone {
    /// The relative velocity in the decision frame, `Vi (cos αi, sin αi)`.
    pub relative_velocity: Vec2,
    /// The centre direction `αi + (γ̄+ + γ̄-) / 2`.
    pub center_rad: f64,
    /// The half-opening `(γ̄+ - γ̄-) / 2` (π or more blocks every direction).
    pub half_width_rad: f64,
    /// `e(center_rad)`, precomputed for [`ExactCone::contains`].
    axis: Vec2,
    /// `e(half_width_rad) = (cos, sin)` of the half-opening, precomputed for the boundary rays
    /// (each `axis` turned by `±half_width_rad`) and `cos_limit`.
    half: Vec2,
    /// `cos(half_width_rad - ANGLE_EPS)`, precomputed for [`ExactCone::contains`].
    cos_limit: f64,
}

impl ExactCone {
    /// The cone for relative velocity `Vi` at angle `αi`, and redesigned angles `γ̄±`.
    pub fn new(alpha_rad: f64, relative_speed_mps: f64, gamma_plus_rad: f64, gamma_minus_rad: f64) -> Self {
        Self::along(alpha_rad, unit(alpha_rad), relative_speed_mps, gamma_plus_rad, gamma_minus_rad)
    }

    /// [`ExactCone::new`] given the direction `e(αi)` as well as `αi` (`e_alpha` is
    /// `(cos αi, sin αi)`, for a caller that has it as a vector).
    pub fn along(
        alpha_rad: f64,
        e_alpha: Vec2,
        relative_speed_mps: f64,
        gamma_plus_rad: f64,
        gamma_minus_rad: f64,
    ) -> Self {
        let center_rad = alpha_rad + 0.5 * (gamma_plus_rad + gamma_minus_rad);
        let half_width_rad = 0.5 * (gamma_plus_rad - gamma_minus_rad);
        let half = unit(half_width_rad);
        // `cos(w - ε) = cos w cos ε + sin w sin ε`, and in f64 `cos ε = 1`, `sin ε = ε` (ε = 1e-9).
        let cos_limit = if half_width_rad - ANGLE_EPS > 0.0 { half.x + half.y * ANGLE_EPS } else { 2.0 };
        ExactCone {
            relative_velocity: e_alpha * relative_speed_mps,
            center_rad,
            half_width_rad,
            axis: unit(center_rad),
            half,
            cos_limit,
        }
    }

    /// The apex `-Vi (cos αi, sin αi)`: the decision that cancels the relative velocity.
    pub fn apex(&self) -> Vec2 {
        -self.relative_velocity
    }

    /// Whether `Vi + p` points strictly inside the cone: its angle to the centre direction is
    /// below the half-opening (compared through cosines: no arctangent).
    pub fn contains(&self, p: Vec2) -> bool {
        // A relative velocity of zero never closes in: the apex is always clear.
        let w = self.relative_velocity + p;
        let len2 = w.length_squared();
        if len2 <= 1e-30 {
            return false;
        }
        if self.half_width_rad >= PI {
            return true;
        }
        w.dot(self.axis) > len2.sqrt() * self.cos_limit
    }

    /// The lines through the two boundary rays (none when the cone is every direction).
    pub fn lines(&self) -> impl Iterator<Item = DecisionLine> {
        let edges = (self.half_width_rad < PI).then(|| {
            let apex = self.apex();
            // `e(center ± w)`: the axis turned by `±w`.
            let (a, h) = (self.axis, self.half);
            let plus = Vec2::new(a.x * h.x - a.y * h.y, a.x * h.y + a.y * h.x);
            let minus = Vec2::new(a.x * h.x + a.y * h.y, a.y * h.x - a.x * h.y);
            [plus, minus].map(|e| {
                let normal = perp(e);
                DecisionLine { normal, offset: normal.dot(apex) }
            })
        });
        edges.into_iter().flatten()
    }
}

/// The safe part Ψi (37): the points of the dangerous region with `direction · p <= bound`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafePart {
    /// `e(Vi)` in the decision frame, `(cos αi, sin αi)`.
    pub direction: Vec2,
    /// The bound of (35)-(38) (`-∞`: no point of the band is safe by (35) itself).
    pub bound: f64,
    /// Full braking along `e(Vi)`, `-T1 amax e(Vi)`, where it stops the robot within li plus
    /// `PSI_DISTANCE_SLACK_M` (planner/decide.rs) although (35) with the exact li just misses the
    /// circle: an isolated safe point (see that constant for why).
    pub brake_point: Option<Vec2>,
}

impl SafePart {
    /// Whether the band point `p` is safe.
    pub fn contains(&self, p: Vec2) -> bool {
        self.direction.dot(p) <= self.bound + LINE_EPS
            || self.brake_point.is_some_and(|b| (p - b).length_squared() <= LINE_EPS * LINE_EPS)
    }
}

/// One considered obstacle's constraint.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleConstraint {
    /// The dangerous band (28) between DLi- and DLi+.
    pub band: DangerousBand,
    /// The exact cone, where the low-speed model replaced the band.
    pub cone: Option<ExactCone>,
    /// Ψi; `None` where no point of the dangerous region is safe.
    pub safe: Option<SafePart>,
    /// For another robot: Ψi holds only where braking together keeps the two apart
    /// (see [`MutualStop`]).
    pub mutual: Option<MutualStop>,
}

impl ObstacleConstraint {
    /// Whether `p` lies in the dangerous region Di.
    pub fn in_danger(&self, p: Vec2) -> bool {
        match &self.cone {
            Some(cone) => cone.contains(p),
            None => self.band.contains(p, LINE_EPS),
        }
    }

    /// `p ∈ U_avoid^i = R² \ Di` (39).
    pub fn allows_avoid(&self, p: Vec2) -> bool {
        !self.in_danger(p)
    }

    /// `p ∈ U_safe^i = R² \ (Di \ Ψi)` (39).
    pub fn allows_safe(&self, p: Vec2) -> bool {
        !self.in_danger(p) || (self.safe.is_some_and(|s| s.contains(p)) && self.mutual.is_none_or(|m| m.allows(p)))
    }

    /// The boundary lines that can hold the minimiser: the DLs (or cone rays) and the Ψ line.
    pub fn boundary_lines(&self, out: &mut Vec<DecisionLine>) {
        match &self.cone {
            Some(cone) => out.extend(cone.lines()),
            None => out.extend(self.band.lines()),
        }
        if let Some(s) = self.safe {
            if s.bound.is_finite() {
                out.push(DecisionLine { normal: s.direction, offset: s.bound });
            }
        }
    }

    /// Points that can hold the minimiser besides line crossings: the cone's apex, and the
    /// isolated braking point of Ψ.
    pub fn boundary_points(&self, out: &mut Vec<Vec2>) {
        out.extend(self.cone.map(|c| c.apex()));
        out.extend(self.safe.and_then(|s| s.brake_point));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cone_blocks_velocity_changes_that_aim_inside() {
        // Slow relative velocity 0.04 along +x, cone ±0.3 rad about it.
        let cone = ExactCone::new(0.0, 0.04, 0.3, -0.3);
        assert!(cone.contains(Vec2::new(0.01, 0.0)), "still heading in");
        assert!(!cone.contains(Vec2::new(0.0, 0.05)), "turned 51° away");
        assert!(!cone.contains(Vec2::new(-0.04, 0.0)), "relative velocity cancelled");
        assert!(!cone.contains(Vec2::new(-0.05, 0.0)), "backing off");
        for l in cone.lines() {
            assert!(l.side(cone.apex()).abs() < 1e-15, "rays pass through the apex");
        }
    }

    #[test]
    fn the_cones_rays_and_limit_from_vectors_are_those_of_the_angles() {
        // The boundary rays (the axis turned by ±w) and the cosine limit (from cos w and sin w)
        // against the lines through `e(center ± w)` and `cos(w - ε)`, for cones of every
        // opening up to π and every direction.
        let mut next = crate::test_support::uniform(5);
        for case in 0..2000 {
            let alpha = (2.0 * next() - 1.0) * PI;
            let (plus, minus) = (PI * next(), -PI * next());
            let cone = ExactCone::new(alpha, 0.5 * next(), plus, minus);
            let lines: Vec<DecisionLine> = cone.lines().collect();
            assert_eq!(lines.len(), 2, "case {case}");
            for (l, a) in
                lines.iter().zip([cone.center_rad + cone.half_width_rad, cone.center_rad - cone.half_width_rad])
            {
                let normal = perp(unit(a));
                assert!((l.normal - normal).length() < 1e-15, "case {case}: normal {} against {normal}", l.normal);
                assert!((l.offset - normal.dot(cone.apex())).abs() < 1e-15, "case {case}: offset");
            }
            let limit = cone.half_width_rad - ANGLE_EPS;
            if limit > 0.0 {
                assert!(
                    (cone.cos_limit - limit.cos()).abs() < 1e-15,
                    "case {case}: {} against {}",
                    cone.cos_limit,
                    limit.cos()
                );
            }
        }
    }

    #[test]
    fn band_model_with_psi() {
        let c = ObstacleConstraint {
            band: DangerousBand::new(0.0, 0.5, 0.6, -0.6),
            cone: None,
            safe: Some(SafePart { direction: Vec2::X, bound: -0.01, brake_point: None }),
            mutual: None,
        };
        let p = Vec2::new(-0.02, 0.0);
        assert!(!c.allows_avoid(p) && c.allows_safe(p), "braking point is in Ψ");
        assert!(!c.allows_safe(Vec2::new(0.0, 0.0)), "coasting is not safe");
    }
}
