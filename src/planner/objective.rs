//! Goal guidance (9)-(10) and the evaluation function (47)-(50), with the GG speed demand.

use crate::geometry::{angle_of, wrap_angle};
use crate::model::SpeedDemand;
use crate::Vec2;

/// The goal terms (9)-(10), (42) and the project's speed demand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalTerms {
    /// `Vd = min(Vmax, |G - R|)` (10); with `speed_demand = "heading"` times [`heading_factor`]
    /// (zero with the goal more than 120° off the velocity).
    pub desired_speed_mps: f64,
    /// `γd`: angle from v to the goal direction (9).
    pub gamma_d_rad: f64,
    /// `γ0 = Vr γd`: the GG line (42) is `y = γ0`.
    pub gamma0: f64,
    /// Speed demand `xg = clamp(Vd - Vr, -T1 amax, T1 amax)`.
    pub xg: f64,
}

/// The share of the desired speed kept for a goal at `γd` from the velocity
/// (`planner.speed_demand = "heading"`): 1 while the goal is within ±90°, falling as
/// `1 + 2 cos γd` to 0 at ±120°, and 0 beyond. A robot whose goal is behind it brakes to rest
/// and starts again towards the goal (at rest the virtual velocity points at it): an
/// omni-directional robot need not keep its speed to turn. Kept at Vmax, a robot carried away
/// from its goal travelled on: two robots side by side, each wanting to turn towards the
/// other, went 90 m at Vmax away from both goals (blocks_4x9); and slowing down only part of
/// the way left robots creeping backwards at a speed where the demand and the speed balance.
pub(super) fn heading_factor(gamma_d_rad: f64) -> f64 {
    (1.0 + 2.0 * crate::math::cos(gamma_d_rad)).clamp(0.0, 1.0)
}

/// GG-dynamics (9)-(10) as used by BDMP: the goal as a special obstacle with `V = Vr`, `α = 0`.
pub fn goal_guidance(
    to_goal: Vec2,
    velocity: Vec2,
    max_speed_mps: f64,
    constraint_radius: f64,
    demand: SpeedDemand,
) -> GoalTerms {
    goal_guidance_with(to_goal, velocity, None, angle_of(velocity), max_speed_mps, constraint_radius, demand)
}

/// [`goal_guidance`] with the angles of `to_goal` and `velocity` the caller has computed (the
/// same values, so the same bits): `heading_rad` is `angle_of(velocity)`, the heading `θr` of
/// the decision space, and `goal_rad` is `angle_of(to_goal)` where the pass to the right left
/// the goal's direction as it is (`None`: computed here).
pub(super) fn goal_guidance_with(
    to_goal: Vec2,
    velocity: Vec2,
    goal_rad: Option<f64>,
    heading_rad: f64,
    max_speed_mps: f64,
    constraint_radius: f64,
    demand: SpeedDemand,
) -> GoalTerms {
    let speed = velocity.length();
    let gamma_d_rad = if to_goal.length_squared() > 0.0 {
        wrap_angle(goal_rad.unwrap_or_else(|| angle_of(to_goal)) - heading_rad)
    } else {
        0.0
    };
    let share = match demand {
        SpeedDemand::Heading => heading_factor(gamma_d_rad),
        SpeedDemand::Distance => 1.0,
    };
    let desired_speed_mps = max_speed_mps.min(to_goal.length()) * share;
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
    fn the_goal_behind_asks_for_rest() {
        // Moving east at 0.3 with the goal 10 m due west: Vd 0, so xg is full braking; at 100°
        // off, 1 + 2 cos 100° = 0.653 of Vmax; within 90° all of it; the paper's demand ignores
        // the heading.
        let behind = goal_guidance(Vec2::new(-10.0, 0.0), Vec2::new(0.3, 0.0), 0.5, 0.05, SpeedDemand::Heading);
        assert_eq!((behind.desired_speed_mps, behind.xg), (0.0, -0.05));
        let side =
            goal_guidance(unit_at(100f64.to_radians()) * 10.0, Vec2::new(0.3, 0.0), 0.5, 0.05, SpeedDemand::Heading);
        assert!((side.desired_speed_mps - 0.5 * (1.0 + 2.0 * 100f64.to_radians().cos())).abs() < 1e-12);
        let ahead = goal_guidance(unit_at(1.5) * 10.0, Vec2::new(0.3, 0.0), 0.5, 0.05, SpeedDemand::Heading);
        assert_eq!(ahead.desired_speed_mps, 0.5);
        let paper = goal_guidance(Vec2::new(-10.0, 0.0), Vec2::new(0.3, 0.0), 0.5, 0.05, SpeedDemand::Distance);
        assert_eq!((paper.desired_speed_mps, paper.xg), (0.5, 0.05));
    }

    fn unit_at(a: f64) -> Vec2 {
        Vec2::new(a.cos(), a.sin())
    }

    #[test]
    fn goal_terms_hand_worked() {
        // Moving east at 0.3, goal north-east far away: γd = π/4, γ0 = 0.3 π/4, xg = 0.05.
        let g = goal_guidance(Vec2::new(10.0, 10.0), Vec2::new(0.3, 0.0), 0.5, 0.05, SpeedDemand::Heading);
        assert!((g.gamma_d_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-15, "γd");
        assert!((g.gamma0 - 0.3 * std::f64::consts::FRAC_PI_4).abs() < 1e-15, "γ0");
        assert!((g.xg - 0.05).abs() < 1e-15 && g.desired_speed_mps == 0.5, "speed demand clamped");
    }
}
