//! The omni-directional platform (12): `M q̈ + f q̇ + g = τ` with `M = m I`, viscous friction
//! `f`, `g = 0`, and the computed torque (13).

use crate::Vec2;

/// Parameters of (12) for a planar omni-directional robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantModel {
    /// Mass m, kg.
    pub mass_kg: f64,
    /// Viscous friction coefficient, N·s/m.
    pub friction_nspm: f64,
}

/// Position and velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    /// q, m.
    pub position: Vec2,
    /// q̇, m/s.
    pub velocity: Vec2,
}

impl PlantModel {
    /// q̈ from (12) under force `tau`.
    pub fn acceleration(&self, velocity: Vec2, tau: Vec2) -> Vec2 {
        (tau - velocity * self.friction_nspm) / self.mass_kg
    }

    /// Advances the state by `dt_s` with `tau` held (zero-order hold), by classical RK4.
    pub fn step(&self, state: PlantState, tau: Vec2, dt_s: f64) -> PlantState {
        let f = |v: Vec2| self.acceleration(v, tau);
        let k1v = f(state.velocity);
        let k1x = state.velocity;
        let k2v = f(state.velocity + k1v * (dt_s / 2.0));
        let k2x = state.velocity + k1v * (dt_s / 2.0);
        let k3v = f(state.velocity + k2v * (dt_s / 2.0));
        let k3x = state.velocity + k2v * (dt_s / 2.0);
        let k4v = f(state.velocity + k3v * dt_s);
        let k4x = state.velocity + k3v * dt_s;
        PlantState {
            position: state.position + (k1x + k2x * 2.0 + k3x * 2.0 + k4x) * (dt_s / 6.0),
            velocity: state.velocity + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt_s / 6.0),
        }
    }
}

/// Computed torque (13): `τ = M̂ u + f̂ q̇ + ĝ`, with the controller's model estimate; when the
/// estimate is exact, (14) `q̈ = u`.
pub fn computed_torque(estimate: &PlantModel, u: Vec2, velocity: Vec2) -> Vec2 {
    u * estimate.mass_kg + velocity * estimate.friction_nspm
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_model_gives_q_ddot_equal_u() {
        let m = PlantModel { mass_kg: 50.0, friction_nspm: 0.0 };
        let u = Vec2::new(0.3, -0.4);
        let s = m.step(
            PlantState { position: Vec2::ZERO, velocity: Vec2::new(0.1, 0.0) },
            computed_torque(&m, u, Vec2::new(0.1, 0.0)),
            0.5,
        );
        assert!((s.velocity - Vec2::new(0.25, -0.2)).length() < 1e-15, "v + u t");
        assert!((s.position - Vec2::new(0.0875, -0.05)).length() < 1e-15, "v t + u t²/2");
    }
}
