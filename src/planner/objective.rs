//! Goal guidance (9)-(10) and the evaluation function (47)-(50), with the GG speed demand.

use crate::geometry::{angle_of, wrap_angle};
use crate::Vec2;

/// The goal terms (9)-(10), (42) and the project's speed demand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalTerms {
    /// `Vd = min(Vmax, |G - R|)` (10).
    pub desired_speed_mps: f64,
    /// `γd`: angle from v to the goal direction (9).
    pub gamma_d_rad: f64,
    /// `γ0 = Vr γd`: the GG line (42) is `y = γ0`.
    pub gamma0: f64,
    /// Speed demand `xg = clamp(Vd - Vr, -T1 amax, T1 amax)`.
    pub xg: f64,
}

/// GG-dynamics (9)-(10) as used by BDMP: the goal as a special obstacle with `V = Vr`, `α = 0`.
pub fn goal_guidance(to_goal: Vec2, velocity: Vec2, max_speed_mps: f64, constraint_radius: f64) -> GoalTerms {
    let speed = velocity.length();
    let desired_speed_mps = max_speed_mps.min(to_goal.length());
    let gamma_d_rad =
        if to_goal.length_squared() > 0.0 { wrap_angle(angle_of(to_goal) - angle_of(velocity)) } else { 0.0 };
    let xg = (desired_speed_mps - speed).clamp(-constraint_radius, constraint_radius);
    GoalTerms { desired_speed_mps, gamma_d_rad, gamma0: speed * gamma_d_rad, xg }
}

/// The evaluation function. The paper's (47) is `J = k1 (x² + y²) + k2 (y - γ0)²`; with
/// `k1 + k2 = 1` it has the minimiser of (48) `J = k1 x² + (y - k2 γ0)²`. The project's one
/// deliberate extension shifts the x term by the GG speed demand:
/// `J = k1 (x - xg)² + (k1 + k2) (y - k2 γ0 / (k1 + k2))²`, which is (48) when `xg = 0` and
/// `k1 + k2 = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    /// Weight of the x term, `k1`.
    pub weight_x: f64,
    /// Weight of the y term, `k1 + k2`.
    pub weight_y: f64,
    /// The unconstrained minimiser `(xg, k2 γ0 / (k1 + k2))`.
    pub target: Vec2,
}

impl Objective {
    /// The objective for weights `k1`, `k2` and the goal terms.
    pub fn new(k1: f64, k2: f64, goal: &GoalTerms) -> Self {
        let weight_y = k1 + k2;
        Objective { weight_x: k1, weight_y, target: Vec2::new(goal.xg, k2 * goal.gamma0 / weight_y) }
    }

    /// `J(p)`.
    pub fn eval(&self, p: Vec2) -> f64 {
        let d = p - self.target;
        self.weight_x * d.x * d.x + self.weight_y * d.y * d.y
    }
}

/// The paper's (47) verbatim: `k1 (x² + y²) + k2 (y - γ0)²`.
pub fn objective_eq47(k1: f64, k2: f64, gamma0: f64, p: Vec2) -> f64 {
    k1 * p.length_squared() + k2 * (p.y - gamma0) * (p.y - gamma0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq47_and_eq48_differ_by_a_constant() {
        // (47) - (48) = k2 (1 - k2) γ0² for every p when k1 + k2 = 1 and xg = 0.
        let goal = GoalTerms { desired_speed_mps: 0.5, gamma_d_rad: 0.6, gamma0: 0.3, xg: 0.0 };
        let j = Objective::new(0.8, 0.2, &goal);
        let c = 0.2 * 0.8 * 0.3 * 0.3;
        for k in 0..100 {
            let p = Vec2::new((k as f64 * 0.37).sin() * 0.05, (k as f64 * 0.91).cos() * 0.05);
            let diff = objective_eq47(0.8, 0.2, 0.3, p) - j.eval(p);
            assert!((diff - c).abs() < 1e-15, "constant difference at {p}: {diff}");
        }
    }

    #[test]
    fn goal_terms_hand_worked() {
        // Moving east at 0.3, goal north-east far away: γd = π/4, γ0 = 0.3 π/4, xg = 0.05.
        let g = goal_guidance(Vec2::new(10.0, 10.0), Vec2::new(0.3, 0.0), 0.5, 0.05);
        assert!((g.gamma_d_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-15, "γd");
        assert!((g.gamma0 - 0.3 * std::f64::consts::FRAC_PI_4).abs() < 1e-15, "γ0");
        assert!((g.xg - 0.05).abs() < 1e-15 && g.desired_speed_mps == 0.5, "speed demand clamped");
    }
}
